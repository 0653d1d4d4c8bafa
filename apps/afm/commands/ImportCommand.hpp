#pragma once
#include "Command.hpp"
#include "afm/terrain/Import.hpp"

namespace afm::cli {

class ImportCommand final : public Command {
 public:
  [[nodiscard]] const char* name() const override { return "import"; }
  [[nodiscard]] const char* description() const override {
    return "Build a TIN (.afmtin) from soundings, rasters and charts";
  }
  void setup(CLI::App& app) override;
  int run() override;

 private:
  terrain::ImportOptions options_;
  std::string output_;
  std::string zPositive_ = "auto";
  std::string duplicates_ = "shoalest";
  std::string origin_;
  double maxEdge_ = 0;
};

}  // namespace afm::cli
