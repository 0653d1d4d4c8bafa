#pragma once
// A folder of afm's tests and fuzz targets in the temporary directory: made empty when it is
// created, removed with what it holds when it is destroyed. Free of GoogleTest, so the fuzz
// targets (built without it) share it with the tests.
#include <filesystem>
#include <string>
#include <system_error>

namespace afm::test {

class TempFolder {
 public:
  //! The folder NAME in the temporary directory.
  explicit TempFolder(const std::string& name) : path_(std::filesystem::temp_directory_path() / name) {
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~TempFolder() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  TempFolder(const TempFolder&) = delete;
  TempFolder& operator=(const TempFolder&) = delete;
  TempFolder(TempFolder&&) = delete;
  TempFolder& operator=(TempFolder&&) = delete;

  [[nodiscard]] const std::filesystem::path& path() const { return path_; }

 private:
  std::filesystem::path path_;
};

}  // namespace afm::test
