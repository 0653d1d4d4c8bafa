#include "SweepCommand.hpp"

#include <atomic>
#include <csignal>
#include <iostream>
#include <optional>

#include "afm/core/Error.hpp"
#include "afm/core/Progress.hpp"
#include "afm/sweep/Sweep.hpp"

namespace afm::cli {
namespace {

std::atomic<bool> interrupted{false};

extern "C" void onInterrupt(int) {
  interrupted.store(true);
  // A second Ctrl-C ends the process at once; the journal keeps every finished run.
  std::signal(SIGINT, SIG_DFL);
}

}  // namespace

void SweepCommand::setup(CLI::App& app) {
  app.add_option("sweep", sweepFile_, "The sweep file: cases, axes, seeds (docs/formats.md)")->required();
  addOutputOption(app, "-o,--output", output_, "The sweep directory: journal, runs.csv, summary.csv")->required();
  app.add_option("-j,--jobs", jobs_, "Runs flown at once; 0: one per core")->capture_default_str();
  addJsonOption(app);
}

int SweepCommand::run() {
  // Under mpirun or srun (a build with AFM_WITH_MPI), rank 0 speaks for the sweep; the other
  // ranks fly runs and say nothing, not even the errors rank 0 reports. They end quietly when
  // rank 0 fails, so that the launcher does not end the job before rank 0 has said why.
  const sweep::MpiWorld world;
  const std::optional<sweep::SweepFile> loaded = sweep::loadSweepFileOnRanks(sweepFile_, world);
  if (world.rank() != 0) {
    if (!loaded) return 0;
    try {
      sweep::SweepOptions o;
      o.outDir = output_;
      sweep::runSweepMpi(*loaded, o, world);
    } catch (const Error& e) {
      return static_cast<int>(e.code());
    }
    return 0;
  }
  const sweep::SweepFile& file = *loaded;
  Progress bar("sweep", file.runs(), true);
  sweep::SweepOptions o;
  o.outDir = output_;
  o.jobs = jobs_;
  o.stop = &interrupted;
  o.progress = [&](std::size_t done, std::size_t) { bar.update(done); };
  interrupted = false;
  auto* previous = std::signal(SIGINT, onInterrupt);
  sweep::SweepOutcome r;
  try {
    r = sweep::runSweepMpi(file, o, world);
  } catch (...) {
    std::signal(SIGINT, previous);
    throw;
  }
  std::signal(SIGINT, previous);
  if (r.interrupted) {
    std::cerr << "\nafm sweep: interrupted with " << r.resumed + r.computed << " of " << r.runs
              << " runs done; run the same command again to resume\n";
    return 130;
  }
  bar.finish();
  if (r.failed > 0) {
    warn(std::to_string(r.failed) + " of " + std::to_string(r.runs) + " runs failed; their errors are in the error " +
         "column of " + r.table.string());
  }
  nlohmann::json report;
  report["sweep"] = sweepFile_;
  report["output"] = output_;
  report["runs"] = r.runs;
  report["resumed"] = r.resumed;
  report["computed"] = r.computed;
  report["failed"] = r.failed;
  report["table"] = r.table.string();
  report["summary"] = r.summary.string();
  report["processes"] = world.size();
  emit(report);
  return 0;
}

}  // namespace afm::cli
