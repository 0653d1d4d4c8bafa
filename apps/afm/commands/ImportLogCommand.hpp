#pragma once
#include <optional>
#include <string>

#include "Command.hpp"

namespace afm::cli {

class ImportLogCommand final : public Command {
 public:
  [[nodiscard]] const char* name() const override { return "import-log"; }
  [[nodiscard]] const char* description() const override {
    return "Turn a vehicle's log (CSV) into a run directory, its pings mapped with trench_finder's detector";
  }
  void setup(CLI::App& app) override;
  int run() override;

 private:
  std::string log_, output_, origin_, zone_, detectType_ = "contour", followMode_ = "contour";
  std::optional<std::string> crs_, targetCrs_, fixes_, tide_;
  double levelM_ = 0, cellM_ = 10, deadBandM_ = 0.02;
  int filterWindow_ = 5;
};

class ExportLogCommand final : public Command {
 public:
  [[nodiscard]] const char* name() const override { return "export-log"; }
  [[nodiscard]] const char* description() const override {
    return "Write a run directory's pings as a vehicle log (CSV) that afm import-log reads";
  }
  void setup(CLI::App& app) override;
  int run() override;

 private:
  std::string runDir_, output_, positions_ = "north,east";
  bool noFiltered_ = false;
};

}  // namespace afm::cli
