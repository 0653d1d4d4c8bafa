#include "afm/sim/Lbl.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "afm/core/Error.hpp"
#include "afm/core/LocalFrame.hpp"
#include "afm/core/Random.hpp"

namespace afm::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

//! The thesis beacon array: a diamond around (350, 500), 300 m north-south by 200 m east-west,
//! beacons at 10 m depth; the vehicle runs at 1.5 m.
const std::vector<Beacon> kThesisArray = {{500, 500, 10}, {350, 600, 10}, {200, 500, 10}, {350, 400, 10}};
constexpr double kVehicleDepthM = 1.5;

//! Positions inside the diamond (|n − 350|/150 + |e − 500|/100 ≤ 0.8), centre included.
const std::vector<Point2> kInside = {{350, 500}, {400, 530}, {300, 460}, {440, 500}, {260, 520}};

std::vector<double> exactTimes(const Point2& v, double depth, const std::vector<Beacon>& beacons, const LblParams& p) {
  std::vector<double> t;
  for (const Beacon& b : beacons) t.push_back(twoWayTravelTime(v.north, v.east, depth, b, p));
  return t;
}

double distance(const LblFix& f, const Point2& v) {
  return std::hypot(f.north - v.north, f.east - v.east);
}

TEST(Lbl, TwoWayTravelTimeIsTheRoundTripPlusTurnaround) {
  // A 3-4-12 offset is 13 m away: 2·13 m / 1300 m/s = 20 ms, plus the 10 ms turnaround.
  LblParams p;
  p.soundSpeedMps = 1300;
  p.turnaroundS = 0.010;
  const Beacon b{100, -50, 40};
  EXPECT_DOUBLE_EQ(twoWayTravelTime(103, -46, 52, b, p), 0.030);
  EXPECT_DOUBLE_EQ(twoWayTravelTime(97, -54, 28, b, p), 0.030);   // the mirror offset
  EXPECT_DOUBLE_EQ(twoWayTravelTime(100, -50, 40, b, p), 0.010);  // at the beacon: turnaround only
}

TEST(Lbl, StatusNamesAreDistinct) {
  std::set<std::string> names;
  for (FixStatus s :
       {FixStatus::Ok, FixStatus::TooFewBeacons, FixStatus::NoConvergence, FixStatus::Gated, FixStatus::BadGeometry})
    names.insert(toString(s));
  EXPECT_EQ(names.size(), 5U);
  EXPECT_STREQ(toString(FixStatus::Ok), "ok");
}

TEST(Lbl, NoiseFreeFixIsExactFromAPrior20mOff) {
  LblParams p;
  p.gateM = 50;  // the default 15 m would gate a prior this far off
  for (const Point2& v : kInside) {
    const Point2 prior{v.north + 12, v.east - 16};  // 20 m off
    const LblFix f = solveLblFix(exactTimes(v, kVehicleDepthM, kThesisArray, p), kThesisArray, kVehicleDepthM,
                                 prior.north, prior.east, p);
    ASSERT_EQ(f.status, FixStatus::Ok) << toString(f.status) << " at " << v.north << ", " << v.east;
    EXPECT_LT(distance(f, v), 1e-6);
    EXPECT_LT(f.residualRmsM, 1e-6);
    EXPECT_EQ(f.beaconsUsed, 4);
    EXPECT_NEAR(f.distanceFromPriorM, 20, 1e-6);
  }
}

TEST(Lbl, ThreeRepliesAreEnoughAndNaNMeansNoReply) {
  LblParams p;
  const Point2 v{380, 480};
  for (std::size_t missing = 0; missing < kThesisArray.size(); ++missing) {
    std::vector<double> t = exactTimes(v, kVehicleDepthM, kThesisArray, p);
    t[missing] = kNaN;
    const LblFix f = solveLblFix(t, kThesisArray, kVehicleDepthM, v.north - 6, v.east + 8, p);
    ASSERT_EQ(f.status, FixStatus::Ok) << "beacon " << missing << " silent";
    EXPECT_LT(distance(f, v), 1e-6);
    EXPECT_EQ(f.beaconsUsed, 3);
  }
}

TEST(Lbl, NoiseFreeFixRightOverABeaconIsExact) {
  // Over a beacon its range says nothing about direction (its row of the Jacobian vanishes);
  // the other three fix the position.
  LblParams p;
  for (const Beacon& b : kThesisArray) {
    const Point2 v{b.north, b.east};
    const LblFix f = solveLblFix(exactTimes(v, kVehicleDepthM, kThesisArray, p), kThesisArray, kVehicleDepthM,
                                 v.north + 5, v.east - 5, p);
    ASSERT_EQ(f.status, FixStatus::Ok) << toString(f.status) << " over " << b.north << ", " << b.east;
    EXPECT_LT(distance(f, v), 1e-6);
  }
}

TEST(Lbl, TwoRepliesAreTooFew) {
  LblParams p;
  const Point2 v{350, 500};
  std::vector<double> t = exactTimes(v, kVehicleDepthM, kThesisArray, p);
  t[1] = kNaN;
  t[3] = kNaN;
  const LblFix f = solveLblFix(t, kThesisArray, kVehicleDepthM, 355, 495, p);
  EXPECT_EQ(f.status, FixStatus::TooFewBeacons);
  EXPECT_FALSE(f.ok());
  EXPECT_EQ(f.beaconsUsed, 2);
  EXPECT_EQ(f.north, 355);  // nothing solved: the prior is handed back
  EXPECT_EQ(f.east, 495);
  EXPECT_EQ(solveLblFix({}, {}, kVehicleDepthM, 0, 0, p).status, FixStatus::TooFewBeacons);
}

TEST(Lbl, MismatchedTravelTimesAndBeaconsAreABug) {
  LblParams p;
  EXPECT_THROW(solveLblFix({0.1, 0.2, 0.3}, kThesisArray, kVehicleDepthM, 0, 0, p), Error);
}

TEST(Lbl, AFixFarFromThePriorIsGatedButStillReturned) {
  LblParams p;  // gate 15 m
  const Point2 v{350, 500};
  const LblFix f = solveLblFix(exactTimes(v, kVehicleDepthM, kThesisArray, p), kThesisArray, kVehicleDepthM,
                               v.north + 60, v.east + 80, p);  // prior 100 m off
  EXPECT_EQ(f.status, FixStatus::Gated);
  EXPECT_FALSE(f.ok());
  EXPECT_LT(distance(f, v), 1e-6);
  EXPECT_NEAR(f.distanceFromPriorM, 100, 1e-6);
  EXPECT_EQ(f.beaconsUsed, 4);
  // The gate is on the distance from the prior: 15.08 m is gated, 14.94 m is accepted.
  const std::vector<double> t = exactTimes(v, kVehicleDepthM, kThesisArray, p);
  EXPECT_EQ(solveLblFix(t, kThesisArray, kVehicleDepthM, v.north + 9, v.east + 12.1, p).status, FixStatus::Gated);
  EXPECT_EQ(solveLblFix(t, kThesisArray, kVehicleDepthM, v.north + 8.9, v.east + 12, p).status, FixStatus::Ok);
}

TEST(Lbl, AnOutlyingReplyIsDropped) {
  // One reply 50 ms late (a multipath arrival: +37 m of range), everything else exact. With 4
  // beacons the least-squares residual RMS is far above 3 m. In 6 of these 20 cases the largest
  // residual of the 4-beacon solution is at a good beacon (e.g. (400, 530) with beacon 3 late),
  // so dropping it would keep the bad reply; the solver keeps the 3-beacon subset that fits
  // best, which is the 3 good ones, and gives the position back exactly.
  LblParams p;
  for (const Point2& v : kInside) {
    for (std::size_t bad = 0; bad < kThesisArray.size(); ++bad) {
      std::vector<double> t = exactTimes(v, kVehicleDepthM, kThesisArray, p);
      t[bad] += 0.050;
      const LblFix f = solveLblFix(t, kThesisArray, kVehicleDepthM, v.north + 3, v.east - 4, p);
      ASSERT_EQ(f.status, FixStatus::Ok) << toString(f.status) << " at " << v.north << ", " << v.east << ", beacon "
                                         << bad << " late";
      EXPECT_EQ(f.beaconsUsed, 3);
      EXPECT_LT(distance(f, v), 1.0);
      EXPECT_LT(f.residualRmsM, 1e-6);
    }
  }
}

TEST(Lbl, EachSpareBeaconAllowsOneDrop) {
  // Five beacons, two late replies: both go, one drop per spare beacon. Here dropping beacon 2
  // first (RMS 7.98 m) looks slightly better than dropping the late beacon 0 (8.00 m), so a
  // greedy one-at-a-time choice would end on a wrong subset; every 3-subset is compared instead.
  std::vector<Beacon> beacons = kThesisArray;
  beacons.push_back({420, 450, 10});
  LblParams p;
  const Point2 v{330, 520};
  std::vector<double> t = exactTimes(v, kVehicleDepthM, beacons, p);
  t[0] += 0.050;
  t[4] += 0.030;
  const LblFix f = solveLblFix(t, beacons, kVehicleDepthM, v.north + 3, v.east - 4, p);
  ASSERT_EQ(f.status, FixStatus::Ok) << toString(f.status);
  EXPECT_EQ(f.beaconsUsed, 3);
  EXPECT_LT(distance(f, v), 1e-6);
  // With only three replies there is nothing to drop: the fix keeps the bad reply and reports
  // its residual for the caller to judge.
  std::vector<double> three = exactTimes(v, kVehicleDepthM, kThesisArray, p);
  three[3] = kNaN;
  three[0] += 0.050;
  const LblFix g = solveLblFix(three, kThesisArray, kVehicleDepthM, v.north, v.east, p);
  EXPECT_EQ(g.beaconsUsed, 3);
  EXPECT_GT(g.residualRmsM, p.maxResidualM);
}

TEST(Lbl, TooFewIterationsIsNoConvergence) {
  LblParams p;
  p.gateM = kInf;
  p.maxIterations = 1;
  const Point2 v{350, 500};
  const LblFix f = solveLblFix(exactTimes(v, kVehicleDepthM, kThesisArray, p), kThesisArray, kVehicleDepthM,
                               v.north + 12, v.east - 16, p);
  EXPECT_EQ(f.status, FixStatus::NoConvergence);
}

// Beacons on one line through the vehicle: their horizontal unit vectors are all parallel, so
// the normal matrix is singular at the solution and the offset across the line is unobservable.
// afm reports this as BadGeometry (not NoConvergence), whether the prior lies on the line
// (singular at the first iteration) or off it (Gauss-Newton creeps towards the line, halving
// the offset each step, until the normal matrix's condition number exceeds 1e6, or the
// iterations run out and the final check finds it so).
TEST(Lbl, BeaconsInLineWithTheVehicleAreBadGeometry) {
  const std::vector<Beacon> line = {{0, 0, 10}, {0, 100, 10}, {0, 300, 10}};
  LblParams p;
  p.gateM = kInf;
  const Point2 v{0, 150};
  const std::vector<double> t = exactTimes(v, kVehicleDepthM, line, p);
  EXPECT_EQ(solveLblFix(t, line, kVehicleDepthM, 0, 170, p).status, FixStatus::BadGeometry);
  EXPECT_EQ(solveLblFix(t, line, kVehicleDepthM, 20, 150, p).status, FixStatus::BadGeometry);
  EXPECT_EQ(solveLblFix(t, line, kVehicleDepthM, -5, 130, p).status, FixStatus::BadGeometry);
  p.maxIterations = 100;
  EXPECT_EQ(solveLblFix(t, line, kVehicleDepthM, 20, 150, p).status, FixStatus::BadGeometry);
  EXPECT_EQ(predictedFixRmsM(v.north, v.east, kVehicleDepthM, line, p), kInf);
}

// Beacons in a line, vehicle off it: the ranges fit the vehicle and its mirror image across the
// line equally well, and the fix is the one on the prior's side. Far outside an array the
// beacons are nearly in line seen from the vehicle, and the prior picks the side in the same way.
TEST(Lbl, BeaconsInLineLeaveAMirrorAmbiguityThePriorResolves) {
  const std::vector<Beacon> line = {{0, 0, 10}, {0, 100, 10}, {0, 300, 10}};
  LblParams p;
  p.gateM = kInf;
  const Point2 v{50, 150};
  const std::vector<double> t = exactTimes(v, kVehicleDepthM, line, p);
  const LblFix near = solveLblFix(t, line, kVehicleDepthM, 40, 160, p);
  ASSERT_EQ(near.status, FixStatus::Ok);
  EXPECT_LT(distance(near, v), 1e-6);
  const LblFix mirror = solveLblFix(t, line, kVehicleDepthM, -40, 160, p);
  ASSERT_EQ(mirror.status, FixStatus::Ok);
  EXPECT_LT(distance(mirror, {-50, 150}), 1e-6);
  EXPECT_LT(mirror.residualRmsM, 1e-6);
}

TEST(Lbl, PredictedRmsMatchesHandComputedGeometries) {
  // σr = c·σt/2 = 1480 · 0.003 / 2 = 2.22 m. Rows of H: u_i·(h_i/r_i), u_i the horizontal unit
  // vector from beacon i to the vehicle, h_i / r_i horizontal over slant range.
  LblParams p;
  const double sigmaR = 2.22;

  // n beacons evenly spaced on a circle around the vehicle, all at horizontal/slant ratio s:
  // HᵀH = s²·Σ u_i u_iᵀ = (n·s²/2)·I, so trace((HᵀH)⁻¹) = 4/(n·s²) and RMS = σr·2/(s·√n).
  // Square, equal depth (s = 1, n = 4): RMS = σr exactly (HDOP = 1: σ = σr/√2 on each axis).
  const std::vector<Beacon> square = {{100, 0, 0}, {0, 100, 0}, {-100, 0, 0}, {0, -100, 0}};
  EXPECT_NEAR(predictedFixRmsM(0, 0, 0, square, p), sigmaR, 1e-12);
  // The same square 100 m below the vehicle: s = 1/√2, RMS = σr·√2 = 3.1396 m.
  std::vector<Beacon> deep = square;
  for (Beacon& b : deep) b.depth = 100;
  EXPECT_NEAR(predictedFixRmsM(0, 0, 0, deep, p), sigmaR * std::sqrt(2.0), 1e-12);
  // Three beacons 120° apart at equal depth: RMS = σr·2/√3 = 2.5634 m.
  const double r = 80, c30 = std::sqrt(3.0) / 2;
  const std::vector<Beacon> triangle = {{r, 0, 5}, {-r / 2, r * c30, 5}, {-r / 2, -r * c30, 5}};
  EXPECT_NEAR(predictedFixRmsM(0, 0, 5, triangle, p), sigmaR * 2 / std::sqrt(3.0), 1e-12);

  // The thesis array from its centre: the north-south pair is 150 m away, the east-west pair
  // 100 m, both 8.5 m deeper. HᵀH = diag(2·s₁², 2·s₂²), s₁² = 150²/(150² + 8.5²),
  // s₂² = 100²/(100² + 8.5²), RMS = σr·√(1/(2s₁²) + 1/(2s₂²)) = 2.22·√(0.50161 + 0.50361) = 2.2258 m.
  const double s1sq = 150 * 150 / (150 * 150 + 8.5 * 8.5), s2sq = 100 * 100 / (100 * 100 + 8.5 * 8.5);
  const double thesis = sigmaR * std::sqrt(1 / (2 * s1sq) + 1 / (2 * s2sq));
  EXPECT_NEAR(predictedFixRmsM(350, 500, kVehicleDepthM, kThesisArray, p), thesis, 1e-12);
  EXPECT_NEAR(thesis, 2.2258, 1e-4);

  // No timing noise, no error.
  p.timingNoiseS = 0;
  EXPECT_EQ(predictedFixRmsM(350, 500, kVehicleDepthM, kThesisArray, p), 0.0);
}

// 2000 seeded fixes with 3 ms timing noise at each of five positions inside the thesis array:
// the RMS horizontal error matches predictedFixRmsM (σr·HDOP, σr = 2.22 m) within 10 %.
// Why 10 % is safe: for a 2-D Gaussian error with axis variances σ₁², σ₂², |e|² has mean
// σ₁² + σ₂² and variance 2(σ₁⁴ + σ₂⁴), so its sample mean over N = 2000 fixes has a relative
// standard deviation of at most √(2/N) = 3.2 %, and the RMS (its square root) at most 1.6 %.
// The prediction is the linearised covariance of exactly this estimator (least squares on the
// slant ranges), so only the linearisation, O(σr/range) ≈ 2 % at 100 m, is left.
// Measured/predicted with this seed: 0.994, 0.981, 1.009, 1.012, 0.989 (predicted 2.226,
// 2.284, 2.292, 2.489, 2.456 m).
// Gate and residual check are off here: they remove a few per cent of the fixes on purpose
// and so change the distribution (checked separately below).
TEST(Lbl, NoisyFixesMatchThePredictedRms) {
  LblParams truth;  // simulates the replies: 3 ms noise
  LblParams solver = truth;
  solver.gateM = kInf;
  solver.maxResidualM = kInf;
  constexpr int kFixes = 2000;
  RandomStream rng = RandomStream::derive(20240611, "lbl");
  for (const Point2& v : kInside) {
    const double predicted = predictedFixRmsM(v.north, v.east, kVehicleDepthM, kThesisArray, truth);
    double sumSq = 0;
    for (int k = 0; k < kFixes; ++k) {
      std::vector<double> t = exactTimes(v, kVehicleDepthM, kThesisArray, truth);
      for (double& ti : t) ti += rng.normal(0, truth.timingNoiseS);
      // A dead-reckoned prior a few metres off, as in a mission.
      const LblFix f =
          solveLblFix(t, kThesisArray, kVehicleDepthM, v.north + rng.normal(0, 3), v.east + rng.normal(0, 3), solver);
      ASSERT_EQ(f.status, FixStatus::Ok) << toString(f.status);
      sumSq += std::pow(distance(f, v), 2);
    }
    const double measured = std::sqrt(sumSq / kFixes);
    EXPECT_NEAR(measured / predicted, 1.0, 0.10)
        << "at " << v.north << ", " << v.east << ": measured " << measured << " m, predicted " << predicted << " m";
  }
}

// With the default gate (15 m) and residual check (3 m) on, a few per cent of noisy fixes drop
// a good beacon (RMS residual over 4 beacons > 3 m happens when SSR/σr² > 7.3, a χ²(2) tail of
// 2.6 %), and the three-beacon fixes are a little worse; the accepted fixes still match the
// prediction within 10 % and almost all are accepted. Measured with this seed: all 2000
// accepted, 41 on 3 beacons, RMS 2.326 m against 2.238 m predicted (ratio 1.04).
TEST(Lbl, NoisyFixesWithDefaultChecksStayNearThePrediction) {
  LblParams p;
  constexpr int kFixes = 2000;
  RandomStream rng = RandomStream::derive(20240612, "lbl");
  const Point2 v{380, 480};
  const double predicted = predictedFixRmsM(v.north, v.east, kVehicleDepthM, kThesisArray, p);
  double sumSq = 0;
  int accepted = 0, dropped = 0;
  for (int k = 0; k < kFixes; ++k) {
    std::vector<double> t = exactTimes(v, kVehicleDepthM, kThesisArray, p);
    for (double& ti : t) ti += rng.normal(0, p.timingNoiseS);
    const LblFix f =
        solveLblFix(t, kThesisArray, kVehicleDepthM, v.north + rng.normal(0, 3), v.east + rng.normal(0, 3), p);
    if (!f.ok()) continue;
    ++accepted;
    if (f.beaconsUsed == 3) ++dropped;
    sumSq += std::pow(distance(f, v), 2);
  }
  EXPECT_GT(accepted, kFixes * 99 / 100);
  EXPECT_LT(dropped, kFixes * 6 / 100);
  EXPECT_NEAR(std::sqrt(sumSq / accepted) / predicted, 1.0, 0.10);
}

}  // namespace
}  // namespace afm::sim
