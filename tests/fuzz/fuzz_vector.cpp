// Fuzzes the vector-file readers: afm::geo::readLines (the recon and truth files of `afm
// contour-compare`) and afm::geo::readPolygons (the `--clip` and `--exclude` masks of `afm
// import`), which open the file through
// GDAL/OGR. The first byte picks the file's extension (.geojson, .kml, .gml, .gpx or .csv,
// the text formats OGR reads whose drivers afm users meet), the rest is the file. GDAL is not
// built with the fuzzer's instrumentation, so the coverage is afm's own (the layer walk, the
// geometry split into lines, the attributes, the CRS); what it checks is what afm makes of
// whatever GDAL gives: one afm::Error or lines whose points are finite, whose attributes each
// say whether they are numbers.
#include <unistd.h>

#include <cstdlib>

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "afm/core/Error.hpp"
#include "afm/geo/Gdal.hpp"

namespace {

constexpr std::array<const char*, 5> kExtensions = {".geojson", ".kml", ".gml", ".gpx", ".csv"};

std::filesystem::path scratch(const char* extension) {
  return std::filesystem::temp_directory_path() /
         ("afm-fuzz-" + std::to_string(::getpid()) + "-vector" + std::string(extension));
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int* /*argc*/, char*** /*argv*/) {
  // GDAL 3.6's NAS driver (German cadastre GML, tried on any .gml naming a NAS namespace)
  // leaks an OGRSpatialReference for some files (3.6 kB; the input is the seed
  // `gml_nas_leak`): a leak inside GDAL that afm cannot free, found by this target. The
  // driver is skipped here so that the target goes on finding afm's faults; the afm binary
  // leaves it on (a command leaks those few kB once and exits).
  ::setenv("GDAL_SKIP", "NAS", 0);
  afm::geo::ensureGdal();
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::filesystem::path path = scratch(kExtensions[data[0] % kExtensions.size()]);
  {
    std::ofstream f(path, std::ios::binary | std::ios::trunc);
    f.write(reinterpret_cast<const char*>(data + 1), static_cast<std::streamsize>(size - 1));
  }
  try {
    const afm::geo::LineSet set = afm::geo::readLines(path.string());
    for (const auto& line : set.lines) {
      for (const auto& p : line.points) {
        if (!std::isfinite(p.x) || !std::isfinite(p.y)) __builtin_trap();
      }
      for (const auto& [name, value] : line.attributes) {
        if (line.isNumber.count(name) == 0) __builtin_trap();
        (void)value;
      }
    }
  } catch (const afm::Error&) {
  }
  try {
    for (const auto& polygon : afm::geo::readPolygons(path.string(), afm::geo::Crs())) {
      for (const auto& ring : polygon) {
        if (ring.size() < 3) __builtin_trap();
        for (const auto& p : ring) {
          if (!std::isfinite(p.x) || !std::isfinite(p.y)) __builtin_trap();
        }
      }
    }
  } catch (const afm::Error&) {
  }
  std::error_code ec;
  std::filesystem::remove(path, ec);
  std::filesystem::path gfs = path;  // the GML driver's schema file, written beside the input
  std::filesystem::remove(gfs.replace_extension(".gfs"), ec);
  return 0;
}
