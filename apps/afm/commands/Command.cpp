#include "Command.hpp"

#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <limits>
#include <set>

#include "afm/core/AtomicFile.hpp"
#include "afm/core/Error.hpp"
#include "afm/core/Numbers.hpp"
#include "afm/core/Option.hpp"
#include "afm/core/ReportRounding.hpp"
#include "afm/core/Version.hpp"
#include "afm/geo/Crs.hpp"
#include "afm/geo/CrsJson.hpp"

namespace afm::cli {
namespace {

bool quietFlag = false;

std::string inQuotes(const std::string& v) {
  return "'" + v + "'";
}

//! The flag of the option the library calls `key`: --KEY with '-' for '_', but for the
//! options whose flags are the short names GDAL's tools use, and --set for an override.
std::string flagOf(std::string_view key) {
  if (key == "source_srs") return "--s-srs";
  if (key == "target_srs") return "--t-srs";
  if (key == "override") return "--set";
  std::string flag = "--" + std::string(key);
  std::replace(flag.begin(), flag.end(), '_', '-');
  return flag;
}

//! Every string of `j`, rendered by `command`.
void renderStrings(nlohmann::json& j, const Command& command) {
  if (j.is_string()) {
    const auto& s = j.get_ref<const std::string&>();
    if (s.find(kOptionOpen) != std::string::npos) j = command.render(s);
  } else if (j.is_structured()) {
    for (auto& v : j) renderStrings(v, command);
  }
}

}  // namespace

void Command::setQuiet(bool quiet) noexcept {
  quietFlag = quiet;
}

bool Command::quiet() noexcept {
  return quietFlag;
}

CLI::Option* Command::addJsonOption(CLI::App& app) {
  outputs_.push_back(&jsonPath_);
  CLI::Option* o = app.add_option("--json", jsonPath_, "Write the JSON report to FILE instead of standard output")
                       ->type_name("FILE");
  outputOptions_.push_back(o);
  return o;
}

CLI::Option* Command::addOutputOption(CLI::App& app, const std::string& flags, std::string& path,
                                      const std::string& help) {
  outputs_.push_back(&path);
  CLI::Option* o = app.add_option(flags, path, help);
  outputOptions_.push_back(o);
  return o;
}

namespace {

//! Whether `a` and `b` name one file or directory (both existing), or the same path.
bool samePath(const std::filesystem::path& a, const std::filesystem::path& b) {
  std::error_code ec;
  if (std::filesystem::exists(a, ec) && std::filesystem::exists(b, ec)) return std::filesystem::equivalent(a, b, ec);
  return std::filesystem::weakly_canonical(a, ec) == std::filesystem::weakly_canonical(b, ec);
}

//! The files a run directory is made of (docs/formats.md), which no output may replace.
bool isRunFile(const std::filesystem::path& name) {
  static const std::set<std::string> kRunFiles = {"summary.json", "mission.msn",  "track.csv",
                                                  "pings.csv",    "cells.csv",    "hits.csv",
                                                  "fixes.csv",    "events.jsonl", "maps"};
  return kRunFiles.count(name.string()) != 0;
}

}  // namespace

void Command::checkOutputs() const {
  namespace fs = std::filesystem;
  if (app_ == nullptr) return;
  std::vector<std::pair<std::string, std::string>> inputs;  // (how the input is named, its value)
  for (const CLI::Option* opt : app_->get_options()) {
    if (std::find(outputOptions_.begin(), outputOptions_.end(), opt) != outputOptions_.end()) continue;
    const bool positional = opt->get_lnames().empty() && opt->get_snames().empty();
    for (const std::string& v : opt->results()) {
      inputs.emplace_back(positional ? "the input" : "the " + opt->get_name() + " input", v);
    }
  }
  for (std::size_t i = 0; i < outputs_.size(); ++i) {
    const std::string& out = *outputs_[i];
    if (out.empty()) continue;
    const fs::path op(out);
    for (std::size_t j = i + 1; j < outputs_.size(); ++j) {
      if (!outputs_[j]->empty() && samePath(op, *outputs_[j])) {
        throw UsageError("the output '" + out +
                         "' is given twice, and the second would replace the first; give each output its own path");
      }
    }
    std::error_code ec;
    for (const auto& [what, value] : inputs) {
      const fs::path ip(value);
      if (!fs::exists(ip, ec)) continue;
      if (samePath(op, ip)) {
        throw UsageError("the output '" + out + "' is " + what + " '" + value +
                         "' itself, which writing it would replace; give the output a new path");
      }
      const fs::path parent = op.parent_path().empty() ? fs::path(".") : op.parent_path();
      if (fs::is_directory(ip, ec) && fs::exists(ip / "summary.json", ec) && samePath(parent, ip) &&
          isRunFile(op.filename())) {
        throw UsageError("the output '" + out + "' is the file " + op.filename().string() + " of the run directory '" +
                         value + "', " + what + ", which writing it would replace; give the output a new path");
      }
    }
    if (outputs_[i] == &jsonPath_ && fs::is_directory(op, ec)) {
      throw IoError("'" + out + "' is a directory; give --json a file to write the report to");
    }
    // An output afm could not write would fail only after the work, and perhaps after
    // another output was written: the directory it goes in is tried first.
    if (fs::is_directory(op, ec)) continue;  // a directory written into (a sweep's), or replaced whole
    const fs::path dir = op.parent_path().empty() ? fs::path(".") : op.parent_path();
    std::string probe = (dir / ".afm-probe-XXXXXX").string();
    const int fd = ::mkstemp(probe.data());
    if (fd < 0) {
      throw IoError("cannot write in the directory '" + dir.string() + "' for '" + out + "': " + std::strerror(errno));
    }
    ::close(fd);
    fs::remove(probe, ec);
  }
}

void Command::createOutputParents() const {
  namespace fs = std::filesystem;
  for (const std::string* out : outputs_) {
    if (out->empty()) continue;
    const fs::path parent = fs::path(*out).parent_path();
    if (parent.empty()) continue;
    std::error_code ec;
    if (fs::is_directory(parent, ec)) continue;
    fs::create_directories(parent, ec);
    if (ec || !fs::is_directory(parent)) {
      throw IoError("cannot create the directory '" + parent.string() + "' for '" + *out +
                    "': " + (ec ? ec.message() : std::string("a file of that name is in the way")));
    }
  }
}

std::string Command::render(std::string_view text) const {
  return renderOptions(text, [this](std::string_view key) -> std::optional<std::string> {
    std::string flag = flagOf(key);
    if (app_ == nullptr || app_->get_option_no_throw(flag) == nullptr) return std::nullopt;
    return flag;
  });
}

void Command::emit(nlohmann::json report) const {
  renderStrings(report, *this);
  if (report.is_object()) report["afm_version"] = afm::version();
  roundLengths(report);
  const std::string text = report.dump(2) + "\n";
  if (jsonPath_.empty()) {
    std::cout << text << std::flush;
  } else {
    writeFileAtomically(jsonPath_, text);
  }
}

void Command::warn(const std::string& message) const {
  if (!quietFlag) std::cerr << "afm " << name() << ": warning: " << render(message) << "\n";
}

nlohmann::json crsReport(const geo::Crs& crs) {
  return geo::crsJson(crs);
}

CLI::Validator numberCheck(bool integer, bool nonNegative) {
  return CLI::Validator(
      [integer, nonNegative](std::string& v) -> std::string {
        if (integer) {
          const auto n = parseInteger(v);
          if (!n) return "is " + inQuotes(v) + ", but should be a whole number" + (nonNegative ? " of at least 0" : "");
          // An unsigned option would take -1 as 2^64 − 1.
          if (nonNegative && *n < 0) return "is " + inQuotes(v) + ", but should be a whole number of at least 0";
          return "";
        }
        const auto d = parseDouble(v);
        if (!d || !std::isfinite(*d)) return "is " + inQuotes(v) + ", but should be a number";
        return "";
      },
      "", "afm number");
}

CLI::Validator positiveCheck() {
  return CLI::Validator(
      [](std::string& v) -> std::string {
        const auto d = parseDouble(v);
        if (!d || !std::isfinite(*d) || !(*d > 0))
          return "is " + inQuotes(v) + ", but should be a number greater than 0";
        return "";
      },
      "> 0", "afm positive");
}

CLI::Validator nonNegativeCheck() {
  return CLI::Validator(
      [](std::string& v) -> std::string {
        const auto d = parseDouble(v);
        if (!d || !std::isfinite(*d) || !(*d >= 0))
          return "is " + inQuotes(v) + ", but should be a number of at least 0";
        return "";
      },
      ">= 0", "afm non-negative");
}

CLI::Validator rangeCheck(double lo, double hi) {
  const std::string span = formatDouble(lo) + " to " + formatDouble(hi);
  return CLI::Validator(
      [lo, hi, span](std::string& v) -> std::string {
        const auto d = parseDouble(v);
        if (!d || !(*d >= lo && *d <= hi)) return "is " + inQuotes(v) + ", but should be a number from " + span;
        return "";
      },
      span, "afm range");
}

CLI::Validator oneOfCheck(std::vector<std::string> choices) {
  std::string list;
  for (std::size_t i = 0; i < choices.size(); ++i) {
    list += (i == 0 ? "" : (i + 1 == choices.size() ? " or " : ", ")) + choices[i];
  }
  return CLI::Validator(
      [choices, list](std::string& v) -> std::string {
        for (const auto& c : choices) {
          if (v == c) return "";
        }
        return "is " + inQuotes(v) + ", but should be one of " + list;
      },
      list, "afm choice");
}

void addNumberChecks(CLI::App& app) {
  for (CLI::Option* opt : app.get_options()) {
    const std::string type = opt->get_type_name();
    const bool isFloat = type.rfind("FLOAT", 0) == 0;
    const bool isUnsigned = type.rfind("UINT", 0) == 0;
    const bool isInt = type.rfind("INT", 0) == 0 || isUnsigned;
    if (isFloat || isInt) opt->check(numberCheck(isInt, isUnsigned));
    // An empty list or a 0 meaning "not given" is no default worth showing in --help.
    if (opt->get_default_str() == "[]") opt->default_str("");
  }
}

}  // namespace afm::cli
