#pragma once
// The scratch folder of a fuzz target whose reader takes a path: one folder a process in the
// temporary directory, removed with what it holds when the target exits. libFuzzer ends a
// timed run with exit(0), which runs the destructor of the function-local static below, so
// a fuzz pass leaves nothing behind; a crash leaves the folder, beside its finding.
#include <unistd.h>

#include <filesystem>
#include <string>

#include "../support/TempFolder.hpp"

namespace afm::fuzz {

//! The target's folder, made on the first call (TARGET names it: afm-TARGET-PID).
inline const std::filesystem::path& scratchDir(const std::string& target) {
  static const test::TempFolder dir("afm-" + target + "-" + std::to_string(::getpid()));
  return dir.path();
}

}  // namespace afm::fuzz
