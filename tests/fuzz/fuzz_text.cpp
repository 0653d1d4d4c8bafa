// Fuzzes the XYZ/CSV soundings reader (afm::terrain::parseTextPoints). The first byte picks
// the reader's options (skip bad lines, z positive up, a --columns choice) so that those
// paths are fuzzed too; the rest is the file's text. afm::Error is the expected answer to
// bad input; anything else (a crash, a sanitizer report, another exception) is a finding.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "afm/core/Error.hpp"
#include "afm/terrain/Import.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::uint8_t flags = data[0];
  afm::terrain::ImportOptions options;
  options.skipBadLines = (flags & 1) != 0;
  options.zPositive = (flags & 2) != 0 ? afm::terrain::ZPositive::Up : afm::terrain::ZPositive::Down;
  switch ((flags >> 2) & 3) {
    case 1:
      options.columns = "2,1,3";
      break;
    case 2:
      options.columns = "x,y,depth";
      break;
    case 3:
      options.columns = "1,2,5";
      break;
    default:
      break;
  }
  const std::string_view text(reinterpret_cast<const char*>(data + 1), size - 1);
  try {
    const auto pts = afm::terrain::parseTextPoints(text, "fuzz.xyz", options);
    if (pts.x.size() != pts.y.size() || pts.x.size() != pts.depth.size()) __builtin_trap();
  } catch (const afm::Error&) {
  }
  return 0;
}
