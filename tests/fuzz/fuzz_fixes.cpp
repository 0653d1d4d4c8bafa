// Fuzzes the CSV table reader (afm::io::readCsvTable) as `afm correct-nav --fixes` calls it:
// `kind` read as text; t, north, east and sigma_m required. The bytes go through a file in
// the temporary directory because the reader reads a path. A table that reads has the
// required columns and as many values in each column as it has rows.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "FuzzScratch.hpp"
#include "afm/core/Error.hpp"
#include "afm/io/RunDirectory.hpp"

namespace {

const std::filesystem::path& scratch() {
  static const std::filesystem::path p = afm::fuzz::scratchDir("fuzz_fixes") / "fixes.csv";
  return p;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  {
    std::ofstream f(scratch(), std::ios::binary | std::ios::trunc);
    f.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    const auto t = afm::io::readCsvTable(scratch(), {"kind"}, {"t", "north", "east", "sigma_m"});
    for (const auto& c : t.columns()) {
      const std::size_t n = c == "kind" ? t.text(c).size() : t.numbers(c).size();
      if (n != t.rows()) __builtin_trap();
    }
    for (const char* c : {"t", "north", "east", "sigma_m"}) {
      if (t.numbers(c).size() != t.rows()) __builtin_trap();
    }
  } catch (const afm::Error&) {
  }
  return 0;
}
