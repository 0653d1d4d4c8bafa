// The navigator's position filter against its closed forms: dead reckoning moves the
// estimate along the compass heading and grows each axis' variance by drift²·dt; a surface
// GPS fix replaces it; an LBL fix is blended with the Kalman gain P(P + R)⁻¹, where R is the
// fix's covariance σr²·(HᵀH)⁻¹; a fix beyond the gate is rejected, and the third of three
// rejected fixes that agree re-initialises the filter on the fix.
#include "afm/sim/Navigator.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "afm/core/Units.hpp"

namespace afm::sim {
namespace {

//! The thesis beacon array (appendix A): a diamond around (350, 500), beacons at 10 m depth.
const std::vector<Beacon> kArray = {{500, 500, 10}, {350, 600, 10}, {200, 500, 10}, {350, 400, 10}};
constexpr double kDepthM = 1.5;

NavigatorParams lblParams() {
  NavigatorParams p;
  p.useLbl = true;
  p.beacons = kArray;
  p.lbl.timingNoiseS = 0.003;  // σr = 1480 m/s · 3 ms / 2 = 2.22 m
  return p;
}

//! Noise-free two-way travel times from a vehicle at (north, east).
std::vector<double> timesFrom(double north, double east, const NavigatorParams& p) {
  std::vector<double> t;
  for (const auto& b : p.beacons) t.push_back(twoWayTravelTime(north, east, kDepthM, b, p.lbl));
  return t;
}

//! The diagonal of R = σr²·(HᵀH)⁻¹ at the centre of the diamond, where HᵀH is diagonal by
//! symmetry: the north-south pair gives 2·(150/ρ_ns)² north, the east-west pair 2·(100/ρ_ew)² east.
struct CentreR {
  double nn, ee;
};
CentreR centreCovariance(const NavigatorParams& p) {
  const double sr = p.lbl.soundSpeedMps * p.lbl.timingNoiseS / 2;
  const double dz = 10 - kDepthM;
  const double hn = 150 / std::hypot(150.0, dz), he = 100 / std::hypot(100.0, dz);
  return {sr * sr / (2 * hn * hn), sr * sr / (2 * he * he)};
}

TEST(Navigator, StartsAtTheLaunchWithItsUncertainty) {
  NavigatorParams p;
  p.initialSigmaM = 3;
  const Navigator nav(10, -20, p);
  EXPECT_DOUBLE_EQ(nav.north(), 10);
  EXPECT_DOUBLE_EQ(nav.east(), -20);
  EXPECT_DOUBLE_EQ(nav.sigmaM(), 3 * std::sqrt(2.0));  // √trace(P), 3 m per axis
  EXPECT_FALSE(nav.usesLbl());
}

TEST(Navigator, DeadReckoningFollowsTheCompassAndGrowsTheVariance) {
  NavigatorParams p;
  p.initialSigmaM = 3;
  p.driftMps = 0.2;
  Navigator nav(0, 0, p);
  for (int i = 0; i < 100; ++i) nav.deadReckon(1.0, degToRad(90), 1.5);  // 100 s east at 1.5 m/s
  EXPECT_NEAR(nav.north(), 0, 1e-9);
  EXPECT_NEAR(nav.east(), 150, 1e-9);
  // Each axis: 3² + 0.2²·100 = 13 m².
  EXPECT_NEAR(nav.sigmaM(), std::sqrt(26.0), 1e-12);
  for (int i = 0; i < 40; ++i) nav.deadReckon(0.5, degToRad(225), 2.0);  // 20 s south-west at 2 m/s
  EXPECT_NEAR(nav.north(), -40 / std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(nav.east(), 150 - 40 / std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(nav.sigmaM(), std::sqrt(2 * (13 + 0.04 * 20)), 1e-12);
}

TEST(Navigator, DeadReckoningProjectsTheSpeedWithThePitch) {
  Navigator nav(0, 0, NavigatorParams{});
  for (int i = 0; i < 100; ++i) nav.deadReckon(1.0, degToRad(90), 1.5, degToRad(-25));  // diving east
  EXPECT_NEAR(nav.north(), 0, 1e-9);
  EXPECT_NEAR(nav.east(), 150 * std::cos(degToRad(25)), 1e-9);
}

TEST(Navigator, AGpsFixReplacesTheEstimate) {
  Navigator nav(0, 0, NavigatorParams{});
  nav.deadReckon(100, 0, 1);
  nav.gpsFix(42, -7, 2.5);
  EXPECT_DOUBLE_EQ(nav.north(), 42);
  EXPECT_DOUBLE_EQ(nav.east(), -7);
  EXPECT_DOUBLE_EQ(nav.sigmaM(), 2.5 * std::sqrt(2.0));
}

TEST(Navigator, AnLblFixIsBlendedWithTheKalmanGain) {
  const NavigatorParams p = lblParams();
  const CentreR r = centreCovariance(p);
  // The vehicle is at the centre; the estimate 10 m north and 5 m east of it, 3 m per axis.
  Navigator nav(360, 505, p);
  const LblFix fix = nav.lblUpdate(timesFrom(350, 500, p), kDepthM);
  ASSERT_TRUE(fix.ok()) << toString(fix.status);
  EXPECT_NEAR(fix.north, 350, 0.01);
  EXPECT_NEAR(fix.east, 500, 0.01);
  // P = 9·I, R diagonal: each axis is the scalar filter, x += P/(P + R)·(fix − x).
  const double kn = 9 / (9 + r.nn), ke = 9 / (9 + r.ee);
  EXPECT_NEAR(nav.north(), 360 + kn * (fix.north - 360), 1e-9);
  EXPECT_NEAR(nav.east(), 505 + ke * (fix.east - 505), 1e-9);
  // P' = P·R/(P + R) per axis.
  EXPECT_NEAR(nav.sigmaM(), std::sqrt(9 * r.nn / (9 + r.nn) + 9 * r.ee / (9 + r.ee)), 1e-9);
  // R is the covariance the LBL model predicts: trace(R) = predictedFixRmsM².
  EXPECT_NEAR(std::sqrt(r.nn + r.ee), predictedFixRmsM(350, 500, kDepthM, kArray, p.lbl), 1e-9);
}

TEST(Navigator, RepeatedFixesConvergeOnTheVehicle) {
  const NavigatorParams p = lblParams();
  Navigator nav(356, 497, p);
  for (int i = 0; i < 50; ++i) ASSERT_TRUE(nav.lblUpdate(timesFrom(350, 500, p), kDepthM).ok()) << i;
  EXPECT_NEAR(nav.north(), 350, 0.05);
  EXPECT_NEAR(nav.east(), 500, 0.05);
  // n fixes of covariance R on a prior of P average to (P⁻¹ + n·R⁻¹)⁻¹ ≈ R/n.
  const CentreR r = centreCovariance(p);
  const double nn = 1 / (1 / 9.0 + 50 / r.nn), ee = 1 / (1 / 9.0 + 50 / r.ee);
  EXPECT_NEAR(nav.sigmaM(), std::sqrt(nn + ee), 1e-9);
}

TEST(Navigator, AFixBeyondTheGateIsRejected) {
  NavigatorParams p = lblParams();
  const CentreR r = centreCovariance(p);
  // The estimate 12 m north of the vehicle with 1 m per axis: d² = 12²/(1 + R_nn) ≈ 41 > 3.7².
  Navigator nav(350, 500, p);
  nav.gpsFix(362, 500, 1);
  ASSERT_GT(144 / (1 + r.nn), p.gateSigma * p.gateSigma);
  const LblFix fix = nav.lblUpdate(timesFrom(350, 500, p), kDepthM);
  EXPECT_EQ(fix.status, FixStatus::Gated);
  EXPECT_NEAR(fix.north, 350, 0.01);  // the fix is still reported
  EXPECT_DOUBLE_EQ(nav.north(), 362);
  EXPECT_DOUBLE_EQ(nav.east(), 500);
  EXPECT_DOUBLE_EQ(nav.sigmaM(), std::sqrt(2.0));
  // A wider gate lets the same fix in.
  p.gateSigma = 10;
  ASSERT_LT(144 / (1 + r.nn), p.gateSigma * p.gateSigma);
  Navigator wide(350, 500, p);
  wide.gpsFix(362, 500, 1);
  EXPECT_TRUE(wide.lblUpdate(timesFrom(350, 500, p), kDepthM).ok());
  EXPECT_NEAR(wide.north(), 362 + (350 - 362) * 1 / (1 + r.nn), 0.01);
}

TEST(Navigator, ThreeAgreeingRejectedFixesReinitialiseTheFilter) {
  const NavigatorParams p = lblParams();
  const CentreR r = centreCovariance(p);
  Navigator nav(350, 500, p);
  nav.gpsFix(380, 500, 1);  // a bad launch position: 30 m north of the vehicle
  EXPECT_EQ(nav.lblUpdate(timesFrom(350, 500, p), kDepthM).status, FixStatus::Gated);
  EXPECT_EQ(nav.lblUpdate(timesFrom(350, 500, p), kDepthM).status, FixStatus::Gated);
  EXPECT_DOUBLE_EQ(nav.north(), 380);
  const LblFix third = nav.lblUpdate(timesFrom(350, 500, p), kDepthM);
  EXPECT_TRUE(third.ok());
  // Re-initialised on the fix, with the fix's own covariance.
  EXPECT_DOUBLE_EQ(nav.north(), third.north);
  EXPECT_DOUBLE_EQ(nav.east(), third.east);
  EXPECT_NEAR(nav.sigmaM(), std::sqrt(r.nn + r.ee), 1e-9);
}

TEST(Navigator, RejectedFixesThatDisagreeNeverReinitialise) {
  const NavigatorParams p = lblParams();
  Navigator nav(350, 500, p);
  nav.gpsFix(380, 500, 1);
  // Outliers 60 m apart, alternating: each is rejected and none confirms the last.
  for (int i = 0; i < 6; ++i) {
    const double north = i % 2 == 0 ? 330 : 390;
    const double east = i % 2 == 0 ? 500 : 530;
    EXPECT_EQ(nav.lblUpdate(timesFrom(north, east, p), kDepthM).status, FixStatus::Gated) << i;
  }
  EXPECT_DOUBLE_EQ(nav.north(), 380);
  EXPECT_DOUBLE_EQ(nav.east(), 500);
  // An accepted fix in between also breaks a run of agreeing rejected ones.
  Navigator other(350, 500, p);
  other.gpsFix(380, 500, 1);
  EXPECT_EQ(other.lblUpdate(timesFrom(350, 500, p), kDepthM).status, FixStatus::Gated);
  EXPECT_EQ(other.lblUpdate(timesFrom(350, 500, p), kDepthM).status, FixStatus::Gated);
  EXPECT_TRUE(other.lblUpdate(timesFrom(379, 500, p), kDepthM).ok());  // within the gate of 380
  EXPECT_EQ(other.lblUpdate(timesFrom(350, 500, p), kDepthM).status, FixStatus::Gated);
}

TEST(Navigator, AFixWithTooFewRepliesLeavesTheEstimate) {
  const NavigatorParams p = lblParams();
  Navigator nav(355, 502, p);
  auto t = timesFrom(350, 500, p);
  t[0] = t[1] = std::nan("");  // two replies only
  const LblFix fix = nav.lblUpdate(t, kDepthM);
  EXPECT_EQ(fix.status, FixStatus::TooFewBeacons);
  EXPECT_DOUBLE_EQ(nav.north(), 355);
  EXPECT_DOUBLE_EQ(nav.east(), 502);
  EXPECT_DOUBLE_EQ(nav.sigmaM(), 3 * std::sqrt(2.0));
}

}  // namespace
}  // namespace afm::sim
