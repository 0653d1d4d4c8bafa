// Fuzzes the run-directory reader (afm::io::openRunDirectory, RunDirectory::track and
// RunDirectory::cells). The input is three files one after another, separated by a line
// "%%": summary.json, track.csv and cells.csv (a missing part is a missing file). They are
// written into a folder in the temporary directory, which is then opened as a run.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>

#include "FuzzScratch.hpp"
#include "afm/core/Error.hpp"
#include "afm/io/RunDirectory.hpp"

namespace {

const std::filesystem::path& folder() {
  return afm::fuzz::scratchDir("fuzz_rundir");
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string_view rest(reinterpret_cast<const char*>(data), size);
  const char* names[] = {"summary.json", "track.csv", "cells.csv"};
  for (const char* name : names) {
    const auto path = folder() / name;
    std::filesystem::remove(path);
    if (rest.data() == nullptr) continue;
    const auto sep = rest.find("\n%%\n");
    const std::string_view part = rest.substr(0, sep);
    std::ofstream(path, std::ios::binary).write(part.data(), static_cast<std::streamsize>(part.size()));
    rest = sep == std::string_view::npos ? std::string_view() : rest.substr(sep + 4);
  }
  try {
    const auto run = afm::io::openRunDirectory(folder());
    try {
      const auto track = run.track();
      if (track.numbers("t").size() != track.rows() || track.text("state").size() != track.rows()) __builtin_trap();
    } catch (const afm::Error&) {
    }
    (void)run.cells();
  } catch (const afm::Error&) {
  }
  return 0;
}
