#pragma once
//! The afm version, for reports and file headers.

namespace afm {
const char* version() noexcept;
}  // namespace afm
