#include "afm/sweep/Sweep.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <exception>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <thread>

#include "SweepSession.hpp"
#include "afm/analysis/RunJudge.hpp"
#include "afm/analysis/ZoneContour.hpp"
#include "afm/core/AtomicFile.hpp"
#include "afm/core/Error.hpp"
#include "afm/core/Numbers.hpp"
#include "afm/sweep/Recorders.hpp"
#include "afm/sweep/SimulateRun.hpp"
#include "afm/sweep/Stats.hpp"
#include "afm/sweep/SweepFile.hpp"
#include "afm/terrain/TinFile.hpp"

namespace afm::sweep {
namespace fs = std::filesystem;

namespace {

//! The metrics of a run, its valid pings for the contour in its zone, and (for a run the
//! sweep keeps) its run directory.
class SweepRecorder final : public sim::Recorder {
 public:
  SweepRecorder(const mission::Mission& mission, const terrain::TinTerrain& terrain, const fs::path& keepDir,
                const RunInputs& inputs)
      : metrics_(mission, terrain), passive_(analysis::passiveMapSpec(mission)) {
    if (!keepDir.empty()) dir_.emplace(keepDir, mission, inputs, terrain);
    // Room for every ping of the mission at once, rather than grown by copies.
    if (const auto* timer = mission.behavior("mission_timer")) {
      const double n = timer->number("time") * mission.sensor("sonar_rate");
      if (n > 0 && n < 5e7) pings_.reserve(static_cast<std::size_t>(n) + 16);
    }
  }
  void begin(const sim::RunStart& s) override {
    metrics_.begin(s);
    if (dir_) dir_->begin(s);
  }
  void track(const sim::TrackRow& r, const std::string& state) override {
    metrics_.track(r, state);
    if (dir_) dir_->track(r, state);
  }
  void ping(const sim::PingRow& r) override {
    metrics_.ping(r);
    if (dir_) dir_->ping(r);
    // As analysis::validPings reads them from pings.csv.
    pings_.add(r.t, r.navNorth, r.navEast, r.filteredDepthM, r.bottomDepthM, r.status == sim::PingStatus::Valid);
  }
  void fix(const sim::FixRow& r) override {
    if (dir_) dir_->fix(r);
  }
  void event(const sim::RunEvent& e) override {
    if (dir_) dir_->event(e);
  }
  void end(const sim::RunEnd& e) override {
    metrics_.end(e);
    if (dir_) dir_->end(e);
    if (e.maps != nullptr) {
      cellM_ = e.maps->spec().cellM;
    } else if (passive_) {
      cellM_ = passive_->cellM;
    }
  }
  [[nodiscard]] const nlohmann::json& metrics() const { return metrics_.metrics(); }
  [[nodiscard]] const std::vector<analysis::PingSample>& pings() const { return pings_.samples(); }
  //! The map cell size when the run has maps (as its run directory's summary.json says).
  [[nodiscard]] std::optional<double> cellM() const { return cellM_; }

 private:
  MetricsRecorder metrics_;
  std::optional<analysis::PassiveMapSpec> passive_;
  std::optional<DirectoryRecorder> dir_;
  analysis::PingSamples pings_;
  std::optional<double> cellM_;
};

//! analysis::zoneContourMetrics' completeness, from the pings in memory: the run's isobath
//! at its feature level against the truth's, both clipped to the zone of the first behavior
//! with limits; nullopt when the run has no level or zone, or the isobath misses the zone.
std::optional<double> zoneCompleteness(const mission::Mission& m, const terrain::TinTerrain& terrain,
                                       const SweepRecorder& rec) {
  const auto& metrics = rec.metrics();
  if (!metrics.contains("feature") || !metrics["feature"].contains("level_m")) return std::nullopt;
  const double level = metrics["feature"]["level_m"].get<double>();
  for (const auto& b : m.behaviors) {
    if (!(b.has("north_lim") && b.has("south_lim") && b.has("east_lim") && b.has("west_lim"))) continue;
    const analysis::Rect zone{b.number("west_lim"), b.number("south_lim"), b.number("east_lim"), b.number("north_lim")};
    const auto truth = analysis::truthIsobathInZone(terrain.tin(), level, zone);
    if (truth.empty()) return std::nullopt;
    analysis::ZoneContourOptions o;
    o.maxPairGapM = analysis::defaultEdgelPairM(rec.cellM());
    const auto z =
        analysis::compareInZone(rec.pings(), truth, zone, level, analysis::defaultEdgelLinkM(rec.cellM()), o);
    return roundDecimals(z.result.truthToRecon.withinShare, 6);
  }
  return std::nullopt;
}

void flattenInto(const nlohmann::json& j, const std::string& prefix, nlohmann::json& out) {
  for (auto it = j.begin(); it != j.end(); ++it) {
    const std::string name = prefix.empty() ? it.key() : prefix + "." + it.key();
    const auto& v = it.value();
    if (v.is_object()) {
      flattenInto(v, name, out);
    } else if (v.is_boolean()) {
      out[name] = v.get<bool>() ? 1 : 0;
    } else if (v.is_number() || v.is_string()) {
      out[name] = v;
    }
  }
}

std::string csvField(std::string s) {
  for (auto& c : s) {
    if (c == '\n' || c == '\r') c = ' ';
  }
  if (s.find_first_of(",\"") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string cell(const nlohmann::json& v) {
  if (v.is_number_unsigned()) return std::to_string(v.get<std::uint64_t>());
  if (v.is_number_integer()) return std::to_string(v.get<std::int64_t>());
  if (v.is_number()) {
    const double d = v.get<double>();
    return std::isfinite(d) ? formatDouble(d) : std::string();  // no "nan" or "inf" in a table
  }
  if (v.is_string()) return csvField(v.get<std::string>());
  return "";
}

std::string stat(double v) {
  return std::isfinite(v) ? formatDouble(roundDecimals(v, 9)) : std::string();
}

//! The columns of the rows in name order: every column some row has.
std::vector<std::string> metricColumns(const std::vector<RunRow>& rows, bool numericOnly) {
  std::set<std::string> names;
  for (const auto& r : rows) {
    for (auto it = r.columns.begin(); it != r.columns.end(); ++it) {
      if (!numericOnly || it.value().is_number()) names.insert(it.key());
    }
  }
  if (numericOnly) {
    // A column that is text in any row is not summarised.
    for (const auto& r : rows) {
      for (auto it = r.columns.begin(); it != r.columns.end(); ++it) {
        if (!it.value().is_number()) names.erase(it.key());
      }
    }
  }
  return {names.begin(), names.end()};
}

std::string header(const SweepFile& f) {
  std::string h = "case";
  for (const auto& a : f.axes) h += "," + csvField(a.key);
  return h;
}

std::string combinationCells(const SweepFile& f, const SweepRun& r) {
  std::string s = csvField(f.cases[r.caseIndex].name);
  for (const auto& v : r.values) s += "," + csvField(v);
  return s;
}

}  // namespace

std::string rowLine(const RunRow& row) {
  nlohmann::json j = {{"run", row.index}, {"columns", row.columns}};
  if (!row.error.empty()) j["error"] = row.error;
  return j.dump();
}

RunRow rowFromLine(const std::string& line) {
  const auto j = nlohmann::json::parse(line);
  RunRow r;
  r.index = j.at("run").get<std::size_t>();
  r.columns = j.at("columns");
  r.error = j.value("error", "");
  return r;
}

nlohmann::json flattenMetrics(const nlohmann::json& metrics) {
  nlohmann::json out = nlohmann::json::object();
  if (metrics.is_object()) flattenInto(metrics, "", out);
  return out;
}

RunRow runOne(const SweepFile& file, const SweepRun& run, const terrain::TinTerrain& terrain, const fs::path& keepDir) {
  RunRow row;
  row.index = run.index;
  const SweepCase& c = file.cases.at(run.caseIndex);
  try {
    mission::Mission m = c.mission;
    mission::applyOverrides(m, run.overrides);
    RunInputs in;
    in.missionPath = c.missionPath.string();
    in.missionHash = c.missionHash;
    in.terrainPath = c.terrainPath.string();
    in.terrainHash = c.terrainHash;
    in.seed = run.seed;
    in.overrides = run.overrides;
    if (!keepDir.empty()) fs::remove_all(keepDir);
    SweepRecorder rec(m, terrain, keepDir, in);
    sim::simulate(m, terrain, run.seed, rec);
    row.columns = flattenMetrics(rec.metrics());
    if (const auto z = zoneCompleteness(m, terrain, rec)) row.columns["contour.completeness"] = *z;
  } catch (const std::exception& e) {
    row.columns = nlohmann::json::object();
    row.error = renderOptions(markedMessage(e), sweepSpelling);
    if (row.error.empty()) row.error = "the run failed";
  }
  return row;
}

std::string runsCsv(const SweepFile& f, const std::vector<SweepRun>& runs, const std::vector<RunRow>& rows) {
  const auto cols = metricColumns(rows, false);
  std::string out = "run," + header(f) + ",seed";
  for (const auto& c : cols) out += "," + csvField(c);
  out += ",error\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& r = rows[i];
    out += std::to_string(r.index) + "," + combinationCells(f, runs.at(r.index)) + "," +
           std::to_string(runs.at(r.index).seed);
    for (const auto& c : cols) out += "," + (r.columns.contains(c) ? cell(r.columns[c]) : std::string());
    out += "," + csvField(r.error) + "\n";
  }
  return out;
}

std::string summaryCsv(const SweepFile& f, const std::vector<SweepRun>& runs, const std::vector<RunRow>& rows) {
  const auto cols = metricColumns(rows, true);
  std::string out = header(f) + ",metric,n,failed,mean,median,sd,min,max,ci95_low,ci95_high\n";
  std::size_t i = 0;
  while (i < rows.size()) {
    const std::size_t comb = runs.at(rows[i].index).combination;
    std::size_t j = i;
    while (j < rows.size() && runs.at(rows[j].index).combination == comb) ++j;
    std::size_t failed = 0;
    for (std::size_t k = i; k < j; ++k) failed += rows[k].error.empty() ? 0 : 1;
    const std::string prefix = combinationCells(f, runs.at(rows[i].index));
    for (const auto& c : cols) {
      std::vector<double> v;
      for (std::size_t k = i; k < j; ++k) {
        if (rows[k].error.empty() && rows[k].columns.contains(c)) v.push_back(rows[k].columns[c].get<double>());
      }
      const Summary s = summarize(v);
      out += prefix + "," + csvField(c) + "," + std::to_string(s.n) + "," + std::to_string(failed);
      if (s.n == 0) {
        out += ",,,,,,,\n";
        continue;
      }
      auto opt = [](const std::optional<double>& x) { return x ? stat(*x) : std::string(); };
      out += "," + stat(s.mean) + "," + stat(s.median) + "," + opt(s.sd) + "," + stat(s.min) + "," + stat(s.max) + "," +
             opt(s.ciLow) + "," + opt(s.ciHigh) + "\n";
    }
    i = j;
  }
  return out;
}

Session::Session(const SweepFile& file, const SweepOptions& o) : file_(file), options_(o), runs_(expandSweep(file)) {
  out_.runs = runs_.size();
  // The output directory: new, empty, or one this sweep began.
  std::error_code ec;
  const fs::path journalPath = o.outDir / kJournal;
  if (fs::exists(o.outDir, ec)) {
    if (!fs::is_directory(o.outDir, ec)) {
      throw UsageError("-o " + o.outDir.string() + " is a file; give a directory for the sweep's results");
    }
    if (!fs::exists(journalPath, ec) && !fs::is_empty(o.outDir, ec)) {
      throw UsageError("-o " + o.outDir.string() +
                       " holds files but no sweep journal; give a new or empty directory, or the directory of the "
                       "sweep to resume");
    }
  }
  // Every terrain once, before anything is written.
  terrains_ = loadTerrains(file);
  fs::create_directories(o.outDir, ec);
  if (ec) throw IoError("cannot create the sweep directory " + o.outDir.string() + ": " + ec.message());
  journal_ = std::make_unique<Journal>(journalPath, sweepFingerprint(file), runs_.size());
  // What a killed sweep left half-written (a table, a kept run directory) under its
  // temporary name: written again from the journal or flown again.
  for (const fs::path& d : {o.outDir, o.outDir / "runs"}) {
    if (!fs::is_directory(d, ec)) continue;
    std::vector<fs::path> stale;
    for (const auto& e : fs::directory_iterator(d, ec)) {
      if (e.path().filename().string().find(".afmtmp-") != std::string::npos) stale.push_back(e.path());
    }
    for (const auto& p : stale) fs::remove_all(p, ec);
  }
  out_.resumed = journal_->rows().size();
  for (const auto& r : runs_) {
    if (!journal_->rows().contains(r.index)) pending_.push_back(r.index);
  }
  done_ = journal_->rows().size();
  if (o.progress) o.progress(done_, runs_.size());
}

Session::~Session() = default;

fs::path Session::keepDir(const SweepRun& run) const {
  if (!file_.keep.contains(run.index)) return {};
  fs::path dir = options_.outDir / "runs" / std::to_string(run.index);
  std::error_code ec;
  fs::create_directories(dir.parent_path(), ec);
  return dir;
}

bool Session::stopRequested() const {
  return options_.stop != nullptr && options_.stop->load();
}

void Session::record(const RunRow& row) {
  journal_->add(row);
  ++done_;
  ++out_.computed;
  if (options_.progress) options_.progress(done_, runs_.size());
}

SweepOutcome Session::finish() {
  if (journal_->rows().size() < runs_.size()) {
    out_.interrupted = true;
    return out_;
  }
  std::vector<RunRow> rows;
  rows.reserve(runs_.size());
  for (const auto& [index, row] : journal_->rows()) {
    rows.push_back(row);
    out_.failed += row.error.empty() ? 0 : 1;
  }
  out_.table = options_.outDir / kTable;
  out_.summary = options_.outDir / kSummary;
  writeFileAtomically(out_.table, runsCsv(file_, runs_, rows));
  writeFileAtomically(out_.summary, summaryCsv(file_, runs_, rows));
  return out_;
}

Terrains loadTerrains(const SweepFile& file) {
  Terrains t;
  for (const auto& c : file.cases) {
    auto& p = t.owned[c.terrainPath];
    if (!p) p = std::make_unique<terrain::TinTerrain>(terrain::readTin(c.terrainPath));
    t.perCase.push_back(p.get());
  }
  return t;
}

SweepOutcome runSweep(const SweepFile& file, const SweepOptions& o) {
  Session session(file, o);
  const auto& pending = session.pending();
  const auto& runs = session.runs();
  unsigned jobs = o.jobs != 0 ? o.jobs : std::max(1u, std::thread::hardware_concurrency());
  jobs = static_cast<unsigned>(std::min<std::size_t>(jobs, std::max<std::size_t>(1, pending.size())));

  std::mutex mutex;
  std::atomic<std::size_t> next{0};
  std::atomic<bool> failedHard{false};
  std::exception_ptr error;
  auto worker = [&] {
    while (!failedHard.load() && !session.stopRequested()) {
      const std::size_t k = next.fetch_add(1);
      if (k >= pending.size()) return;
      const SweepRun& run = runs[pending[k]];
      RunRow row = runOne(file, run, session.terrain(run), session.keepDir(run));
      std::lock_guard lock(mutex);
      try {
        session.record(row);
      } catch (...) {
        if (!error) error = std::current_exception();
        failedHard = true;
      }
    }
  };
  std::vector<std::thread> pool;
  for (unsigned w = 1; w < jobs; ++w) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  return session.finish();
}

}  // namespace afm::sweep
