// Navigation-bias estimation on synthetic tracks with a known bias: the true track is integrated
// sample by sample here (the navigator's rule: each sample's heading and speed held to the next),
// independently of the estimator's cumulative integrals.
#include "afm/analysis/NavCorrection.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "afm/core/Error.hpp"
#include "afm/core/Random.hpp"

namespace afm::analysis {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

struct Leg {
  double headingDeg;
  double speedMps;
  double durationS;
};

struct Truth {
  Point2 e0;
  double headingBiasRad = 0;
  double speedScale = 0;
  double speedOffsetMps = 0;
  std::vector<Point2> currentMps{{0, 0}};
  std::vector<double> segmentStartS{0};  // must fall on sample times
};

struct Scenario {
  NavigationLog log;
  std::vector<Point2> truth;          // true position at each sample
  std::vector<std::size_t> legStart;  // sample index where each leg begins
  double dtS = 1;

  [[nodiscard]] Point2 truthAt(double t) const {
    const double x = t / dtS;
    const auto i = std::min(static_cast<std::size_t>(std::floor(x)), truth.size() - 2);
    const double f = x - static_cast<double>(i);
    return {truth[i].north + f * (truth[i + 1].north - truth[i].north),
            truth[i].east + f * (truth[i + 1].east - truth[i].east)};
  }
};

// A survey of 30 000 s (8 h 20 min): `pairs` pairs of north-south lanes `laneM` long stepping
// `spacingM` east, then east-west cross lines over them stepping `crossStepM` north, so that the
// track crosses itself; the last leg is cut at 30 000 s.
struct Survey {
  double laneM = 1500;
  double spacingM = 100;
  int pairs = 5;
  double crossStepM = 150;
};

std::vector<Leg> surveyLegs(double speedMps, bool varySpeed, const Survey& sv = {}) {
  std::vector<Leg> legs;
  double total = 0;
  auto add = [&](double hdg, double metres) {
    const double i = static_cast<double>(legs.size());
    const double s = varySpeed ? speedMps * (1.0 + 0.3 * std::sin(1.7 * i)) : speedMps;
    const double d = std::min(std::round(metres / s), 30000 - total);
    if (d > 0) legs.push_back({hdg, s, d});
    total += std::max(d, 0.0);
  };
  for (int i = 0; i < sv.pairs; ++i) {
    add(0, sv.laneM);
    add(90, sv.spacingM);
    add(180, sv.laneM);
    add(90, sv.spacingM);
  }
  const double crossM = 2 * sv.pairs * sv.spacingM;
  while (total < 30000) {
    add(0, sv.crossStepM);
    add(270, crossM);
    add(0, sv.crossStepM);
    add(90, crossM);
  }
  return legs;
}

Scenario makeScenario(const std::vector<Leg>& legs, const Truth& th, double dtS = 1.0) {
  Scenario sc;
  sc.dtS = dtS;
  sc.log.start = {100, 200};
  std::size_t i = 0;
  for (const auto& l : legs) {
    sc.legStart.push_back(i);
    const auto n = static_cast<std::size_t>(std::llround(l.durationS / dtS));
    for (std::size_t k = 0; k < n; ++k, ++i) {
      sc.log.samples.push_back({static_cast<double>(i) * dtS, l.headingDeg * kDeg, l.speedMps});
    }
  }
  sc.log.samples.push_back({static_cast<double>(i) * dtS, legs.back().headingDeg * kDeg, legs.back().speedMps});
  Point2 p{sc.log.start.north + th.e0.north, sc.log.start.east + th.e0.east};
  Point2 nav = sc.log.start;
  std::size_t seg = 0;
  for (std::size_t k = 0; k < sc.log.samples.size(); ++k) {
    sc.truth.push_back(p);
    sc.log.navigated.push_back(nav);
    if (k + 1 == sc.log.samples.size()) break;
    const auto& s = sc.log.samples[k];
    while (seg + 1 < th.segmentStartS.size() && s.timeS >= th.segmentStartS[seg + 1]) ++seg;
    const double w = (1 + th.speedScale) * s.speedMps + th.speedOffsetMps;
    p.north += (w * std::cos(s.headingRad + th.headingBiasRad) + th.currentMps[seg].north) * dtS;
    p.east += (w * std::sin(s.headingRad + th.headingBiasRad) + th.currentMps[seg].east) * dtS;
    nav.north += s.speedMps * std::cos(s.headingRad) * dtS;
    nav.east += s.speedMps * std::sin(s.headingRad) * dtS;
  }
  return sc;
}

std::vector<AbsoluteFix> fixesEvery(const Scenario& sc, double intervalS, double sigmaM, double noiseM,
                                    std::uint64_t seed = 7) {
  RandomStream rng(seed);
  const double end = sc.log.samples.back().timeS;
  std::vector<double> times;
  for (double t = 0; t < end; t += intervalS) times.push_back(t);
  times.push_back(end);
  std::vector<AbsoluteFix> fixes;
  for (double t : times) {
    const Point2 p = sc.truthAt(t);
    fixes.push_back({t, {p.north + noiseM * rng.normal(), p.east + noiseM * rng.normal()}, sigmaM, "gps"});
  }
  return fixes;
}

RelocationTie tie(double ta, double tb, double sigmaM, std::optional<Point2> normal = std::nullopt) {
  RelocationTie t;
  t.timeAS = ta;
  t.timeBS = tb;
  t.sigmaM = sigmaM;
  t.normal = normal;
  return t;
}

// Where the true track crosses itself: leg against leg (each leg is straight in the truth).
std::vector<RelocationTie> crossings(const Scenario& sc, double sigmaM) {
  std::vector<RelocationTie> ties;
  const std::size_t n = sc.legStart.size();
  auto end = [&](std::size_t leg) { return leg + 1 < n ? sc.legStart[leg + 1] : sc.truth.size() - 1; };
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = a + 2; b < n; ++b) {
      const Point2 p = sc.truth[sc.legStart[a]], q = sc.truth[end(a)];
      const Point2 r = sc.truth[sc.legStart[b]], s = sc.truth[end(b)];
      const double d1n = q.north - p.north, d1e = q.east - p.east;
      const double d2n = s.north - r.north, d2e = s.east - r.east;
      const double den = d1n * d2e - d1e * d2n;
      if (std::abs(den) < 1e-9) continue;
      const double wn = r.north - p.north, we = r.east - p.east;
      const double u = (wn * d2e - we * d2n) / den;
      const double v = (wn * d1e - we * d1n) / den;
      if (u <= 0.01 || u >= 0.99 || v <= 0.01 || v >= 0.99) continue;
      const double ta = sc.log.samples[sc.legStart[a]].timeS +
                        u * (sc.log.samples[end(a)].timeS - sc.log.samples[sc.legStart[a]].timeS);
      const double tb = sc.log.samples[sc.legStart[b]].timeS +
                        v * (sc.log.samples[end(b)].timeS - sc.log.samples[sc.legStart[b]].timeS);
      ties.push_back(tie(ta, tb, sigmaM));
    }
  }
  return ties;
}

double trueRmsError(const Scenario& sc, const CorrectedTrack& track) {
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < sc.truth.size(); i += 10, ++n) {
    const Point2 p = track.at(sc.log.samples[i].timeS);
    sum += std::pow(p.north - sc.truth[i].north, 2) + std::pow(p.east - sc.truth[i].east, 2);
  }
  return std::sqrt(sum / static_cast<double>(n));
}

const NavParameter& param(const NavCorrectionResult& r, const std::string& name) {
  for (const auto& p : r.parameters) {
    if (p.name == name) return p;
  }
  throw std::runtime_error("no parameter " + name);
}

bool named(const NavCorrectionResult& r, const std::string& name) {
  return std::find(r.undetermined.begin(), r.undetermined.end(), name) != r.undetermined.end();
}

template <class E, class F>
void expectError(F&& f, const std::string& message) {
  try {
    f();
    ADD_FAILURE() << "no error; expected: " << message;
  } catch (const E& e) {
    EXPECT_EQ(std::string(e.what()), message);
  }
}

Truth combinedCase() {
  Truth th;
  th.headingBiasRad = -1.1 * kDeg;
  th.speedOffsetMps = 0.05;
  th.currentMps = {{0.004, 0.011}};
  return th;
}

TEST(NavCorrection, NoiseFreeRecoversEveryParameter) {
  Truth th;
  th.e0 = {4.0, -3.0};
  th.headingBiasRad = -1.1 * kDeg;
  th.speedScale = 0.03;
  th.speedOffsetMps = 0.05;
  th.currentMps = {{0.004, 0.011}};
  const Scenario sc = makeScenario(surveyLegs(1.0, true), th);
  const auto fixes = fixesEvery(sc, 3600, 3.0, 0.0);
  const auto r = estimateNavBias(sc.log, fixes, {});
  EXPECT_TRUE(r.undetermined.empty());
  EXPECT_EQ(r.rank, 7u);
  EXPECT_EQ(r.parametersAsked, 7u);
  EXPECT_NEAR(r.bias.initialOffset.north, 4.0, 4e-6);
  EXPECT_NEAR(r.bias.initialOffset.east, -3.0, 3e-6);
  EXPECT_NEAR(r.bias.headingBiasRad, th.headingBiasRad, 1e-6 * std::abs(th.headingBiasRad));
  EXPECT_NEAR(r.bias.speedScale, 0.03, 3e-8);
  EXPECT_NEAR(r.bias.speedOffsetMps, 0.05, 5e-8);
  ASSERT_EQ(r.bias.currentMps.size(), 1u);
  EXPECT_NEAR(r.bias.currentMps[0].north, 0.004, 1e-8);
  EXPECT_NEAR(r.bias.currentMps[0].east, 0.011, 1e-8);
  EXPECT_LT(r.after.fixRmsM, 1e-5);
  EXPECT_GT(r.before.fixRmsM, 100.0);
  EXPECT_TRUE(std::isfinite(r.conditionNumber));
  EXPECT_GT(r.conditionNumber, 1.0);
  // 1σ from the covariance: with σ = 3 m fixes the heading bias is known to a fraction of a degree.
  EXPECT_GT(param(r, "heading bias").sigma, 0.0);
  EXPECT_LT(param(r, "heading bias").sigma, 0.2 * kDeg);
  // Re-integrated with θ, the track is the truth at every sample, and shift() moves the
  // navigated position onto it.
  const auto track = correctedTrack(sc.log, r.bias);
  EXPECT_LT(trueRmsError(sc, *track), 1e-5);
  const double t = 12345.5;
  const Point2 nav = sc.log.navigated[12345];
  const Point2 s = track->shift(12345.0);
  EXPECT_NEAR(nav.north + s.north, sc.truth[12345].north, 1e-5);
  EXPECT_NEAR(nav.east + s.east, sc.truth[12345].east, 1e-5);
  EXPECT_NEAR(track->at(t).north, sc.truthAt(t).north, 1e-5);
}

TEST(NavCorrection, NoiseFreePiecewiseCurrentBetweenFixes) {
  Truth th;
  th.headingBiasRad = 2.0 * kDeg;
  th.speedScale = -0.02;
  th.currentMps = {{0.01, 0.0}, {0.0, -0.02}, {-0.015, 0.005}, {0.02, 0.02}};
  th.segmentStartS = {0, 7200, 14400, 21600};
  const Scenario sc = makeScenario(surveyLegs(1.0, false), th);
  const auto fixes = fixesEvery(sc, 1800, 3.0, 0.0);
  NavCorrectionOptions opt;
  opt.currentModel = CurrentModel::PiecewiseBetweenFixes;
  opt.minCurrentSegmentS = 7200;
  const auto r = estimateNavBias(sc.log, fixes, {}, opt);
  ASSERT_EQ(r.bias.segmentStartS, th.segmentStartS);
  // The speed is constant, so an offset is a scale: the offset is the one held and named.
  EXPECT_EQ(r.undetermined, std::vector<std::string>{"speed offset"});
  EXPECT_NEAR(r.bias.headingBiasRad, th.headingBiasRad, 1e-6 * th.headingBiasRad);
  EXPECT_NEAR(r.bias.speedScale, -0.02, 2e-8);
  for (std::size_t j = 0; j < 4; ++j) {
    EXPECT_NEAR(r.bias.currentMps[j].north, th.currentMps[j].north, 1e-8) << j;
    EXPECT_NEAR(r.bias.currentMps[j].east, th.currentMps[j].east, 1e-8) << j;
  }
  EXPECT_EQ(param(r, "current east, segment 3").unit, "m/s");
}

// The acceptance tolerances: δψ within 0.1°, k within 0.5 %, each current component within
// 0.5 cm/s, for each of ten noise draws (GPS σ 3 m per axis), and every error within 3.5 of the
// 1σ the solver reports. The survey surfaces for its fixes at the lane ends: lanes one fix
// interval long, so that the fixes lie alternately at the far and the near end. A heading bias
// shows as a cross-track misfit of lane length × δψ (7.2 km × 0.1° = 12.6 m, 4 σ of a fix);
// with fixes only near launch it would hide behind the current.
void expectWithinTolerances(const Truth& th, double speedMps, double fixIntervalS) {
  const double spacingM = 100;
  const Survey lanesToFixes{speedMps * fixIntervalS - spacingM, spacingM, 10, 300};
  const Scenario sc = makeScenario(surveyLegs(speedMps, false, lanesToFixes), th);
  const double k = th.speedScale + th.speedOffsetMps / speedMps;  // the offset is a scale at one speed
  for (std::uint64_t seed = 1; seed <= 10; ++seed) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    const auto fixes = fixesEvery(sc, fixIntervalS, 3.0, 3.0, seed);
    const auto r = estimateNavBias(sc.log, fixes, {});
    EXPECT_NEAR(r.bias.headingBiasRad, th.headingBiasRad, 0.1 * kDeg);
    EXPECT_NEAR(r.bias.speedScale, k, 0.005);
    EXPECT_NEAR(r.bias.currentMps[0].north, th.currentMps[0].north, 0.005);
    EXPECT_NEAR(r.bias.currentMps[0].east, th.currentMps[0].east, 0.005);
    EXPECT_LT(std::abs(r.bias.headingBiasRad - th.headingBiasRad), 3.5 * param(r, "heading bias").sigma);
    EXPECT_LT(std::abs(r.bias.speedScale - k), 3.5 * param(r, "speed scale").sigma);
    EXPECT_LT(std::abs(r.bias.currentMps[0].east - th.currentMps[0].east), 3.5 * param(r, "current east").sigma);
    // With a constant speed log the offset cannot be told from the scale: it is held and named.
    EXPECT_EQ(r.undetermined, std::vector<std::string>{"speed offset"});
    EXPECT_EQ(r.rank, 6u);
    EXPECT_EQ(r.parametersAsked, 7u);
    EXPECT_TRUE(std::isinf(r.conditionNumberAsked));
    EXPECT_TRUE(std::isfinite(r.conditionNumber));
    EXPECT_LT(r.after.fixRmsM, 6.0);
    EXPECT_GT(r.before.fixRmsM, 100.0);
    EXPECT_LT(trueRmsError(sc, *correctedTrack(sc.log, r.bias)), 5.0);
  }
}

TEST(NavCorrection, ThesisCombinedCaseWithGpsEveryTwoHours) {
  expectWithinTolerances(combinedCase(), 1.0, 7200);
}

TEST(NavCorrection, StrongerCaseWithHourlyFixes) {
  Truth th;
  th.headingBiasRad = 2.5 * kDeg;
  th.speedScale = -0.03;
  th.currentMps = {{0.03 * std::cos(40 * kDeg), 0.03 * std::sin(40 * kDeg)}};
  expectWithinTolerances(th, 1.2, 3600);
}

TEST(NavCorrection, LaunchAndRecoveryOnlyNamesWhatIsUndetermined) {
  const Truth th = combinedCase();
  const Scenario sc = makeScenario(surveyLegs(1.0, false), th);
  const double end = sc.log.samples.back().timeS;
  RandomStream rng(3);
  std::vector<AbsoluteFix> fixes;
  for (double t : {0.0, end}) {
    const Point2 p = sc.truthAt(t);
    fixes.push_back({t, {p.north + 3 * rng.normal(), p.east + 3 * rng.normal()}, 3.0, "gps"});
  }
  const auto r = estimateNavBias(sc.log, fixes, {});
  EXPECT_TRUE(named(r, "heading bias"));
  EXPECT_TRUE(named(r, "speed scale"));
  EXPECT_TRUE(named(r, "speed offset"));
  EXPECT_FALSE(named(r, "current north"));
  EXPECT_EQ(r.bias.headingBiasRad, 0.0);
  EXPECT_EQ(r.bias.speedScale, 0.0);
  EXPECT_TRUE(param(r, "heading bias").undetermined);
  EXPECT_FALSE(param(r, "heading bias").estimated);
  EXPECT_EQ(param(r, "heading bias").sigma, 0.0);
  EXPECT_TRUE(param(r, "current east").estimated);
  EXPECT_LT(r.rank, r.parametersAsked);
  EXPECT_LT(r.after.fixRmsM, 1e-3);
  const auto before = correctedTrack(sc.log, NavBias{{}, 0, 0, 0, {{0, 0}}, {0}});
  const auto after = correctedTrack(sc.log, r.bias);
  EXPECT_LT(trueRmsError(sc, *after), 0.5 * trueRmsError(sc, *before));
}

// Fixes of a large stated σ (and no noise) leave the speed scale's 1σ above its typical 1 %,
// but a scale of −6 % lies several σ from zero: the data determine it, and holding it at zero
// would turn the heading bias to make up for it.
TEST(NavCorrection, AScaleManySigmaFromZeroIsEstimatedThoughItsSigmaExceedsTheTypical) {
  Truth th = combinedCase();
  th.speedOffsetMps = 0;
  th.speedScale = -0.06;
  const Scenario sc = makeScenario(surveyLegs(1.0, false), th);
  NavCorrectionOptions opt;
  opt.estimateSpeedOffset = false;
  // σ 20 m: the scale to ±1.6 %, −6 % of it 3.8 σ from zero.
  const auto r = estimateNavBias(sc.log, fixesEvery(sc, 7200, 20.0, 0.0), {}, opt);
  EXPECT_TRUE(r.undetermined.empty());
  EXPECT_GT(param(r, "speed scale").sigma, 0.01);
  EXPECT_NEAR(r.bias.speedScale, -0.06, 1e-6);
  EXPECT_NEAR(r.bias.headingBiasRad, th.headingBiasRad, 1e-6);
  // σ 40 m: ±3.1 %, under two of its σ: held at zero and named, and so is the heading bias
  // (±1.9°, −1.1° of it).
  const auto weak = estimateNavBias(sc.log, fixesEvery(sc, 7200, 40.0, 0.0), {}, opt);
  EXPECT_TRUE(named(weak, "speed scale"));
  EXPECT_TRUE(named(weak, "heading bias"));
  EXPECT_EQ(weak.bias.speedScale, 0.0);
}

TEST(NavCorrection, ALaunchFixAloneGivesOnlyTheInitialOffset) {
  Truth th = combinedCase();
  th.e0 = {6, -8};
  const Scenario sc = makeScenario(surveyLegs(1.0, false), th);
  const std::vector<AbsoluteFix> launch{{0, sc.truth[0], 3.0, "gps_launch"}};
  const auto r = estimateNavBias(sc.log, launch, {});
  EXPECT_EQ(r.undetermined,
            (std::vector<std::string>{"current north", "current east", "heading bias", "speed scale", "speed offset"}));
  EXPECT_EQ(r.rank, 2u);
  EXPECT_NEAR(r.bias.initialOffset.north, 6, 1e-6);
  EXPECT_NEAR(r.bias.initialOffset.east, -8, 1e-6);
  EXPECT_NEAR(param(r, "initial offset north").sigma, 3.0, 1e-6);
  EXPECT_NEAR(r.conditionNumber, 1.0, 1e-9);
}

TEST(NavCorrection, TiesAloneGiveTheCurrentButNotHeadingOrScale) {
  const Truth th = combinedCase();
  const Scenario sc = makeScenario(surveyLegs(1.0, false), th);
  const auto ties = crossings(sc, 1.0);
  ASSERT_GT(ties.size(), 20u);
  const auto r = estimateNavBias(sc.log, {}, ties);
  EXPECT_TRUE(named(r, "initial offset north"));
  EXPECT_TRUE(named(r, "initial offset east"));
  EXPECT_TRUE(named(r, "heading bias"));
  EXPECT_TRUE(named(r, "speed scale"));
  EXPECT_TRUE(param(r, "current north").estimated);
  EXPECT_TRUE(param(r, "current east").estimated);
  // Ties see the current in the dead-reckoned map's frame: R(−δψ)·c / (1 + k).
  const double c = std::cos(-th.headingBiasRad), s = std::sin(-th.headingBiasRad), f = 1.0 / 1.05;
  const Point2 expected{f * (c * 0.004 - s * 0.011), f * (s * 0.004 + c * 0.011)};
  EXPECT_NEAR(r.bias.currentMps[0].north, expected.north, 1e-6);
  EXPECT_NEAR(r.bias.currentMps[0].east, expected.east, 1e-6);
  EXPECT_NEAR(r.bias.currentMps[0].north, 0.004, 0.005);
  EXPECT_NEAR(r.bias.currentMps[0].east, 0.011, 0.005);
  EXPECT_GT(r.before.tieRmsM, 10.0);
  EXPECT_LT(r.after.tieRmsM, 1e-4);
}

TEST(NavCorrection, PointToLineTies) {
  const Truth th = combinedCase();
  const Scenario sc = makeScenario(surveyLegs(1.0, false), th);
  auto ties = crossings(sc, 1.0);
  // Each crossing as an edgel of one pass on the other pass's line: only across it.
  std::vector<RelocationTie> lines;
  for (const auto& t : ties) {
    const auto i = static_cast<std::size_t>(t.timeBS);
    const double hdg = sc.log.samples[i].headingRad;
    lines.push_back(tie(t.timeAS, t.timeBS, 1.0, Point2{-std::sin(hdg), std::cos(hdg)}));
  }
  const auto r = estimateNavBias(sc.log, {}, lines);
  EXPECT_TRUE(named(r, "heading bias"));
  EXPECT_TRUE(param(r, "current north").estimated);
  EXPECT_NEAR(r.bias.currentMps[0].north, 0.004, 0.005);
  EXPECT_NEAR(r.bias.currentMps[0].east, 0.011, 0.005);
  EXPECT_LT(r.after.tieRmsM, 1e-3);
}

TEST(NavCorrection, RobustLossRejectsAWrongTie) {
  const Truth th = combinedCase();
  const Scenario sc = makeScenario(surveyLegs(1.0, false), th);
  const auto fixes = fixesEvery(sc, 7200, 3.0, 3.0);
  auto ties = crossings(sc, 1.0);
  const auto good = estimateNavBias(sc.log, fixes, ties);
  // A wrong tie: two places about 800 m apart taken for one.
  ties.push_back(tie(3000, 20000, 1.0));
  const auto r = estimateNavBias(sc.log, fixes, ties);
  EXPECT_EQ(good.downWeighted, 0u);
  EXPECT_EQ(r.downWeighted, 1u);
  // With the Cauchy loss the wrong tie moves no parameter by more than a twentieth of its 1σ.
  for (const char* name : {"heading bias", "speed scale", "current north", "current east"}) {
    EXPECT_NEAR(param(r, name).value, param(good, name).value, 0.05 * param(good, name).sigma) << name;
  }
  // Without the robust loss, the same tie drags the solution off.
  NavCorrectionOptions plain;
  plain.loss = RobustLoss::None;
  const auto p = estimateNavBias(sc.log, fixes, ties, plain);
  const auto robustTrack = correctedTrack(sc.log, r.bias);
  const auto plainTrack = correctedTrack(sc.log, p.bias);
  EXPECT_GT(trueRmsError(sc, *plainTrack), 5 * trueRmsError(sc, *robustTrack));
}

TEST(NavCorrection, LinearMethodMeetsEveryFixAndIsComparedWithTheEstimate) {
  const Truth th = combinedCase();
  const Scenario sc = makeScenario(surveyLegs(1.0, false), th);
  const auto fixes = fixesEvery(sc, 7200, 3.0, 3.0);
  const auto linear = linearCorrection(sc.log, fixes);
  const auto st = residualStats(*linear, fixes, {});
  EXPECT_LT(st.fixRmsM, 1e-9);
  // Between fixes the jump is spread linearly: halfway between the first two fixes, half of each.
  const Point2 s0 = linear->shift(0), s1 = linear->shift(7200), sm = linear->shift(3600);
  EXPECT_NEAR(sm.north, 0.5 * (s0.north + s1.north), 1e-9);
  EXPECT_NEAR(sm.east, 0.5 * (s0.east + s1.east), 1e-9);
  const auto r = estimateNavBias(sc.log, fixes, {});
  const auto model = correctedTrack(sc.log, r.bias);
  const auto none = linearCorrection(sc.log, std::vector<AbsoluteFix>{fixes.front()});
  const double eLinear = trueRmsError(sc, *linear), eModel = trueRmsError(sc, *model), eNone = trueRmsError(sc, *none);
  EXPECT_LT(eLinear, eNone);
  // The lawnmower's heading-dependent error between fixes is what the linear method cannot follow.
  EXPECT_LT(eModel, 0.5 * eLinear);
}

// A log whose true track runs through `waypoints` at about 1 m/s (the model inverted: the logged
// heading and speed that, with the bias and a constant current, give each leg's ground velocity).
// The first waypoint is the log's start; e0 must be zero.
Scenario throughWaypoints(const std::vector<Point2>& wp, const Truth& th) {
  std::vector<Leg> legs;
  for (std::size_t i = 0; i + 1 < wp.size(); ++i) {
    const double dn = wp[i + 1].north - wp[i].north, de = wp[i + 1].east - wp[i].east;
    const double n = std::max(1.0, std::round(std::hypot(dn, de)));
    const double wn = dn / n - th.currentMps[0].north, we = de / n - th.currentMps[0].east;
    const double course = std::atan2(we, wn);
    legs.push_back(
        {(course - th.headingBiasRad) / kDeg, (std::hypot(wn, we) - th.speedOffsetMps) / (1 + th.speedScale), n});
  }
  Scenario sc = makeScenario(legs, th);
  return sc;
}

TEST(NavCorrection, ContourPassesMatchedIntoTiesGiveTheCurrent) {
  const Truth th = combinedCase();
  // The contour: a circle of 300 m; each pass zigzags across it (±15 m, a crossing every 5°).
  const Point2 start{100, 200};
  const Point2 centre{start.north - 285, start.east};
  auto lap = [&](double phaseDeg, std::vector<Point2>& wp) {
    for (int k = 0; k <= 72; ++k) {
      const double phi = (phaseDeg + 5.0 * k) * kDeg, r = 300 + (k % 2 == 1 ? 15 : -15);
      wp.push_back({centre.north + r * std::cos(phi), centre.east + r * std::sin(phi)});
    }
  };
  std::vector<Point2> wp;
  lap(0, wp);
  const std::size_t lap1Legs = wp.size() - 1;
  // Away for 6000 s between the passes, then the second pass, half a zigzag out of phase.
  for (const Point2 d : {Point2{1500, 0}, Point2{1500, 1500}, Point2{0, 1500}, Point2{0, 0}}) {
    wp.push_back({start.north + d.north, start.east + d.east});
  }
  const std::size_t lap2First = wp.size();
  lap(2.5, wp);
  const Scenario sc = throughWaypoints(wp, th);
  ASSERT_NEAR(sc.truth[0].north, start.north, 1e-9);
  // Edgels: where each zigzag leg of the true track crosses the circle.
  auto edgels = [&](std::size_t firstLeg, std::size_t lastLeg) {
    ContourPass pass;
    for (std::size_t leg = firstLeg; leg < lastLeg; ++leg) {
      const std::size_t i0 = sc.legStart[leg],
                        i1 = leg + 1 < sc.legStart.size() ? sc.legStart[leg + 1] : sc.truth.size() - 1;
      const Point2 p = sc.truth[i0], q = sc.truth[i1];
      const double dn = q.north - p.north, de = q.east - p.east;
      const double fn = p.north - centre.north, fe = p.east - centre.east;
      const double A = dn * dn + de * de, B = 2 * (fn * dn + fe * de), C = fn * fn + fe * fe - 300.0 * 300.0;
      const double disc = std::sqrt(B * B - 4 * A * C);
      for (const double u : {(-B - disc) / (2 * A), (-B + disc) / (2 * A)}) {
        if (u > 0 && u < 1) {
          pass.edgelTimesS.push_back(sc.log.samples[i0].timeS +
                                     u * (sc.log.samples[i1].timeS - sc.log.samples[i0].timeS));
        }
      }
    }
    return pass;
  };
  const std::vector<ContourPass> passes{edgels(0, lap1Legs), edgels(lap2First - 1, sc.legStart.size())};
  ASSERT_EQ(passes[0].edgelTimesS.size(), 72u);
  ASSERT_EQ(passes[1].edgelTimesS.size(), 72u);
  const std::vector<AbsoluteFix> launch{{0, start, 3.0, "gps_launch"}};
  TieMatchOptions match;
  match.maxDistanceM = 150;
  const auto r = estimateWithContourTies(sc.log, launch, passes, {}, match);
  EXPECT_TRUE(r.converged);
  EXPECT_GE(r.iterations, 2);
  EXPECT_GT(r.ties.size(), 60u);
  EXPECT_TRUE(named(r.estimate, "heading bias"));
  EXPECT_TRUE(named(r.estimate, "speed scale"));
  EXPECT_TRUE(param(r.estimate, "current north").estimated);
  EXPECT_NEAR(r.estimate.bias.currentMps[0].north, 0.004, 0.005);
  EXPECT_NEAR(r.estimate.bias.currentMps[0].east, 0.011, 0.005);
  // The passes, tens of metres apart as navigated, lie on each other after the correction.
  EXPECT_GT(r.estimate.before.tieRmsM, 20.0);
  EXPECT_LT(r.estimate.after.tieRmsM, 0.5);
  // Too small a search distance finds no tie, and without fixes that is an error.
  TieMatchOptions near;
  near.maxDistanceM = 1;
  expectError<GeometryError>([&] { (void)estimateWithContourTies(sc.log, {}, passes, {}, near); },
                             "no edgel lies within 1 m of another pass's contour and there are no fixes; give fixes or "
                             "a larger distance");
}

// --- Bad inputs -------------------------------------------------------------------------------

NavigationLog tinyLog() {
  NavigationLog log;
  for (int i = 0; i <= 10; ++i) log.samples.push_back({static_cast<double>(i), 0.0, 1.0});
  return log;
}

TEST(NavCorrection, NoFixesAndNoTiesIsAnError) {
  expectError<GeometryError>([] { (void)estimateNavBias(tinyLog(), {}, {}); },
                             "there are no absolute fixes and no relocation ties to estimate the navigation bias "
                             "from; give at least one");
}

TEST(NavCorrection, FixOutsideTheTrackIsAnError) {
  const std::vector<AbsoluteFix> fixes{{0, {0, 0}, 3, "gps_launch"}, {12.5, {0, 0}, 3, "gps_recovery"}};
  expectError<GeometryError>([&] { (void)estimateNavBias(tinyLog(), fixes, {}); },
                             "fix 2 (gps_recovery) at 12.5 s lies outside the navigation log's time span 0–10 s");
  expectError<GeometryError>([&] { (void)linearCorrection(tinyLog(), fixes); },
                             "fix 2 (gps_recovery) at 12.5 s lies outside the navigation log's time span 0–10 s");
  const std::vector<RelocationTie> ties{tie(2, -1, 1)};
  expectError<GeometryError>([&] { (void)estimateNavBias(tinyLog(), {}, ties); },
                             "tie 1's second time at -1 s lies outside the navigation log's time span 0–10 s");
}

TEST(NavCorrection, NonMonotonicTimeIsAnError) {
  auto log = tinyLog();
  log.samples[4].timeS = 3.0;
  const std::vector<AbsoluteFix> fixes{{0, {0, 0}, 3, ""}};
  expectError<ParseError>([&] { (void)estimateNavBias(log, fixes, {}); },
                          "dead-reckoning sample 5 is at 3 s, not after sample 4 at 3 s; sample times must increase");
}

TEST(NavCorrection, OtherBadInputsAreErrors) {
  const std::vector<AbsoluteFix> badSigma{{1, {0, 0}, 0, "lbl"}};
  expectError<ParseError>([&] { (void)estimateNavBias(tinyLog(), badSigma, {}); },
                          "fix 1 (lbl) has sigma 0 m, but it should be a number greater than 0");
  const std::vector<RelocationTie> zeroNormal{tie(1, 5, 1, Point2{0, 0})};
  expectError<ParseError>([&] { (void)estimateNavBias(tinyLog(), {}, zeroNormal); },
                          "tie 1 has a normal of zero length or not finite; give a direction");
  RelocationTie between = tie(1, 5, 1);
  between.timeB2S = 6;
  between.fractionB = 1.5;
  expectError<ParseError>([&] { (void)estimateNavBias(tinyLog(), {}, std::vector<RelocationTie>{between}); },
                          "tie 1 has the fraction 1.5, but it should be from 0 to 1");
  NavigationLog one;
  one.samples.push_back({0, 0, 1});
  expectError<GeometryError>([&] { (void)estimateNavBias(one, badSigma, {}); },
                             "the navigation log has 1 dead-reckoning samples, but at least 2 are needed");
  NavCorrectionOptions opt;
  opt.robustScale = -1;
  const std::vector<AbsoluteFix> fixes{{1, {0, 0}, 3, ""}};
  expectError<UsageError>([&] { (void)estimateNavBias(tinyLog(), fixes, {}, opt); },
                          "the robust loss scale is -1, but should be greater than 0 (in units of σ)");
  NavCorrectionOptions none;
  none.estimateInitialOffset = none.estimateHeadingBias = none.estimateSpeedScale = none.estimateSpeedOffset =
      none.estimateCurrent = false;
  expectError<UsageError>([&] { (void)estimateNavBias(tinyLog(), fixes, {}, none); },
                          "no parameter is to be estimated; ask for at least one of initial offset, heading bias, "
                          "speed scale, speed offset and current");
  expectError<GeometryError>([&] { (void)linearCorrection(tinyLog(), {}); },
                             "the linear method needs at least one absolute fix");
  expectError<GeometryError>(
      [&] {
        (void)correctedTrack(tinyLog(), NavBias{{}, 0, 0, 0, {{0, 0}}, {0}})->at(11);
      },
      "a corrected position at 11 s lies outside the navigation log's time span 0–10 s");
}

}  // namespace
}  // namespace afm::analysis
