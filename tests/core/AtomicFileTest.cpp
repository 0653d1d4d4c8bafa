#include "afm/core/AtomicFile.hpp"

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>

#include <fstream>
#include <string>
#include <vector>

#include "EndlessLine.hpp"
#include "TestSupport.hpp"
#include "afm/core/Error.hpp"

namespace afm {
namespace {

namespace fs = std::filesystem;
using test::ScratchDir;

void writeText(const fs::path& p, const std::string& s) {
  std::ofstream f(p, std::ios::binary | std::ios::trunc);
  ASSERT_TRUE(f) << p;
  f << s;
}

TEST(AtomicOutput, TempPathSitsBesideTheTargetAndKeepsItsExtension) {
  ScratchDir dir;
  AtomicOutput out(dir / "isobaths.gpkg");
  EXPECT_EQ(out.target(), dir / "isobaths.gpkg");
  EXPECT_EQ(out.tempPath().parent_path(), dir.path());
  EXPECT_EQ(out.tempPath().extension(), ".gpkg");
  EXPECT_NE(out.tempPath(), out.target());
  // Two outputs for the same target never share a temporary file.
  AtomicOutput other(dir / "isobaths.gpkg");
  EXPECT_NE(out.tempPath(), other.tempPath());
}

TEST(AtomicOutput, NothingAppearsAtTheTargetUntilCommit) {
  ScratchDir dir;
  const fs::path target = dir / "out.txt";
  {
    AtomicOutput out(target);
    writeText(out.tempPath(), "hello");
    EXPECT_FALSE(fs::exists(target));
    EXPECT_TRUE(fs::exists(out.tempPath()));
    out.commit();
    EXPECT_TRUE(fs::exists(target));
    EXPECT_FALSE(fs::exists(out.tempPath()));
  }
  EXPECT_EQ(readFile(target), "hello");
  EXPECT_EQ(dir.files(), std::vector<std::string>{"out.txt"});
}

TEST(AtomicOutput, DestructionWithoutCommitLeavesNoFileAndNoTemp) {
  ScratchDir dir;
  const fs::path target = dir / "out.txt";
  fs::path temp;
  {
    AtomicOutput out(target);
    temp = out.tempPath();
    writeText(out.tempPath(), "half-written");
    ASSERT_TRUE(fs::exists(temp));
  }
  EXPECT_FALSE(fs::exists(target));
  EXPECT_FALSE(fs::exists(temp));
  EXPECT_TRUE(dir.files().empty());
}

TEST(AtomicOutput, DestructionWithoutCommitLeavesAnExistingTargetUntouched) {
  ScratchDir dir;
  const fs::path target = dir / "out.txt";
  writeText(target, "old");
  {
    AtomicOutput out(target);
    writeText(out.tempPath(), "new");
  }
  EXPECT_EQ(readFile(target), "old");
  EXPECT_EQ(dir.files(), std::vector<std::string>{"out.txt"});
}

TEST(AtomicOutput, CommitReplacesAnExistingFile) {
  ScratchDir dir;
  const fs::path target = dir / "out.txt";
  writeText(target, "old contents, longer than the new");
  AtomicOutput out(target);
  writeText(out.tempPath(), "new");
  EXPECT_EQ(readFile(target), "old contents, longer than the new");
  out.commit();
  EXPECT_EQ(readFile(target), "new");
  EXPECT_EQ(dir.files(), std::vector<std::string>{"out.txt"});
}

TEST(AtomicOutput, CommitReplacesAnExistingDirectoryWithTheTemporaryDirectory) {
  ScratchDir dir;
  const fs::path target = dir / "run";
  fs::create_directories(target);
  writeText(target / "stale.txt", "stale");
  AtomicOutput out(target);
  fs::create_directories(out.tempPath());
  writeText(out.tempPath() / "fresh.txt", "fresh");
  out.commit();
  EXPECT_FALSE(fs::exists(target / "stale.txt"));
  EXPECT_EQ(readFile(target / "fresh.txt"), "fresh");
  EXPECT_EQ(dir.files(), std::vector<std::string>{"run"});
}

TEST(AtomicOutput, CommitWithNothingWrittenThrowsIoError) {
  ScratchDir dir;
  AtomicOutput out(dir / "never.txt");
  EXPECT_THROW(out.commit(), IoError);
  EXPECT_FALSE(fs::exists(dir / "never.txt"));
}

TEST(AtomicOutput, AMissingDirectoryThrowsIoErrorNamingTheTarget) {
  ScratchDir dir;
  const fs::path target = dir / "no" / "such" / "out.txt";
  try {
    AtomicOutput out(target);
    FAIL() << "no IoError for a missing directory";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(target.string()), std::string::npos) << e.what();
    EXPECT_EQ(e.code(), ExitCode::Io);
  }
}

TEST(WriteFileAtomically, WritesTheExactBytes) {
  ScratchDir dir;
  const fs::path target = dir / "bytes.bin";
  std::string bytes("a\0b\r\n\xff end", 10);
  writeFileAtomically(target, bytes);
  EXPECT_EQ(readFile(target), bytes);
  EXPECT_EQ(fs::file_size(target), bytes.size());
  EXPECT_EQ(dir.files(), std::vector<std::string>{"bytes.bin"});
  // Writing again replaces the file, and an empty file is a valid result.
  writeFileAtomically(target, "");
  EXPECT_EQ(readFile(target), "");
  EXPECT_EQ(dir.files(), std::vector<std::string>{"bytes.bin"});
}

TEST(WriteFileAtomically, IntoAMissingDirectoryThrowsIoErrorAndCreatesNothing) {
  ScratchDir dir;
  const fs::path target = dir / "missing" / "out.txt";
  try {
    writeFileAtomically(target, "data");
    FAIL() << "no IoError for a missing directory";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(target.string()), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir / "missing"));
  EXPECT_TRUE(dir.files().empty());
}

TEST(ReadFile, AMissingFileOrADirectoryThrowsIoErrorNamingIt) {
  ScratchDir dir;
  const fs::path missing = dir / "nothing.txt";
  try {
    (void)readFile(missing);
    FAIL() << "no IoError for a missing file";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(missing.string()), std::string::npos) << e.what();
  }
  try {
    (void)readFile(dir.path());
    FAIL() << "no IoError for a directory";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find(dir.path().string()), std::string::npos) << e.what();
  }
}

// In a child process: temporaries of a file and of a directory with a folder in it are under
// way when `sig` arrives; the child must die of the signal with both removed.
void expectSignalRemovesTemporaries(int sig) {
  ScratchDir dir;
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    AtomicOutput file(dir / "out.tif");
    { std::ofstream(file.tempPath()) << "partial"; }
    AtomicOutput run(dir / "run");
    fs::create_directories(run.tempPath() / "maps");
    { std::ofstream(run.tempPath() / "track.csv") << "t,north\n"; }
    { std::ofstream(run.tempPath() / "maps" / "feature.tif") << "x"; }
    ::raise(sig);
    ::_exit(99);  // not reached: the signal ends the process
  }
  int status = 0;
  ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == sig) << status;
  for (const auto& e : fs::directory_iterator(dir.path())) ADD_FAILURE() << "left behind: " << e.path();
}

TEST(AtomicOutput, SigintSigtermAndSighupRemoveTheTemporariesUnderWayAndEndTheProcess) {
  expectSignalRemovesTemporaries(SIGINT);
  expectSignalRemovesTemporaries(SIGTERM);
  expectSignalRemovesTemporaries(SIGHUP);
}

TEST(ReadTextFile, ReadsWhatReadFileReadsAcrossItsBlocks) {
  ScratchDir dir;
  std::string text = "first\r\nsecond\n\n";
  for (int i = 0; text.size() < 3 * kMaxLineBytes; ++i) text += "line " + std::to_string(i) + ", 1.5, 2.5\n";
  text += "last, without a line break";
  writeText(dir / "t.txt", text);
  EXPECT_EQ(readTextFile(dir / "t.txt"), text);
  EXPECT_EQ(readTextFile(dir / "t.txt"), readFile(dir / "t.txt"));
  writeText(dir / "empty.txt", "");
  EXPECT_EQ(readTextFile(dir / "empty.txt"), "");
}

TEST(ReadTextFile, DropsAUtf8ByteOrderMarkAtTheStartOnly) {
  ScratchDir dir;
  writeText(dir / "bom.txt", "\xEF\xBB\xBFt,north\n\xEF\xBB\xBF\n");
  EXPECT_EQ(readTextFile(dir / "bom.txt"), "t,north\n\xEF\xBB\xBF\n");
}

TEST(ReadTextFile, ALineOfTheLimitReadsAndOneByteMoreIsAParseErrorNamingTheLine) {
  ScratchDir dir;
  const std::string longest(kMaxLineBytes, 'x');
  writeText(dir / "ok.txt", "a\nb\n" + longest + "\nc\n");
  EXPECT_EQ(readTextFile(dir / "ok.txt").size(), longest.size() + 7);
  writeText(dir / "long.txt", "a\nb\n" + longest + "x\nc\n");
  EXPECT_EQ(test::messageOf([&] { readTextFile(dir / "long.txt"); }),
            (dir / "long.txt").string() +
                ":3: the line is longer than 1048576 bytes, the longest afm reads; is this a text file?");
  EXPECT_THROW(readTextFile(dir / "long.txt"), ParseError);
  EXPECT_THROW(readTextFile(dir / "long.txt", 10), ParseError);
  writeText(dir / "short.txt", "0123456789\n0123456789");
  EXPECT_NO_THROW(readTextFile(dir / "short.txt", 10));
}

TEST(ReadTextFile, ATenGigabyteLineIsRefusedAfterAboutAMebibyteRead) {
  ScratchDir dir;
  test::EndlessLine line(dir / "endless.txt", "x,y,z\n");
  EXPECT_THROW(readTextFile(line.path()), ParseError);
  // The writer got at most the limit, a block and the pipe's buffer in: nothing like 10 GB.
  EXPECT_LT(line.written(), 8 * kMaxLineBytes);
  EXPECT_GE(line.written(), kMaxLineBytes);
}

}  // namespace
}  // namespace afm
