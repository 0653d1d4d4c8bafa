// Numerical edge cases flown end to end: a flat TIN whose every vertex lies at the feature
// level, zero speed, a current faster than the vehicle, headings of +180° and -180°, a
// trench_finder zone of one cell. Each run completes, and no NaN or infinity reaches a CSV
// table or summary.json of its run directory. (A depth asked exactly at a vertex or on an
// edge of the TIN: tests/terrain/TinTerrainTest.cpp.)
#include <cctype>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "CliTestUtil.hpp"

namespace afm::test {
namespace {

namespace fs = std::filesystem;

class CliEdgeCases : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(importBasin(dir_.path()).code, 0);
    fs::copy_file(dataDir().parent_path() / "examples" / "thesis_appendix_a.msn", dir_.path() / "a.msn");
  }
  RunResult afm(const std::string& args) { return runAfm(dir_.path(), "afm", args, dir_.path()); }
  //! Flies the appendix A mission for 120 s with `sets` over `terrain` into `out`.
  void fly(const std::string& out, const std::string& sets, const std::string& terrain = "basin.afmtin") {
    const auto r = afm("--quiet simulate a.msn --terrain " + terrain + " --set 'mission_timer.time(s)=120' " + sets +
                       " -o " + out);
    ASSERT_EQ(r.code, 0) << out << ": " << r.err;
    expectOnlyFiniteNumbers(dir_.path() / out);
  }
  //! No field of a CSV table is nan or inf (in any spelling); summary.json parses (JSON has
  //! no NaN, so a writer that printed one would make it unreadable).
  static void expectOnlyFiniteNumbers(const fs::path& run) {
    for (const auto& e : fs::recursive_directory_iterator(run)) {
      if (e.path().extension() != ".csv") continue;
      std::istringstream in(slurp(e.path()));
      int line = 0;
      for (std::string l; std::getline(in, l);) {
        ++line;
        std::istringstream fields(l);
        for (std::string f; std::getline(fields, f, ',');) {
          std::string low;
          for (char c : f) low += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
          if (!low.empty() && (low[0] == '-' || low[0] == '+')) low.erase(0, 1);
          EXPECT_TRUE(low != "nan" && low != "inf" && low != "infinity") << e.path() << ":" << line << ": " << l;
        }
      }
    }
    EXPECT_TRUE(nlohmann::json::accept(slurp(run / "summary.json"))) << run;
  }

  ScratchDir dir_;
};

TEST_F(CliEdgeCases, AFlatTinAtTheFeatureLevelEverywhere) {
  // Every vertex at 7 m, the level trench_finder looks for (detect_thresh 7).
  std::ofstream xyz(dir_.path() / "flat.xyz");
  for (int x = 0; x <= 2000; x += 100) {
    for (int y = 0; y <= 2000; y += 100) xyz << 500000 + x << ' ' << 4690000 + y << " 7\n";
  }
  xyz.close();
  ASSERT_EQ(afm("import flat.xyz --s-srs EPSG:32619 -o flat.afmtin").code, 0);
  fly("flat", "", "flat.afmtin");
}

TEST_F(CliEdgeCases, ZeroSpeedAndACurrentFasterThanTheVehicle) {
  fly("still", "--set 'setpoint.speed(m/s)=0'");
  fly("swept", "--set 'real_current_east(m/s)=3' --set 'real_current_north(m/s)=-2'");
}

TEST_F(CliEdgeCases, HeadingsOfPlusAndMinus180DegreesFlyTheSameTrack) {
  fly("plus", "--set 'setpoint.heading(deg)=180'");
  fly("minus", "--set 'setpoint.heading(deg)=-180'");
  EXPECT_EQ(slurp(dir_.path() / "plus" / "track.csv"), slurp(dir_.path() / "minus" / "track.csv"));
}

TEST_F(CliEdgeCases, AZoneOfOneCell) {
  fly("one",
      "--set 'trench_finder.cell_size(m)=10' --set 'trench_finder.south_lim(m)=700' --set "
      "'trench_finder.north_lim(m)=710' --set 'trench_finder.west_lim(m)=800' --set 'trench_finder.east_lim(m)=810'");
}

}  // namespace
}  // namespace afm::test
