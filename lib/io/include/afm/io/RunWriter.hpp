#pragma once
//! Writing a run directory (docs/formats.md, "Run directory") as the run goes: the rows of
//! track.csv, pings.csv, fixes.csv and events.jsonl are appended as they come, so the memory
//! a run needs does not grow with its length; the maps, cells.csv, hits.csv and
//! summary.json are written at the end. Everything goes to a temporary directory beside the
//! target, renamed into place by finish(): a run that fails leaves nothing behind.

#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "afm/core/AtomicFile.hpp"
#include "afm/io/RunModel.hpp"
#include "afm/mapping/GridMaps.hpp"

namespace afm::io {

//! Throws UsageError when `dir` exists and is neither a run directory (it has a
//! summary.json) nor an empty directory: a run never replaces anything else.
void checkRunOutput(const std::filesystem::path& dir);

class RunWriter {
 public:
  //! Starts the run directory `dir` (checkRunOutput first) with its mission.msn. Throws
  //! IoError when the temporary directory or a file cannot be created.
  RunWriter(const std::filesystem::path& dir, const std::string& missionScript);
  ~RunWriter();
  RunWriter(const RunWriter&) = delete;
  RunWriter& operator=(const RunWriter&) = delete;

  void track(const TrackRecord& row);
  void ping(const PingRecord& row);
  void fix(const FixRecord& row);
  void event(const EventRecord& row);

  //! Ends the run: with `maps`, writes hits.csv from `hits`, one GeoTIFF per map layer in
  //! `summary.frame` and cells.csv, and fills `summary.mapping` (behavior `mapBehavior`);
  //! then writes summary.json and renames the directory into place, replacing an old run
  //! there. Returns summary.json as written.
  nlohmann::json finish(RunSummary& summary, const mapping::GridMaps* maps, const std::string& mapBehavior,
                        const std::vector<HitRecord>& hits);

 private:
  struct Table;
  std::filesystem::path dir_;
  AtomicOutput out_;
  std::unique_ptr<Table> track_, pings_, fixes_, events_;
};

//! The cells of `maps` as cells.csv holds them: every visited or feature cell, row-major from the south.
std::vector<CellRecord> cellRecords(const mapping::GridMaps& maps);

}  // namespace afm::io
