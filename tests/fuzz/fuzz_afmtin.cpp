// Fuzzes the .afmtin loader (afm::terrain::readTin). The loader checks a CRC-32 before it
// looks at the triangles, so a mutated file would almost never get past the checksum: the
// target rewrites the trailing four bytes with the checksum of the rest, as a writer would,
// and so fuzzes the header, the sizes, the CRS and the topology checks behind it. The bytes
// go through a file in the temporary directory because readTin reads a path.
#include <zlib.h>

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "FuzzScratch.hpp"
#include "afm/core/Error.hpp"
#include "afm/terrain/TinFile.hpp"

namespace {

const std::filesystem::path& scratch() {
  static const std::filesystem::path p = afm::fuzz::scratchDir("fuzz_afmtin") / "input.afmtin";
  return p;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::vector<std::uint8_t> bytes(data, data + size);
  if (bytes.size() >= 68) {
    const std::size_t body = bytes.size() - 4;
    const auto c = static_cast<std::uint32_t>(crc32(0L, bytes.data(), static_cast<uInt>(body)));
    std::memcpy(bytes.data() + body, &c, 4);
  }
  {
    std::ofstream f(scratch(), std::ios::binary | std::ios::trunc);
    f.write(reinterpret_cast<const char*>(bytes.data()), static_cast<std::streamsize>(bytes.size()));
  }
  try {
    const auto tin = afm::terrain::readTin(scratch());
    // A TIN that loads is consistent: every triangle names existing vertices.
    for (const auto& t : tin.triangles) {
      for (int i = 0; i < 3; ++i) {
        if (t[i] < 0 || static_cast<std::size_t>(t[i]) >= tin.vertices.size()) __builtin_trap();
      }
    }
  } catch (const afm::Error&) {
  }
  return 0;
}
