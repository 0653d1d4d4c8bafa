#pragma once
// Running the afm binary from the tests: exit code, standard output and standard error, each
// captured to a file in the test's scratch directory.

#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "TestSupport.hpp"

namespace afm::test {

struct RunResult {
  int code = -1;
  std::string out;
  std::string err;
  //! The lines of standard error (without their newlines).
  [[nodiscard]] std::vector<std::string> errLines() const {
    std::vector<std::string> lines;
    std::istringstream s(err);
    for (std::string l; std::getline(s, l);) lines.push_back(l);
    return lines;
  }
};

inline std::string slurp(const std::filesystem::path& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream s;
  s << f.rdbuf();
  return s.str();
}

inline void writeText(const std::filesystem::path& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f << text;
  ASSERT_TRUE(f.good()) << "cannot write " << path;
}

//! Single-quotes `s` for /bin/sh.
inline std::string shellQuote(const std::string& s) {
  std::string q = "'";
  for (char c : s) {
    if (c == '\'') {
      q += "'\\''";
    } else {
      q += c;
    }
  }
  return q + "'";
}

//! Runs `afm ARGS` (ARGS already quoted as needed) in `cwd`, with `env` (e.g. "LC_ALL=C")
//! prefixed. Standard output and error go to files named after `tag` in `captureDir`.
inline RunResult runAfm(const std::filesystem::path& captureDir, const std::string& tag, const std::string& args,
                        const std::filesystem::path& cwd, const std::string& env = "") {
  const auto outPath = captureDir / (tag + ".stdout");
  const auto errPath = captureDir / (tag + ".stderr");
  const std::string cmd = "cd " + shellQuote(cwd.string()) + " && " + env + (env.empty() ? "" : " ") +
                          shellQuote(afmBinary().string()) + " " + args + " >" + shellQuote(outPath.string()) + " 2>" +
                          shellQuote(errPath.string()) + " </dev/null";
  const int status = std::system(cmd.c_str());
  RunResult r;
  if (status != -1 && WIFEXITED(status)) r.code = WEXITSTATUS(status);
  r.out = slurp(outPath);
  r.err = slurp(errPath);
  std::error_code ec;
  std::filesystem::remove(outPath, ec);
  std::filesystem::remove(errPath, ec);
  return r;
}

//! The names of the files in `dir` (sorted), including hidden ones such as temporaries.
inline std::vector<std::string> filesIn(const std::filesystem::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

//! An empty directory for one test suite: PREFIX-PID under the temporary directory (the
//! process id keeps two builds' test runs apart).
inline std::filesystem::path freshSuiteDir(const std::string& prefix) {
  const auto dir = std::filesystem::temp_directory_path() / (prefix + "-" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

//! Imports the bundled synthetic basin into DIR/basin.afmtin.
inline RunResult importBasin(const std::filesystem::path& dir) {
  return runAfm(dir, "import",
                "import " + shellQuote((dataDir() / "synthetic" / "charles_basin.xyz").string()) + " -o basin.afmtin",
                dir);
}

}  // namespace afm::test
