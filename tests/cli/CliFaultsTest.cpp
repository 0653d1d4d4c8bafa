// Faults as a user meets them: a disk that fills up part-way (RLIMIT_FSIZE, set with
// `ulimit -f` in the shell that starts afm, SIGXFSZ ignored so that a write fails as on a full
// disk) during simulate, import, export-geotiff, contour (vector files), plot and sweep; SIGINT
// and SIGTERM during import and export-geotiff. Each time the command stops with one clear line
// (or dies of the signal), the previous output is byte for byte as it was and no partial or
// temporary file is left; a sweep started again afterwards loses no finished run.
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

//! The shell's words that make every file afm writes stop at 32 KiB (64 blocks of 512 bytes).
const char* kSmallDisk = "ulimit -f 64 && trap '' XFSZ &&";

class CliFaults : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_EQ(importBasin(dir_.path()).code, 0);
    fs::copy_file(dataDir().parent_path() / "examples" / "thesis_appendix_a.msn", dir_.path() / "a.msn");
  }
  RunResult afm(const std::string& args, const std::string& env = "") {
    return runAfm(dir_.path(), "afm", args, dir_.path(), env);
  }
  [[nodiscard]] std::string read(const std::string& name) const { return slurp(dir_.path() / name); }
  //! No temporary (.NAME.afmtmp-…) is left in the folder or in `sub`.
  void expectNoTemporaries(const std::string& sub = "") const {
    for (const auto& f : filesIn(sub.empty() ? dir_.path() : dir_.path() / sub)) {
      EXPECT_EQ(f.find(".afmtmp-"), std::string::npos) << f;
    }
  }
  //! Starts `afm ARGS...` in the folder, sends `sig` as soon as a temporary output appears
  //! in it and returns the exit status; -1 when the command ended before one was seen.
  int signalWhileWriting(const std::vector<std::string>& words, int sig) {
    const std::string bin = afmBinary().string();
    std::vector<std::string> args = {bin};
    args.insert(args.end(), words.begin(), words.end());
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&fa, STDERR_FILENO, (dir_.path() / "signal.stderr").c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_addchdir_np(&fa, dir_.path().c_str());
    pid_t pid = 0;
    EXPECT_EQ(posix_spawn(&pid, bin.c_str(), &fa, nullptr, argv.data(), environ), 0);
    posix_spawn_file_actions_destroy(&fa);
    bool sent = false;
    for (int status = 0; !sent;) {
      if (::waitpid(pid, &status, WNOHANG) == pid) return -1;
      for (const auto& f : filesIn(dir_.path())) {
        if (f.find(".afmtmp-") != std::string::npos) {
          ::kill(pid, sig);
          sent = true;
          break;
        }
      }
    }
    int status = 0;
    ::waitpid(pid, &status, 0);
    // The command can rename its temporary and end between the look that saw it and the
    // signal (a loaded machine deschedules this process there): that is a try that missed.
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return -1;
    return status;
  }
  //! signalWhileWriting, tried up to 25 times (a command can finish between two looks, or
  //! between a look and the signal); a command that never dies of the signal fails.
  void expectDiesOfSignalLeavingNothing(const std::vector<std::string>& words, int sig, const std::string& output) {
    const std::string before = read(output);
    int status = -1;
    for (int attempt = 0; attempt < 25 && status == -1; ++attempt) {
      fs::remove(dir_.path() / output);
      writeText(dir_.path() / output, before);
      status = signalWhileWriting(words, sig);
    }
    ASSERT_NE(status, -1) << "the command never had a temporary output to interrupt";
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == sig) << status;
    EXPECT_EQ(read(output), before) << output << " changed";
    expectNoTemporaries();
  }

  ScratchDir dir_;
};

TEST_F(CliFaults, ADiskFullDuringSimulateKeepsThePreviousRun) {
  const std::string mission = "simulate a.msn --terrain basin.afmtin --set 'mission_timer.time(s)=300'";
  const std::string args = mission + " -o run";
  ASSERT_EQ(afm(args).code, 0);
  const std::string track = read("run/track.csv");
  const std::string summary = read("run/summary.json");
  const auto r = afm(args + " --seed 2", kSmallDisk);
  EXPECT_EQ(r.code, 3) << r.err;
  ASSERT_EQ(r.errLines().size(), 1U) << r.err;
  EXPECT_EQ(r.err.rfind("afm simulate: error: cannot write ", 0), 0U) << r.err;
  EXPECT_NE(r.err.find("the disk may be full"), std::string::npos) << r.err;
  EXPECT_EQ(read("run/track.csv"), track);
  EXPECT_EQ(read("run/summary.json"), summary);
  expectNoTemporaries();
  // Without a previous run there is no run directory at all.
  EXPECT_EQ(afm(mission + " -o fresh", kSmallDisk).code, 3);
  EXPECT_FALSE(fs::exists(dir_.path() / "fresh"));
  expectNoTemporaries();
}

TEST_F(CliFaults, ADiskFullDuringImportKeepsThePreviousTin) {
  const std::string before = read("basin.afmtin");
  const auto r =
      afm("import " + shellQuote((dataDir() / "synthetic" / "charles_basin.xyz").string()) + " -o basin.afmtin",
          kSmallDisk);
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_EQ(r.errLines(),
            std::vector<std::string>{"afm import: error: cannot write 'basin.afmtin': the disk may be full"});
  EXPECT_EQ(read("basin.afmtin"), before);
  expectNoTemporaries();
}

TEST_F(CliFaults, ADiskFullDuringExportGeoTiffKeepsThePreviousGeoTiff) {
  ASSERT_EQ(afm("export-geotiff basin.afmtin --cell-size-m 20 -o d.tif").code, 0);
  const std::string before = read("d.tif");
  const auto r = afm("export-geotiff basin.afmtin --cell-size-m 5 -o d.tif", kSmallDisk);
  EXPECT_EQ(r.code, 3) << r.err;
  ASSERT_EQ(r.errLines().size(), 1U) << r.err;
  EXPECT_EQ(r.err.rfind("afm export-geotiff: error: cannot finish writing 'd.tif' (is the disk full, or the folder not "
                        "writable?): ",
                        0),
            0U)
      << r.err;
  EXPECT_EQ(read("d.tif"), before);
  expectNoTemporaries();
}

TEST_F(CliFaults, ADiskFullDuringContourKeepsThePreviousVectorFile) {
  // GeoJSON (which GDAL writes without checking its writes) and GeoPackage alike.
  for (const std::string out : {"c.geojson", "c.gpkg"}) {
    ASSERT_EQ(afm("contour basin.afmtin --levels 7 -o " + out).code, 0) << out;
    const std::string before = read(out);
    const auto r = afm("contour basin.afmtin --interval 0.5 -o " + out, kSmallDisk);
    EXPECT_EQ(r.code, 3) << out << ": " << r.err;
    ASSERT_EQ(r.errLines().size(), 1U) << r.err;
    EXPECT_EQ(r.err.rfind("afm contour: error: cannot ", 0), 0U) << r.err;
    EXPECT_NE(r.err.find("'" + out + "'"), std::string::npos) << r.err;
    EXPECT_EQ(read(out), before) << out;
    expectNoTemporaries();
  }
}

TEST_F(CliFaults, ADiskFullDuringPlotKeepsThePreviousFigure) {
  ASSERT_EQ(afm("simulate a.msn --terrain basin.afmtin --set 'mission_timer.time(s)=300' -o run").code, 0);
  ASSERT_EQ(afm("plot run --kind track --width-px 200 --height-px 200 -o fig.png").code, 0);
  const std::string before = read("fig.png");
  const auto r = afm("plot run --kind track --width-px 2000 --height-px 2000 -o fig.png", kSmallDisk);
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_EQ(r.errLines(), std::vector<std::string>{"afm plot: error: cannot write 'fig.png': the disk may be full"});
  EXPECT_EQ(read("fig.png"), before);
  expectNoTemporaries();
}

TEST_F(CliFaults, ADiskFullDuringASweepStopsItAndItResumesWithoutLosingARun) {
  writeText(dir_.path() / "s.sweep",
            "case: basin a.msn basin.afmtin\naxis: mission_timer.time(s) 120\n"
            "range: real_current_east(m/s) 0 0.1 0.05\nseeds: 2\n");
  ASSERT_EQ(afm("sweep s.sweep -o whole -j 1").code, 0);
  // 4 KiB: the journal fills after a few runs.
  const auto r = afm("sweep s.sweep -o sw -j 1", "ulimit -f 8 && trap '' XFSZ &&");
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_EQ(r.errLines(),
            std::vector<std::string>{"afm sweep: error: cannot append to sw/journal.jsonl: the disk is full"});
  EXPECT_FALSE(fs::exists(dir_.path() / "sw" / "runs.csv"));
  expectNoTemporaries("sw");
  const auto again = afm("sweep s.sweep -o sw -j 1 --json report.json");
  ASSERT_EQ(again.code, 0) << again.err;
  const auto report = nlohmann::json::parse(read("report.json"));
  EXPECT_GE(report["resumed"].get<int>(), 1);  // the runs the journal held were not flown again
  EXPECT_EQ(report["resumed"].get<int>() + report["computed"].get<int>(), 6);
  EXPECT_EQ(read("sw/runs.csv"), read("whole/runs.csv"));
  EXPECT_EQ(read("sw/summary.csv"), read("whole/summary.csv"));
}

TEST_F(CliFaults, SigintAndSigtermDuringImportLeaveThePreviousTinAndNoTemporary) {
  const std::string xyz = (dataDir() / "synthetic" / "charles_basin.xyz").string();
  for (const int sig : {SIGINT, SIGTERM}) {
    SCOPED_TRACE(sig);
    expectDiesOfSignalLeavingNothing({"import", xyz, "-o", "basin.afmtin"}, sig, "basin.afmtin");
  }
}

TEST_F(CliFaults, SigintAndSigtermDuringExportGeoTiffLeaveThePreviousGeoTiffAndNoTemporary) {
  ASSERT_EQ(afm("export-geotiff basin.afmtin --cell-size-m 20 -o d.tif").code, 0);
  for (const int sig : {SIGINT, SIGTERM}) {
    SCOPED_TRACE(sig);
    expectDiesOfSignalLeavingNothing({"export-geotiff", "basin.afmtin", "--cell-size-m", "2", "-o", "d.tif"}, sig,
                                     "d.tif");
  }
}

}  // namespace
}  // namespace afm::test
