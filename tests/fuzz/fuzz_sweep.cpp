// Fuzzes the sweep file reader (afm::sweep::parseSweepFile). The input is the text of a sweep
// file read against a folder in the temporary directory that holds a mission, m.msn, and a
// terrain, t.afmtin, so that `case:` lines naming them are reached and the mission is loaded;
// other names are missing files. A file that reads expands to as many runs as it says, each
// with one override per axis, and the keep list names runs it has.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "FuzzScratch.hpp"
#include "afm/core/Error.hpp"
#include "afm/sweep/SweepFile.hpp"

namespace {

const std::filesystem::path& folder() {
  static const std::filesystem::path dir = [] {
    const auto& d = afm::fuzz::scratchDir("fuzz_sweep");
    std::ofstream(d / "m.msn") << "behavior: mission_timer 1\nb_arg: time(s) 60\nbehavior: setpoint 2\n"
                                  "b_arg: heading(deg) 0\nb_arg: depth(m) 1.5\nb_arg: speed(m/s) 1\n";
    std::ofstream(d / "t.afmtin") << "not read by the sweep file reader, only hashed";
    return d;
  }();
  return dir;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const auto file = afm::sweep::parseSweepFile(text, "fuzz.sweep", folder());
    // Expanding is bounded by the reader's cap on runs; keep the fuzzer's inputs small.
    if (file.runs() > 100000) return 0;
    const auto runs = afm::sweep::expandSweep(file);
    if (runs.size() != file.runs()) __builtin_trap();
    for (const auto& r : runs) {
      if (r.caseIndex >= file.cases.size()) __builtin_trap();
      if (r.overrides.size() != file.cases[r.caseIndex].settings.size() + file.axes.size()) __builtin_trap();
    }
    for (const auto k : file.keep) {
      if (k >= runs.size()) __builtin_trap();
    }
    (void)afm::sweep::sweepFingerprint(file);
  } catch (const afm::Error&) {
  }
  return 0;
}
