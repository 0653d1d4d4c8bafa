#pragma once
#include "Command.hpp"
#include "afm/terrain/Synth.hpp"

namespace afm::cli {

class SynthCommand final : public Command {
 public:
  [[nodiscard]] const char* name() const override { return "synth"; }
  [[nodiscard]] const char* description() const override {
    return "Write soundings of a synthetic Charles-River-like basin (XYZ, UTM 19N)";
  }
  void setup(CLI::App& app) override;
  int run() override;

 private:
  terrain::SynthOptions options_;
  std::string output_;
  std::string kind_ = "basin";
};

}  // namespace afm::cli
