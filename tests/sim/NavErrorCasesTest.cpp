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

TEST(NavErrorCases, TheTrackRecordsTheReadingsTheNavigatorDeadReckonedWith) {
  // The combined case flies dead reckoning with a biased compass and speed log. The readings
  // the track records carry those biases, and integrating them (each second the mean of a row
  // and the next) gives back the navigated track the vehicle believed, to centimetres an hour.
  const RunResult r = runExample("nav_combined");
  ASSERT_GT(r.track.size(), 3600U);
  double n = r.track.front().navNorth, e = r.track.front().navEast;
  double speedBias = 0, headingBias = 0;
  for (std::size_t i = 0; i + 1 < r.track.size() && i < 3600; ++i) {
    const auto& a = r.track[i];
    const auto& b = r.track[i + 1];
    const double h = std::atan2(std::sin(a.navHeadingRad) + std::sin(b.navHeadingRad),
                                std::cos(a.navHeadingRad) + std::cos(b.navHeadingRad));
    const double u = 0.5 * (a.speedLogMps + b.speedLogMps);
    n += u * std::cos(h) * (b.t - a.t);
    e += u * std::sin(h) * (b.t - a.t);
    speedBias += a.speedLogMps - a.speedMps;
    headingBias += std::remainder(a.navHeadingRad - a.headingRad, 2 * 3.14159265358979323846);
    EXPECT_DOUBLE_EQ(a.depthSensorM, a.depth);  // real_depth_noise 0: the sensor reads the depth
  }
  const auto& end = r.track.at(3600);
  EXPECT_LT(std::hypot(n - end.navNorth, e - end.navEast), 0.5);
  EXPECT_GT(std::hypot(end.north - end.navNorth, end.east - end.navEast), 100.0);  // and the truth is far off
  EXPECT_NEAR(headingBias / 3600 * 180 / 3.14159265358979323846, -1.1, 0.05);
  EXPECT_NEAR(speedBias / 3600, 0.05, 0.01);  // the surge is close to the speed through the water
}

}  // namespace
}  // namespace afm::sim
