#pragma once
#include <string>
#include <vector>

#include "Command.hpp"

namespace afm::cli {

class SimulateCommand final : public Command {
 public:
  [[nodiscard]] const char* name() const override { return "simulate"; }
  [[nodiscard]] const char* description() const override {
    return "Fly a mission script over a TIN and write a run directory";
  }
  void setup(CLI::App& app) override;
  int run() override;

 private:
  std::string mission_;
  std::string terrain_;
  std::string output_;
  std::uint64_t seed_ = 1;
  std::vector<std::string> overrides_;
};

}  // namespace afm::cli
