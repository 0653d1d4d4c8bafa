#pragma once
//! A progress bar on stderr, shown only when stderr is a terminal (quiet otherwise, so logs
//! and CI output stay clean).

#include <chrono>
#include <cstdint>
#include <string>

namespace afm {

class Progress {
 public:
  //! `label` is printed before the bar; `total` is the number of units of work. With
  //! `countsAndEta`, the bar also shows "done/total" and the time left at the pace so far.
  Progress(std::string label, std::uint64_t total, bool countsAndEta = false);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  //! Sets the units done so far; redraws at most ten times a second.
  void update(std::uint64_t done);
  //! Draws 100 % and ends the line.
  void finish();
  //! Whether anything is drawn (stderr is a terminal and AFM_NO_PROGRESS is unset).
  [[nodiscard]] bool enabled() const noexcept { return enabled_; }

 private:
  void draw(std::uint64_t done);
  std::string label_;
  std::uint64_t total_;
  bool enabled_;
  bool countsAndEta_;
  bool finished_ = false;
  bool started_ = false;
  std::uint64_t first_ = 0;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_{};
};

}  // namespace afm
