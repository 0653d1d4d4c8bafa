// afm sweep as a user runs it: killed part-way (SIGINT, SIGKILL) and started again, it gives
// the table of a sweep never interrupted; a failed run is a row; bad sweep files leave nothing.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include <nlohmann/json.hpp>

#include "CliTestUtil.hpp"

extern char** environ;

namespace afm::test {
namespace {

namespace fs = std::filesystem;

//! A folder with the basin's TIN and the appendix A mission cut to five minutes: twelve runs.
class CliSweep : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(importBasin(dir_.path()).code, 0);
    fs::copy_file(dataDir().parent_path() / "examples" / "thesis_appendix_a.msn", dir_.path() / "a.msn");
    writeText(dir_.path() / "s.sweep",
              "# twelve short runs\ncase: basin a.msn basin.afmtin\naxis: mission_timer.time(s) 300\n"
              "range: real_current_east(m/s) 0 0.1 0.05\nseeds: 4\n");
  }
  RunResult afm(const std::string& args, const std::string& tag = "afm") {
    return runAfm(dir_.path(), tag, args, dir_.path());
  }
  [[nodiscard]] std::string read(const std::string& name) const { return slurp(dir_.path() / name); }
  [[nodiscard]] std::size_t journalLines(const std::string& out) const {
    const std::string j = read(out + "/journal.jsonl");
    return static_cast<std::size_t>(std::count(j.begin(), j.end(), '\n'));
  }

  //! Starts `afm sweep s.sweep -o OUT -j 1`, waits until the journal holds `runs` finished
  //! runs, sends `sig` and returns the exit status.
  int interruptAfter(const std::string& out, std::size_t runs, int sig) {
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, (dir_.path() / (out + ".stdout")).c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addopen(&fa, STDERR_FILENO, (dir_.path() / (out + ".stderr")).c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const std::string bin = afmBinary().string();
    const std::string outPath = (dir_.path() / out).string();
    const std::string sweepPath = (dir_.path() / "s.sweep").string();
    std::vector<std::string> args = {bin, "sweep", sweepPath, "-o", outPath, "-j", "1"};
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    pid_t pid = 0;
    EXPECT_EQ(posix_spawn(&pid, bin.c_str(), &fa, nullptr, argv.data(), environ), 0);
    posix_spawn_file_actions_destroy(&fa);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
    while (journalLines(out) < runs + 1 && std::chrono::steady_clock::now() < deadline) {
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    ::kill(pid, sig);
    int status = 0;
    ::waitpid(pid, &status, 0);
    return status;
  }

  ScratchDir dir_;
};

TEST_F(CliSweep, KilledThenStartedAgainGivesTheSameTable) {
  const auto whole = afm("sweep s.sweep -o whole -j 2", "whole");
  ASSERT_EQ(whole.code, 0) << whole.err;
  EXPECT_EQ(whole.err, "");  // no progress bar off a terminal
  const std::string table = read("whole/runs.csv");
  ASSERT_EQ(std::count(table.begin(), table.end(), '\n'), 13);

  const int status = interruptAfter("killed", 1, SIGKILL);
  ASSERT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGKILL) << status;
  ASSERT_FALSE(fs::exists(dir_.path() / "killed" / "runs.csv")) << "the sweep finished before it was killed";
  const std::size_t before = journalLines("killed") - 1;
  const auto again = afm("sweep s.sweep -o killed -j 2 --json report.json", "again");
  ASSERT_EQ(again.code, 0) << again.err;
  const auto report = nlohmann::json::parse(read("report.json"));
  EXPECT_EQ(report["runs"], 12);
  EXPECT_EQ(report["resumed"].get<std::size_t>(), before);
  EXPECT_EQ(report["computed"].get<std::size_t>(), 12 - before);
  EXPECT_EQ(read("killed/runs.csv"), read("whole/runs.csv"));
  EXPECT_EQ(read("killed/summary.csv"), read("whole/summary.csv"));
}

TEST_F(CliSweep, InterruptedThenStartedAgainGivesTheSameTable) {
  ASSERT_EQ(afm("sweep s.sweep -o whole -j 1", "whole").code, 0);
  const int status = interruptAfter("stopped", 2, SIGINT);
  ASSERT_TRUE(WIFEXITED(status)) << status;
  EXPECT_EQ(WEXITSTATUS(status), 130);
  EXPECT_FALSE(fs::exists(dir_.path() / "stopped" / "runs.csv"));
  const std::string err = read("stopped.stderr");
  EXPECT_NE(err.find("afm sweep: interrupted with "), std::string::npos) << err;
  EXPECT_NE(err.find("run the same command again to resume"), std::string::npos) << err;
  const auto again = afm("sweep s.sweep -o stopped", "again");
  ASSERT_EQ(again.code, 0) << again.err;
  EXPECT_EQ(read("stopped/runs.csv"), read("whole/runs.csv"));
  EXPECT_EQ(read("stopped/summary.csv"), read("whole/summary.csv"));
}

TEST_F(CliSweep, AFailedRunIsARowAndTheSweepGoesOn) {
  writeText(dir_.path() / "f.sweep", "case: basin a.msn basin.afmtin\naxis: mission_timer.time(s) 120 -5 240\n");
  const auto r = afm("sweep f.sweep -o out");
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.errLines(),
            std::vector<std::string>{"afm sweep: warning: 1 of 3 runs failed; their errors are in the error column of "
                                     "out/runs.csv"});
  const std::string table = read("out/runs.csv");
  EXPECT_NE(table.find("\n1,basin,-5,1,"), std::string::npos) << table;
  EXPECT_NE(table.find("\n2,basin,240,1,"), std::string::npos) << table;
  EXPECT_NE(table.find("mission_timer.time(s)=-5"), std::string::npos) << table;
  // --quiet: no warning either.
  const auto q = afm("--quiet sweep f.sweep -o quiet");
  EXPECT_EQ(q.code, 0);
  EXPECT_EQ(q.err, "");
  EXPECT_EQ(read("quiet/runs.csv"), table);
}

TEST_F(CliSweep, BadSweepFilesGiveOneLineAndLeaveNoOutput) {
  struct Case {
    std::string text;
    int code;
    std::string message;
  };
  const std::string c = "case: basin a.msn basin.afmtin\n";
  for (const auto& k : std::vector<Case>{
           {c + "axes: real_u 1 2\n", 4,
            "bad.sweep:2: 'axes' is not a sweep key; the keys are case, axis, range, seeds and keep"},
           {c + "axis: real_u\n", 4,
            "bad.sweep:2: axis 'real_u' has no values; give one or more after the key, e.g. axis: real_u 5 10 20"},
           {c + "range: real_u 1 2 0\n", 4,
            "bad.sweep:2: range 'real_u' has a step of 0; give a step other than 0 (negative to count down)"},
           {"case: basin a.msn none.afmtin\n", 3, "bad.sweep:1: case 'basin': the terrain '"},
           {"\ncase: basin a.msn basin.afmtin trench_finder.follow_mode=sideways\n", 4,
            "bad.sweep:2: case 'basin': setting 'trench_finder.follow_mode=sideways': "},
           {"case: basin a.msn basin.afmtin mission_timer.time(s)=300\naxis: mission_timer.time 100\n", 4,
            "bad.sweep:1: case 'basin' sets mission_timer.time, which is the axis on line 2; give the key as a "
            "case's setting or as an axis, not both"},
           // Two axes of one key in different units: every run would fly the second's value.
           {c + "axis: real_current_east 0 1\naxis: real_current_east(cm/s) 2\n", 4,
            "bad.sweep:3: axis 'real_current_east(cm/s)' is a second axis of real_current_east (the first is on "
            "line 2); give each key one axis"},
           // Keys the mission cannot take, refused as a case's setting is rather than failing every run.
           {c + "axis: real_bogus 0 1\n", 4,
            "bad.sweep:2: axis 'real_bogus' on case 'basin': 'real_bogus' is not a sensor key; for a behavior "
            "argument write BEHAVIOR.ARG"},
           {c + "axis: lawnmower.lane_spacing 5 10\n", 4,
            "bad.sweep:2: axis 'lawnmower.lane_spacing' on case 'basin': the mission has no behavior 'lawnmower'; "
            "it has mission_timer, trench_finder, setpoint"},
       }) {
    writeText(dir_.path() / "bad.sweep", k.text);
    const auto r = afm("sweep bad.sweep -o sub/out");
    EXPECT_EQ(r.code, k.code) << k.text;
    ASSERT_EQ(r.errLines().size(), 1U) << r.err;
    EXPECT_EQ(r.errLines()[0].rfind("afm sweep: error: " + k.message, 0), 0U) << r.err;
    EXPECT_EQ(r.out, "");
    EXPECT_FALSE(fs::exists(dir_.path() / "sub" / "out")) << k.text;
  }
}

}  // namespace
}  // namespace afm::test
