#include "afm/analysis/TruthCheck.hpp"

#include <cctype>
#include <cmath>
#include <system_error>

#include "afm/core/Error.hpp"
#include "afm/core/Hash.hpp"
#include "afm/core/Numbers.hpp"
#include "afm/core/Option.hpp"
#include "afm/geo/Gdal.hpp"
#include "afm/terrain/TinFile.hpp"

namespace afm::analysis {

namespace {

constexpr const char* kHashTag = "terrain hash ";

std::string originText(double x, double y) {
  return "(" + formatFixed(x, 3) + ", " + formatFixed(y, 3) + ")";
}

}  // namespace

std::optional<std::string> truthMismatch(const io::RunDirectory& run, const std::filesystem::path& tinPath,
                                         const terrain::Tin& tin) {
  const auto& rc = run.frame.crs;
  const auto& tc = tin.frame.crs;
  if (rc.empty() != tc.empty() || (!rc.empty() && !rc.horizontal().equivalentTo(tc.horizontal()))) {
    return "it is in " + (tc.empty() ? std::string("no CRS") : tc.name()) + ", the run in " +
           (rc.empty() ? std::string("no CRS") : rc.name());
  }
  // A run imported from a vehicle log was flown over no TIN: any reference survey in its CRS
  // will do, whatever its origin (afm plot shifts the survey's isobaths into the run's frame).
  if (run.isImportedLog()) return std::nullopt;
  if (std::abs(run.frame.originX - tin.frame.originX) > 1e-6 ||
      std::abs(run.frame.originY - tin.frame.originY) > 1e-6) {
    return "its origin is " + originText(tin.frame.originX, tin.frame.originY) + ", the run's " +
           originText(run.frame.originX, run.frame.originY);
  }
  const auto& s = run.summary;
  if (s.contains("terrain") && s["terrain"].is_object() && s["terrain"].contains("hash") &&
      s["terrain"]["hash"].is_string()) {
    const std::string want = s["terrain"]["hash"].get<std::string>();
    const std::string have = want.empty() ? want : hashFile(tinPath);
    if (have != want) {
      std::string was;
      if (s["terrain"].contains("path") && s["terrain"]["path"].is_string()) {
        was = " ('" + s["terrain"]["path"].get<std::string>() + "')";
      }
      return "its hash is " + have + ", the run's terrain" + was + " has " + want;
    }
  }
  return std::nullopt;
}

std::string describeRunTerrain(const std::string& runDir, const std::string& hash) {
  return "isobaths reconstructed by afm contour from the run " + runDir + ", " + kHashTag + hash;
}

std::string terrainHashInDescription(const std::string& description) {
  const auto at = description.rfind(kHashTag);
  if (at == std::string::npos) return "";
  std::string h = description.substr(at + std::string(kHashTag).size());
  const auto end = h.find_first_of(" ,;)");
  return end == std::string::npos ? h : h.substr(0, end);
}

std::optional<std::string> reconTruthMismatch(const std::string& reconSpec, const std::filesystem::path& tinPath) {
  std::string ext = tinPath.extension().string();
  for (auto& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  std::error_code ec;
  if (ext != ".afmtin" || !std::filesystem::is_regular_file(tinPath, ec)) return std::nullopt;
  std::string want;
  try {
    want = terrainHashInDescription(geo::layerDescription(reconSpec));
  } catch (const Error&) {
    return std::nullopt;  // the comparison itself reports a recon it cannot read
  }
  if (want.empty()) return std::nullopt;
  const std::string have = hashFile(tinPath);
  if (have == want) return std::nullopt;
  // A file that is no TIN at all (empty, truncated, corrupt) is said to be so, not taken for
  // another survey's TIN.
  (void)terrain::readTin(tinPath);
  return "its hash is " + have + ", the run's terrain has " + want;
}

std::string refuseOtherTruth(const std::optional<std::string>& mismatch, const std::string& truthPath,
                             const std::string& runName, bool allowOther) {
  if (!mismatch) return "";
  std::string what =
      option("truth") + " '" + truthPath + "' is not the TIN the run " + runName + " was simulated over: " + *mismatch;
  if (!allowOther)
    throw UsageError(what + "; give that TIN, or " + option("allow_other_truth") + " to use this one anyway");
  return what;
}

}  // namespace afm::analysis
