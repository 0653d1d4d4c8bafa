#pragma once
//! `afm correct-nav`: a run directory's navigation bias estimated after the mission and removed.
//! The dead reckoning is re-integrated from what the sensors read (track.csv `compass_deg`,
//! `speed_log_mps`), θ is estimated from absolute fixes (the run's fixes.csv or a user's fixes
//! CSV, docs/formats.md) and, optionally, relocation ties between passes over the mapped contour
//! (NavCorrection.hpp), and a complete corrected run directory is written: the corrected
//! navigated track, the pings at their corrected positions, and the maps, cells and hits rebuilt
//! from the corrected pings with the run's own detector and cell grid.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "afm/analysis/NavCorrection.hpp"
#include "afm/io/RunDirectory.hpp"

namespace afm::analysis {

enum class CorrectionMethod {
  Lsq,    //!< estimateNavBias / estimateWithContourTies, re-integrated with θ
  Linear  //!< linearCorrection: each fix's jump spread linearly back over the track before it
};
//! "lsq" or "linear"; throws UsageError otherwise.
CorrectionMethod parseCorrectionMethod(const std::string& name);

struct RunCorrectionOptions {
  //! A user's fixes CSV (readFixesCsv) instead of the run's fixes.csv.
  std::optional<std::filesystem::path> fixesPath;
  bool ties = true;  //!< relocation ties between passes over the run's feature contour (lsq only)
  //! The parameters estimated besides the initial offset: "heading", "scale", "offset", "current".
  std::vector<std::string> params = {"heading", "scale", "offset", "current"};
  CorrectionMethod method = CorrectionMethod::Lsq;
  //! Edgels closer in time than this belong to one pass over the contour (ties).
  double passGapS = 60;
  //! 1σ of a relocation tie along the contour's normal (m): an edgel's position carries the
  //! altimeter's footprint (a 20° cone is 2–4 m across at 6–12 m range) and the depth
  //! filter's lag along the track.
  double tieSigmaM = 5;
};

//! The navigation log of a run: one dead-reckoning sample per row of track.csv, the compass and
//! speed-log readings of a row and the next averaged (the navigator integrates every simulation
//! step, the track holds one row a second), starting at the first navigated position. Throws
//! ParseError naming track.csv when it lacks compass_deg or speed_log_mps (a run from an afm
//! before they were recorded).
NavigationLog runNavigationLog(const io::RunDirectory& run);

//! The absolute fixes of the run's fixes.csv: every row with status `ok` and a positive sigma_m.
//! Throws ParseError naming the file when it has no sigma_m column.
std::vector<AbsoluteFix> runFixes(const io::RunDirectory& run);

//! A user's fixes CSV (docs/formats.md, "Fixes for afm correct-nav"): a header naming at least
//! t, north, east and sigma_m (an optional text column `kind` labels each fix). Throws IoError
//! when it cannot be read and ParseError naming file and line for a malformed line, a value that
//! is not finite, or a sigma_m that is not greater than 0.
std::vector<AbsoluteFix> readFixesCsv(const std::filesystem::path& path);

//! Estimates the run's navigation bias and writes the corrected run directory `out` (which must
//! not be the input; io::checkRunOutput rules). Returns the report: method, parameters (θ with
//! 1σ, estimated/undetermined), undetermined names, rank, condition numbers, residuals before
//! and after, fixes and ties used, navigation error before and after (the truth of a simulated
//! run), and the output. Throws UsageError for bad options, no fixes with ties off, or an output
//! that is the input; GeometryError for a fix outside the mission's time span or nothing to
//! estimate from; ParseError/IoError for malformed or missing files. Nothing is written unless
//! everything succeeds.
nlohmann::json correctRunNavigation(const io::RunDirectory& run, const std::filesystem::path& out,
                                    const RunCorrectionOptions& options);

}  // namespace afm::analysis
