#pragma once
// Helpers shared by the tests: a scratch directory per test and the paths of
// the bundled data and of the afm binary.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "TempFolder.hpp"
#include "afm/core/Error.hpp"

namespace afm::test {

inline std::filesystem::path dataDir() {
  return AFM_TEST_DATA_DIR;
}
inline std::filesystem::path afmBinary() {
  return AFM_BINARY;
}

/// Writes `text` to `path` as it is (binary).
inline void writeFile(const std::filesystem::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

/// What afm::Error `f` throws, or "(no error)".
inline std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

/// A fresh, empty directory named after the running test, removed at the end.
class ScratchDir {
 public:
  // The process id keeps two test runs on one machine (two build trees) apart.
  ScratchDir() : folder_("afm-test-" + std::to_string(::getpid()) + "-" + testName()) {}
  [[nodiscard]] const std::filesystem::path& path() const { return folder_.path(); }
  [[nodiscard]] std::filesystem::path operator/(const std::string& name) const { return folder_.path() / name; }
  /// The names of the files in the directory, sorted.
  [[nodiscard]] std::vector<std::string> files() const {
    std::vector<std::string> names;
    for (const auto& e : std::filesystem::directory_iterator(folder_.path())) {
      names.push_back(e.path().filename().string());
    }
    std::sort(names.begin(), names.end());
    return names;
  }

 private:
  static std::string testName() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    std::string name = std::string(info->test_suite_name()) + "." + info->name();
    for (auto& c : name) {
      if (c == '/') c = '_';
    }
    return name;
  }
  TempFolder folder_;
};

}  // namespace afm::test
