// A truth TIN that is not the one a run was simulated over: afm metrics, afm plot and
// afm contour-compare refuse it (exit 2, one line, no output), and --allow-other-truth turns
// the refusal into a warning on standard error.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "CliTestUtil.hpp"

namespace afm::test {
namespace {

namespace fs = std::filesystem;

class CliTruth : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = freshSuiteDir("afm-cli-truth");
    auto r = importBasin(dir_);
    ASSERT_EQ(r.code, 0) << r.err;
    const std::string xyz = shellQuote((dataDir() / "synthetic" / "charles_basin.xyz").string());
    // The same soundings: in another zone (the file's own CRS overridden), with another
    // origin, and with long edges masked (same CRS and origin, another file).
    r = runAfm(dir_, "i15", "import " + xyz + " --s-srs EPSG:32615 -o zone15.afmtin", dir_);
    ASSERT_EQ(r.code, 0) << r.err;
    r = runAfm(dir_, "iorg", "import " + xyz + " --origin 327000,4690000 -o origin.afmtin", dir_);
    ASSERT_EQ(r.code, 0) << r.err;
    r = runAfm(dir_, "iedge", "import " + xyz + " --max-edge-m 40 -o edges.afmtin", dir_);
    ASSERT_EQ(r.code, 0) << r.err;
    r = runAfm(dir_, "sim",
               "simulate " + shellQuote((dataDir().parent_path() / "examples" / "thesis_appendix_a.msn").string()) +
                   " --terrain basin.afmtin -o run --set mission_timer.time=1500",
               dir_);
    ASSERT_EQ(r.code, 0) << r.err;
    r = runAfm(dir_, "simo",
               "simulate " + shellQuote((dataDir().parent_path() / "examples" / "thesis_appendix_a.msn").string()) +
                   " --terrain edges.afmtin -o run_other --set mission_timer.time=200",
               dir_);
    ASSERT_EQ(r.code, 0) << r.err;
    r = runAfm(dir_, "recon", "contour run -o recon.gpkg", dir_);
    ASSERT_EQ(r.code, 0) << r.err;
    r = runAfm(dir_, "reconj", "contour run -o recon.geojson", dir_);
    ASSERT_EQ(r.code, 0) << r.err;
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  //! Runs a command that must refuse the truth: exit 2, one line naming the TIN and why, no output.
  static void expectRefused(const std::string& tag, const std::string& command, const std::string& args,
                            const std::string& tin, const std::string& why, const std::string& output) {
    const auto r = runAfm(dir_, tag, command + " " + args, dir_);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    ASSERT_EQ(r.errLines().size(), 1U) << r.err;
    const std::string line = r.errLines()[0];
    EXPECT_EQ(line.rfind("afm " + command + ": error: --truth '" + tin + "' is not the TIN the run ", 0), 0U) << line;
    EXPECT_NE(line.find(why), std::string::npos) << line;
    EXPECT_NE(line.find("; give that TIN, or --allow-other-truth to use this one anyway"), std::string::npos) << line;
    EXPECT_TRUE(r.out.empty()) << r.out;
    if (!output.empty()) {
      EXPECT_FALSE(fs::exists(dir_ / output)) << output;
    }
  }

  //! Runs it again with --allow-other-truth: exit 0, a warning on stderr and in the report.
  static nlohmann::json expectWarned(const std::string& tag, const std::string& command, const std::string& args,
                                     const std::string& why) {
    const auto r = runAfm(dir_, tag, command + " " + args + " --allow-other-truth", dir_);
    EXPECT_EQ(r.code, 0) << args << "\n" << r.err;
    EXPECT_EQ(r.err.rfind("afm " + command + ": warning: --truth ", 0), 0U) << r.err;
    EXPECT_NE(r.err.find(why), std::string::npos) << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_EQ(j["warnings"].size(), 1U);
    return j;
  }

  static fs::path dir_;
};
fs::path CliTruth::dir_;

TEST_F(CliTruth, MetricsRefusesAnotherTinAndWarnsWhenAllowed) {
  const auto ok = runAfm(dir_, "mok", "metrics run --truth basin.afmtin", dir_);
  ASSERT_EQ(ok.code, 0) << ok.err;
  EXPECT_TRUE(ok.err.empty()) << ok.err;
  EXPECT_FALSE(nlohmann::json::parse(ok.out).contains("warnings"));
  expectRefused("m15", "metrics", "run --truth zone15.afmtin", "zone15.afmtin",
                "it is in WGS 84 / UTM zone 15N, the run in WGS 84 / UTM zone 19N", "");
  expectRefused("morg", "metrics", "run --truth origin.afmtin", "origin.afmtin",
                "its origin is (327000.000, 4690000.000), the run's (327600.000, 4690400.000)", "");
  expectRefused("medge", "metrics", "run --truth edges.afmtin", "edges.afmtin", "its hash is fnv1a64:", "");
  expectRefused("mj", "metrics", "run --truth edges.afmtin --json m.json", "edges.afmtin", "('basin.afmtin')",
                "m.json");
  // A baseline run is checked as well.
  expectRefused("mbase", "metrics", "run --truth basin.afmtin --baseline run_other", "basin.afmtin",
                "the run run_other was simulated over", "");
  const auto j = expectWarned("medgeok", "metrics", "run --truth edges.afmtin", "its hash is fnv1a64:");
  EXPECT_TRUE(j["metrics"].contains("recall"));
}

TEST_F(CliTruth, PlotRefusesAnotherTinAndWarnsWhenAllowed) {
  ASSERT_EQ(runAfm(dir_, "pok", "plot run --truth basin.afmtin --kind track -o ok.png", dir_).code, 0);
  expectRefused("p15", "plot", "run --truth zone15.afmtin --kind track -o p15.png", "zone15.afmtin",
                "it is in WGS 84 / UTM zone 15N", "p15.png");
  expectRefused("porg", "plot", "run --truth origin.afmtin --kind track -o porg.png", "origin.afmtin",
                "its origin is (327000.000, 4690000.000)", "porg.png");
  expectRefused("pedge", "plot", "run --truth edges.afmtin --kind track -o pedge.png", "edges.afmtin",
                "its hash is fnv1a64:", "pedge.png");
  (void)expectWarned("porgok", "plot", "run --truth origin.afmtin --kind track -o porg.png", "its origin is");
  EXPECT_TRUE(fs::exists(dir_ / "porg.png"));
}

TEST_F(CliTruth, ContourCompareRefusesAnotherTinForARunsReconAndWarnsWhenAllowed) {
  for (const std::string recon : {"recon.gpkg", "recon.geojson"}) {
    const auto ok = runAfm(dir_, "cok", "contour-compare " + recon + " --truth basin.afmtin", dir_);
    ASSERT_EQ(ok.code, 0) << ok.err;
    EXPECT_TRUE(ok.err.empty()) << ok.err;
    expectRefused("cedge", "contour-compare", recon + " --truth edges.afmtin --json c.json", "edges.afmtin",
                  "its hash is fnv1a64:", "c.json");
    EXPECT_NE(runAfm(dir_, "cedge2", "contour-compare " + recon + " --truth edges.afmtin", dir_)
                  .err.find("the run of the recon '" + recon + "' was simulated over"),
              std::string::npos);
    (void)expectWarned("cedgeok", "contour-compare", recon + " --truth edges.afmtin", "its hash is fnv1a64:");
  }
  // A recon that records no run (a TIN's own contour) is compared with any TIN.
  ASSERT_EQ(runAfm(dir_, "tc", "contour basin.afmtin --levels 7 -o tin7.gpkg", dir_).code, 0);
  const auto r = runAfm(dir_, "ctin", "contour-compare tin7.gpkg --truth edges.afmtin", dir_);
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
}

TEST_F(CliTruth, TheReconIsJudgedWhereTheTruthHasData) {
  // A plane deepening north (7 m at local north 0) with a hole 40 m square on the isobath, at
  // local east 20 to 60: a survey's gap. A lawnmower's lanes cross the level; over the hole
  // they get no return, and the crossing bridged across it lies where the truth has no depth.
  const fs::path d = dir_ / "hole";
  fs::create_directories(d);
  std::string xyz;
  for (int i = 0; i <= 100; ++i) {
    for (int j = 0; j <= 100; ++j) {
      const int n = 2 * i, e = 2 * j;
      if (n > 80 && n < 120 && e > 120 && e < 160) continue;
      xyz += std::to_string(330000 + e) + "," + std::to_string(4690000 + n) + "," + std::to_string(2 + n / 20.0) + "\n";
    }
  }
  writeText(d / "plane.xyz", xyz);
  writeText(d / "m.msn",
            "P_state: one\nsensor: real_x(m) -90\nsensor: real_y(m) -90\n"
            "behavior: mission_timer 1\nb_arg: time(s) 3000\n"
            "behavior: lawnmower 2\nb_arg: north_lim(m) 90\nb_arg: south_lim(m) -90\nb_arg: east_lim(m) 90\n"
            "b_arg: west_lim(m) -90\nb_arg: lane_spacing(m) 10\nb_arg: detect_thresh(m) 7\n"
            "behavior: setpoint 3\nb_arg: depth(m) 1.5\nb_arg: speed(m/s) 1.0\n");
  auto r = runAfm(d, "hi", "import plane.xyz --s-srs EPSG:32619 --max-edge-m 5 -o plane.afmtin", d);
  ASSERT_EQ(r.code, 0) << r.err;
  r = runAfm(d, "hs", "simulate m.msn --terrain plane.afmtin -o run", d);
  ASSERT_EQ(r.code, 0) << r.err;
  r = runAfm(d, "hm", "metrics run --truth plane.afmtin", d);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto c = nlohmann::json::parse(r.out)["metrics"]["contour"];
  ASSERT_TRUE(c.is_object()) << r.out;
  // The hole holds 40 m of the recon's some 140 m in the zone; the rest lies on the truth.
  const double off = c["recon_off_truth_share"].get<double>();
  EXPECT_GT(off, 0.15);
  EXPECT_LT(off, 0.35);
  EXPECT_LT(c["recon_to_truth_p95_m"].get<double>(), 3.0);
  EXPECT_DOUBLE_EQ(c["correctness"].get<double>(), 1.0);
  // afm contour-compare judges the same recon the same way.
  r = runAfm(d, "hc", "contour run -o recon.gpkg", d);
  ASSERT_EQ(r.code, 0) << r.err;
  r = runAfm(d, "hcc", "contour-compare recon.gpkg --truth plane.afmtin --zone run", d);
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_NEAR(j["recon_off_truth"]["share"].get<double>(), off, 1e-6);
  EXPECT_NEAR(j["recon_to_truth"]["p95_m"].get<double>(), c["recon_to_truth_p95_m"].get<double>(), 1e-3);
  EXPECT_GT(j["recon_off_truth"]["samples"].get<int>(), 20);
}

}  // namespace
}  // namespace afm::test
