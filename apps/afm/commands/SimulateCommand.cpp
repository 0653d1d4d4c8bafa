#include "SimulateCommand.hpp"

#include "afm/core/Progress.hpp"
#include "afm/sweep/SimulateRun.hpp"

namespace afm::cli {

void SimulateCommand::setup(CLI::App& app) {
  app.add_option("mission", mission_, "The mission script (.msn)")->required();
  app.add_option("--terrain", terrain_, "The TIN to fly over (.afmtin, from 'afm import')")->required();
  addOutputOption(app, "-o,--output", output_, "The run directory to write")->required();
  app.add_option("--seed", seed_, "Seed of every noise source of the run");
  app.add_option("--set", overrides_,
                 "Override a mission key: KEY[(UNIT)]=VALUE for a sensor key, BEHAVIOR.ARG=VALUE for an argument")
      ->allow_extra_args(false);
  addJsonOption(app);
}

int SimulateCommand::run() {
  sweep::SimulateOptions o;
  o.missionPath = mission_;
  o.terrainPath = terrain_;
  o.outputDir = output_;
  o.seed = seed_;
  o.overrides = overrides_;
  o.warning = [this](const std::string& w) { warn(w); };
  Progress bar("simulate", 1000);
  auto summary = sweep::simulateToDirectory(
      o, [&](double t, double total) { bar.update(static_cast<std::uint64_t>(1000.0 * t / std::max(total, 1e-9))); });
  bar.finish();
  summary["output"] = output_;
  emit(summary);
  return 0;
}

}  // namespace afm::cli
