#pragma once
#include <optional>
#include <string>
#include <vector>

#include "Command.hpp"

namespace afm::cli {

class CorrectNavCommand final : public Command {
 public:
  [[nodiscard]] const char* name() const override { return "correct-nav"; }
  [[nodiscard]] const char* description() const override {
    return "Estimate a run's navigation bias from its fixes and contour ties, and write the corrected run";
  }
  void setup(CLI::App& app) override;
  int run() override;

 private:
  std::string runDir_, output_, method_ = "lsq";
  std::optional<std::string> fixes_;
  std::vector<std::string> params_ = {"heading", "scale", "offset", "current"};
  bool noTies_ = false;
  double tieSigmaM_ = 5;
};

}  // namespace afm::cli
