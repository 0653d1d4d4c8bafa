// afm: one binary, one command class per subcommand, one place where errors become exit codes.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <clocale>
#include <iostream>
#include <memory>
#include <vector>

#include "afm/core/Error.hpp"
#include "afm/core/Version.hpp"
#include "commands/ContourCommand.hpp"
#include "commands/ContourCompareCommand.hpp"
#include "commands/ExportGeoTiffCommand.hpp"
#include "commands/ExportVectorCommand.hpp"
#include "commands/ImportCommand.hpp"
#include "commands/InfoCommand.hpp"
#include "commands/MetricsCommand.hpp"
#include "commands/PlotCommand.hpp"
#include "commands/SimulateCommand.hpp"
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
  commands.push_back(std::make_unique<afm::cli::ExportGeoTiffCommand>());
  commands.push_back(std::make_unique<afm::cli::ExportVectorCommand>());
  commands.push_back(std::make_unique<afm::cli::PlotCommand>());
  commands.push_back(std::make_unique<afm::cli::SynthCommand>());
  return commands;
}

}  // namespace

int main(int argc, char** argv) {
  // Honour the user's locale for messages; afm parses and prints numbers with '.' regardless.
  std::setlocale(LC_ALL, "");
  std::setlocale(LC_NUMERIC, "C");

  CLI::App app{"afm: adaptive feature mapping for autonomous underwater vehicles", "afm"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("afm ") + afm::version());
  bool debug = false;
  app.add_flag("--debug", debug, "Let errors escape for a stack trace");
  auto commands = makeCommands();
  std::vector<std::pair<CLI::App*, afm::cli::Command*>> subs;
  for (auto& c : commands) {
    CLI::App* sub = app.add_subcommand(c->name(), c->description());
    c->setup(*sub);
    subs.emplace_back(sub, c.get());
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
    bool inCommand = false;
    for (auto& [sub, cmd] : subs) {
      if (sub->parsed()) {
        where += std::string(" ") + cmd->name();
        inCommand = true;
      }
    }
    std::string what = e.what();
    if (!inCommand) {
      // "afm frobnicate": CLI11 says only that a subcommand is required; name the stranger.
      for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg.empty() || arg.front() == '-') continue;
        std::string names;
        bool known = false;
        for (auto& c : commands) {
          names += (names.empty() ? "" : ", ") + std::string(c->name());
          known = known || arg == c->name();
        }
        if (!known) what = "unknown command '" + arg + "'; the commands are: " + names;
        break;
      }
    }
    std::replace(what.begin(), what.end(), '\n', ' ');
    std::cerr << where << ": error: " << what << "; run '" << where << " --help' for the options\n";
    return static_cast<int>(afm::ExitCode::Usage);
  }

  for (auto& [sub, cmd] : subs) {
    if (!sub->parsed()) continue;
    const std::string where = std::string("afm ") + cmd->name();
    if (debug) return cmd->run();
    try {
      return cmd->run();
    } catch (const afm::Error& e) {
      std::cerr << where << ": error: " << e.what() << "\n";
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
