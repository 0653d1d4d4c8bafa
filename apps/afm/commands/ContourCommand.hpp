#pragma once
#include <optional>
#include <string>
#include <vector>

#include "Command.hpp"

namespace afm::cli {

class ContourCommand final : public Command {
 public:
  [[nodiscard]] const char* name() const override { return "contour"; }
  [[nodiscard]] const char* description() const override {
    return "Write the isobaths of a TIN, or the isobath a run mapped";
  }
  void setup(CLI::App& app) override;
  int run() override;

 private:
  std::string input_;
  std::string output_;
  std::vector<double> levels_;
  double interval_ = 0;
  std::optional<double> level_;
  std::string method_ = "edgels";
  std::optional<double> maxGapM_;

  int runDirectory();
};

}  // namespace afm::cli
