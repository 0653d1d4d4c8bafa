#include "CorrectNavCommand.hpp"

#include "afm/analysis/RunNavCorrection.hpp"
#include "afm/io/RunDirectory.hpp"

namespace afm::cli {

void CorrectNavCommand::setup(CLI::App& app) {
  app.add_option("run", runDir_,
                 "The run directory to correct (afm simulate -o, or afm import-log -o for a vehicle's log)")
      ->required();
  addOutputOption(app, "-o,--output", output_, "The corrected run directory to write (a new directory)")->required();
  app.add_option("--fixes", fixes_, "A fixes CSV (t, north, east, sigma_m) instead of the run's fixes.csv");
  app.add_flag("--no-ties", noTies_, "Use the absolute fixes only, no relocation ties between contour passes");
  app.add_option("--tie-sigma-m", tieSigmaM_, "1σ of a relocation tie along the contour's normal (m)")
      ->check(positiveCheck())
      ->capture_default_str();
  app.add_option("--params", params_, "What to estimate besides the initial offset: heading, scale, offset, current")
      ->delimiter(',')
      ->check(oneOfCheck({"heading", "scale", "offset", "current"}))
      ->capture_default_str();
  app.add_option("--method", method_, "lsq (estimate θ) or linear (spread each fix's jump back over the track)")
      ->check(oneOfCheck({"lsq", "linear"}))
      ->capture_default_str();
  addJsonOption(app);
}

int CorrectNavCommand::run() {
  analysis::RunCorrectionOptions o;
  if (fixes_) o.fixesPath = *fixes_;
  o.ties = !noTies_;
  o.tieSigmaM = tieSigmaM_;
  o.params = params_;
  o.method = analysis::parseCorrectionMethod(method_);
  const auto run = io::openRunDirectory(runDir_);
  emit(analysis::correctRunNavigation(run, output_, o));
  return 0;
}

}  // namespace afm::cli
