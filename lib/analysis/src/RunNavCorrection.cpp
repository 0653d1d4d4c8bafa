// afm correct-nav: a run's navigation bias estimated and removed, written as a new run directory.
#include "afm/analysis/RunNavCorrection.hpp"

#include <algorithm>
#include <cmath>

#include "afm/analysis/ContourRecon.hpp"
#include "afm/analysis/RunJudge.hpp"
#include "afm/analysis/RunProducts.hpp"
#include "afm/core/AtomicFile.hpp"
#include "afm/core/Error.hpp"
#include "afm/core/Numbers.hpp"
#include "afm/core/Option.hpp"
#include "afm/core/ReportRounding.hpp"
#include "afm/core/Units.hpp"
#include "afm/io/RunWriter.hpp"
#include "afm/mapping/PingMapper.hpp"
#include "afm/mission/Schema.hpp"

namespace afm::analysis {
namespace fs = std::filesystem;

CorrectionMethod parseCorrectionMethod(const std::string& name) {
  if (name == "lsq") return CorrectionMethod::Lsq;
  if (name == "linear") return CorrectionMethod::Linear;
  throw UsageError(option("method") + " is '" + name + "', but should be one of lsq or linear");
}

namespace {

const std::vector<double>& column(const io::CsvTable& t, const std::string& name, const std::string& why) {
  if (!t.has(name)) {
    throw ParseError(t.path().string() + " has no column '" + name + "' (" + why + ")");
  }
  return t.numbers(name);
}

//! Whether the track rows carry the readings the log needs.
constexpr const char* kReadings =
    "the sensors' readings, which afm simulate records since correct-nav exists; re-run afm simulate";

}  // namespace

NavigationLog runNavigationLog(const io::RunDirectory& run) {
  const io::CsvTable track = run.track();
  const auto& t = track.numbers("t");
  const auto& compass = column(track, "compass_deg", kReadings);
  const auto& speed = column(track, "speed_log_mps", kReadings);
  const auto& nn = track.numbers("nav_north");
  const auto& ne = track.numbers("nav_east");
  const std::size_t n = track.rows();
  // The navigator projects the speed log onto the horizontal with the pitch (a run without
  // the column, or with it empty, is taken as level).
  std::vector<double> horizontal(speed);
  if (track.has("pitch_deg")) {
    const auto& pitch = track.numbers("pitch_deg");
    for (std::size_t i = 0; i < n; ++i) {
      if (std::isfinite(pitch[i])) horizontal[i] *= std::cos(degToRad(pitch[i]));
    }
  }
  NavigationLog log;
  log.samples.resize(n);
  log.navigated.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double a = degToRad(compass[i]);
    double h = a, u = horizontal[i];
    if (i + 1 < n) {
      // The navigator integrates every step: over a row's second the mean of its and the next reading.
      const double b = degToRad(compass[i + 1]);
      h = std::atan2(std::sin(a) + std::sin(b), std::cos(a) + std::cos(b));
      u = 0.5 * (horizontal[i] + horizontal[i + 1]);
    }
    log.samples[i] = {t[i], h, u};
    log.navigated[i] = {nn[i], ne[i]};
  }
  if (n > 0) log.start = log.navigated.front();
  return log;
}

std::vector<AbsoluteFix> runFixes(const io::RunDirectory& run) {
  const io::CsvTable f = run.fixes();
  const auto& t = f.numbers("t");
  const auto& n = f.numbers("north");
  const auto& e = f.numbers("east");
  const auto& s = column(f, "sigma_m", "the 1σ of each fix; re-run afm simulate, or give " + option("fixes") + " FILE");
  const auto& kind = f.text("kind");
  const auto& status = f.text("status");
  std::vector<AbsoluteFix> out;
  for (std::size_t i = 0; i < f.rows(); ++i) {
    if (status[i] != "ok" || !(s[i] > 0) || !std::isfinite(n[i]) || !std::isfinite(e[i])) continue;
    out.push_back({t[i], {n[i], e[i]}, s[i], kind[i]});
  }
  return out;
}

std::vector<AbsoluteFix> readFixesCsv(const fs::path& path) {
  std::vector<AbsoluteFix> out;
  for (const io::FixRow& r : io::readFixRows(path, "north", "east")) out.push_back({r.t, {r.a, r.b}, r.sigmaM, r.kind});
  return out;
}

namespace {

NavCorrectionOptions estimatorOptions(const std::vector<std::string>& params) {
  NavCorrectionOptions o;
  o.estimateHeadingBias = o.estimateSpeedScale = o.estimateSpeedOffset = o.estimateCurrent = false;
  for (const auto& p : params) {
    if (p == "heading") {
      o.estimateHeadingBias = true;
    } else if (p == "scale") {
      o.estimateSpeedScale = true;
    } else if (p == "offset") {
      o.estimateSpeedOffset = true;
    } else if (p == "current") {
      o.estimateCurrent = true;
    } else {
      throw UsageError(option("params") + " names '" + p +
                       "', but should list some of heading, scale, offset, current");
    }
  }
  return o;
}

nlohmann::json residualsJson(const ResidualStats& r) {
  return {{"fixes", r.fixes},
          {"ties", r.ties},
          {"fix_rms_m", r.fixRmsM},
          {"tie_rms_m", r.tieRmsM},
          {"whitened_rms", roundDecimals(r.whitenedRms, 4)}};
}

double finiteOrMinusOne(double v) {
  return std::isfinite(v) ? v : -1;
}

//! The map a run keeps or is judged with: its first trench_finder, else a lawnmower with detect_thresh.
struct RunMapSpec {
  std::string behavior;
  Zone zone;
  double cellM = 10;
  mapping::DetectParams detect;
};

//! The map spec of one behavior of the run's mission.msn (afm's canonical script, which
//! leaves out the arguments at their defaults: the cell size's is the schema's, the
//! detector's are runDetector's).
RunMapSpec mapSpecOf(const io::RunBehavior& b) {
  RunMapSpec s;
  s.behavior = b.type;
  s.zone = {b.number("south_lim"), b.number("north_lim"), b.number("west_lim"), b.number("east_lim")};
  if (b.has("cell_size")) {
    s.cellM = b.number("cell_size");
  } else if (const mission::BehaviorSpec* spec = mission::findBehavior(b.type)) {
    if (const mission::KeySpec* k = mission::findArg(*spec, "cell_size")) s.cellM = k->defaultValue;
  }
  s.detect = runDetector(&b, b.number("detect_thresh"));
  return s;
}

std::optional<RunMapSpec> runMapSpec(const io::RunDirectory& run) {
  (void)run.file("mission.msn");  // the IoError naming the run when it has none
  const auto behaviors = run.missionBehaviors();
  for (const auto& b : *behaviors) {
    if (b.type == "trench_finder") return mapSpecOf(b);
  }
  for (const auto& b : *behaviors) {
    if (b.type == "lawnmower" && b.has("detect_thresh")) return mapSpecOf(b);
  }
  return std::nullopt;
}

//! Contour passes of the run's feature: its edgels split where consecutive ones are far apart in time.
std::vector<ContourPass> contourPasses(const io::RunDirectory& run, double passGapS) {
  const auto level = runLevel(run, std::nullopt);
  if (!level) return {};
  const double gap = defaultEdgelPairM(runCellM(run));
  std::vector<ContourPass> passes;
  double last = -1e300;
  for (const auto& e : findEdgels(validPings(run), level->levelM, gap)) {
    if (passes.empty() || e.t - last > passGapS) passes.emplace_back();
    passes.back().edgelTimesS.push_back(e.t);
    last = e.t;
  }
  std::erase_if(passes, [](const ContourPass& p) { return p.edgelTimesS.size() < 2; });
  return passes;
}

io::RunSummary summaryFrom(const io::RunDirectory& run) {
  const auto& j = run.summary;
  io::RunSummary s;
  auto str = [](const nlohmann::json& o, const char* a, const char* b) {
    return o.contains(a) && o[a].is_object() && o[a].contains(b) && o[a][b].is_string() ? o[a][b].get<std::string>()
                                                                                        : std::string();
  };
  s.missionName = run.missionName;
  s.missionPath = str(j, "mission", "path");
  s.missionHash = str(j, "mission", "hash");
  s.terrainPath = str(j, "terrain", "path");
  s.terrainHash = str(j, "terrain", "hash");
  s.frame = run.frame;
  if (j.contains("seed") && j["seed"].is_number_unsigned()) s.seed = j["seed"].get<std::uint64_t>();
  if (j.contains("overrides") && j["overrides"].is_array())
    s.overrides = j["overrides"].get<std::vector<std::string>>();
  if (j.contains("unmodelled_keys") && j["unmodelled_keys"].is_array()) {
    s.unmodelledKeys = j["unmodelled_keys"].get<std::vector<std::string>>();
  }
  if (j.contains("behaviors") && j["behaviors"].is_array()) {
    for (const auto& b : j["behaviors"]) {
      if (b.is_object() && b.contains("type") && b["type"].is_string() && b.contains("priority") &&
          b["priority"].is_number_integer()) {
        s.behaviors.push_back({b["type"].get<std::string>(), b["priority"].get<int>()});
      }
    }
  }
  if (j.contains("metrics") && j["metrics"].is_object()) s.metrics = j["metrics"];
  s.imported = io::importedLog(j);  // a corrected log is still a log: no truth
  return s;
}

struct NavErrorStats {
  double rms = 0, max = 0, final = 0;
};

nlohmann::json navErrorJson(const NavErrorStats& e) {
  return {{"final", roundDecimals(e.final, 3)}, {"max", roundDecimals(e.max, 3)}, {"rms", roundDecimals(e.rms, 3)}};
}

}  // namespace

nlohmann::json correctRunNavigation(const io::RunDirectory& run, const fs::path& out,
                                    const RunCorrectionOptions& options) {
  // Everything is checked and estimated before anything is written.
  std::error_code ec;
  if (fs::exists(out, ec) && fs::equivalent(out, run.dir, ec)) {
    throw UsageError("the output '" + out.string() + "' is the run directory itself; give a new directory with -o");
  }
  io::checkRunOutput(out);
  if (!(options.tieSigmaM > 0) || !std::isfinite(options.tieSigmaM)) {
    throw UsageError(option("tie_sigma_m") + " is " + formatDouble(options.tieSigmaM) +
                     ", but should be a number greater than 0");
  }
  const NavCorrectionOptions est = estimatorOptions(options.params);
  // A user's fixes keep their lines for messages; a row left out (status not ok) or a blank
  // line makes the row's index no guide to them.
  std::vector<std::size_t> fixLines;
  std::vector<AbsoluteFix> fixes;
  if (options.fixesPath) {
    for (const io::FixRow& r : io::readFixRows(*options.fixesPath, "north", "east")) {
      fixes.push_back({r.t, {r.a, r.b}, r.sigmaM, r.kind});
      fixLines.push_back(r.line);
    }
  } else {
    fixes = runFixes(run);
  }
  const std::string fixesFrom = options.fixesPath ? options.fixesPath->string() : (run.dir / "fixes.csv").string();
  const bool useTies = options.ties && options.method == CorrectionMethod::Lsq;
  if (fixes.empty() && !useTies) {
    throw UsageError(fixesFrom + " holds no fix to correct the navigation with, and " +
                     (options.ties ? std::string(option("method") + " linear uses fixes only")
                                   : std::string(option("no_ties") + " leaves no relocation ties")) +
                     "; give a fixes file with " + option("fixes") +
                     (options.ties ? "" : ", or drop " + option("no_ties")));
  }
  const NavigationLog log = runNavigationLog(run);
  if (!log.samples.empty()) {
    const double t0 = log.samples.front().timeS, t1 = log.samples.back().timeS;
    for (std::size_t i = 0; i < fixes.size(); ++i) {
      const auto& f = fixes[i];
      if (f.timeS >= t0 && f.timeS <= t1) continue;
      const std::string where = options.fixesPath ? fixesFrom + ":" + std::to_string(fixLines[i]) + ": the fix"
                                                  : fixesFrom + ": the " + f.source + " fix";
      throw GeometryError(where + " at " + formatDouble(f.timeS) + " s lies outside the mission's time span " +
                          formatDouble(t0) + "–" + formatDouble(t1) + " s (track.csv); give fixes within it");
    }
  }

  nlohmann::json report;
  report["run"] = run.dir.string();
  report["output"] = out.string();
  report["fixes_from"] = fixesFrom;
  report["fixes"] = fixes.size();
  std::unique_ptr<CorrectedTrack> corrected;
  double headingBiasRad = 0;
  if (options.method == CorrectionMethod::Linear) {
    report["method"] = "linear";
    corrected = linearCorrection(NavigationLog{log.samples, log.start, {}}, fixes);
    const auto before = correctedTrack(log, NavBias{});
    report["residuals"] = {{"before", residualsJson(residualStats(*before, fixes, {}))},
                           {"after", residualsJson(residualStats(*corrected, fixes, {}))}};
  } else {
    report["method"] = "lsq";
    NavCorrectionResult r;
    std::vector<RelocationTie> ties;
    std::size_t passes = 0;
    if (useTies) {
      const auto cp = contourPasses(run, options.passGapS);
      passes = cp.size();
      if (cp.size() >= 2) {
        TieMatchOptions match;
        match.sigmaM = options.tieSigmaM;
        ContourTieResult tr = estimateWithContourTies(log, fixes, cp, est, match);
        r = std::move(tr.estimate);
        ties = std::move(tr.ties);
        report["tie_iterations"] = tr.iterations;
        report["ties_converged"] = tr.converged;
      } else if (fixes.empty()) {
        throw GeometryError("the run " + run.dir.string() + " has " + std::to_string(cp.size()) +
                            " pass over its feature contour, too few for relocation ties, and no fixes; give " +
                            option("fixes"));
      } else {
        r = estimateNavBias(log, fixes, {}, est);
      }
    } else {
      r = estimateNavBias(log, fixes, {}, est);
    }
    report["contour_passes"] = passes;
    report["ties"] = ties.size();
    nlohmann::json params = nlohmann::json::array();
    for (std::size_t i = 0; i < r.parameters.size(); ++i) {
      const auto& p = r.parameters[i];
      params.push_back({{"name", p.name},
                        {"unit", p.unit},
                        {"value", p.value},
                        {"sigma", p.sigma},
                        {"estimated", p.estimated},
                        {"undetermined", p.undetermined}});
    }
    report["parameters"] = params;
    report["undetermined"] = r.undetermined;
    report["rank"] = r.rank;
    report["parameters_asked"] = r.parametersAsked;
    report["condition_number"] = finiteOrMinusOne(r.conditionNumber);
    report["condition_number_asked"] = finiteOrMinusOne(r.conditionNumberAsked);
    report["residuals"] = {{"before", residualsJson(r.before)}, {"after", residualsJson(r.after)}};
    report["down_weighted"] = r.downWeighted;
    report["iterations"] = r.iterations;
    const auto& b = r.bias;
    nlohmann::json theta = {{"initial_offset_north_m", b.initialOffset.north},
                            {"initial_offset_east_m", b.initialOffset.east},
                            {"heading_bias_deg", radToDeg(b.headingBiasRad)},
                            {"speed_scale", b.speedScale},
                            {"speed_offset_mps", b.speedOffsetMps}};
    nlohmann::json cur = nlohmann::json::array();
    for (std::size_t j = 0; j < b.currentMps.size(); ++j) {
      cur.push_back({{"start_s", b.segmentStartS.at(j)},
                     {"north_mps", b.currentMps[j].north},
                     {"east_mps", b.currentMps[j].east}});
    }
    theta["current"] = cur;
    report["theta"] = theta;
    headingBiasRad = b.headingBiasRad;
    corrected = correctedTrack(log, b);
  }

  // The corrected run directory.
  const double t0 = log.samples.front().timeS, t1 = log.samples.back().timeS;
  auto at = [&](double t) { return corrected->at(std::clamp(t, t0, t1)); };
  io::RunWriter w(out, readFile(run.file("mission.msn")));
  {
    NavErrorStats before, after;
    std::size_t rows = 0;
    bool truth = false;
    for (io::TrackRecord r : run.trackRecords()) {
      const Point2 c = at(r.t);
      const double eb = std::hypot(r.north - r.navNorth, r.east - r.navEast);
      r.navNorth = c.north;
      r.navEast = c.east;
      r.navHeadingDeg = wrap360(r.navHeadingDeg + radToDeg(headingBiasRad));
      r.navErrorM = std::hypot(r.north - c.north, r.east - c.east);
      w.track(r);
      before.rms += eb * eb;
      after.rms += r.navErrorM * r.navErrorM;
      before.max = std::max(before.max, eb);
      after.max = std::max(after.max, r.navErrorM);
      before.final = eb;
      after.final = r.navErrorM;
      truth = truth || std::isfinite(r.north);
      ++rows;
    }
    const double n = static_cast<double>(std::max<std::size_t>(1, rows));
    before.rms = std::sqrt(before.rms / n);
    after.rms = std::sqrt(after.rms / n);
    if (truth) report["navigation_error_m"] = {{"before", navErrorJson(before)}, {"after", navErrorJson(after)}};
  }

  std::optional<mapping::PingMapper> mapper;
  std::optional<RunMapSpec> spec = runMapSpec(run);
  if (spec) mapper.emplace(spec->zone, spec->cellM, spec->detect);
  for (io::PingRecord p : run.pingRecords()) {
    const Point2 c = at(p.t);
    p.navNorth = c.north;
    p.navEast = c.east;
    w.ping(p);
    if (mapper) mapper->add({p.t, c.north, c.east, p.bottomDepthM, p.filteredDepthM});
  }
  for (const io::FixRecord& f : run.fixRecords()) w.fix(f);
  for (const io::EventRecord& e : run.events()) w.event(e);
  io::RunSummary summary = summaryFrom(run);
  if (report.contains("navigation_error_m"))
    summary.metrics["navigation_error_m"] = report["navigation_error_m"]["after"];
  nlohmann::json correction = {{"from", run.dir.string()}, {"method", report["method"]}, {"fixes", fixes.size()}};
  if (report.contains("theta")) correction["theta"] = report["theta"];
  if (report.contains("undetermined")) correction["undetermined"] = report["undetermined"];
  summary.metrics["navigation_correction"] = correction;
  std::vector<io::HitRecord> hits;
  if (mapper) {
    // The rebuilt map is not judged here (that needs the truth: afm metrics); its feature stays named.
    summary.metrics["feature"] = {{"level_m", spec->detect.threshM},
                                  {"mode", mapping::followModeName(spec->detect.follow)}};
    hits = hitRecords(mapper->hits(), {});
  }
  const nlohmann::json written =
      w.finish(summary, mapper ? &mapper->maps() : nullptr, spec ? spec->behavior : std::string(), hits);
  if (written.contains("mapping")) report["mapping"] = written["mapping"];
  return report;
}

}  // namespace afm::analysis
