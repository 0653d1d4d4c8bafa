#include "afm/core/AtomicFile.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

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

}  // namespace
}  // namespace afm
