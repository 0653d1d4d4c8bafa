#include "Command.hpp"

#include <iostream>

#include "afm/core/AtomicFile.hpp"

namespace afm::cli {

void Command::addJsonOption(CLI::App& app) {
  app.add_option("--json", jsonPath_, "Write the JSON report to FILE instead of standard output");
}

void Command::emit(const nlohmann::json& report) const {
  const std::string text = report.dump(2) + "\n";
  if (jsonPath_.empty()) {
    std::cout << text << std::flush;
  } else {
    writeFileAtomically(jsonPath_, text);
  }
}

}  // namespace afm::cli
