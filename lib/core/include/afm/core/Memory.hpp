#pragma once
//! Large arrays and the cost of fresh memory. Every 4 KiB page a process touches for the
//! first time is a page fault; on virtual machines that can cost ~10 µs, so a 1 M-vertex
//! TIN (≈ 75 MB) spends more time faulting than computing. Asking the kernel for
//! transparent huge pages (2 MiB) on the big arrays cuts the faults 512-fold.

#include <cstddef>
#include <vector>

namespace afm {

//! Advises the kernel to back [data, data + bytes) with transparent huge pages (Linux
//! madvise MADV_HUGEPAGE on the 2 MiB-aligned part). Harmless where unsupported.
void adviseHugePages(void* data, std::size_t bytes);

//! Resizes an empty vector to n value-initialised elements, advising huge pages for its
//! storage before the elements are first touched.
template <class T>
void resizeHuge(std::vector<T>& v, std::size_t n) {
  v.reserve(n);
  adviseHugePages(v.data(), n * sizeof(T));
  v.resize(n);
}

}  // namespace afm
