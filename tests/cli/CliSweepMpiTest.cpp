// afm sweep under MPI (a build with AFM_WITH_MPI): mpirun -n 2 and -n 3 give the table of
// the threaded sweep, byte for byte, and finish a sweep the threaded one began.
#include <nlohmann/json.hpp>

#include "CliTestUtil.hpp"

namespace afm::test {
namespace {

namespace fs = std::filesystem;

//! Whether `message` is in `err` exactly once: rank 0 reported it, and no other rank did.
::testing::AssertionResult reportedOnce(const std::string& err, const std::string& message) {
  const auto first = err.find(message);
  if (first == std::string::npos) return ::testing::AssertionFailure() << "not reported: " << err;
  if (err.find(message, first + 1) != std::string::npos) {
    return ::testing::AssertionFailure() << "more than one rank reported it: " << err;
  }
  return ::testing::AssertionSuccess();
}

class CliSweepMpi : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(importBasin(dir_.path()).code, 0);
    fs::copy_file(dataDir().parent_path() / "examples" / "thesis_appendix_a.msn", dir_.path() / "a.msn");
    // Twelve short runs, of which the six with a negative mission time fail; run 1 kept.
    writeText(dir_.path() / "s.sweep",
              "case: basin a.msn basin.afmtin\naxis: mission_timer.time(s) 300 -5\n"
              "range: real_current_east(m/s) 0 0.1 0.05\nseeds: 2\nkeep: 1\n");
  }
  //! `mpirun -n RANKS afm ARGS`, allowed to run as root (as CI does) in this command only.
  RunResult mpirun(int ranks, const std::string& args, const std::string& tag) {
    const std::string launcher = std::string("OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 ") +
                                 shellQuote(AFM_MPIEXEC) + " --oversubscribe -n " + std::to_string(ranks) + " " +
                                 shellQuote(afmBinary().string()) + " " + args;
    const auto out = dir_.path() / (tag + ".stdout");
    const auto err = dir_.path() / (tag + ".stderr");
    const std::string cmd = "cd " + shellQuote(dir_.path().string()) + " && " + launcher + " >" +
                            shellQuote(out.string()) + " 2>" + shellQuote(err.string()) + " </dev/null";
    const int status = std::system(cmd.c_str());
    RunResult r;
    if (status != -1 && WIFEXITED(status)) r.code = WEXITSTATUS(status);
    r.out = slurp(out);
    r.err = slurp(err);
    return r;
  }
  [[nodiscard]] std::string read(const std::string& name) const { return slurp(dir_.path() / name); }
  ScratchDir dir_;
};

TEST_F(CliSweepMpi, TwoAndThreeRanksGiveTheThreadedTable) {
  const auto threaded = runAfm(dir_.path(), "threaded", "--quiet sweep s.sweep -o threaded -j 2", dir_.path());
  ASSERT_EQ(threaded.code, 0) << threaded.err;
  for (int ranks : {2, 3}) {
    const std::string out = "mpi" + std::to_string(ranks);
    const auto r = mpirun(ranks, "--quiet sweep s.sweep -o " + out, out);
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(r.err, "");
    const auto report = nlohmann::json::parse(r.out);  // rank 0's report alone
    EXPECT_EQ(report["processes"], ranks);
    EXPECT_EQ(report["computed"], 12);
    EXPECT_EQ(report["failed"], 6);
    EXPECT_EQ(read(out + "/runs.csv"), read("threaded/runs.csv")) << ranks;
    EXPECT_EQ(read(out + "/summary.csv"), read("threaded/summary.csv")) << ranks;
    EXPECT_EQ(read(out + "/runs/1/summary.json").size(), read("threaded/runs/1/summary.json").size());
  }
}

TEST_F(CliSweepMpi, FinishesASweepTheThreadedOneBegan) {
  ASSERT_EQ(runAfm(dir_.path(), "whole", "--quiet sweep s.sweep -o whole", dir_.path()).code, 0);
  // The header and four runs of the whole sweep's journal, as a killed sweep leaves them.
  std::istringstream journal(read("whole/journal.jsonl"));
  std::string text;
  std::string line;
  for (int i = 0; i < 5 && std::getline(journal, line); ++i) text += line + "\n";
  fs::create_directories(dir_.path() / "part");
  writeText(dir_.path() / "part" / "journal.jsonl", text);
  const auto r = mpirun(2, "--quiet sweep s.sweep -o part", "part");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto report = nlohmann::json::parse(r.out);
  EXPECT_EQ(report["resumed"], 4);
  EXPECT_EQ(report["computed"], 8);
  EXPECT_EQ(read("part/runs.csv"), read("whole/runs.csv"));
}

TEST_F(CliSweepMpi, ABadSweepFileIsOneErrorFromRankZero) {
  writeText(dir_.path() / "bad.sweep", "case: basin a.msn basin.afmtin\naxes: real_u 1\n");
  const auto r = mpirun(2, "sweep bad.sweep -o bad", "bad");
  EXPECT_EQ(r.code, 4);
  EXPECT_EQ(r.out, "");
  EXPECT_TRUE(reportedOnce(r.err, "afm sweep: error: bad.sweep:2: 'axes' is not a sweep key"));
  EXPECT_FALSE(fs::exists(dir_.path() / "bad"));
}

TEST_F(CliSweepMpi, AnOutputRankZeroRefusesIsOneErrorFromRankZero) {
  // The sweep file reads on every rank; rank 0 refuses the output when it starts the sweep.
  fs::create_directories(dir_.path() / "taken");
  writeText(dir_.path() / "taken" / "notes.txt", "not a sweep\n");
  const auto r = mpirun(3, "sweep s.sweep -o taken", "taken");
  EXPECT_EQ(r.code, 2);
  EXPECT_EQ(r.out, "");
  EXPECT_TRUE(reportedOnce(r.err, "afm sweep: error: -o taken holds files but no sweep journal"));
  EXPECT_EQ(read("taken/notes.txt"), "not a sweep\n");
  EXPECT_FALSE(fs::exists(dir_.path() / "taken" / "journal.jsonl"));
}

}  // namespace
}  // namespace afm::test
