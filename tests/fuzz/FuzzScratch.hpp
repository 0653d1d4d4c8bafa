#pragma once
// The scratch folder of a fuzz target whose reader takes a path: one folder a process in the
// temporary directory, removed with what it holds when the target exits. libFuzzer ends a
// timed run with exit(0), which runs the destructor of the function-local static below, so
// a fuzz pass leaves nothing behind; a crash leaves the folder, beside its finding.
#include <unistd.h>

#include <filesystem>
#include <string>
#include <system_error>

namespace afm::fuzz {

class ScratchDir {
 public:
  explicit ScratchDir(const std::string& target)
      : path_(std::filesystem::temp_directory_path() / ("afm-" + target + "-" + std::to_string(::getpid()))) {
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  ScratchDir(const ScratchDir&) = delete;
  ScratchDir& operator=(const ScratchDir&) = delete;
  ScratchDir(ScratchDir&&) = delete;
  ScratchDir& operator=(ScratchDir&&) = delete;

  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

//! The target's folder, made on the first call (TARGET names it: afm-TARGET-PID).
inline const std::filesystem::path& scratchDir(const std::string& target) {
  static const ScratchDir dir(target);
  return dir.path();
}

}  // namespace afm::fuzz
