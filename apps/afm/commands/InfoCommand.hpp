#pragma once
#include "Command.hpp"

namespace afm::cli {

class InfoCommand final : public Command {
 public:
  [[nodiscard]] const char* name() const override { return "info"; }
  [[nodiscard]] const char* description() const override { return "Describe a TIN file as JSON"; }
  void setup(CLI::App& app) override;
  int run() override;

 private:
  std::string input_;
};

}  // namespace afm::cli
