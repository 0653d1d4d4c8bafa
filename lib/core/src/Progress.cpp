#include "afm/core/Progress.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace afm {

Progress::Progress(std::string label, std::uint64_t total, bool countsAndEta)
    : label_(std::move(label)),
      total_(total == 0 ? 1 : total),
      enabled_(::isatty(STDERR_FILENO) == 1 && std::getenv("AFM_NO_PROGRESS") == nullptr),
      countsAndEta_(countsAndEta),
      start_(std::chrono::steady_clock::now()) {}

Progress::~Progress() {
  if (enabled_ && !finished_) std::fputs("\n", stderr);
}

void Progress::update(std::uint64_t done) {
  if (!enabled_) return;
  if (!started_) {
    // Work done before the first update (a resumed sweep's) does not count for the pace.
    started_ = true;
    first_ = done;
    start_ = std::chrono::steady_clock::now();
  }
  auto now = std::chrono::steady_clock::now();
  if (now - last_ < std::chrono::milliseconds(100)) return;
  last_ = now;
  draw(done);
}

void Progress::finish() {
  if (!enabled_ || finished_) return;
  draw(total_);
  std::fputs("\n", stderr);
  finished_ = true;
}

void Progress::draw(std::uint64_t done) {
  constexpr int kWidth = 40;
  double frac = static_cast<double>(done > total_ ? total_ : done) / static_cast<double>(total_);
  int filled = static_cast<int>(frac * kWidth);
  std::string bar(static_cast<size_t>(filled), '#');
  bar.append(static_cast<size_t>(kWidth - filled), '.');
  std::fprintf(stderr, "\r%s [%s] %3d%%", label_.c_str(), bar.c_str(), static_cast<int>(frac * 100.0));
  if (countsAndEta_) {
    const auto shown = done > total_ ? total_ : done;
    std::fprintf(stderr, " %llu/%llu", static_cast<unsigned long long>(shown), static_cast<unsigned long long>(total_));
    // The time left at the pace since the start; the first update gives no pace yet.
    const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    if (shown > first_ && shown < total_) {
      const double left = elapsed / static_cast<double>(shown - first_) * static_cast<double>(total_ - shown);
      const auto s = static_cast<unsigned long long>(std::llround(left));
      std::fprintf(stderr, " ETA %lluh%02llum%02llus  ", s / 3600, s / 60 % 60, s % 60);
    } else {
      std::fputs("                ", stderr);
    }
  }
  std::fflush(stderr);
}

}  // namespace afm
