// afm correct-nav: the thesis' combined navigation error case (compass −1.1°, speed log +5 cm/s,
// a current of 0.4 cm/s north and 1.1 cm/s east, 8 h 20 min of dead reckoning) with GPS fixes
// at launch, every 2 h and at recovery, estimated and removed; the corrected run read by every
// product command; and the bad inputs, refused in one line with no output left behind.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>

#include "CliTestUtil.hpp"

namespace afm::test {
namespace {
namespace fs = std::filesystem;

std::string example(const std::string& name) {
  return shellQuote((dataDir().parent_path() / "examples" / (name + ".msn")).string());
}

constexpr double kPi = 3.14159265358979323846;

const std::string kStrong =
    " --set compass_bias_noise=2.5 --set speed_scale_noise=-0.03 --set speed_bias_noise=0"
    " --set real_current_north=0.015 --set real_current_east=0.026";

class CliCorrectNav : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = freshSuiteDir("afm-cli-correct-nav");
    auto r = importBasin(dir_);
    ASSERT_EQ(r.code, 0) << r.err;
    // The side-slip-free vehicle, as docs/results.md's second half of the table (the slip the
    // speed log does not see moves the vehicle sideways by about 1 m at most, whatever the turns).
    r = runAfm(dir_, "sim",
               "simulate " + example("tf_combined") +
                   " --terrain basin.afmtin -o combined --set gps_surface_every=7200 --set vehicle_sideslip=0",
               dir_);
    ASSERT_EQ(r.code, 0) << r.err;
    // The combined case as flown, default side-slip and all, with fixes of σ 1 m (a
    // differential or SBAS receiver's) instead of the default 3 m.
    r = runAfm(dir_, "sim_1m",
               "simulate " + example("tf_combined") +
                   " --terrain basin.afmtin -o combined_1m --set gps_surface_every=7200 --set gps_noise=1",
               dir_);
    ASSERT_EQ(r.code, 0) << r.err;
    r = runAfm(dir_, "sim_lr", "simulate " + example("tf_combined") + " --terrain basin.afmtin -o two_fixes", dir_);
    ASSERT_EQ(r.code, 0) << r.err;
    // The stronger case: the compass 2.5° high, the speed log 3 % low, a current of
    // 3 cm/s (1.5 north, 2.6 east), the speed-log bias of the combined case removed, and a
    // GPS fix every hour; the vehicle keeps its default side-slip.
    r = runAfm(dir_, "sim_strong",
               "simulate " + example("tf_combined") + " --terrain basin.afmtin -o strong" + kStrong +
                   " --set gps_surface_every=3600",
               dir_);
    ASSERT_EQ(r.code, 0) << r.err;
    r = runAfm(dir_, "short",
               "simulate " + example("thesis_appendix_a") +
                   " --terrain basin.afmtin -o short --set nav_mode=dead_reckoning --set mission_timer.time=900",
               dir_);
    ASSERT_EQ(r.code, 0) << r.err;
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  static nlohmann::json correct(const std::string& tag, const std::string& args) {
    const auto r = runAfm(dir_, tag, "correct-nav " + args, dir_);
    EXPECT_EQ(r.code, 0) << args << "\n" << r.err;
    return nlohmann::json::parse(r.out.empty() ? "{}" : r.out);
  }
  //! The p95 distance of a run's mapped 7 m contour from the true one, inside the run's zone.
  static double contourP95(const std::string& run) {
    auto r = runAfm(dir_, "contour_" + run, "contour " + run + " -o " + run + "_7m.gpkg", dir_);
    EXPECT_EQ(r.code, 0) << r.err;
    r = runAfm(dir_, "compare_" + run,
               "contour-compare " + run + "_7m.gpkg --truth basin.afmtin --level 7 --zone " + run, dir_);
    EXPECT_TRUE(r.code == 0 || r.code == 1) << r.err;
    const auto j = nlohmann::json::parse(r.out.empty() ? "{}" : r.out);
    return j.at("recon_to_truth").at("p95_m").get<double>();
  }
  static double param(const nlohmann::json& report, const std::string& name) {
    for (const auto& p : report.at("parameters")) {
      if (p.at("name") == name) return p.at("value").get<double>();
    }
    ADD_FAILURE() << "no parameter " << name;
    return std::nan("");
  }
  //! The heading bias and its 1σ, in degrees.
  static double headingDeg(const nlohmann::json& report) { return param(report, "heading bias") * 180 / kPi; }
  static double headingSigmaDeg(const nlohmann::json& report) { return paramSigma(report, "heading bias") * 180 / kPi; }
  //! The current the report estimates is within 0.5 cm/s of (north, east).
  static void expectCurrent(const nlohmann::json& report, double north, double east) {
    EXPECT_NEAR(param(report, "current north"), north, 0.005);
    EXPECT_NEAR(param(report, "current east"), east, 0.005);
  }
  //! The corrected run's contour lies within p95 ≤ 10 m of the truth, and the flown one's
  //! more than three times as far; returns the flown one's p95.
  static double expectMapCorrected(const std::string& flown, const std::string& corrected) {
    const double before = contourP95(flown);
    const double after = contourP95(corrected);
    EXPECT_LE(after, 10.0);
    EXPECT_GT(before, 3 * after);
    return before;
  }
  static double paramSigma(const nlohmann::json& report, const std::string& name) {
    for (const auto& p : report.at("parameters")) {
      if (p.at("name") == name) return p.at("sigma").get<double>();
    }
    ADD_FAILURE() << "no parameter " << name;
    return std::nan("");
  }
  //! A refused correct-nav: the exit code, one line starting with `start` and holding `part`, no output.
  static void expectRefused(const std::string& tag, const std::string& args, int code, const std::string& part,
                            const std::string& output) {
    const auto r = runAfm(dir_, tag, "correct-nav " + args, dir_);
    EXPECT_EQ(r.code, code) << args << "\n" << r.err;
    ASSERT_EQ(r.errLines().size(), 1U) << r.err;
    EXPECT_EQ(r.errLines()[0].rfind("afm correct-nav: error: ", 0), 0U) << r.err;
    EXPECT_NE(r.err.find(part), std::string::npos) << r.err;
    EXPECT_TRUE(r.out.empty()) << r.out;
    EXPECT_FALSE(fs::exists(dir_ / output)) << output;
    for (const auto& f : filesIn(dir_)) EXPECT_EQ(f.find(".afmtmp"), std::string::npos) << f;
  }
  static fs::path dir_;
};
fs::path CliCorrectNav::dir_;

TEST_F(CliCorrectNav, TheThesisCombinedErrorCaseIsEstimatedAndTheMapCorrected) {
  const auto fixes = slurp(dir_ / "combined" / "fixes.csv");
  // gps_surface_every: the vehicle surfaced four times, each within a minute of 2 h after the last fix.
  std::istringstream rows(fixes);
  std::string row;
  std::getline(rows, row);
  double last = 0;
  int surfacings = 0;
  while (std::getline(rows, row)) {
    if (row.find(",gps_surface,ok,") == std::string::npos) continue;
    const double t = std::stod(row.substr(0, row.find(',')));
    EXPECT_GE(t, last + 7200) << row;
    EXPECT_LE(t, last + 7260) << row;
    EXPECT_NE(row.find(",3.000"), std::string::npos) << row;  // sigma_m: gps_noise
    last = t;
    ++surfacings;
  }
  EXPECT_EQ(surfacings, 4) << fixes;
  const auto r = correct("lsq", "combined -o corrected --no-ties --params heading,scale,current");
  EXPECT_EQ(r.at("method"), "lsq");
  EXPECT_EQ(r.at("fixes"), 6);  // launch, four surfacings every 2 h, recovery
  EXPECT_TRUE(r.at("undetermined").empty()) << r.dump(1);
  // The compass reads 1.1° low, so the true heading is the reading + 1.1°. How well the
  // six fixes fix the heading depends on the track between them: trench_finder's tracking
  // runs go back and forth along the contours, and the solver's 1σ is 0.2–0.3° on this
  // track. The estimate lies within two of its σ of the truth (and within 0.1° whenever the
  // track determines it to better than 0.05°).
  EXPECT_LT(headingSigmaDeg(r), 0.5);
  EXPECT_NEAR(headingDeg(r), 1.1, std::max(0.1, 2 * headingSigmaDeg(r)));
  // The log reads 5 cm/s high at about 1.05 m/s: a scale of 1/1.05 − 1.
  EXPECT_NEAR(param(r, "speed scale"), 1 / 1.05 - 1, 0.005);
  expectCurrent(r, 0.004, 0.011);
  EXPECT_LT(r.at("residuals").at("after").at("fix_rms_m").get<double>(),
            0.1 * r.at("residuals").at("before").at("fix_rms_m").get<double>());
  EXPECT_LT(r.at("navigation_error_m").at("after").at("rms").get<double>(), 10.0);
  const double before = expectMapCorrected("combined", "corrected");
  // With the relocation ties between the passes over the contour as well.
  const auto ties = correct("ties", "combined -o corrected_ties --params heading,scale,current");
  EXPECT_GT(ties.at("ties").get<int>(), 100);
  EXPECT_TRUE(ties.at("undetermined").empty()) << ties.dump(1);
  EXPECT_NEAR(param(ties, "current east"), 0.011, 0.005);
  EXPECT_LE(contourP95("corrected_ties"), 10.0);
  // The linear method, beside: it meets every fix, and also improves the map.
  const auto lin = correct("linear", "combined -o corrected_linear --method linear");
  EXPECT_EQ(lin.at("method"), "linear");
  EXPECT_LT(lin.at("residuals").at("after").at("fix_rms_m").get<double>(), 1e-3);
  EXPECT_LT(contourP95("corrected_linear"), before);
}

TEST_F(CliCorrectNav, WithMetreFixesAndTheSpeedErrorAsAnOffsetTheHeadingBiasIsWithinATenthOfADegree) {
  // The speed log's error is an offset (+5 cm/s): estimated as one, nothing is left for the
  // heading bias to absorb where the speed varies, and six fixes of σ 1 m put it within
  // 0.1° (18 of 20 seeds in docs/results.md; this is seed 1, whose track gives the solver
  // a 1σ of 0.11°).
  const auto r = correct("offset_1m", "combined_1m -o corrected_1m --no-ties --params heading,offset,current");
  EXPECT_EQ(r.at("fixes"), 6);
  EXPECT_TRUE(r.at("undetermined").empty()) << r.dump(1);
  EXPECT_NEAR(headingDeg(r), 1.1, 0.1);
  EXPECT_LT(headingSigmaDeg(r), 0.15);
  EXPECT_NEAR(param(r, "speed offset"), -0.05, 0.005);
  expectCurrent(r, 0.004, 0.011);
  expectMapCorrected("combined_1m", "corrected_1m");
}

TEST_F(CliCorrectNav, LaunchAndRecoveryFixesAloneNameTheUndeterminedAndStillImproveTheMap) {
  const auto r = correct("lr", "two_fixes -o two_fixes_corrected --no-ties");
  EXPECT_EQ(r.at("fixes"), 2);
  const auto& u = r.at("undetermined");
  EXPECT_NE(std::find(u.begin(), u.end(), "heading bias"), u.end()) << r.dump(1);
  EXPECT_NE(std::find(u.begin(), u.end(), "speed scale"), u.end()) << r.dump(1);
  EXPECT_LT(r.at("rank").get<int>(), r.at("parameters_asked").get<int>());
  for (const auto& p : r.at("parameters")) {
    if (p.at("undetermined").get<bool>()) {
      EXPECT_EQ(p.at("value").get<double>(), 0.0) << p.dump();
    }
  }
  EXPECT_LT(contourP95("two_fixes_corrected"), 0.5 * contourP95("two_fixes"));

  // With the relocation ties (the default) the passes over the contour pin down what two fixes
  // cannot, and the speed scale stays far from the −1 that would shrink the track to a point.
  const auto t = correct("lr_ties", "two_fixes -o two_fixes_ties");
  EXPECT_GT(t.at("theta").at("speed_scale").get<double>(), -0.2) << t.dump(1);
  EXPECT_LT(contourP95("two_fixes_ties"), 0.5 * contourP95("two_fixes_corrected"));
  EXPECT_LT(t.at("navigation_error_m").at("after").at("rms").get<double>(), 10.0) << t.dump(1);
}

TEST_F(CliCorrectNav, AStrongerCaseWithHourlyFixesIsCorrectedToWithinTenMetres) {
  const auto r = correct("strong_lsq", "strong -o strong_lsq --no-ties --params heading,scale,current");
  EXPECT_EQ(r.at("fixes"), 10);  // launch, eight surfacings an hour apart, recovery
  EXPECT_TRUE(r.at("undetermined").empty()) << r.dump(1);
  EXPECT_LT(headingSigmaDeg(r), 0.5);
  // The compass reads 2.5° high: the true heading is the reading − 2.5°.
  EXPECT_NEAR(headingDeg(r), -2.5, std::max(0.1, 2 * headingSigmaDeg(r)));
  // The log reads 3 % low: the true speed is the reading × 1/0.97.
  EXPECT_NEAR(param(r, "speed scale"), 1 / 0.97 - 1, 0.005);
  expectCurrent(r, 0.015, 0.026);
  const double flown = expectMapCorrected("strong", "strong_lsq");
  // With the ties, and the linear method beside: it meets the fixes but leaves the drift
  // between them in the map.
  const auto ties = correct("strong_ties", "strong -o strong_ties --params heading,scale,current");
  EXPECT_GT(ties.at("ties").get<int>(), 100);
  EXPECT_LE(contourP95("strong_ties"), 10.0);
  const auto lin = correct("strong_linear", "strong -o strong_linear --method linear");
  EXPECT_LT(lin.at("residuals").at("after").at("fix_rms_m").get<double>(), 1e-3);
  EXPECT_LT(contourP95("strong_linear"), flown);
}

TEST_F(CliCorrectNav, TiesAloneGiveTheCurrentAndNameHeadingAndScaleUndetermined) {
  // --fixes with a file that holds no fix: only the passes over the contour are left.
  {
    std::ofstream f(dir_ / "no_fixes.csv");
    f << "t,north,east,sigma_m\n";
  }
  const auto r = correct("ties_alone", "two_fixes -o ties_alone --fixes no_fixes.csv");
  EXPECT_EQ(r.at("fixes"), 0);
  EXPECT_GT(r.at("ties").get<int>(), 100);
  const auto& u = r.at("undetermined");
  for (const char* name :
       {"initial offset north", "initial offset east", "heading bias", "speed scale", "speed offset"}) {
    EXPECT_NE(std::find(u.begin(), u.end(), name), u.end()) << name << "\n" << r.dump(1);
  }
  EXPECT_EQ(r.at("rank").get<int>(), 2);
  EXPECT_NEAR(param(r, "current north"), 0.004, 0.005);
  EXPECT_NEAR(param(r, "current east"), 0.011, 0.005);
  EXPECT_GT(paramSigma(r, "current east"), 0.0);
  EXPECT_LT(contourP95("ties_alone"), 0.5 * contourP95("two_fixes"));
}

TEST_F(CliCorrectNav, TheCorrectedRunIsACompleteRunDirectory) {
  const auto r = correct("short", "short -o short_corrected --no-ties --params current");
  EXPECT_TRUE(r.contains("mapping")) << r.dump(1);
  for (const char* f : {"mission.msn", "summary.json", "track.csv", "pings.csv", "fixes.csv", "events.jsonl",
                        "hits.csv", "cells.csv", "maps/feature.tif", "maps/depth.tif"}) {
    EXPECT_TRUE(fs::exists(dir_ / "short_corrected" / f)) << f;
  }
  EXPECT_EQ(slurp(dir_ / "short" / "events.jsonl"), slurp(dir_ / "short_corrected" / "events.jsonl"));
  for (const std::string& cmd : {std::string("contour short_corrected -o sc.gpkg --method both"),
                                 std::string("metrics short_corrected --truth basin.afmtin"),
                                 std::string("export-geotiff short_corrected --layer feature -o sc.tif"),
                                 std::string("export-vector short_corrected -o sc_layers.gpkg"),
                                 std::string("plot short_corrected --truth basin.afmtin -o sc.png")}) {
    const auto c = runAfm(dir_, "product", cmd, dir_);
    EXPECT_EQ(c.code, 0) << cmd << "\n" << c.err;
  }
  // The track before and after, drawn from the corrected run; an uncorrected run has no "before".
  auto c = runAfm(dir_, "plot_corr", "plot short_corrected --kind correction --truth basin.afmtin -o corr.png", dir_);
  EXPECT_EQ(c.code, 0) << c.err;
  EXPECT_GT(fs::file_size(dir_ / "corr.png"), 1000U);
  c = runAfm(dir_, "plot_uncorr", "plot short --kind correction -o uncorr.png", dir_);
  EXPECT_EQ(c.code, 2) << c.err;
  EXPECT_NE(c.err.find("was not written by afm correct-nav"), std::string::npos) << c.err;
  EXPECT_FALSE(fs::exists(dir_ / "uncorr.png"));
  // Same inputs, same outputs.
  correct("short2", "short -o short_corrected2 --no-ties --params current");
  for (const char* f : {"track.csv", "pings.csv", "cells.csv", "summary.json"}) {
    EXPECT_EQ(slurp(dir_ / "short_corrected" / f), slurp(dir_ / "short_corrected2" / f)) << f;
  }
  // The run's own fixes.csv, given as --fixes, is read as the run's fixes are: its text
  // columns (kind, status) ignored, the same correction.
  correct("own_fixes", "short -o short_own --no-ties --params current --fixes short/fixes.csv");
  EXPECT_EQ(slurp(dir_ / "short_corrected" / "track.csv"), slurp(dir_ / "short_own" / "track.csv"));
}

TEST_F(CliCorrectNav, BadInputsAreRefusedInOneLineAndLeaveNoOutput) {
  writeText(dir_ / "none.csv", "t,north,east,sigma_m\n");
  expectRefused("nofix", "short -o out_nofix --fixes none.csv --no-ties", 2, "none.csv holds no fix", "out_nofix");
  // The line named is the file's, past a row left out (status not ok).
  writeText(dir_ / "late.csv",
            "t,north,east,sigma_m,status\n0,600,1000,3,ok\n100,600,1000,3,rejected\n5000,700,1000,3,ok\n");
  expectRefused("late", "short -o out_late --fixes late.csv --no-ties", 6,
                "late.csv:4: the fix at 5000 s lies outside the mission's time span", "out_late");
  writeText(dir_ / "bad.csv", "t,north,east,sigma_m\n0,600,1000,3\n300,700\n");
  expectRefused("bad", "short -o out_bad --fixes bad.csv --no-ties", 4, "bad.csv:3:", "out_bad");
  writeText(dir_ / "zero.csv", "t,north,east,sigma_m\n0,600,1000,0\n");
  expectRefused("zero", "short -o out_zero --fixes zero.csv --no-ties", 4, "zero.csv:2: sigma_m is 0", "out_zero");
  expectRefused("param", "short -o out_param --params heading,tilt", 2, "tilt", "out_param");
  expectRefused("self", "short -o short", 2, "the output 'short' is the input 'short' itself", "nonexistent");
}

}  // namespace
}  // namespace afm::test
