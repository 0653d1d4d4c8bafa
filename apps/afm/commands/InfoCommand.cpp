#include "InfoCommand.hpp"

#include "afm/terrain/TinFile.hpp"
#include "afm/terrain/TinReport.hpp"

namespace afm::cli {

void InfoCommand::setup(CLI::App& app) {
  app.add_option("input", input_, "The TIN file (.afmtin)")->required();
  addJsonOption(app);
}

int InfoCommand::run() {
  const auto tin = terrain::readTin(input_);
  emit(terrain::describeTin(tin, input_));
  return 0;
}

}  // namespace afm::cli
