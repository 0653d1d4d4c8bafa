#pragma once
#include <optional>
#include <string>

#include "Command.hpp"

namespace afm::cli {

class MetricsCommand final : public Command {
 public:
  [[nodiscard]] const char* name() const override { return "metrics"; }
  [[nodiscard]] const char* description() const override {
    return "Judge a run's feature map against the truth of a TIN, and against a baseline run";
  }
  void setup(CLI::App& app) override;
  int run() override;

 private:
  std::string runDir_, truth_, baseline_, detectType_ = "contour", follow_ = "contour", contourFrom_ = "edgels";
  std::optional<double> level_;
  bool allowOtherTruth_ = false;
  double cellM_ = 10;
  bool withHits_ = false;
};

}  // namespace afm::cli
