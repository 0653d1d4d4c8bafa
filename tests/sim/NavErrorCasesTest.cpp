// The navigation error cases of thesis chapter 4, run as the example missions over the
// bundled synthetic basin: LBL stays within a few metres; the biases and currents grow.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <vector>

#include "TestSupport.hpp"
#include "afm/mission/Mission.hpp"
#include "afm/sim/Simulation.hpp"
#include "afm/terrain/Import.hpp"

namespace afm::sim {
namespace {

const terrain::TinTerrain& basin() {
  static const terrain::TinTerrain t = [] {
    terrain::ImportOptions o;
    o.inputs = {(afm::test::dataDir() / "synthetic" / "charles_basin.xyz").string()};
    return terrain::TinTerrain(terrain::importTin(o).tin);
  }();
  return t;
}

RunResult runExample(const std::string& name) {
  const auto path = afm::test::dataDir().parent_path() / "examples" / (name + ".msn");
  return simulate(mission::loadMission(path), basin(), 1);
}

//! |true − navigated| at time t (the track is sampled once a second).
double errorAt(const RunResult& r, double t) {
  const auto& row = r.track.at(static_cast<std::size_t>(t));
  EXPECT_NEAR(row.t, t, 1e-6);
  return std::hypot(row.north - row.navNorth, row.east - row.navEast);
}

TEST(NavErrorCases, LblWithThreeMillisecondNoiseStaysWithinAFewMetres) {
  for (const char* name : {"nav_lbl_3ms", "nav_lbl_current_east"}) {
    const RunResult r = runExample(name);
    EXPECT_LT(r.metrics["navigation_error_m"]["rms"].get<double>(), 3.0) << name;
    EXPECT_LT(r.metrics["navigation_error_m"]["max"].get<double>(), 8.0) << name;
  }
}

TEST(NavErrorCases, UnmodelledCurrentsGrowAsSpeedTimesTime) {
  for (const char* name : {"nav_current_south", "nav_current_east"}) {
    const RunResult r = runExample(name);
    for (double t : {3600.0, 7200.0, 10800.0})
      EXPECT_NEAR(errorAt(r, t), 0.15 * t, 0.01 * 0.15 * t) << name << " " << t;
  }
}

//! Quantiles (5 %, 50 %, 95 %) of |true − navigated| / |true − launch| over the samples
//! farther than 500 m from the launch point.
std::array<double, 3> errorPerDistance(const RunResult& r) {
  std::vector<double> ratios;
  const double n0 = r.track.front().north, e0 = r.track.front().east;
  for (const auto& row : r.track) {
    const double d = std::hypot(row.north - n0, row.east - e0);
    if (d > 500) ratios.push_back(std::hypot(row.north - row.navNorth, row.east - row.navEast) / d);
  }
  std::sort(ratios.begin(), ratios.end());
  const auto q = [&](double f) {
    return ratios.at(static_cast<std::size_t>(f * static_cast<double>(ratios.size() - 1)));
  };
  return {q(0.05), q(0.5), q(0.95)};
}

TEST(NavErrorCases, BiasesGrowWithTheDistanceFromLaunchWithoutBound) {
  // A constant heading bias b rotates the dead-reckoned track about the launch point, so
  // the error is 2·sin(b/2) times the distance from it (1 km·sin b on a straight leg); a
  // speed-log bias δ at speed u scales the track by 1 + δ/u. Neither is ever corrected, so
  // the error grows without bound as the vehicle moves away. Turns add a little (side-slip).
  const auto h = errorPerDistance(runExample("nav_heading_bias"));
  const double expected = 2 * std::sin(1.88 * 3.14159265358979323846 / 360);
  EXPECT_NEAR(h[1], expected, 0.02 * expected);
  EXPECT_NEAR(h[0], expected, 0.05 * expected);
  EXPECT_NEAR(h[2], expected, 0.05 * expected);
  const auto s = errorPerDistance(runExample("nav_speed_bias"));
  EXPECT_NEAR(s[1], 0.17 / 1.0, 0.02 * 0.17);  // setpoint speed 1.0 m/s
  EXPECT_NEAR(s[0], 0.17, 0.05 * 0.17);
  EXPECT_NEAR(s[2], 0.17, 0.05 * 0.17);
}

TEST(NavErrorCases, TheCombinedCaseGrowsWithoutBound) {
  // Dominated by its unmodelled 11 cm/s easterly current.
  const RunResult c = runExample("nav_combined");
  EXPECT_GT(errorAt(c, 7200), errorAt(c, 3600));
  EXPECT_GT(errorAt(c, 10800), errorAt(c, 7200));
  EXPECT_NEAR(errorAt(c, 10800), 0.11 * 10800, 0.15 * 0.11 * 10800);
}

}  // namespace
}  // namespace afm::sim
