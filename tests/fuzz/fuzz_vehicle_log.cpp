// Fuzzes the vehicle-log reader (afm::io::readVehicleLog), which `afm import-log` calls on the
// user's log (docs/formats.md, "Vehicle log"). The bytes go through a file in the temporary
// directory because the reader reads a path. A log that reads must keep the reader's promises:
// at least one row, times that never go backwards, every required value finite, an altitude
// that is empty (NaN) or at least 0, a filtered depth only when the header names it, a pitch of
// 0 without a pitch column. And it must come back the same after writeVehicleLog (what
// `afm export-log` writes): as many rows, the same position columns and optional columns,
// the same pings without a return, times still in order.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>

#include "FuzzScratch.hpp"
#include "afm/core/Error.hpp"
#include "afm/io/VehicleLog.hpp"

namespace {

// The log as the fuzzer gave it, or as writeVehicleLog wrote it back.
std::filesystem::path scratch(bool written) {
  return afm::fuzz::scratchDir("fuzz_vehicle_log") / (written ? "log-written.csv" : "log.csv");
}

void check(const afm::io::VehicleLog& log) {
  if (log.rows.empty()) __builtin_trap();
  for (std::size_t i = 0; i < log.rows.size(); ++i) {
    const auto& r = log.rows[i];
    for (const double v : {r.t, r.x, r.y, r.headingDeg, r.speedMps, r.depthM, r.pitchDeg}) {
      if (!std::isfinite(v)) __builtin_trap();
    }
    if (i > 0 && r.t < log.rows[i - 1].t) __builtin_trap();
    if (!std::isnan(r.altitudeM) && !(r.altitudeM >= 0 && std::isfinite(r.altitudeM))) __builtin_trap();
    if (!log.hasFilteredDepth && !std::isnan(r.filteredDepthM)) __builtin_trap();
    if (log.hasFilteredDepth && std::isinf(r.filteredDepthM)) __builtin_trap();
    if (!log.hasPitch && r.pitchDeg != 0) __builtin_trap();
  }
}

// Whether every value prints in the writer's fixed notation (the writer's buffer holds 64
// characters: a run's own values are far below 1e40).
bool printable(const afm::io::VehicleLog& log) {
  for (const auto& r : log.rows) {
    for (const double v :
         {r.t, r.x, r.y, r.headingDeg, r.speedMps, r.depthM, r.altitudeM, r.filteredDepthM, r.pitchDeg}) {
      if (std::fabs(v) >= 1e40) return false;
    }
  }
  return true;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  {
    std::ofstream f(scratch(false), std::ios::binary | std::ios::trunc);
    f.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  afm::io::VehicleLog log;
  try {
    log = afm::io::readVehicleLog(scratch(false));
  } catch (const afm::Error&) {
    return 0;
  }
  check(log);
  if (!printable(log)) return 0;
  afm::io::writeVehicleLog(scratch(true), log);
  afm::io::VehicleLog back;
  try {
    back = afm::io::readVehicleLog(scratch(true));
  } catch (const afm::Error&) {
    __builtin_trap();  // a log that read must read again as written
  }
  check(back);
  if (back.rows.size() != log.rows.size() || back.position != log.position ||
      back.hasFilteredDepth != log.hasFilteredDepth || back.hasPitch != log.hasPitch) {
    __builtin_trap();
  }
  for (std::size_t i = 0; i < log.rows.size(); ++i) {
    if (std::isnan(back.rows[i].altitudeM) != std::isnan(log.rows[i].altitudeM)) __builtin_trap();
    if (std::isnan(back.rows[i].filteredDepthM) != std::isnan(log.rows[i].filteredDepthM)) __builtin_trap();
  }
  return 0;
}
