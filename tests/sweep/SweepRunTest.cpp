// A sweep flown in process: the same table whatever the number of workers, failed runs as
// rows, resuming from the journal, and the zone completeness `afm metrics` reports.
#include "afm/sweep/Sweep.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <sstream>

#include "TestSupport.hpp"
#include "afm/analysis/RunEvaluation.hpp"
#include "afm/core/AtomicFile.hpp"
#include "afm/core/Error.hpp"
#include "afm/core/Numbers.hpp"
#include "afm/io/RunDirectory.hpp"
#include "afm/terrain/Import.hpp"
#include "afm/terrain/TinFile.hpp"

namespace afm::sweep {
namespace {

namespace fs = std::filesystem;

const terrain::Tin& basinTin() {
  static const terrain::Tin t = [] {
    terrain::ImportOptions o;
    o.inputs = {(afm::test::dataDir() / "synthetic" / "charles_basin.xyz").string()};
    return terrain::importTin(o).tin;
  }();
  return t;
}

//! A scratch folder with the appendix A mission and the basin's TIN, and a sweep file.
struct Study {
  afm::test::ScratchDir dir;
  explicit Study(const std::string& body) {
    fs::copy_file(afm::test::dataDir().parent_path() / "examples" / "thesis_appendix_a.msn", dir.path() / "a.msn");
    terrain::writeTin(dir.path() / "basin.afmtin", basinTin());
    afm::test::writeFile(dir.path() / "s.sweep", "case: basin a.msn basin.afmtin\n" + body);
  }
  [[nodiscard]] SweepFile file() const { return loadSweepFile(dir.path() / "s.sweep"); }
  SweepOutcome run(const std::string& out, unsigned jobs, const std::atomic<bool>* stop = nullptr,
                   std::function<void(std::size_t, std::size_t)> progress = {}) const {
    SweepOptions o;
    o.outDir = dir.path() / out;
    o.jobs = jobs;
    o.stop = stop;
    o.progress = std::move(progress);
    return runSweep(file(), o);
  }
  [[nodiscard]] std::string read(const std::string& name) const { return readFile(dir.path() / name); }
};

std::vector<std::string> linesOf(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

const char* kGrid = "axis: mission_timer.time(s) 200 400\nrange: real_current_east(m/s) 0 0.1 0.1\nseeds: 2\n";

TEST(Sweep, TheTableIsTheSameWhateverTheWorkers) {
  Study s(kGrid);
  const auto one = s.run("one", 1);
  const auto three = s.run("three", 3);
  EXPECT_EQ(one.runs, 8U);
  EXPECT_EQ(one.computed, 8U);
  EXPECT_EQ(one.failed, 0U);
  EXPECT_FALSE(one.interrupted);
  EXPECT_EQ(s.read("one/runs.csv"), s.read("three/runs.csv"));
  EXPECT_EQ(s.read("one/summary.csv"), s.read("three/summary.csv"));

  const auto rows = linesOf(s.read("one/runs.csv"));
  ASSERT_EQ(rows.size(), 9U);
  EXPECT_EQ(rows[0].rfind("run,case,mission_timer.time(s),real_current_east(m/s),seed,contour.completeness,", 0), 0U)
      << rows[0];
  EXPECT_TRUE(rows[0].ends_with(",error")) << rows[0];
  EXPECT_NE(rows[0].find(",feature.recall,"), std::string::npos);
  EXPECT_EQ(rows[1].rfind("0,basin,200,0,1,", 0), 0U) << rows[1];
  EXPECT_EQ(rows[2].rfind("1,basin,200,0,2,", 0), 0U) << rows[2];
  EXPECT_EQ(rows[3].rfind("2,basin,200,0.1,1,", 0), 0U) << rows[3];
  EXPECT_EQ(rows[8].rfind("7,basin,400,0.1,2,", 0), 0U) << rows[8];
  // Seeds differ: the two runs of a combination are not the same run.
  EXPECT_NE(rows[1].substr(rows[1].find(",1,")), rows[2].substr(rows[2].find(",2,")));

  // The summary: per combination and metric, n = 2 and an interval around the mean.
  const auto sum = linesOf(s.read("one/summary.csv"));
  EXPECT_EQ(sum[0],
            "case,mission_timer.time(s),real_current_east(m/s),metric,n,failed,mean,median,sd,min,max,ci95_low,"
            "ci95_high");
  bool sawDuration = false;
  for (const auto& l : sum) {
    if (l.rfind("basin,400,0.1,duration_s,", 0) == 0) {
      EXPECT_EQ(l, "basin,400,0.1,duration_s,2,0,400,400,0,400,400,400,400");
      sawDuration = true;
    }
  }
  EXPECT_TRUE(sawDuration);
}

TEST(Sweep, AFailedRunIsARowWithItsErrorAndTheOthersComplete) {
  Study s("axis: mission_timer.time(s) 200 -5\n");
  const auto r = s.run("out", 2);
  EXPECT_EQ(r.runs, 2U);
  EXPECT_EQ(r.failed, 1U);
  const auto rows = linesOf(s.read("out/runs.csv"));
  ASSERT_EQ(rows.size(), 3U);
  EXPECT_TRUE(rows[1].ends_with(",")) << rows[1];  // no error
  EXPECT_NE(rows[1].find(",200,"), std::string::npos);
  EXPECT_EQ(rows[2].rfind("1,basin,-5,1,", 0), 0U) << rows[2];
  EXPECT_NE(rows[2].find("mission_timer.time(s)=-5"), std::string::npos) << rows[2];
  // In a sweep's words: the axis' value is a setting of the run, not an option of afm simulate.
  EXPECT_NE(rows[2].find("setting 'mission_timer.time(s)=-5'"), std::string::npos) << rows[2];
  EXPECT_EQ(rows[2].find("--set"), std::string::npos) << rows[2];
  // The failed run counts as failed in its combination's summary and gives no values.
  bool saw = false;
  for (const auto& l : linesOf(s.read("out/summary.csv"))) {
    if (l.rfind("basin,-5,duration_s,", 0) == 0) {
      EXPECT_EQ(l, "basin,-5,duration_s,0,1,,,,,,,");
      saw = true;
    }
  }
  EXPECT_TRUE(saw);
}

TEST(Sweep, ResumesFromAJournalCutInTheMiddleOfALine) {
  Study s(kGrid);
  s.run("whole", 2);
  const auto journal = linesOf(s.read("whole/journal.jsonl"));
  ASSERT_EQ(journal.size(), 9U);  // the header and eight runs
  // A kill while the fifth run was written: four whole lines after the header, half a line.
  fs::create_directories(s.dir.path() / "cut");
  std::string text;
  for (int i = 0; i < 5; ++i) text += journal[static_cast<std::size_t>(i)] + "\n";
  text += journal[5].substr(0, journal[5].size() / 2);
  afm::test::writeFile(s.dir.path() / "cut" / "journal.jsonl", text);
  // And a table the kill caught half-written under its temporary name.
  afm::test::writeFile(s.dir.path() / "cut" / ".runs.csv.afmtmp-1-0.csv", "run,ca");
  const auto r = s.run("cut", 2);
  EXPECT_FALSE(fs::exists(s.dir.path() / "cut" / ".runs.csv.afmtmp-1-0.csv"));
  EXPECT_EQ(r.resumed, 4U);
  EXPECT_EQ(r.computed, 4U);
  EXPECT_EQ(s.read("cut/runs.csv"), s.read("whole/runs.csv"));
  EXPECT_EQ(s.read("cut/summary.csv"), s.read("whole/summary.csv"));
  EXPECT_EQ(linesOf(s.read("cut/journal.jsonl")).size(), 9U);
  // Run again on a finished sweep: nothing is flown, the table is rewritten the same.
  const auto again = s.run("cut", 2);
  EXPECT_EQ(again.computed, 0U);
  EXPECT_EQ(s.read("cut/runs.csv"), s.read("whole/runs.csv"));
}

TEST(Sweep, StoppedPartWayWritesNoTableAndContinuesWhereItStopped) {
  Study s(kGrid);
  s.run("whole", 1);
  std::atomic<bool> stop{false};
  const auto first = s.run("part", 1, &stop, [&](std::size_t done, std::size_t) {
    if (done >= 3) stop = true;
  });
  EXPECT_TRUE(first.interrupted);
  EXPECT_EQ(first.computed, 3U);
  EXPECT_FALSE(fs::exists(s.dir.path() / "part" / "runs.csv"));
  EXPECT_FALSE(fs::exists(s.dir.path() / "part" / "summary.csv"));
  const auto rest = s.run("part", 2);
  EXPECT_FALSE(rest.interrupted);
  EXPECT_EQ(rest.resumed, 3U);
  EXPECT_EQ(rest.computed, 5U);
  EXPECT_EQ(s.read("part/runs.csv"), s.read("whole/runs.csv"));
}

TEST(Sweep, RefusesAnotherSweepsDirectory) {
  Study s("axis: mission_timer.time(s) 100\n");
  s.run("out", 1);
  afm::test::writeFile(s.dir.path() / "s.sweep", "case: basin a.msn basin.afmtin\naxis: mission_timer.time(s) 150\n");
  const std::string m = afm::test::messageOf([&] { s.run("out", 1); });
  EXPECT_NE(m.find("holds the journal of another sweep"), std::string::npos) << m;
  fs::create_directories(s.dir.path() / "busy");
  afm::test::writeFile(s.dir.path() / "busy" / "notes.txt", "mine");
  EXPECT_THROW(s.run("busy", 1), UsageError);
  std::size_t files = 0;
  for (const auto& e : fs::directory_iterator(s.dir.path() / "busy"))
    files += e.path().filename() == "notes.txt" ? 1 : 100;
  EXPECT_EQ(files, 1U);
}

//! The cells of row `row` (1: the first run) of a runs.csv, by column name.
std::map<std::string, std::string> rowOf(const std::string& csv, std::size_t row) {
  const auto lines = linesOf(csv);
  std::map<std::string, std::string> out;
  if (row >= lines.size()) return out;
  std::vector<std::string> names, cells;
  std::stringstream h(lines[0]), r(lines[row]);
  for (std::string c; std::getline(h, c, ',');) names.push_back(c);
  for (std::string c; std::getline(r, c, ',');) cells.push_back(c);
  if (lines[row].ends_with(',')) cells.emplace_back();  // the last cell, empty
  for (std::size_t i = 0; i < names.size() && i < cells.size(); ++i) out[names[i]] = cells[i];
  return out;
}

TEST(Sweep, ACasesSettingsFlyAsTheSameKeysGivenAsAxes) {
  // The case 'coarse' sets its cells to 20 m; the same run as an axis of a sweep of its own.
  Study s("case: coarse a.msn basin.afmtin trench_finder.cell_size(m)=20\naxis: mission_timer.time(s) 300\nkeep: 1\n");
  s.run("cases", 1);
  afm::test::writeFile(s.dir.path() / "axes.sweep",
                       "case: basin a.msn basin.afmtin\naxis: trench_finder.cell_size(m) 20\n"
                       "axis: mission_timer.time(s) 300\n");
  SweepOptions o;
  o.outDir = s.dir.path() / "axes";
  o.jobs = 1;
  runSweep(loadSweepFile(s.dir.path() / "axes.sweep"), o);
  const auto base = rowOf(s.read("cases/runs.csv"), 1);
  const auto coarse = rowOf(s.read("cases/runs.csv"), 2);
  const auto axes = rowOf(s.read("axes/runs.csv"), 1);
  EXPECT_EQ(base.at("case"), "basin");
  EXPECT_EQ(coarse.at("case"), "coarse");
  EXPECT_EQ(coarse.at("error"), "");
  // 20 m cells: fewer true cells along the same isobath than the mission's own 10 m.
  EXPECT_LT(std::stod(coarse.at("feature.true_cells")), std::stod(base.at("feature.true_cells")));
  for (const char* metric :
       {"feature.true_cells", "feature.mapped_cells", "feature.recall", "path_length_m", "navigation_error_m.rms"}) {
    EXPECT_EQ(coarse.at(metric), axes.at(metric)) << metric;
  }
  // A kept run records the case's settings with the axis' value, as afm simulate --set would.
  const auto summary = nlohmann::json::parse(s.read("cases/runs/1/summary.json"));
  EXPECT_EQ(summary["overrides"], (nlohmann::json{"trench_finder.cell_size(m)=20", "mission_timer.time(s)=300"}));
}

TEST(Sweep, ACaseWithOtherSettingsIsAnotherSweepAndTheSameSettingsResume) {
  Study s("case: short a.msn basin.afmtin mission_timer.time(s)=100\n");
  s.run("out", 1);
  const std::string table = s.read("out/runs.csv");
  // The same file again: a finished sweep, nothing flown, the same table.
  const auto again = s.run("out", 2);
  EXPECT_EQ(again.computed, 0U);
  EXPECT_EQ(again.resumed, 2U);
  EXPECT_EQ(s.read("out/runs.csv"), table);
  afm::test::writeFile(s.dir.path() / "s.sweep",
                       "case: basin a.msn basin.afmtin\ncase: short a.msn basin.afmtin mission_timer.time(s)=150\n");
  const std::string m = afm::test::messageOf([&] { s.run("out", 1); });
  EXPECT_NE(m.find("holds the journal of another sweep"), std::string::npos) << m;
  EXPECT_EQ(s.read("out/runs.csv"), table);
}

TEST(Sweep, AKeptRunIsARunDirectoryThatAfmMetricsJudgesAsTheRowDoes) {
  Study s("axis: mission_timer.time(s) 3000\nkeep: 0\n");
  s.run("out", 1);
  const auto dir = s.dir.path() / "out" / "runs" / "0";
  ASSERT_TRUE(fs::exists(dir / "summary.json"));
  const terrain::TinTerrain truth(terrain::readTin(s.dir.path() / "basin.afmtin"));
  const auto m = analysis::evaluateRun(io::openRunDirectory(dir), truth, {});
  const auto rows = linesOf(s.read("out/runs.csv"));
  ASSERT_EQ(rows.size(), 2U);
  // run,case,axis,seed,contour.completeness,…
  std::vector<std::string> cells;
  std::stringstream row(rows[1]);
  for (std::string c; std::getline(row, c, ',');) cells.push_back(c);
  ASSERT_GE(cells.size(), 5U);
  ASSERT_TRUE(m["contour"].is_object());
  EXPECT_GT(m["contour"]["completeness"].get<double>(), 0.1);
  EXPECT_EQ(cells[4], formatDouble(m["contour"]["completeness"].get<double>()));
}

}  // namespace
}  // namespace afm::sweep
