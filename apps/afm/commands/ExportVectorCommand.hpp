#pragma once
#include <optional>
#include <string>

#include "Command.hpp"

namespace afm::cli {

class ExportVectorCommand final : public Command {
 public:
  [[nodiscard]] const char* name() const override { return "export-vector"; }
  [[nodiscard]] const char* description() const override {
    return "Write a run's tracks, pings, edgels, fixes and zone as vector layers";
  }
  void setup(CLI::App& app) override;
  int run() override;

 private:
  std::string input_;
  std::string output_;
  std::optional<double> level_;
  bool pings_ = false;
  bool noPings_ = false;
};

}  // namespace afm::cli
