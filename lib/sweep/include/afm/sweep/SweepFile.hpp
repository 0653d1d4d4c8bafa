#pragma once
//! The sweep file (docs/formats.md, "Sweep file"): the base missions and their terrains, the
//! axes of mission keys and the number of seeds of a parameter study, and its expansion into
//! runs, one per combination of the axes' values and seed, in a stable order.

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "afm/mission/Mission.hpp"

namespace afm::sweep {

//! A base mission flown over a terrain, with settings of its own (`case: NAME MISSION TERRAIN
//! [KEY=VALUE …]`): settings that change together, such as a detector and a follow mode.
struct SweepCase {
  std::string name;
  std::filesystem::path missionPath;  //!< as resolved against the sweep file's folder
  std::filesystem::path terrainPath;
  mission::Mission mission;  //!< loaded and checked when the file is read, without the settings
  //! "KEY=VALUE" as mission::applyOverrides takes them, applied before the axes' values; checked
  //! against the mission when the file is read.
  std::vector<std::string> settings;
  std::string missionHash, terrainHash;
  int line = 0;
};

//! One axis: a mission key (as mission::applyOverrides takes it) and its values, as text. The
//! key is checked on every case's mission when the file is read, the values when a run starts.
struct SweepAxis {
  std::string key;
  std::vector<std::string> values;
  int line = 0;
  std::string statement = "axis";  //!< "axis" or "range", as written
};

struct SweepFile {
  std::filesystem::path path;
  std::vector<SweepCase> cases;
  std::vector<SweepAxis> axes;
  std::uint64_t seeds = 1;     //!< seeds 1 … seeds
  std::set<std::size_t> keep;  //!< run indices whose full run directories are written
  [[nodiscard]] std::size_t combinationsPerCase() const;
  [[nodiscard]] std::size_t combinations() const { return cases.size() * combinationsPerCase(); }
  [[nodiscard]] std::size_t runs() const { return combinations() * static_cast<std::size_t>(seeds); }
};

//! A sweep file's words for the options a message names (afm::option): a mission override is a
//! case's setting. Its messages, and the errors of its runs, are rendered with it.
std::optional<std::string> sweepSpelling(std::string_view key);

//! Parses a sweep file's text; relative paths are resolved against `baseDir`. Each missing
//! terrain or mission file is an afm::IoError, every other fault an afm::ParseError, one
//! sentence naming `source`, the line, the key and what is accepted.
SweepFile parseSweepFile(const std::string& text, const std::string& source, const std::filesystem::path& baseDir);
//! Reads and parses a sweep file (paths relative to its folder).
SweepFile loadSweepFile(const std::filesystem::path& path);

//! One run of a sweep.
struct SweepRun {
  std::size_t index = 0;        //!< 0 … runs − 1
  std::size_t combination = 0;  //!< 0 … combinations − 1: the case and the axes' values
  std::size_t caseIndex = 0;
  std::vector<std::string> values;     //!< one per axis
  std::vector<std::string> overrides;  //!< "KEY=VALUE": the case's settings, then one per axis
  std::uint64_t seed = 1;
};

//! Every run, in the documented order: cases in file order; within a case the axes'
//! combinations with the last axis changing fastest; within a combination seeds 1 … N.
std::vector<SweepRun> expandSweep(const SweepFile& file);

//! A fingerprint of the sweep's runs (cases' mission and terrain hashes, axes, seeds): a
//! journal written for another sweep is refused.
std::string sweepFingerprint(const SweepFile& file);

}  // namespace afm::sweep
