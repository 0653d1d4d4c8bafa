#pragma once
//! A named pipe that a thread fills with one line of up to 10 GB (no line break), for tests of
//! the line-length limit: a reader must stop after about 1 MiB instead of reading it whole.
//! `written()` says how many bytes the reader took before it closed the pipe.

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdint>
#include <filesystem>
#include <string>
#include <thread>

namespace afm::test {

class EndlessLine {
 public:
  //! `head` is written first (a header line, say), then the endless line.
  EndlessLine(std::filesystem::path path, std::string head = {}) : path_(std::move(path)) {
    std::signal(SIGPIPE, SIG_IGN);  // a closed reader makes write() fail with EPIPE
    ::mkfifo(path_.c_str(), 0600);
    writer_ = std::thread([this, head = std::move(head)] {
      const int fd = ::open(path_.c_str(), O_WRONLY);
      if (fd < 0) return;
      const std::string block(64 * 1024, 'x');
      bool ok = head.empty() || ::write(fd, head.data(), head.size()) == static_cast<ssize_t>(head.size());
      constexpr std::uint64_t kTenGb = 10ULL * 1000 * 1000 * 1000;
      while (ok && written_ < kTenGb) {
        const ssize_t n = ::write(fd, block.data(), block.size());
        if (n <= 0) break;
        written_ += static_cast<std::uint64_t>(n);
      }
      ::close(fd);
      done_ = true;
    });
  }
  ~EndlessLine() {
    // Unblocks a writer still waiting for a reader, then lets it see the pipe closed.
    while (!done_) {
      const int fd = ::open(path_.c_str(), O_RDONLY | O_NONBLOCK);
      if (fd >= 0) ::close(fd);
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    writer_.join();
    std::filesystem::remove(path_);
  }
  EndlessLine(const EndlessLine&) = delete;
  EndlessLine& operator=(const EndlessLine&) = delete;

  [[nodiscard]] const std::filesystem::path& path() const { return path_; }
  //! Bytes of the endless line written so far (taken by the reader, or in the pipe's buffer).
  [[nodiscard]] std::uint64_t written() const { return written_; }

 private:
  std::filesystem::path path_;
  std::atomic<std::uint64_t> written_{0};
  std::atomic<bool> done_{false};
  std::thread writer_;
};

}  // namespace afm::test
