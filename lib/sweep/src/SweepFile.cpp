#include "afm/sweep/SweepFile.hpp"

#include <cmath>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>

#include "afm/core/AtomicFile.hpp"
#include "afm/core/Error.hpp"
#include "afm/core/Hash.hpp"
#include "afm/core/Numbers.hpp"
#include "afm/core/Option.hpp"

namespace afm::sweep {
namespace fs = std::filesystem;

namespace {

// 10^6 runs: the list of runs a sweep holds takes about 340 MB at this cap (docs/errors.md, "Limits").
constexpr std::size_t kMaxRuns = 1'000'000;
constexpr const char* kKeys = "case, axis, range, seeds and keep";

std::vector<std::string> words(std::string_view s) {
  std::vector<std::string> out;
  std::istringstream in{std::string(s)};
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

//! The key of a setting ("trench_finder.cell_size(m)=5") or of an axis, without its unit.
std::string settingKey(std::string_view s) {
  s = s.substr(0, s.find('='));
  return std::string(trim(s.substr(0, s.find('('))));
}

}  // namespace

std::optional<std::string> sweepSpelling(std::string_view key) {
  if (key == "override") return std::string("setting");
  return std::nullopt;
}

std::size_t SweepFile::combinationsPerCase() const {
  std::size_t n = 1;
  for (const auto& a : axes) n *= a.values.size();
  return n;
}

SweepFile parseSweepFile(const std::string& text, const std::string& source, const fs::path& baseDir) {
  SweepFile f;
  f.path = source;
  bool seedsGiven = false;
  double combinations = 1;                             // the product of the axes read so far
  std::vector<std::pair<std::size_t, int>> keepLines;  // (run, line)
  std::istringstream in(text);
  int lineNo = 0;
  for (std::string raw; std::getline(in, raw);) {
    ++lineNo;
    const std::string at = source + ":" + std::to_string(lineNo) + ": ";
    std::string_view line = raw;
    if (const auto hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
    line = trim(line);
    if (line.empty()) continue;
    const auto colon = line.find(':');
    if (colon == std::string_view::npos) {
      throw ParseError(at + "'" + std::string(line) + "' is not a statement; write KEY: VALUES with a key of " + kKeys);
    }
    const std::string key(trim(line.substr(0, colon)));
    const auto args = words(line.substr(colon + 1));
    if (key == "case") {
      if (args.size() < 3) {
        throw ParseError(at +
                         "case needs a name, a mission and a terrain (case: NAME MISSION.msn TERRAIN.afmtin "
                         "[KEY=VALUE …]), but " +
                         std::to_string(args.size()) + " words are given");
      }
      for (const auto& c : f.cases) {
        if (c.name == args[0]) {
          throw ParseError(at + "case '" + args[0] + "' is named on line " + std::to_string(c.line) +
                           " already; give each case a name of its own");
        }
      }
      SweepCase c;
      c.name = args[0];
      c.line = lineNo;
      c.missionPath = fs::path(args[1]).is_absolute() ? fs::path(args[1]) : baseDir / args[1];
      c.terrainPath = fs::path(args[2]).is_absolute() ? fs::path(args[2]) : baseDir / args[2];
      std::error_code ec;
      const auto missing = [&](const fs::path& p) {
        return fs::is_directory(p, ec) ? std::string("' is a directory") : std::string("' does not exist");
      };
      if (!fs::is_regular_file(c.missionPath, ec)) {
        throw IoError(at + "case '" + c.name + "': the mission '" + c.missionPath.string() + missing(c.missionPath) +
                      "; give a mission script (.msn), relative to the sweep file's folder");
      }
      if (!fs::is_regular_file(c.terrainPath, ec)) {
        throw IoError(at + "case '" + c.name + "': the terrain '" + c.terrainPath.string() + missing(c.terrainPath) +
                      "; give a TIN (.afmtin) written by afm import, relative to the sweep file's "
                      "folder");
      }
      c.mission = mission::loadMission(c.missionPath);
      c.missionHash = hashFile(c.missionPath);
      c.terrainHash = hashFile(c.terrainPath);
      for (std::size_t i = 3; i < args.size(); ++i) {
        const auto& w = args[i];
        const auto eq = w.find('=');
        if (eq == std::string::npos || eq == 0) {
          throw ParseError(at + "case '" + c.name + "': '" + w +
                           "' is not a setting; after the terrain write KEY=VALUE, a mission key and its value, "
                           "e.g. trench_finder.follow_mode=region");
        }
        for (const auto& earlier : c.settings) {
          if (settingKey(earlier) == settingKey(w)) {
            throw ParseError(at + "case '" + c.name + "' sets " + settingKey(w) + " twice; give each key once");
          }
        }
        c.settings.push_back(w);
      }
      if (!c.settings.empty()) {
        // The settings are checked together on the mission, as afm simulate checks its overrides;
        // an override is a setting in a sweep file, and its message says so.
        mission::Mission m = c.mission;
        try {
          mission::applyOverrides(m, c.settings);
        } catch (const UsageError& e) {
          throw ParseError(at + "case '" + c.name + "': " + renderOptions(markedMessage(e), sweepSpelling));
        }
      }
      f.cases.push_back(std::move(c));
    } else if (key == "axis" || key == "range") {
      if (args.empty()) {
        throw ParseError(at + key + " names no mission key; write " +
                         (key == "axis" ? "axis: KEY VALUE …, e.g. axis: trench_finder.cell_size(m) 5 10"
                                        : "range: KEY FROM TO STEP, e.g. range: real_current_east(m/s) 0 0.2 0.05"));
      }
      SweepAxis a;
      a.key = args[0];
      a.line = lineNo;
      if (a.key.find('=') != std::string::npos) {
        throw ParseError(at + key + " '" + a.key +
                         "': the key holds '='; write the key, then its values separated by blanks");
      }
      a.statement = key;
      // One key, whatever unit each axis writes it in: the runs would fly the last one's
      // values only.
      for (const auto& b : f.axes) {
        if (settingKey(b.key) == settingKey(a.key)) {
          throw ParseError(at + key + " '" + a.key + "' is a second axis of " + settingKey(a.key) +
                           " (the first is on line " + std::to_string(b.line) + "); give each key one axis");
        }
      }
      if (key == "axis") {
        if (args.size() < 2) {
          throw ParseError(at + "axis '" + a.key +
                           "' has no values; give one or more after the key, e.g. axis: " + a.key + " 5 10 20");
        }
        a.values.assign(args.begin() + 1, args.end());
      } else {
        if (args.size() != 4) {
          throw ParseError(at + "range '" + a.key + "' needs FROM TO STEP after the key (range: " + a.key +
                           " 0 0.2 0.05), but " + std::to_string(args.size() - 1) + " values are given");
        }
        double v[3];
        const char* names[3] = {"FROM", "TO", "STEP"};
        for (int i = 0; i < 3; ++i) {
          const auto d = parseDouble(args[static_cast<std::size_t>(i) + 1]);
          if (!d || !std::isfinite(*d)) {
            throw ParseError(at + "range '" + a.key + "': " + names[i] + " '" + args[static_cast<std::size_t>(i) + 1] +
                             "' is not a finite number; give FROM TO STEP as numbers");
          }
          v[i] = *d;
        }
        const double from = v[0], to = v[1], step = v[2];
        if (step == 0) {
          throw ParseError(at + "range '" + a.key +
                           "' has a step of 0; give a step other than 0 (negative to count down)");
        }
        const double span = (to - from) / step;
        if (span < -1e-9) {
          throw ParseError(at + "range '" + a.key + "' never reaches " + args[2] + " from " + args[1] +
                           " in steps of " + args[3] + "; give a step of the other sign");
        }
        if (span > static_cast<double>(kMaxRuns)) {
          throw ParseError(at + "range '" + a.key + "' has more than " + std::to_string(kMaxRuns) +
                           " values; give a larger step");
        }
        const auto n = static_cast<std::size_t>(std::floor(span + 1e-9)) + 1;
        // Refused before its values are made: ranges of up to 10^6 values each, many of them,
        // would otherwise hold far more strings than any sweep may fly.
        if (const double c = combinations * static_cast<double>(n); c > static_cast<double>(kMaxRuns)) {
          // c ≤ 10^6 · (10^6 + 1): a whole number a long long holds exactly enough to print.
          throw ParseError(at + "range '" + a.key + "' makes the axes so far " +
                           std::to_string(static_cast<long long>(c)) + " combinations, more than " +
                           std::to_string(kMaxRuns) + " runs; give a larger step or fewer axes");
        }
        for (std::size_t k = 0; k < n; ++k) {
          a.values.push_back(formatDouble(roundDecimals(from + static_cast<double>(k) * step, 10)));
        }
      }
      combinations *= static_cast<double>(a.values.size());
      f.axes.push_back(std::move(a));
    } else if (key == "seeds") {
      const auto n = args.size() == 1 ? parseInteger(args[0]) : std::nullopt;
      if (!n || *n < 1 || *n > static_cast<long long>(kMaxRuns)) {
        throw ParseError(at + "seeds needs one whole number from 1 to " + std::to_string(kMaxRuns) +
                         " (the runs of each combination are seeds 1 … N), e.g. seeds: 20");
      }
      if (seedsGiven) throw ParseError(at + "seeds is given twice; give it once");
      seedsGiven = true;
      f.seeds = static_cast<std::uint64_t>(*n);
    } else if (key == "keep") {
      if (args.empty())
        throw ParseError(at + "keep names no run; give run numbers (the table's run column), e.g. keep: 0 7");
      for (const auto& w : args) {
        const auto n = parseInteger(w);
        if (!n || *n < 0) {
          throw ParseError(at + "keep: '" + w +
                           "' is not a run number; give run numbers from 0 (the table's run column)");
        }
        keepLines.emplace_back(static_cast<std::size_t>(*n), lineNo);
      }
    } else {
      throw ParseError(at + "'" + key + "' is not a sweep key; the keys are " + kKeys);
    }
  }
  if (f.cases.empty()) {
    throw ParseError(source + " names no case; add a line 'case: NAME MISSION.msn TERRAIN.afmtin'");
  }
  // The number of runs, checked without overflow.
  double runs = static_cast<double>(f.cases.size()) * static_cast<double>(f.seeds);
  for (const auto& a : f.axes) runs *= static_cast<double>(a.values.size());
  if (runs > static_cast<double>(kMaxRuns)) {
    throw ParseError(source + " asks for " + formatDouble(runs) + " runs, more than " + std::to_string(kMaxRuns) +
                     "; give fewer values or seeds");
  }
  // An axis's key is checked on each case's mission as a case's setting is, its unit too;
  // its values are checked when each run starts.
  for (const auto& a : f.axes) {
    for (const auto& c : f.cases) {
      try {
        mission::checkOverrideKey(c.mission, a.key);
      } catch (const UsageError& e) {
        throw ParseError(source + ":" + std::to_string(a.line) + ": " + a.statement + " '" + a.key + "' on case '" +
                         c.name + "': " + renderOptions(markedMessage(e), sweepSpelling));
      }
    }
  }
  for (const auto& c : f.cases) {
    for (const auto& set : c.settings) {
      for (const auto& a : f.axes) {
        if (settingKey(a.key) == settingKey(set)) {
          throw ParseError(source + ":" + std::to_string(c.line) + ": case '" + c.name + "' sets " + settingKey(set) +
                           ", which is the axis on line " + std::to_string(a.line) +
                           "; give the key as a case's setting or as an axis, not both");
        }
      }
    }
  }
  for (const auto& [run, line] : keepLines) {
    if (run >= f.runs()) {
      throw ParseError(source + ":" + std::to_string(line) + ": keep: run " + std::to_string(run) +
                       " does not exist; the sweep's runs are 0 to " + std::to_string(f.runs() - 1));
    }
    f.keep.insert(run);
  }
  return f;
}

SweepFile loadSweepFile(const fs::path& path) {
  return parseSweepFile(readTextFile(path), path.string(), path.parent_path());
}

std::vector<SweepRun> expandSweep(const SweepFile& f) {
  std::vector<SweepRun> runs;
  runs.reserve(f.runs());
  const std::size_t perCase = f.combinationsPerCase();
  std::size_t combination = 0;
  for (std::size_t c = 0; c < f.cases.size(); ++c) {
    for (std::size_t k = 0; k < perCase; ++k, ++combination) {
      // The k-th combination, the last axis changing fastest.
      std::vector<std::string> values(f.axes.size());
      std::size_t rest = k;
      for (std::size_t a = f.axes.size(); a-- > 0;) {
        values[a] = f.axes[a].values[rest % f.axes[a].values.size()];
        rest /= f.axes[a].values.size();
      }
      std::vector<std::string> overrides = f.cases[c].settings;
      for (std::size_t a = 0; a < f.axes.size(); ++a) overrides.push_back(f.axes[a].key + "=" + values[a]);
      for (std::uint64_t s = 1; s <= f.seeds; ++s) {
        SweepRun r;
        r.index = runs.size();
        r.combination = combination;
        r.caseIndex = c;
        r.values = values;
        r.overrides = overrides;
        r.seed = s;
        runs.push_back(std::move(r));
      }
    }
  }
  return runs;
}

std::string sweepFingerprint(const SweepFile& f) {
  std::string text = "afm sweep 1\n";
  for (const auto& c : f.cases) {
    // A case without settings adds nothing, so the journals of earlier sweeps still resume.
    text += "case " + c.name + " " + c.missionHash + " " + c.terrainHash;
    for (const auto& set : c.settings) text += " " + set;
    text += "\n";
  }
  for (const auto& a : f.axes) {
    text += "axis " + a.key;
    for (const auto& v : a.values) text += " " + v;
    text += "\n";
  }
  text += "seeds " + std::to_string(f.seeds) + "\n";
  return hashText(text);
}

}  // namespace afm::sweep
