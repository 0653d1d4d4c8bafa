#include "afm/sweep/Recorders.hpp"

#include <cmath>

#include "afm/core/Units.hpp"

namespace afm::sweep {

io::TrackRecord toRecord(const sim::TrackRow& r, const std::string& state) {
  io::TrackRecord o;
  o.t = r.t;
  o.north = r.north;
  o.east = r.east;
  o.depth = r.depth;
  o.headingDeg = radToDeg(r.headingRad);
  o.pitchDeg = radToDeg(r.pitchRad);
  o.speedMps = r.speedMps;
  o.navNorth = r.navNorth;
  o.navEast = r.navEast;
  o.navHeadingDeg = radToDeg(r.navHeadingRad);
  o.navErrorM = std::hypot(r.north - r.navNorth, r.east - r.navEast);
  o.altitudeM = r.altitudeM;
  o.bottomDepthM = r.bottomDepthM;
  o.grounded = r.grounded;
  o.state = state;
  o.compassDeg = radToDeg(r.navHeadingRad);
  o.speedLogMps = r.speedLogMps;
  o.depthSensorM = r.depthSensorM;
  return o;
}

io::PingRecord toRecord(const sim::PingRow& r) {
  return {r.t,
          r.north,
          r.east,
          r.navNorth,
          r.navEast,
          r.depthM,
          radToDeg(r.pitchRad),
          toString(r.status),
          r.slantRangeM,
          r.bottomDepthM,
          r.filteredDepthM};
}

io::FixRecord toRecord(const sim::FixRow& r) {
  io::FixRecord o;
  o.t = r.t;
  o.kind = r.kind;
  o.status = r.status;
  o.north = r.north;
  o.east = r.east;
  o.trueNorth = r.trueNorth;
  o.trueEast = r.trueEast;
  o.priorNorth = r.priorNorth;
  o.priorEast = r.priorEast;
  o.errorM = std::hypot(r.north - r.trueNorth, r.east - r.trueEast);
  o.priorErrorM = std::hypot(r.priorNorth - r.trueNorth, r.priorEast - r.trueEast);
  o.residualM = r.residualM;
  o.beacons = r.beacons;
  o.sigmaM = r.sigmaM;
  return o;
}

Judge::Judge(const mission::Mission& mission, const terrain::TinTerrain& truth)
    : truth_(truth), passive_(analysis::passiveMapSpec(mission)) {
  if (passive_) mapper_.emplace(passive_->zone, passive_->cellM, passive_->detect);
}

void Judge::begin(const sim::RunStart& start) {
  if (start.maps != nullptr) {
    path_.emplace(start.maps->spec());
  } else if (mapper_) {
    path_.emplace(mapper_->maps().spec());
  }
}

void Judge::ping(const sim::PingRow& p) {
  if (mapper_) mapper_->add({p.t, p.navNorth, p.navEast, p.bottomDepthM, p.filteredDepthM});
}

Judge::Outcome Judge::judge(const sim::RunEnd& end) {
  Outcome out;
  const std::vector<std::array<double, 2>>* hits = nullptr;
  std::optional<mapping::DetectParams> detect;
  if (end.maps != nullptr) {
    out.maps = end.maps;
    out.mapBehavior = end.mapBehavior;
    hits = end.hits;
    detect = end.detect;
  } else if (mapper_) {
    out.maps = &mapper_->maps();
    out.mapBehavior = passive_->behavior;
    hits = &mapper_->hits();
    detect = passive_->detect;
  }
  if (out.maps == nullptr) return out;
  std::vector<std::array<double, 2>> truthHits;
  if (detect && path_) {
    auto j = analysis::judgeFeature(*out.maps, *detect, truth_, *path_, end.endTimeS, end.pathLengthM);
    out.feature = std::move(j.feature);
    truthHits = std::move(j.truthHits);
  }
  static const std::vector<std::array<double, 2>> kNone;
  out.hits = analysis::hitRecords(hits != nullptr ? *hits : kNone, truthHits);
  return out;
}

DirectoryRecorder::DirectoryRecorder(const std::filesystem::path& dir, const mission::Mission& mission,
                                     RunInputs inputs, const terrain::TinTerrain& terrain)
    : mission_(mission),
      inputs_(std::move(inputs)),
      terrain_(terrain),
      writer_(dir, mission.toScript()),
      judge_(mission, terrain) {}

void DirectoryRecorder::track(const sim::TrackRow& row, const std::string& state) {
  judge_.track(row);
  writer_.track(toRecord(row, state));
}

void DirectoryRecorder::ping(const sim::PingRow& row) {
  judge_.ping(row);
  writer_.ping(toRecord(row));
}

void DirectoryRecorder::fix(const sim::FixRow& row) {
  writer_.fix(toRecord(row));
}

void DirectoryRecorder::event(const sim::RunEvent& e) {
  writer_.event({e.t, e.source, e.kind, e.detail});
}

void DirectoryRecorder::end(const sim::RunEnd& end) {
  Judge::Outcome j = judge_.judge(end);
  io::RunSummary s;
  s.missionName = mission_.name;
  s.missionPath = inputs_.missionPath;
  s.missionHash = inputs_.missionHash;
  s.terrainPath = inputs_.terrainPath;
  s.terrainHash = inputs_.terrainHash;
  s.frame = terrain_.tin().frame;
  s.seed = inputs_.seed;
  s.overrides = inputs_.overrides;
  s.unmodelledKeys = mission_.unmodelledKeys();
  for (const auto& b : mission_.behaviors) s.behaviors.push_back({b.type, b.priority});
  s.metrics = end.metrics;
  if (j.feature) s.metrics["feature"] = std::move(*j.feature);
  summary_ = writer_.finish(s, j.maps, j.mapBehavior, j.hits);
}

MetricsRecorder::MetricsRecorder(const mission::Mission& mission, const terrain::TinTerrain& truth,
                                 std::set<std::string> keys)
    : judge_(mission, truth), keys_(std::move(keys)) {}

void MetricsRecorder::track(const sim::TrackRow& row, const std::string&) {
  judge_.track(row);
}

void MetricsRecorder::end(const sim::RunEnd& end) {
  Judge::Outcome j = judge_.judge(end);
  nlohmann::json m = end.metrics;
  if (j.feature) m["feature"] = std::move(*j.feature);
  if (keys_.empty()) {
    metrics_ = std::move(m);
    return;
  }
  metrics_ = nlohmann::json::object();
  for (const auto& k : keys_) {
    if (m.contains(k)) metrics_[k] = m[k];
  }
}

}  // namespace afm::sweep
