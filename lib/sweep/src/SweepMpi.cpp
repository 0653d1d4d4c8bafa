// afm sweep under MPI: rank 0 hands out runs and writes the journal and the tables; the
// other ranks fly runs. A worker asks for work by sending the row of its last run (empty
// the first time) and gets back a run index, or −1 to stop.
#include <mpi.h>

#include <cstdlib>
#include <exception>
#include <optional>

#include "SweepSession.hpp"
#include "afm/core/Error.hpp"
#include "afm/sweep/Sweep.hpp"

namespace afm::sweep {
namespace {

constexpr int kTagRow = 1;
constexpr int kTagWork = 2;

bool launchedByMpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMIX_RANK", "PMI_SIZE", "PMI_RANK"}) {
    if (std::getenv(v) != nullptr) return true;
  }
  return false;
}

}  // namespace

MpiWorld::MpiWorld() {
  if (!launchedByMpi()) return;
  int already = 0;
  MPI_Initialized(&already);
  if (already == 0) {
    MPI_Init(nullptr, nullptr);
    initialised_ = true;
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
  MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiWorld::~MpiWorld() {
  if (initialised_) MPI_Finalize();
}

bool MpiWorld::built() noexcept {
  return true;
}

namespace {

// Rank 0's exit code (0: it went on) from `status` on rank 0, on every rank.
int rootStatus(int status) {
  MPI_Bcast(&status, 1, MPI_INT, 0, MPI_COMM_WORLD);
  return status;
}

int exitCodeOf(const std::exception_ptr& e) {
  try {
    std::rethrow_exception(e);
  } catch (const Error& error) {
    return static_cast<int>(error.code());
  } catch (...) {
    return static_cast<int>(ExitCode::Internal);
  }
}

}  // namespace

std::optional<SweepFile> loadSweepFileOnRanks(const std::filesystem::path& path, const MpiWorld& world) {
  if (world.size() < 2) return loadSweepFile(path);
  std::optional<SweepFile> file;
  std::exception_ptr failed;
  try {
    file = loadSweepFile(path);
  } catch (...) {
    failed = std::current_exception();
  }
  const int root = rootStatus(failed ? exitCodeOf(failed) : 0);
  if (world.rank() == 0 && failed) std::rethrow_exception(failed);
  if (root != 0) return std::nullopt;
  if (failed) std::rethrow_exception(failed);
  return file;
}

SweepOutcome runSweepMpi(const SweepFile& file, const SweepOptions& options, const MpiWorld& world) {
  if (world.size() < 2) return runSweep(file, options);

  if (world.rank() != 0) {
    if (rootStatus(0) != 0) return {};  // rank 0 reports why
    const auto runs = expandSweep(file);
    const Terrains terrains = loadTerrains(file);
    std::string row;  // the last run's journal line; empty: the first request
    for (;;) {
      MPI_Send(row.data(), static_cast<int>(row.size()), MPI_CHAR, 0, kTagRow, MPI_COMM_WORLD);
      long long index = -1;
      MPI_Recv(&index, 1, MPI_LONG_LONG, 0, kTagWork, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
      if (index < 0) break;
      const SweepRun& run = runs.at(static_cast<std::size_t>(index));
      std::filesystem::path keep;
      if (file.keep.contains(run.index)) {
        keep = options.outDir / "runs" / std::to_string(run.index);
        std::error_code ec;
        std::filesystem::create_directories(keep.parent_path(), ec);
      }
      row = rowLine(runOne(file, run, *terrains.perCase[run.caseIndex], keep));
    }
    return {};
  }

  // Rank 0: the output checked, the terrains read and the journal open before any worker starts.
  std::unique_ptr<Session> session;
  int status = 0;
  std::exception_ptr failed;
  try {
    session = std::make_unique<Session>(file, options);
  } catch (const Error& e) {
    status = static_cast<int>(e.code());
    failed = std::current_exception();
  } catch (...) {
    status = static_cast<int>(ExitCode::Internal);
    failed = std::current_exception();
  }
  rootStatus(status);
  if (failed) std::rethrow_exception(failed);

  const auto& pending = session->pending();
  std::size_t next = 0;
  int active = world.size() - 1;
  std::exception_ptr error;
  while (active > 0) {
    MPI_Status st;
    MPI_Probe(MPI_ANY_SOURCE, kTagRow, MPI_COMM_WORLD, &st);
    int n = 0;
    MPI_Get_count(&st, MPI_CHAR, &n);
    std::string line(static_cast<std::size_t>(n), '\0');
    MPI_Recv(line.data(), n, MPI_CHAR, st.MPI_SOURCE, kTagRow, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    if (n > 0 && !error) {
      try {
        session->record(rowFromLine(line));
      } catch (...) {
        error = std::current_exception();
      }
    }
    long long index = -1;
    if (!error && !session->stopRequested() && next < pending.size()) {
      index = static_cast<long long>(pending[next++]);
    } else {
      --active;
    }
    MPI_Send(&index, 1, MPI_LONG_LONG, st.MPI_SOURCE, kTagWork, MPI_COMM_WORLD);
  }
  if (error) std::rethrow_exception(error);
  return session->finish();
}

}  // namespace afm::sweep
