#pragma once
//! Atomic output: write to a temporary name beside the target, then rename into place, so
//! that a failed command leaves no partial file. Throws afm::IoError.

#include <cstddef>
#include <filesystem>
#include <string>

namespace afm {

//! A temporary path beside `target` that keeps the target's extension (so GDAL/OGR pick the
//! same driver), removed on destruction unless commit() renamed it onto the target. It is
//! removed too when the process is stopped by SIGINT, SIGTERM or SIGHUP: the first
//! AtomicOutput installs a handler for each of these the process leaves at its default,
//! which removes the temporaries under way and then lets the signal end the process.
class AtomicOutput {
 public:
  explicit AtomicOutput(std::filesystem::path target);
  ~AtomicOutput();
  AtomicOutput(const AtomicOutput&) = delete;
  AtomicOutput& operator=(const AtomicOutput&) = delete;

  //! Where to write now.
  [[nodiscard]] const std::filesystem::path& tempPath() const noexcept { return temp_; }
  //! The final name.
  [[nodiscard]] const std::filesystem::path& target() const noexcept { return target_; }
  //! Renames the temporary file or directory onto the target (replacing it).
  void commit();

 private:
  std::filesystem::path target_;
  std::filesystem::path temp_;
  bool committed_ = false;
  int slot_ = -1;  //!< its place in the list SIGINT and SIGTERM clean up
};

//! Writes `bytes` to `target` atomically.
void writeFileAtomically(const std::filesystem::path& target, const std::string& bytes);

//! Reads a whole file; throws IoError naming the file when it cannot be read.
std::string readFile(const std::filesystem::path& path);

//! The longest line readTextFile accepts: 1 MiB (docs/errors.md, "Limits").
inline constexpr std::size_t kMaxLineBytes = std::size_t{1} << 20;

//! Reads a whole text file (or a pipe) in blocks, and stops with afm::ParseError naming the
//! file and the line as soon as a line grows longer than `maxLineBytes`, so that a file
//! without line breaks is refused after reading about that many bytes rather than read
//! whole. A UTF-8 byte-order mark at the start is dropped. Throws IoError as readFile does.
std::string readTextFile(const std::filesystem::path& path, std::size_t maxLineBytes = kMaxLineBytes);

}  // namespace afm
