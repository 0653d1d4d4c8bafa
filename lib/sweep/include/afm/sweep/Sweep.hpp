#pragma once
//! `afm sweep`: every run of a sweep file flown in process on a pool of threads, each
//! terrain loaded once; each finished run a line of the journal in the sweep directory, so
//! that an interrupted sweep resumes where it stopped; at the end one table of the runs and
//! one summary per combination (docs/formats.md, "Sweep directory").

#include <atomic>
#include <cstddef>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "afm/sweep/SweepFile.hpp"
#include "afm/terrain/Terrain.hpp"

namespace afm::sweep {

//! What one run gives: its metrics flattened to columns ("feature.recall"), each a number or
//! a text, and the zone-clipped contour completeness; or the error that stopped it.
struct RunRow {
  std::size_t index = 0;
  nlohmann::json columns = nlohmann::json::object();  //!< name → number or string (flat)
  std::string error;                                  //!< empty for a run that finished
};

//! Flies run `run` of `file` over `terrain` and judges it; writes its run directory to
//! `keepDir` when that is not empty. An afm::Error or other failure of the run (an override
//! the mission refuses, a simulation error) becomes the row's error, never an exception.
RunRow runOne(const SweepFile& file, const SweepRun& run, const terrain::TinTerrain& terrain,
              const std::filesystem::path& keepDir = {});

//! The columns of a run's metrics (MetricsRecorder's JSON): nested objects joined with '.',
//! numbers, strings and booleans (as 0/1) kept, arrays and nulls left out.
nlohmann::json flattenMetrics(const nlohmann::json& metrics);

struct SweepOptions {
  std::filesystem::path outDir;
  unsigned jobs = 0;  //!< worker threads; 0: every core
  //! Called after each finished run with (done, total), done counting runs of the journal.
  std::function<void(std::size_t, std::size_t)> progress;
  //! Set (e.g. by SIGINT) to stop handing out runs; runs under way finish and are recorded.
  const std::atomic<bool>* stop = nullptr;
};

struct SweepOutcome {
  std::size_t runs = 0;      //!< in the sweep
  std::size_t resumed = 0;   //!< found finished in the journal
  std::size_t computed = 0;  //!< flown now
  std::size_t failed = 0;    //!< rows with an error (of all runs)
  bool interrupted = false;  //!< stopped before every run was done: no table written
  std::filesystem::path table, summary;
};

//! Runs the sweep (SWEEP_DIR = options.outDir: journal.jsonl, runs.csv, summary.csv, and
//! runs/RUN for the runs the file keeps). The terrains are read before anything is written.
//! A directory that holds a journal of another sweep, or files but no journal, is refused
//! (afm::UsageError).
SweepOutcome runSweep(const SweepFile& file, const SweepOptions& options);

//! The processes of an MPI job when afm is built with AFM_WITH_MPI and started by an MPI
//! launcher (mpirun, srun: OMPI_COMM_WORLD_SIZE, PMIX_RANK or PMI_SIZE in the environment);
//! otherwise one process, rank 0 of 1. MPI is initialised by the constructor and finalised
//! by the destructor.
class MpiWorld {
 public:
  MpiWorld();
  ~MpiWorld();
  MpiWorld(const MpiWorld&) = delete;
  MpiWorld& operator=(const MpiWorld&) = delete;
  [[nodiscard]] int rank() const noexcept { return rank_; }
  [[nodiscard]] int size() const noexcept { return size_; }
  //! Whether afm was built with MPI.
  [[nodiscard]] static bool built() noexcept;

 private:
  int rank_ = 0, size_ = 1;
  [[maybe_unused]] bool initialised_ = false;  // read by SweepMpi.cpp only, not in a build without MPI
};

//! runSweep over the ranks of `world` (runSweep itself for one rank): rank 0 checks the
//! output, reads the terrains and the journal, hands out the runs one at a time and writes
//! each row it gets back to the journal, then the tables; every other rank reads the
//! terrains once and flies the runs it is given, one at a time (`options.jobs` is not used).
//! The outcome is rank 0's; the other ranks return an empty one, also when rank 0 could not
//! start the sweep (rank 0 throws that error, and only rank 0 should report it).
SweepOutcome runSweepMpi(const SweepFile& file, const SweepOptions& options, const MpiWorld& world);

//! loadSweepFile on every rank of `world`, with rank 0 speaking for all: rank 0 throws its
//! error; another rank returns nothing when rank 0 failed, so that it can end quietly while
//! rank 0 reports (a rank that ends with an error first makes the launcher end the job, and
//! rank 0 with it, perhaps before it has said why), and throws its own error only when rank 0
//! read the file. One process: loadSweepFile.
std::optional<SweepFile> loadSweepFileOnRanks(const std::filesystem::path& path, const MpiWorld& world);

//! The table (runs.csv) of `rows` (one per run, in run order): run, case, the axes, seed, the
//! metric columns in name order (the union over the rows), error.
std::string runsCsv(const SweepFile& file, const std::vector<SweepRun>& runs, const std::vector<RunRow>& rows);
//! The summary (summary.csv): per combination and numeric metric, n, failed, mean, median,
//! sd, min, max, ci95_low, ci95_high.
std::string summaryCsv(const SweepFile& file, const std::vector<SweepRun>& runs, const std::vector<RunRow>& rows);

}  // namespace afm::sweep
