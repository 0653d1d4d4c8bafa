#pragma once
#include <string>

#include "Command.hpp"

namespace afm::cli {

class SweepCommand final : public Command {
 public:
  [[nodiscard]] const char* name() const override { return "sweep"; }
  [[nodiscard]] const char* description() const override {
    return "Fly every combination of a sweep file's axes and seeds; one table of metrics and a summary";
  }
  void setup(CLI::App& app) override;
  int run() override;

 private:
  std::string sweepFile_;
  std::string output_;
  unsigned jobs_ = 0;
};

}  // namespace afm::cli
