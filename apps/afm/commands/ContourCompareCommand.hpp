#pragma once
#include <optional>
#include <string>

#include "Command.hpp"

namespace afm::cli {

class ContourCompareCommand final : public Command {
 public:
  [[nodiscard]] const char* name() const override { return "contour-compare"; }
  [[nodiscard]] const char* description() const override {
    return "Measure how far a reconstructed isobath lies from the true one";
  }
  void setup(CLI::App& app) override;
  int run() override;

 private:
  std::string recon_;
  std::string truth_;
  bool allowOtherTruth_ = false;
  std::string output_;
  std::optional<double> level_;
  std::optional<double> toleranceM_;
  std::string order_ = "1a";
  std::optional<double> maxP95M_;
  std::optional<double> minCompleteness_;
  double densifyM_ = 1;
  std::string method_;
  std::string zone_;
};

}  // namespace afm::cli
