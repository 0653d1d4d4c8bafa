#pragma once
#include <string>

#include "Command.hpp"

namespace afm::cli {

//! afm plot: the figures of a run directory as PNG, SVG or PDF.
class PlotCommand final : public Command {
 public:
  [[nodiscard]] const char* name() const override { return "plot"; }
  [[nodiscard]] const char* description() const override {
    return "Draw a run's tracks, maps, feature hits and navigation error (PNG, SVG, PDF)";
  }
  void setup(CLI::App& app) override;
  int run() override;

 private:
  std::string input_;
  std::string output_;
  std::string truth_;
  bool allowOtherTruth_ = false;
  std::string kind_ = "all";
  double level_ = 0;
  CLI::Option* levelOption_ = nullptr;
  int widthPx_ = 1200;
  int heightPx_ = 900;
};

}  // namespace afm::cli
