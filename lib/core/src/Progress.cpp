#include "afm/core/Progress.hpp"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>

namespace afm {

Progress::Progress(std::string label, std::uint64_t total)
    : label_(std::move(label)),
      total_(total == 0 ? 1 : total),
      enabled_(::isatty(STDERR_FILENO) == 1 && std::getenv("AFM_NO_PROGRESS") == nullptr) {}

Progress::~Progress() {
  if (enabled_ && !finished_) std::fputs("\n", stderr);
}

void Progress::update(std::uint64_t done) {
  if (!enabled_) return;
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
  constexpr int width = 40;
  double frac = static_cast<double>(done > total_ ? total_ : done) / static_cast<double>(total_);
  int filled = static_cast<int>(frac * width);
  std::string bar(static_cast<size_t>(filled), '#');
  bar.append(static_cast<size_t>(width - filled), '.');
  std::fprintf(stderr, "\r%s [%s] %3d%%", label_.c_str(), bar.c_str(), static_cast<int>(frac * 100.0));
  std::fflush(stderr);
}

}  // namespace afm
