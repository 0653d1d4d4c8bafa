#pragma once
// Inside afm::sweep: the journal of a sweep directory and a sweep under way (the output
// checked, the terrains read, the journal open), shared by the threaded and the MPI runner.

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <vector>

#include <nlohmann/json.hpp>

#include "afm/core/AtomicFile.hpp"
#include "afm/core/Error.hpp"
#include "afm/sweep/Sweep.hpp"

namespace afm::sweep {

inline constexpr const char* kJournal = "journal.jsonl";
inline constexpr const char* kTable = "runs.csv";
inline constexpr const char* kSummary = "summary.csv";

//! The journal line of a row, and the row of a line (as the journal writes and reads them).
std::string rowLine(const RunRow& row);
RunRow rowFromLine(const std::string& line);

//! The journal: a header line naming the sweep, then one line per finished run, each
//! written by one write(2) so that it is on disk whole or not at all.
class Journal {
 public:
  Journal(const std::filesystem::path& path, const std::string& fingerprint, std::size_t runs) : path_(path) {
    std::string text;
    std::error_code ec;
    if (std::filesystem::exists(path, ec)) text = readFile(path);
    // A last line without its newline was cut short by a kill: it is dropped.
    std::size_t good = text.rfind('\n');
    good = good == std::string::npos ? 0 : good + 1;
    std::size_t pos = 0, lineNo = 0;
    bool header = false;
    while (pos < good) {
      const std::size_t eol = text.find('\n', pos);
      const std::string line = text.substr(pos, eol - pos);
      pos = eol + 1;
      ++lineNo;
      const std::string at = path.string() + ":" + std::to_string(lineNo) + ": ";
      nlohmann::json j;
      try {
        j = nlohmann::json::parse(line);
      } catch (const nlohmann::json::exception&) {
        throw ParseError(at +
                         "the line is not JSON; the journal is damaged, so remove the sweep directory and run the "
                         "sweep again");
      }
      if (!header) {
        if (!j.is_object() || j.value("fingerprint", "") != fingerprint || j.value("runs", std::size_t{0}) != runs) {
          throw UsageError("the sweep directory " + path.parent_path().string() +
                           " holds the journal of another sweep (other cases, axes or seeds); give another -o, or "
                           "remove it to start again");
        }
        header = true;
        continue;
      }
      if (!j.is_object() || !j.contains("run") || !j["run"].is_number_unsigned() ||
          j["run"].get<std::size_t>() >= runs || !j.contains("columns") || !j["columns"].is_object()) {
        throw ParseError(at +
                         "the line is not a run of this sweep; the journal is damaged, so remove the sweep "
                         "directory and run the sweep again");
      }
      RunRow r;
      r.index = j["run"].get<std::size_t>();
      r.columns = j["columns"];
      r.error = j.value("error", "");
      rows_.emplace(r.index, std::move(r));
    }
    if (good < text.size()) {
      if (::truncate(path.c_str(), static_cast<off_t>(good)) != 0) {
        throw IoError("cannot cut the unfinished last line of " + path.string() + ": " + std::strerror(errno));
      }
    }
    fd_ = ::open(path.c_str(), O_WRONLY | O_APPEND | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw IoError("cannot open " + path.string() + " for writing: " + std::strerror(errno));
    if (!header) {
      nlohmann::json h = {{"afm_sweep_journal", 1}, {"fingerprint", fingerprint}, {"runs", runs}};
      append(h.dump() + "\n");
    }
  }
  ~Journal() {
    if (fd_ >= 0) ::close(fd_);
  }
  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;

  [[nodiscard]] const std::map<std::size_t, RunRow>& rows() const { return rows_; }

  void add(const RunRow& row) {
    const std::string line = rowLine(row);
    append(line + "\n");
    // Kept as read back, so that a row is the same whether this process or a resumed one
    // put it in the table.
    RunRow back = rowFromLine(line);
    rows_.emplace(back.index, std::move(back));
  }

 private:
  void append(const std::string& line) {
    const ssize_t n = ::write(fd_, line.data(), line.size());
    if (n != static_cast<ssize_t>(line.size())) {
      throw IoError("cannot append to " + path_.string() + ": " +
                    (n < 0 ? std::strerror(errno) : std::string("the disk is full")));
    }
  }
  std::filesystem::path path_;
  int fd_ = -1;
  std::map<std::size_t, RunRow> rows_;
};

//! Each terrain of a sweep read once, and the one of each case.
struct Terrains {
  std::map<std::filesystem::path, std::unique_ptr<terrain::TinTerrain>> owned;
  std::vector<const terrain::TinTerrain*> perCase;
};
Terrains loadTerrains(const SweepFile& file);

//! A sweep under way: the output directory checked and created, the terrains read, the
//! journal open, the runs left to fly. record() is not thread-safe.
class Session {
 public:
  Session(const SweepFile& file, const SweepOptions& options);
  ~Session();
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
  [[nodiscard]] const std::vector<SweepRun>& runs() const { return runs_; }
  [[nodiscard]] const std::vector<std::size_t>& pending() const { return pending_; }
  [[nodiscard]] const terrain::TinTerrain& terrain(const SweepRun& run) const {
    return *terrains_.perCase[run.caseIndex];
  }
  //! Where the run directory of `run` goes (its parent created), or empty when it is not kept.
  [[nodiscard]] std::filesystem::path keepDir(const SweepRun& run) const;
  [[nodiscard]] bool stopRequested() const;
  void record(const RunRow& row);
  //! The tables when every run is done, else an interrupted outcome.
  SweepOutcome finish();

 private:
  const SweepFile& file_;
  SweepOptions options_;
  std::vector<SweepRun> runs_;
  Terrains terrains_;
  std::unique_ptr<Journal> journal_;
  std::vector<std::size_t> pending_;
  std::size_t done_ = 0;
  SweepOutcome out_;
};

}  // namespace afm::sweep
