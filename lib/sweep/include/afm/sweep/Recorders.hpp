#pragma once
//! Recorders of a simulated run (sim::Recorder): one that streams the run directory to disk
//! as the run goes, one that keeps only the metrics. Both judge the run's feature map against
//! the truth at the end (analysis::judgeFeature), mapping a lawnmower's pings passively when
//! no behavior keeps maps.

#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "afm/analysis/RunJudge.hpp"
#include "afm/io/RunWriter.hpp"
#include "afm/mission/Mission.hpp"
#include "afm/sim/Simulation.hpp"
#include "afm/terrain/Terrain.hpp"

namespace afm::sweep {

//! What summary.json records about the inputs.
struct RunInputs {
  std::string missionPath, missionHash;
  std::string terrainPath, terrainHash;
  std::uint64_t seed = 0;
  std::vector<std::string> overrides;
};

//! The judging both recorders share: the true track counted per map cell, the passive map,
//! and at the end the feature metrics; its memory is bounded by the map grid.
class Judge {
 public:
  Judge(const mission::Mission& mission, const terrain::TinTerrain& truth);
  //! Sizes the per-cell count of the true track on the grid of the maps to be judged.
  void begin(const sim::RunStart& start);
  void track(const sim::TrackRow& row) {
    if (path_) path_->add(row.north, row.east);
  }
  void ping(const sim::PingRow& row);
  struct Outcome {
    const mapping::GridMaps* maps = nullptr;  //!< the run's maps (the behavior's, or the passive ones)
    std::string mapBehavior;
    std::vector<io::HitRecord> hits;
    std::optional<nlohmann::json> feature;  //!< metrics.feature
  };
  //! Judges the maps of `end` (or the passive ones). Valid while `end` is.
  Outcome judge(const sim::RunEnd& end);

 private:
  const terrain::TinTerrain& truth_;
  std::optional<analysis::PassiveMapSpec> passive_;
  std::optional<mapping::PingMapper> mapper_;
  std::optional<analysis::PathCells> path_;
};

//! Streams the run directory `dir` (docs/formats.md) as the run goes: memory is bounded by
//! the maps, not by the length of the run. Nothing appears at `dir` unless the run ends.
class DirectoryRecorder final : public sim::Recorder {
 public:
  DirectoryRecorder(const std::filesystem::path& dir, const mission::Mission& mission, RunInputs inputs,
                    const terrain::TinTerrain& terrain);
  void begin(const sim::RunStart& start) override { judge_.begin(start); }
  void track(const sim::TrackRow& row, const std::string& state) override;
  void ping(const sim::PingRow& row) override;
  void fix(const sim::FixRow& row) override;
  void event(const sim::RunEvent& event) override;
  void end(const sim::RunEnd& end) override;
  //! summary.json, once the run has ended.
  [[nodiscard]] const nlohmann::json& summary() const { return summary_; }

 private:
  const mission::Mission& mission_;
  RunInputs inputs_;
  const terrain::TinTerrain& terrain_;
  io::RunWriter writer_;
  Judge judge_;
  nlohmann::json summary_;
};

//! Keeps only the run's metrics (summary.json's `metrics`, with `feature` for a run with
//! maps); with `keys`, only those top-level metrics.
class MetricsRecorder final : public sim::Recorder {
 public:
  MetricsRecorder(const mission::Mission& mission, const terrain::TinTerrain& truth, std::set<std::string> keys = {});
  void begin(const sim::RunStart& start) override { judge_.begin(start); }
  void track(const sim::TrackRow& row, const std::string& state) override;
  void ping(const sim::PingRow& row) override { judge_.ping(row); }
  void fix(const sim::FixRow&) override {}
  void event(const sim::RunEvent&) override {}
  void end(const sim::RunEnd& end) override;
  [[nodiscard]] const nlohmann::json& metrics() const { return metrics_; }

 private:
  Judge judge_;
  std::set<std::string> keys_;
  nlohmann::json metrics_;
};

//! A simulator record in the file's terms (degrees, the navigation error, the state name).
io::TrackRecord toRecord(const sim::TrackRow& row, const std::string& state);
io::PingRecord toRecord(const sim::PingRow& row);
io::FixRecord toRecord(const sim::FixRow& row);

}  // namespace afm::sweep
