#include "afm/core/Memory.hpp"

#include <sys/mman.h>

#include <cstdint>

namespace afm {

void adviseHugePages(void* data, std::size_t bytes) {
#ifdef MADV_HUGEPAGE
  constexpr std::uintptr_t kHuge = 2U << 20;
  if (data == nullptr || bytes < kHuge) return;
  const auto begin = (reinterpret_cast<std::uintptr_t>(data) + kHuge - 1) & ~(kHuge - 1);
  const auto end = (reinterpret_cast<std::uintptr_t>(data) + bytes) & ~(kHuge - 1);
  // The aligned start as an offset into the block: no pointer is made from an integer.
  const auto addr = reinterpret_cast<std::uintptr_t>(data);
  if (end > begin) madvise(static_cast<char*>(data) + (begin - addr), end - begin, MADV_HUGEPAGE);
#else
  (void)data;
  (void)bytes;
#endif
}

}  // namespace afm
