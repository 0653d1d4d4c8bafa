// afm built without MPI: one process, and a sweep over it is the threaded one.
#include "afm/sweep/Sweep.hpp"

namespace afm::sweep {

MpiWorld::MpiWorld() = default;
MpiWorld::~MpiWorld() = default;
bool MpiWorld::built() noexcept {
  return false;
}

std::optional<SweepFile> loadSweepFileOnRanks(const std::filesystem::path& path, const MpiWorld&) {
  return loadSweepFile(path);
}

SweepOutcome runSweepMpi(const SweepFile& file, const SweepOptions& options, const MpiWorld&) {
  return runSweep(file, options);
}

}  // namespace afm::sweep
