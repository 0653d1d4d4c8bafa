#pragma once
//! The mission simulator: a validated mission flown over a terrain, with the vehicle,
//! the environment, the sensors, the navigator and the layered-control behaviors, at a
//! fixed step. The truth stays here; the behaviors see only the navigator's estimate.
//! Same mission, terrain and seed ⇒ the same run, bit for bit.

#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "afm/core/LocalFrame.hpp"
#include "afm/mapping/Detector.hpp"
#include "afm/mapping/GridMaps.hpp"
#include "afm/mission/Mission.hpp"
#include "afm/sim/Altimeter.hpp"
#include "afm/sim/Lbl.hpp"
#include "afm/sim/Vehicle.hpp"
#include "afm/terrain/Terrain.hpp"

namespace afm::sim {

//! Everything the loop needs, read from a mission (units converted to SI and radians).
struct SimConfig {
  double dtS = 0.1;
  double durationS = 0;
  VehicleParams vehicle;
  VehicleState start;
  double navNorth = 0, navEast = 0, navHeadingRad = 0;  //!< what the vehicle is told at launch
  double startDepthCmd = 1.5, startSpeedCmd = 1.4;
  double currentNorthMps = 0, currentEastMps = 0, currentNoiseMps = 0, currentNoiseTauS = 600;
  double surgeNoise = 0;
  double driftNorthMps = 0, driftEastMps = 0;
  double depthNoiseM = 0;
  double compassBiasRad = 0, compassNoiseRad = 0;
  double speedBiasMps = 0, speedNoiseMps = 0, speedScale = 0;
  AltimeterParams altimeter;
  double sonarRateHz = 5;
  int filterWindow = 5;
  bool useLbl = false;
  LblParams lbl;
  std::vector<Beacon> beacons;
  double lblIntervalS = 3;
  double lblGateSigma = 3.7;
  double navDriftMps = 0.2;
  double gpsNoiseM = 3;
  double gpsSurfaceDepthM = 0.3;
  double gpsFixIntervalS = 30;
  double gpsSurfaceEveryS = 0;  //!< periodic surfacing for a GPS fix (0: never)
  double trackIntervalS = 1;
};

//! Reads the configuration from a mission; throws SimulationError (with the script line)
//! when the mission cannot be flown over this terrain, e.g. a start position off the TIN.
SimConfig configure(const mission::Mission& mission, const terrain::TinTerrain& terrain);

struct TrackRow {
  double t, north, east, depth, headingRad, pitchRad, speedMps;
  double navNorth, navEast, navHeadingRad;
  double altitudeM;     //!< true altitude over the bottom (NaN off the terrain)
  double bottomDepthM;  //!< true bottom depth below the vehicle
  std::uint16_t state;  //!< index into RunResult::states
  bool grounded;
  double speedLogMps;   //!< the speed log's reading the navigator used (with its bias and noise)
  double depthSensorM;  //!< the depth sensor's reading (with its noise)
};

struct PingRow {
  double t, north, east, navNorth, navEast, depthM, pitchRad;
  PingStatus status;
  double slantRangeM;     //!< measured (NaN without a return)
  double bottomDepthM;    //!< rebuilt from this ping (NaN without a return)
  double filteredDepthM;  //!< moving-window bottom depth after this ping (NaN before any)
};

struct FixRow {
  double t;
  std::string kind;    //!< "lbl", "gps_launch", "gps_surface", "gps_recovery"
  std::string status;  //!< FixStatus name, or "ok"
  double north, east;  //!< the fix
  double trueNorth, trueEast;
  double priorNorth, priorEast;  //!< the estimate before the fix
  double residualM;
  int beacons;
  double sigmaM;  //!< 1σ per axis of the fix: gps_noise for GPS, the range σ c·σt/2 for LBL
};

struct RunEvent {
  double t;
  std::string source;  //!< "sim" or a behavior's name
  std::string kind;
  std::string detail;
};

//! What the simulator knows at launch.
struct RunStart {
  const SimConfig* config = nullptr;
  //! The maps of the behavior that keeps them (behavior::MapKeeper), if any: their grid is
  //! fixed for the run, so a recorder can size what it keeps per cell.
  const mapping::GridMaps* maps = nullptr;
};

//! What the simulator knows when the run is over.
struct RunEnd {
  double endTimeS = 0;
  double pathLengthM = 0;  //!< true path length (m)
  nlohmann::json metrics;  //!< path length, duration, navigation error, pings, fixes, …
  //! The maps of the behavior that kept them (behavior::MapKeeper), valid during Recorder::end only.
  const mapping::GridMaps* maps = nullptr;
  const std::vector<std::array<double, 2>>* hits = nullptr;  //!< (t, feature cells mapped)
  std::string mapBehavior;                                   //!< the behavior that kept the maps
  std::optional<mapping::DetectParams> detect;               //!< how it detected the feature
};

//! Where the simulator hands what happens, record by record, in time order; it keeps
//! nothing itself. One implementation streams a run directory to disk, another keeps only
//! a few figures, another (MemoryRecorder) keeps everything.
class Recorder {
 public:
  virtual ~Recorder() = default;
  //! Once, before the first record.
  virtual void begin(const RunStart& /*start*/) {}
  //! A track sample (every SimConfig::trackIntervalS); `state` names TrackRow::state.
  virtual void track(const TrackRow& row, const std::string& state) = 0;
  virtual void ping(const PingRow& row) = 0;
  virtual void fix(const FixRow& row) = 0;
  virtual void event(const RunEvent& event) = 0;
  //! Once, after the last record.
  virtual void end(const RunEnd& end) = 0;
};

//! Everything a run produced, in memory.
struct RunResult {
  SimConfig config;
  std::vector<TrackRow> track;
  std::vector<PingRow> pings;
  std::vector<FixRow> fixes;
  std::vector<RunEvent> events;
  std::vector<std::string> states;  //!< "behavior:state" names that TrackRow::state indexes
  nlohmann::json metrics;           //!< path length, duration, navigation error, pings, fixes, …
  double endTimeS = 0;
  double pathLengthM = 0;
  std::optional<mapping::GridMaps> maps;    //!< the map-keeping behavior's maps at the end of the run
  std::vector<std::array<double, 2>> hits;  //!< (t, feature cells mapped), one point per new cell
  std::string mapBehavior;                  //!< the behavior that kept the maps
  std::optional<mapping::DetectParams> detect;
};

//! A recorder that keeps every record in a RunResult.
class MemoryRecorder final : public Recorder {
 public:
  void track(const TrackRow& row, const std::string& state) override;
  void ping(const PingRow& row) override { run_.pings.push_back(row); }
  void fix(const FixRow& row) override { run_.fixes.push_back(row); }
  void event(const RunEvent& event) override { run_.events.push_back(event); }
  void end(const RunEnd& end) override;
  [[nodiscard]] RunResult& result() { return run_; }

 private:
  RunResult run_;
};

//! Cost of each part of the loop, for the benchmark (seconds of CPU, summed over the run).
struct StepTimings {
  double dynamics = 0, altimeter = 0, navigation = 0, behaviors = 0, recording = 0;
};

//! Flies the mission, handing every record to `recorder`. `progress` (optional) is called
//! with the simulated time now and then. Returns the configuration it flew.
SimConfig simulate(const mission::Mission& mission, const terrain::TinTerrain& terrain, std::uint64_t seed,
                   Recorder& recorder, const std::function<void(double)>& progress = {},
                   StepTimings* timings = nullptr);

//! Flies the mission and keeps everything in memory (MemoryRecorder).
RunResult simulate(const mission::Mission& mission, const terrain::TinTerrain& terrain, std::uint64_t seed,
                   const std::function<void(double)>& progress = {}, StepTimings* timings = nullptr);

//! A zone a behavior of the mission searches or surveys (its north_lim, south_lim, east_lim,
//! west_lim) and the share of its area over the terrain's data.
struct ZoneCoverage {
  std::string behavior;
  Zone zone;
  double shareOverTerrain = 0;
};

//! The share (0-1) of the zone's area over data of the terrain (not off the surface, not in
//! a masked triangle), sampled at the centres of a 100 x 100 grid over the zone.
double zoneShareOverTerrain(const Zone& zone, const terrain::Terrain& terrain);

//! Every zone the mission's behaviors name, in script order, with its share over the terrain.
std::vector<ZoneCoverage> missionZoneCoverage(const mission::Mission& mission, const terrain::Terrain& terrain);

//! One warning for every trench_finder of the mission whose cell_size is less than twice
//! the vehicle's turning radius (vehicle_turn_radius), the thesis' rule for the cell size:
//! a smaller cell cannot be turned onto from the one beside it. Only for a follow that steers
//! from cell to cell (follow_mode region, or contour_tracking 0): contour tracking follows the
//! contour whatever the cells. Each names the script line and the size that would do.
//! `afm simulate` prints them as warnings before it flies.
std::vector<std::string> cellSizeWarnings(const mission::Mission& mission);

//! Below this share over the terrain, `afm simulate` warns before flying a zone.
inline constexpr double kZoneMinShareOverTerrain = 0.5;

}  // namespace afm::sim
