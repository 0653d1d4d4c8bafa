#include "MetricsCommand.hpp"

#include <iostream>

#include "afm/analysis/LogImport.hpp"
#include "afm/analysis/RunEvaluation.hpp"
#include "afm/analysis/TruthCheck.hpp"
#include "afm/core/Error.hpp"
#include "afm/core/Numbers.hpp"
#include "afm/io/RunDirectory.hpp"
#include "afm/terrain/Terrain.hpp"
#include "afm/terrain/TinFile.hpp"

namespace afm::cli {

void MetricsCommand::setup(CLI::App& app) {
  app.add_option("run", runDir_, "The run directory (afm simulate -o)")->required();
  app.add_option("--truth", truth_, "The TIN the run flew over (.afmtin); the truth the run is judged by")->required();
  app.add_option("--level", level_, "Depth of the feature (m); default: the run's own detect_thresh");
  app.add_option("--cell-size-m", cellM_, "For a run without maps: the cell size its pings are mapped in (m)")
      ->capture_default_str();
  app.add_option("--detect-type", detectType_, "For a run without maps: what counts as a feature")
      ->capture_default_str();
  app.add_option("--follow-mode", follow_, "For a run without maps: contour, region or region_outside")
      ->capture_default_str();
  app.add_option("--contour-from", contourFrom_,
                 "How the run's pings become the contour judged in its zone: edgels or tin")
      ->capture_default_str();
  app.add_option("--baseline", baseline_, "A baseline run (a lawnmower) judged the same way, to compare with");
  app.add_flag("--allow-other-truth", allowOtherTruth_,
               "Only warn when --truth is not the TIN the run was simulated over (hash, CRS or origin differ)");
  app.add_flag("--hits", withHits_, "Keep the feature-hits curves (hits, hits_path_m) in the report");
  addJsonOption(app);
}

int MetricsCommand::run() {
  if (!(cellM_ > 0)) throw UsageError("value of --cell-size-m is " + formatDouble(cellM_) + ", but should be > 0");
  analysis::EvaluationOptions o;
  o.levelM = level_;
  o.cellM = cellM_;
  o.detectType = mapping::parseDetectType(detectType_);
  o.follow = mapping::parseFollowMode(follow_);
  o.contourFrom = analysis::parseContourFrom(contourFrom_);
  const auto run = io::openRunDirectory(runDir_);
  analysis::requireSimulatedRun(run, "afm metrics",
                                "judge its contour against a reference survey instead: afm contour " + runDir_ +
                                    " -o mapped.gpkg, then afm contour-compare mapped.gpkg --truth SURVEY");
  const terrain::TinTerrain truth(terrain::readTin(truth_));
  nlohmann::json report;
  report["run"] = runDir_;
  report["truth"] = truth_;
  auto checkTruth = [&](const io::RunDirectory& r, const std::string& name) {
    const std::string w =
        analysis::refuseOtherTruth(analysis::truthMismatch(r, truth_, truth.tin()), truth_, name, allowOtherTruth_);
    if (w.empty()) return;
    warn(w);
    report["warnings"].push_back(w);
  };
  checkTruth(run, runDir_);
  std::optional<io::RunDirectory> baseRun;
  if (!baseline_.empty()) {
    baseRun = io::openRunDirectory(baseline_);
    analysis::requireSimulatedRun(*baseRun, "afm metrics --baseline", "give a run of afm simulate as the baseline");
    checkTruth(*baseRun, baseline_);
  }
  nlohmann::json metrics = analysis::evaluateRun(run, truth, o);
  if (!baseline_.empty()) {
    // The baseline is judged at the run's level and cell size.
    analysis::EvaluationOptions ob = o;
    ob.levelM = metrics["level_m"].get<double>();
    ob.cellM = metrics["cell_size_m"].get<double>();
    ob.contourFrom = analysis::ContourFrom::Tin;  // a survey's soundings are contoured through their TIN
    nlohmann::json base = analysis::evaluateRun(*baseRun, truth, ob);
    report["versus_baseline"] = analysis::compareWithBaseline(metrics, base);
    if (!withHits_) {
      base.erase("hits");
      base.erase("hits_path_m");
    }
    report["baseline"] = std::move(base);
    report["baseline"]["run"] = baseline_;
  }
  if (!withHits_) {
    metrics.erase("hits");
    metrics.erase("hits_path_m");
  }
  report["metrics"] = std::move(metrics);
  emit(report);
  return 0;
}

}  // namespace afm::cli
