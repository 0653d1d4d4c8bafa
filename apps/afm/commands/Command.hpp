#pragma once
// One subcommand of afm: declares its options on a CLI11 sub-app, then calls one library function.
// What every command shares lives here: the --json report, output paths whose parent
// directories are created, warnings that --quiet silences, afm's own option checks, the
// one shape of a CRS in a report, and the spelling of the options a library message names.

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace afm::geo {
class Crs;
}

namespace afm::cli {

class Command {
 public:
  virtual ~Command() = default;
  [[nodiscard]] virtual const char* name() const = 0;
  [[nodiscard]] virtual const char* description() const = 0;
  //! Declares options and positional arguments.
  virtual void setup(CLI::App& app) = 0;
  //! Runs after parsing; returns the exit code (errors are thrown as afm::Error).
  virtual int run() = 0;

  //! Creates the missing parent directories of every output given on the command line
  //! (files and run directories alike), as `mkdir -p` would. Called before run().
  void createOutputParents() const;
  //! Refuses, before run() does any work, an output that cannot be written or would destroy
  //! an input: one that is also an input of the command, or a file of a run directory given
  //! as input; two outputs at one path; a --json FILE that is a directory; and an output in a
  //! directory afm cannot write in (so the main output is not written when the report cannot be).
  void checkOutputs() const;
  //! Whether --quiet was given: no progress bar, no warnings (errors are still printed).
  static void setQuiet(bool quiet) noexcept;
  [[nodiscard]] static bool quiet() noexcept;

  //! The sub-app setup() declared the options on, whose flags render() spells.
  void attach(const CLI::App& app) { app_ = &app; }
  //! `text` (a library's message, warning or report string) with each option the library
  //! names by its key (afm::option) spelt as this command's flag: "band" as --band,
  //! "source_srs" as --s-srs, "target_srs" as --t-srs, "override" as --set. A key the command
  //! has no flag for stays as the library wrote it.
  [[nodiscard]] std::string render(std::string_view text) const;

 protected:
  //! Adds --json FILE to the command.
  CLI::Option* addJsonOption(CLI::App& app);
  //! Adds an output option (e.g. "-o,--output") whose parent directories are created.
  CLI::Option* addOutputOption(CLI::App& app, const std::string& flags, std::string& path, const std::string& help);
  //! Prints the report on stdout, or writes it to the --json file atomically. Adds
  //! afm_version and rounds every length and distance (a key ending in _m) to the millimetre.
  void emit(nlohmann::json report) const;
  //! Prints "afm NAME: warning: MESSAGE" on stderr unless --quiet.
  void warn(const std::string& message) const;
  [[nodiscard]] const std::string& jsonPath() const { return jsonPath_; }
  //! Sets the --json path (for a deprecated alias of --json).
  void setJsonPath(const std::string& path) { jsonPath_ = path; }

 private:
  std::string jsonPath_;
  std::vector<const std::string*> outputs_;
  std::vector<const CLI::Option*> outputOptions_;
  const CLI::App* app_ = nullptr;
};

//! The one shape of a CRS in every report: {"name", "code" (when it has one), "wkt"}; null
//! when there is none.
nlohmann::json crsReport(const geo::Crs& crs);

//! afm's option checks, with messages naming the value and what is accepted (the option's
//! name is put in front by main.cpp): a number, a number greater than 0, at least 0, or
//! within [lo, hi]. numberCheck with `nonNegative` refuses a negative whole number (an
//! unsigned option, which would otherwise take -1 as 2^64 − 1).
CLI::Validator numberCheck(bool integer, bool nonNegative = false);
CLI::Validator positiveCheck();
CLI::Validator nonNegativeCheck();
CLI::Validator rangeCheck(double lo, double hi);
CLI::Validator oneOfCheck(std::vector<std::string> choices);

//! Adds afm's number check to every option of `app` that takes numbers (CLI11's FLOAT, INT,
//! UINT types), so a value such as "x" is refused in afm's words, not the parser's.
void addNumberChecks(CLI::App& app);

}  // namespace afm::cli
