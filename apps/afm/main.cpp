// afm: one binary, one command class per subcommand, one place where errors become exit codes.
#include <cxxabi.h>
#include <execinfo.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cctype>
#include <clocale>
#include <cstdlib>
#include <exception>
#include <iostream>
#include <map>
#include <memory>
#include <sstream>
#include <string>
#include <typeinfo>
#include <vector>

#include "afm/core/Error.hpp"
#include "afm/core/Version.hpp"
#include "commands/ContourCommand.hpp"
#include "commands/ContourCompareCommand.hpp"
#include "commands/CorrectNavCommand.hpp"
#include "commands/ExportGeoTiffCommand.hpp"
#include "commands/ExportVectorCommand.hpp"
#include "commands/ImportCommand.hpp"
#include "commands/ImportLogCommand.hpp"
#include "commands/InfoCommand.hpp"
#include "commands/MetricsCommand.hpp"
#include "commands/PlotCommand.hpp"
#include "commands/SimulateCommand.hpp"
#include "commands/SweepCommand.hpp"
#include "commands/SynthCommand.hpp"

namespace {

//! The dispatch table: every subcommand of afm, in the order `afm --help` lists them.
std::vector<std::unique_ptr<afm::cli::Command>> makeCommands() {
  std::vector<std::unique_ptr<afm::cli::Command>> commands;
  commands.push_back(std::make_unique<afm::cli::ImportCommand>());
  commands.push_back(std::make_unique<afm::cli::InfoCommand>());
  commands.push_back(std::make_unique<afm::cli::SimulateCommand>());
  commands.push_back(std::make_unique<afm::cli::MetricsCommand>());
  commands.push_back(std::make_unique<afm::cli::ContourCommand>());
  commands.push_back(std::make_unique<afm::cli::ContourCompareCommand>());
  commands.push_back(std::make_unique<afm::cli::CorrectNavCommand>());
  commands.push_back(std::make_unique<afm::cli::ImportLogCommand>());
  commands.push_back(std::make_unique<afm::cli::ExportLogCommand>());
  commands.push_back(std::make_unique<afm::cli::ExportGeoTiffCommand>());
  commands.push_back(std::make_unique<afm::cli::ExportVectorCommand>());
  commands.push_back(std::make_unique<afm::cli::PlotCommand>());
  commands.push_back(std::make_unique<afm::cli::SynthCommand>());
  commands.push_back(std::make_unique<afm::cli::SweepCommand>());
  return commands;
}

//! One example per command, shown at the end of `afm COMMAND --help`.
const std::map<std::string, std::string>& examples() {
  static const std::map<std::string, std::string> kExamples = {
      {"import", "afm import data/synthetic/charles_basin.xyz -o basin.afmtin"},
      {"info", "afm info basin.afmtin"},
      {"simulate", "afm simulate examples/thesis_appendix_a.msn --terrain basin.afmtin -o runs/appendix_a"},
      {"metrics", "afm metrics runs/appendix_a --truth basin.afmtin --baseline runs/lawnmower"},
      {"contour", "afm contour basin.afmtin --levels 6,7 -o isobaths.gpkg"},
      {"contour-compare", "afm contour-compare mapped.gpkg --truth basin.afmtin --level 7 --json compare.json"},
      {"correct-nav", "afm correct-nav runs/tf_combined -o runs/tf_combined_corrected --json correction.json"},
      {"import-log", "afm import-log vehicle_log.csv --crs EPSG:4326 --level 5 -o runs/from_log"},
      {"export-log", "afm export-log runs/appendix_a -o appendix_a_log.csv"},
      {"export-geotiff", "afm export-geotiff runs/appendix_a --layer feature -o feature.tif"},
      {"export-vector", "afm export-vector runs/appendix_a -o appendix_a.gpkg"},
      {"plot", "afm plot runs/appendix_a --truth basin.afmtin -o appendix_a.png"},
      {"synth", "afm synth -o soundings.xyz --seed 7"},
      {"sweep", "afm sweep examples/chapter4.sweep -o sweeps/chapter4 -j 2"},
  };
  return kExamples;
}

// --debug: the command whose error is being traced, for the first line of the trace, and
// the one that spells the options its message names.
std::string debugWhere = "afm";  // NOLINT(cert-err58-cpp): "afm" is in the small-string buffer, nothing is allocated
const afm::cli::Command* debugCommand = nullptr;

std::string demangle(const char* mangled) {
  int status = 0;
  char* s = abi::__cxa_demangle(mangled, nullptr, nullptr, &status);
  std::string out = status == 0 && s != nullptr ? s : mangled;
  std::free(s);
  return out;
}

//! `afm --debug`: an error escapes the command and ends here, at the point where it was
//! thrown, with the stack still in place. Prints the error, its type and the stack, and
//! exits with the error's code.
[[noreturn]] void debugTerminate() {
  void* frames[64];
  const int n = ::backtrace(frames, 64);
  std::string type = "an unknown exception";
  std::string what;
  int code = static_cast<int>(afm::ExitCode::Internal);
  if (auto ep = std::current_exception()) {
    try {
      std::rethrow_exception(ep);
    } catch (const afm::Error& e) {
      type = demangle(typeid(e).name());
      what = debugCommand != nullptr ? debugCommand->render(e.marked()) : e.what();
      code = static_cast<int>(e.code());
    } catch (const std::exception& e) {
      type = demangle(typeid(e).name());
      what = e.what();
    } catch (...) {
    }
  }
  std::cerr << debugWhere << ": error (" << type << ", exit " << code << "): " << what << "\n";
  std::cerr << "stack trace, innermost first:\n";
  char** symbols = ::backtrace_symbols(frames, n);
  for (int i = 0; i < n; ++i) {
    std::string line = symbols != nullptr ? symbols[i] : "?";
    // "binary(mangled+0x1f) [0x...]": demangle the function's name.
    const auto open = line.find('(');
    const auto plus = line.find('+', open == std::string::npos ? 0 : open);
    if (open != std::string::npos && plus != std::string::npos && plus > open + 1) {
      line = line.substr(0, open + 1) + demangle(line.substr(open + 1, plus - open - 1).c_str()) + line.substr(plus);
    }
    std::cerr << "  #" << i << " " << line << "\n";
  }
  std::free(symbols);
  std::cerr << std::flush;
  std::_Exit(code);
}

//! CLI11's messages in afm's words: "--interval: is '0', but …" (from afm's checks) becomes
//! "--interval is '0', but …"; "--levels: 1 required FLOAT missing" becomes "--levels needs a
//! value (a number)"; "The following argument was not expected: --bogus" becomes "unknown
//! option '--bogus'" (or "unexpected argument 'x'" for a word that is not an option).
std::string optionMessage(const CLI::ParseError& e) {
  std::string what = e.what();
  const auto colon = what.find(": is '");
  if (colon != std::string::npos) what.erase(colon, 1);
  // Parsed by hand, not with std::regex: GCC 12 warns of std::regex's own internals
  // (-Wmaybe-uninitialized) in the sanitizer build.
  if (const auto sep = what.find(": "); sep != std::string::npos && what.ends_with(" missing")) {
    std::istringstream rest(what.substr(sep + 2));
    std::string count, required, type, missing;
    if (rest >> count >> required >> type >> missing && required == "required" && missing == "missing" &&
        std::all_of(count.begin(), count.end(), [](unsigned char c) { return std::isdigit(c) != 0; })) {
      const std::string kind = type == "FLOAT"                     ? " (a number)"
                               : (type == "INT" || type == "UINT") ? " (a whole number)"
                                                                   : "";
      return what.substr(0, sep) + " needs a value" + kind;
    }
  }
  std::string listed;
  for (const char* prefix :
       {"The following argument was not expected: ", "The following arguments were not expected: "}) {
    if (what.starts_with(prefix)) listed = what.substr(std::string(prefix).size());
  }
  if (!listed.empty()) {
    std::istringstream words(listed);
    std::vector<std::string> options, others;
    for (std::string w; words >> w;) (w.front() == '-' ? options : others).push_back("'" + w + "'");
    // CLI11 lists them last first.
    std::reverse(options.begin(), options.end());
    std::reverse(others.begin(), others.end());
    auto join = [](const std::vector<std::string>& v) {
      std::string out;
      for (const auto& w : v) out += (out.empty() ? "" : ", ") + w;
      return out;
    };
    std::string out;
    if (!options.empty()) out = (options.size() == 1 ? "unknown option " : "unknown options ") + join(options);
    if (!others.empty()) {
      out += (out.empty() ? "" : "; ") +
             std::string(others.size() == 1 ? "unexpected argument " : "unexpected arguments ") + join(others);
    }
    return out;
  }
  return what;
}

}  // namespace

int main(int argc, char** argv) {
  // Honour the user's locale for messages; afm parses and prints numbers with '.' regardless.
  std::setlocale(LC_ALL, "");
  std::setlocale(LC_NUMERIC, "C");

  CLI::App app{"afm: adaptive feature mapping for autonomous underwater vehicles", "afm"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("afm ") + afm::version());
  app.option_defaults()->always_capture_default();
  bool debug = false;
  bool quiet = false;
  app.add_flag("--debug", debug, "On an error, print its type and a stack trace (for a bug report)");
  app.add_flag("--quiet", quiet, "No progress bar and no warnings (errors are still printed)");
  auto commands = makeCommands();
  std::vector<std::pair<CLI::App*, afm::cli::Command*>> subs;
  std::string names;
  for (auto& c : commands) {
    CLI::App* sub = app.add_subcommand(c->name(), c->description());
    c->setup(*sub);
    c->attach(*sub);
    afm::cli::addNumberChecks(*sub);
    const auto ex = examples().find(c->name());
    if (ex != examples().end()) sub->footer("Example:\n  " + ex->second + "\n");
    subs.emplace_back(sub, c.get());
    names += (names.empty() ? "" : ", ") + std::string(c->name());
  }

  // The first word that is not an option names the command: an unknown one is an error even
  // with --help, which would otherwise print the main help as if all were well.
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.empty() || arg.front() == '-') continue;
    const bool known = std::any_of(commands.begin(), commands.end(), [&](const auto& c) { return arg == c->name(); });
    if (!known) {
      std::cerr << "afm: error: unknown command '" << arg << "'; the commands are: " << names
                << "; run 'afm --help' for the options\n";
      return static_cast<int>(afm::ExitCode::Usage);
    }
    break;
  }

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // One line on stderr, as for every other error (docs/errors.md).
    std::string where = "afm";
    for (auto& [sub, cmd] : subs) {
      if (sub->parsed()) where += std::string(" ") + cmd->name();
    }
    std::string what = optionMessage(e);
    if (where == "afm" && dynamic_cast<const CLI::RequiredError*>(&e) != nullptr && app.get_subcommands().empty()) {
      what = "no command given; the commands are: " + names;
    }
    std::replace(what.begin(), what.end(), '\n', ' ');
    std::cerr << where << ": error: " << what << "; run '" << where << " --help' for the options\n";
    return static_cast<int>(afm::ExitCode::Usage);
  }

  if (quiet) {
    afm::cli::Command::setQuiet(true);
    ::setenv("AFM_NO_PROGRESS", "1", 1);
  }
  for (auto& [sub, cmd] : subs) {
    if (!sub->parsed()) continue;
    const std::string where = std::string("afm ") + cmd->name();
    if (debug) {
      debugWhere = where;
      debugCommand = cmd;
      std::set_terminate(debugTerminate);
      cmd->createOutputParents();
      cmd->checkOutputs();
      return cmd->run();
    }
    try {
      cmd->createOutputParents();
      cmd->checkOutputs();
      return cmd->run();
    } catch (const afm::Error& e) {
      // The library names options by their keys; the command spells them as its flags.
      std::cerr << where << ": error: " << cmd->render(e.marked()) << "\n";
      return static_cast<int>(e.code());
    } catch (const std::bad_alloc&) {
      std::cerr << where << ": error: out of memory\n";
      return static_cast<int>(afm::ExitCode::Internal);
    } catch (const std::exception& e) {
      std::cerr << where << ": internal error: " << e.what() << "; please report this as a bug\n";
      return static_cast<int>(afm::ExitCode::Internal);
    }
  }
  return static_cast<int>(afm::ExitCode::Usage);
}
