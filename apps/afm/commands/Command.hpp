#pragma once
// One subcommand of afm: declares its options on a CLI11 sub-app, then calls one library function.

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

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

 protected:
  //! Adds --json FILE to the command.
  void addJsonOption(CLI::App& app);
  //! Prints the report on stdout, or writes it to the --json file atomically.
  void emit(const nlohmann::json& report) const;

 private:
  std::string jsonPath_;
};

}  // namespace afm::cli
