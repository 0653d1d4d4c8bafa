#include "ContourCompareCommand.hpp"

#include <iostream>

#include "afm/analysis/ContourCompare.hpp"
#include "afm/analysis/TruthCheck.hpp"
#include "afm/core/Error.hpp"

namespace afm::cli {

void ContourCompareCommand::setup(CLI::App& app) {
  app.add_option("recon", recon_, "The reconstructed contour: a vector file (e.g. the output of afm contour RUN_DIR)")
      ->required();
  app.add_option("--truth", truth_, "The true contour: a vector file of lines, or a TIN (.afmtin)")->required();
  app.add_option("--level", level_, "Depth of the isobath (m); default: the recon's single level attribute");
  auto* tol = app.add_option("--tolerance-m", toleranceM_, "Tolerance T (m); default: the S-44 THU at the level")
                  ->check(positiveCheck());
  app.add_option("--s44-order", order_, "IHO S-44 order for the default tolerance: exclusive, special, 1a, 1b, 2")
      ->excludes(tol);
  app.add_option("--max-p95-m", maxP95M_, "Exit 1 when the larger p95 distance of both directions exceeds this (m)")
      ->check(nonNegativeCheck());
  app.add_option("--min-completeness", minCompleteness_, "Exit 1 when the completeness falls below this share")
      ->check(rangeCheck(0.0, 1.0));
  app.add_option("--densify-m", densifyM_, "Longest piece between sample points (m), default 1")
      ->check(positiveCheck());
  app.add_option("--method", method_, "The recon's method to compare when it holds several (default edgels)");
  app.add_option("--zone", zone_,
                 "Judge inside this zone only: a run directory (its mission's zone) or N,S,E,W (local frame, m)");
  app.add_flag("--allow-other-truth", allowOtherTruth_,
               "Only warn when --truth is not the TIN the run was simulated over (hash, CRS or origin differ)");
  addJsonOption(app);
  // Before --json, -o wrote the report; it is kept as a deprecated alias of --json.
  addOutputOption(app, "-o,--output", output_, "Deprecated: use --json FILE")->group("");
}

int ContourCompareCommand::run() {
  if (!output_.empty()) {
    if (!jsonPath().empty()) throw UsageError("-o is a deprecated alias of --json; give --json alone");
    warn("-o is deprecated for the report; use --json " + output_);
    setJsonPath(output_);
  }
  analysis::ContourCompareOptions o;
  o.reconPath = recon_;
  o.truthPath = truth_;
  o.levelM = level_;
  o.toleranceM = toleranceM_;
  o.order = analysis::parseS44Order(order_);
  o.densifyM = densifyM_;
  o.method = method_;
  o.maxP95M = maxP95M_;
  o.minCompleteness = minCompleteness_;
  if (!zone_.empty()) o.zone = analysis::parseZoneSpec(zone_);
  std::string warning;
  warning = analysis::refuseOtherTruth(analysis::reconTruthMismatch(recon_, truth_), truth_,
                                       "of the recon '" + recon_ + "'", allowOtherTruth_);
  if (!warning.empty()) warn(warning);
  auto outcome = analysis::compareContourFiles(o);
  if (!warning.empty()) outcome.report["warnings"].push_back(warning);
  emit(outcome.report);
  if (outcome.failures.empty()) return 0;
  std::string line;
  for (const auto& f : outcome.failures) line += (line.empty() ? "" : "; ") + f;
  std::cerr << "afm contour-compare: no: " << render(line) << "\n";
  return static_cast<int>(ExitCode::No);
}

}  // namespace afm::cli
