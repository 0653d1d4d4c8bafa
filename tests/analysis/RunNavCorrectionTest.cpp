// correctRunNavigation on a run directory with a known bias: a vehicle that flies north, then
// east, with a compass that reads low and a speed log that reads slow, and exact fixes. The
// bias is recovered and the corrected run's navigated track lies on the true one.
#include "afm/analysis/RunNavCorrection.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "TestSupport.hpp"
#include "afm/core/AtomicFile.hpp"
#include "afm/core/Error.hpp"
#include "afm/io/RunWriter.hpp"

namespace afm::analysis {
namespace {
namespace fs = std::filesystem;

constexpr double kDeg = std::numbers::pi / 180;
constexpr double kHeadingBiasDeg = 0.8;  // the compass reads this much low
constexpr double kScale = 0.03;          // the log reads 1/(1 + k) of the speed

//! The true heading at `t` of a run of `n` seconds: north, a turn of 90° at 0.9°/s
//! half-way, then east.
double headingAt(double t, int n) {
  return std::clamp(t - n / 2.0, 0.0, 100.0) * 0.9 * kDeg;
}

//! The pitch at `t` of a run that dives: 20° nose down for its first quarter, levelling
//! out over 50 s; level throughout unless `dives`.
double pitchAt(double t, int n, bool dives) {
  return dives ? -20 * kDeg * std::clamp((n / 4.0 - t) / 50.0, 0.0, 1.0) : 0.0;
}

//! A run of `n` seconds at 1.2 m/s along the hull: north, a turn, east. The truth, the
//! readings the navigator had, one row a second, and its dead-reckoned track, integrated
//! every 0.05 s as a navigator does, the speed projected onto the horizontal with the
//! pitch; and GPS fixes with σ 0.5 m at launch, half-way and at the end, exactly on the
//! truth.
void writeBiasedRun(const fs::path& dir, int n, bool dives = false) {
  io::RunWriter w(dir, "P_state: one\nbehavior: mission_timer 1\nb_arg: time(s) " + std::to_string(n) + "\n");
  double tn = 0, te = 0, nn = 0, ne = 0;
  for (int i = 0; i <= n; ++i) {
    const double psi = headingAt(i, n);
    const double u = 1.2;
    io::TrackRecord r;
    r.t = i;
    r.north = tn;
    r.east = te;
    r.headingDeg = psi / kDeg;
    r.pitchDeg = pitchAt(i, n, dives) / kDeg;
    r.speedMps = u;
    r.navNorth = nn;
    r.navEast = ne;
    r.compassDeg = psi / kDeg - kHeadingBiasDeg;
    if (r.compassDeg < 0) r.compassDeg += 360;
    r.navHeadingDeg = r.compassDeg;
    r.speedLogMps = u / (1 + kScale);
    r.depthSensorM = 1.5;
    r.altitudeM = r.bottomDepthM = std::nan("");
    r.state = "none";
    w.track(r);
    if (i == 0 || i == n / 2 || i == n) {
      io::FixRecord f;
      f.t = i;
      f.kind = i == 0 ? "gps_launch" : i == n ? "gps_recovery" : "gps_surface";
      f.status = "ok";
      f.north = f.trueNorth = tn;
      f.east = f.trueEast = te;
      f.sigmaM = 0.5;
      w.fix(f);
    }
    // Both advance by one second: the truth along ψ, the navigator along its readings.
    for (int k = 0; k < 20; ++k) {
      const double h = headingAt(i + (k + 0.5) * 0.05, n);
      const double c = std::cos(pitchAt(i + (k + 0.5) * 0.05, n, dives));
      tn += u * c * std::cos(h) * 0.05;
      te += u * c * std::sin(h) * 0.05;
      nn += u * c / (1 + kScale) * std::cos(h - kHeadingBiasDeg * kDeg) * 0.05;
      ne += u * c / (1 + kScale) * std::sin(h - kHeadingBiasDeg * kDeg) * 0.05;
    }
  }
  io::RunSummary s;
  s.missionName = "biased";
  w.finish(s, nullptr, "", {});
}

//! The biased run of 2000 s written to dir/run, corrected into dir/out from its fixes alone
//! for the heading bias and the speed scale: the report.
nlohmann::json correctHeadingAndScale(const fs::path& dir, bool dives) {
  writeBiasedRun(dir / "run", 2000, dives);
  RunCorrectionOptions o;
  o.ties = false;
  o.params = {"heading", "scale"};
  return correctRunNavigation(io::openRunDirectory(dir / "run"), dir / "out", o);
}

TEST(RunNavCorrection, RecoversAKnownHeadingBiasAndScaleAndPutsTheTrackOnTheTruth) {
  test::ScratchDir dir;
  const auto report = correctHeadingAndScale(dir.path(), false);
  // The log holds one reading a second (to 0.0001°), so the recovery is close, not exact.
  EXPECT_NEAR(report.at("theta").at("heading_bias_deg").get<double>(), kHeadingBiasDeg, 1e-3);
  EXPECT_NEAR(report.at("theta").at("speed_scale").get<double>(), kScale, 1e-4);
  EXPECT_TRUE(report.at("undetermined").empty());
  EXPECT_LT(report.at("residuals").at("after").at("fix_rms_m").get<double>(), 1.0);
  EXPECT_GT(report.at("residuals").at("before").at("fix_rms_m").get<double>(), 20.0);
  const auto out = io::openRunDirectory(dir / "out");
  const auto t = out.track();
  const auto& n = t.numbers("north");
  const auto& nn = t.numbers("nav_north");
  const auto& e = t.numbers("east");
  const auto& ne = t.numbers("nav_east");
  double worst = 0;
  for (std::size_t i = 0; i < t.rows(); ++i) worst = std::max(worst, std::hypot(n[i] - nn[i], e[i] - ne[i]));
  EXPECT_LT(worst, 1.0);
  EXPECT_LT(report.at("navigation_error_m").at("after").at("max").get<double>(), 1.0);
  EXPECT_GT(report.at("navigation_error_m").at("before").at("max").get<double>(), 40.0);
}

TEST(RunNavCorrection, ADiveIsReintegratedOverTheHorizontalAsTheNavigatorDidIt) {
  // The first quarter at 20° nose down: along the hull the log runs 6 % faster than over
  // the ground there. Re-integrated without the pitch, the scale would take up part of it
  // and the fixes would not be met.
  test::ScratchDir dir;
  const auto report = correctHeadingAndScale(dir.path(), true);
  EXPECT_NEAR(report.at("theta").at("heading_bias_deg").get<double>(), kHeadingBiasDeg, 1e-3);
  EXPECT_NEAR(report.at("theta").at("speed_scale").get<double>(), kScale, 1e-4);
  EXPECT_LT(report.at("residuals").at("after").at("fix_rms_m").get<double>(), 0.1);
  EXPECT_LT(report.at("navigation_error_m").at("after").at("max").get<double>(), 1.0);
}

TEST(RunNavCorrection, TooFewFixesLeaveParametersUndeterminedHeldAtZeroAndNamed) {
  // Every parameter asked for, from three fixes: the estimator's rank and the names of the
  // parameters it holds at zero reach the report.
  test::ScratchDir dir;
  writeBiasedRun(dir / "run", 600);
  const auto run = io::openRunDirectory(dir / "run");
  RunCorrectionOptions o;
  o.ties = false;
  o.params = {"heading", "scale", "offset", "current"};
  const auto report = correctRunNavigation(run, dir / "out", o);
  // Three fixes (six equations) cannot determine eight parameters: the report names those held.
  EXPECT_FALSE(report.at("undetermined").empty()) << report.dump(1);
  EXPECT_LT(report.at("rank").get<std::size_t>(), report.at("parameters_asked").get<std::size_t>());
  for (const auto& p : report.at("parameters")) {
    if (p.at("undetermined").get<bool>()) {
      EXPECT_EQ(p.at("value").get<double>(), 0.0) << p.dump();
    }
  }
}

TEST(RunNavCorrection, AFixesFileIsReadWithItsSigmaAndRefusedNamingTheLine) {
  test::ScratchDir dir;
  test::writeFile(dir / "f.csv", "t,north,east,sigma_m,kind\n0,1,2,3,gps\n10,4,5,0.5,lbl\n");
  const auto f = readFixesCsv(dir / "f.csv");
  ASSERT_EQ(f.size(), 2U);
  EXPECT_EQ(f[1].timeS, 10);
  EXPECT_EQ(f[1].position.east, 5);
  EXPECT_EQ(f[1].sigmaM, 0.5);
  EXPECT_EQ(f[1].source, "lbl");
  // The line named is the file's own, blank lines counted.
  test::writeFile(dir / "g.csv", "t,north,east,sigma_m\n0,1,2,3\n\n10,4,5,-1\n");
  try {
    (void)readFixesCsv(dir / "g.csv");
    FAIL() << "a negative sigma_m was accepted";
  } catch (const ParseError& e) {
    EXPECT_NE(std::string(e.what()).find("g.csv:4: sigma_m is -1"), std::string::npos) << e.what();
  }
  test::writeFile(dir / "h.csv", "t,north,sigma_m\n0,1,3\n");
  EXPECT_THROW((void)readFixesCsv(dir / "h.csv"), ParseError);
  EXPECT_THROW((void)parseCorrectionMethod("spline"), UsageError);
  EXPECT_EQ(parseCorrectionMethod("linear"), CorrectionMethod::Linear);
}

TEST(RunNavCorrection, NoFixesWithoutTiesIsRefusedAndLeavesNoOutput) {
  test::ScratchDir dir;
  writeBiasedRun(dir / "run", 100);
  test::writeFile(dir / "none.csv", "t,north,east,sigma_m\n");
  const auto run = io::openRunDirectory(dir / "run");
  RunCorrectionOptions o;
  o.ties = false;
  o.fixesPath = dir / "none.csv";
  EXPECT_THROW((void)correctRunNavigation(run, dir / "out", o), UsageError);
  EXPECT_FALSE(fs::exists(dir / "out"));
  test::writeFile(dir / "late.csv", "t,north,east,sigma_m\n0,0,0,1\n101,0,0,1\n");
  o.fixesPath = dir / "late.csv";
  EXPECT_THROW((void)correctRunNavigation(run, dir / "out", o), GeometryError);
  EXPECT_FALSE(fs::exists(dir / "out"));
}

}  // namespace
}  // namespace afm::analysis
