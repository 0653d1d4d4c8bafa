#include "afm/terrain/Synth.hpp"

#include <algorithm>
#include <cmath>

#include "afm/core/Error.hpp"
#include "afm/core/Numbers.hpp"
#include "afm/core/Option.hpp"
#include "afm/core/Random.hpp"

namespace afm::terrain {
namespace {

constexpr double kPi = 3.14159265358979323846;

double smoothstep(double a, double b, double x) {
  const double t = std::clamp((x - a) / (b - a), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

std::uint64_t hash3(std::uint64_t seed, std::int64_t i, std::int64_t j) {
  std::uint64_t h = seed * 0x9E3779B97F4A7C15ULL;
  h ^= static_cast<std::uint64_t>(i) * 0xBF58476D1CE4E5B9ULL;
  h = (h ^ (h >> 31)) * 0x94D049BB133111EBULL;
  h ^= static_cast<std::uint64_t>(j) * 0xD6E8FEB86659FD93ULL;
  h = (h ^ (h >> 29)) * 0xBF58476D1CE4E5B9ULL;
  return h ^ (h >> 32);
}

double lattice(std::uint64_t seed, std::int64_t i, std::int64_t j) {
  return static_cast<double>(hash3(seed, i, j) >> 11) * 0x1.0p-53 * 2.0 - 1.0;  // [-1, 1)
}

//! Distance from a point to the segment a-b in the north-east plane.
double segmentDistance(double n, double e, double an, double ae, double bn, double be) {
  const double dn = bn - an, de = be - ae;
  const double t = std::clamp(((n - an) * dn + (e - ae) * de) / (dn * dn + de * de), 0.0, 1.0);
  return std::hypot(n - (an + t * dn), e - (ae + t * de));
}

}  // namespace

SynthBasin::SynthBasin(std::uint64_t seed) : seed_(seed) {}

double SynthBasin::noise(double north, double east, double wavelengthM, std::uint64_t salt) const {
  const double x = east / wavelengthM;
  const double y = north / wavelengthM;
  const double fx = std::floor(x), fy = std::floor(y);
  const auto i = static_cast<std::int64_t>(fx);
  const auto j = static_cast<std::int64_t>(fy);
  auto fade = [](double t) { return t * t * t * (t * (t * 6 - 15) + 10); };
  const double u = fade(x - fx), v = fade(y - fy);
  const std::uint64_t s = seed_ ^ (salt * 0x2545F4914F6CDD1DULL);
  const double a = lattice(s, i, j), b = lattice(s, i + 1, j);
  const double c = lattice(s, i, j + 1), d = lattice(s, i + 1, j + 1);
  return (a + (b - a) * u) + ((c + (d - c) * u) - (a + (b - a) * u)) * v;
}

double SynthBasin::shoreDistance(double north, double east) const {
  // Distance inside the basin's rectangle, with a shoreline that wanders by tens of metres.
  const double s = std::min({north, kNorthExtentM - north, east, kEastExtentM - east});
  return s + 35.0 * noise(north, east, 260.0, 11) + 15.0 * noise(north, east, 90.0, 12);
}

double SynthBasin::depth(double north, double east) const {
  const double shore = shoreDistance(north, east);
  if (shore <= 0) return 0.0;
  const double bank = smoothstep(0.0, 200.0, shore);
  // Floor 3-6 m, varying over kilometres.
  const double floor = 4.5 + 1.5 * noise(north, east, 700.0, 1);
  // Main trench: a winding channel running east-west through the middle of the basin.
  const double centre =
      640.0 + 140.0 * std::sin(2.0 * kPi * (east - 250.0) / 950.0) + 30.0 * std::sin(2.0 * kPi * east / 330.0);
  const double slope = 140.0 * 2.0 * kPi / 950.0 * std::cos(2.0 * kPi * (east - 250.0) / 950.0);
  const double across = (north - centre) / std::sqrt(1.0 + slope * slope);
  const double taper = smoothstep(300.0, 520.0, east) * (1.0 - smoothstep(1380.0, 1560.0, east));
  const double widthM = 55.0 + 12.0 * noise(north, east, 300.0, 2);
  const double mainTrench = 6.8 * taper * std::exp(-(across * across) / (widthM * widthM));
  // North-eastern trench: two pits joined by a saddle about 8 m deep.
  const double p1n = 1240.0, p1e = 1480.0, p2n = 1330.0, p2e = 1820.0;
  const double r1 = std::hypot(north - p1n, east - p1e);
  const double r2 = std::hypot(north - p2n, east - p2e);
  const double pits = 6.4 * std::exp(-(r1 * r1) / (95.0 * 95.0)) + 6.0 * std::exp(-(r2 * r2) / (85.0 * 85.0));
  const double ds = segmentDistance(north, east, p1n, p1e, p2n, p2e);
  const double saddle = 2.6 * std::exp(-(ds * ds) / (60.0 * 60.0));
  const double trenches = std::max(mainTrench, std::max(pits, saddle) + 0.25 * std::min(pits, saddle));
  // Fractal roughness: four octaves, a few decimetres in all.
  double rough = 0;
  double amp = 0.18, wave = 160.0;
  for (std::uint64_t k = 0; k < 4; ++k) {
    rough += amp * noise(north, east, wave, 20 + k);
    amp *= 0.5;
    wave *= 0.5;
  }
  return std::max(0.0, bank * (floor + trenches + rough));
}

SynthKind parseSynthKind(const std::string& name) {
  if (name == "basin") return SynthKind::Basin;
  if (name == "trench") return SynthKind::Trench;
  if (name == "ridge") return SynthKind::Ridge;
  if (name == "features") return SynthKind::Features;
  if (name == "steep") return SynthKind::Steep;
  if (name == "rings") return SynthKind::Rings;
  if (name == "pit") return SynthKind::Pit;
  throw UsageError(option("kind") + " '" + name +
                   "' is not a synthetic terrain; give basin, trench, ridge, features, steep, rings or pit");
}

std::string synthKindName(SynthKind kind) {
  switch (kind) {
    case SynthKind::Basin:
      return "basin";
    case SynthKind::Trench:
      return "trench";
    case SynthKind::Ridge:
      return "ridge";
    case SynthKind::Features:
      return "features";
    case SynthKind::Steep:
      return "steep";
    case SynthKind::Rings:
      return "rings";
    case SynthKind::Pit:
      return "pit";
  }
  return "";
}

SynthTerrain::SynthTerrain(SynthKind kind, std::uint64_t seed, double roughnessM)
    : kind_(kind), roughnessM_(roughnessM), basin_(seed) {
  if (!(roughnessM >= 0) || !std::isfinite(roughnessM)) {
    throw UsageError(option("roughness_m") + " is " + formatDouble(roughnessM) + ", but should be at least 0 m");
  }
  if (kind == SynthKind::Features) {
    // Four pits of different sizes and depths, well apart.
    pits_ = {{{500, 450, 70, 7.5}}, {{600, 1450, 120, 8}}, {{1450, 600, 45, 6.5}}, {{1400, 1500, 160, 8.5}}};
  }
  if (kind == SynthKind::Rings) {
    RandomStream rng = RandomStream::derive(seed, "synth.rings");
    while (pits_.size() < 16) {
      const double n = rng.uniform(200, 1800), e = rng.uniform(200, 1800);
      const double sigma = rng.uniform(22, 30), amp = rng.uniform(4, 6);
      bool apart = true;
      for (const auto& p : pits_) apart = apart && std::hypot(p[0] - n, p[1] - e) > 180;
      if (apart) pits_.push_back({n, e, sigma, amp});
    }
  }
}

double SynthTerrain::northExtentM() const {
  return kind_ == SynthKind::Basin ? SynthBasin::kNorthExtentM : 2000.0;
}
double SynthTerrain::eastExtentM() const {
  return kind_ == SynthKind::Basin ? SynthBasin::kEastExtentM : 2000.0;
}

double SynthTerrain::depth(double north, double east) const {
  if (kind_ == SynthKind::Basin) return basin_.depth(north, east);
  double d = 0;
  // The distance across the diagonal north = east.
  const double across = (north - east) / std::sqrt(2.0);
  switch (kind_) {
    case SynthKind::Basin:
      break;
    case SynthKind::Trench:
      d = 4.0 + 8.0 * std::exp(-(across * across) / (2.0 * 45.0 * 45.0));
      break;
    case SynthKind::Ridge:
      d = 12.0 - 9.0 * std::exp(-(across * across) / (2.0 * 60.0 * 60.0));
      break;
    case SynthKind::Features:
    case SynthKind::Rings: {
      double pit = 0;
      for (const auto& p : pits_) {
        const double r2 = (north - p[0]) * (north - p[0]) + (east - p[1]) * (east - p[1]);
        pit = std::max(pit, p[3] * std::exp(-r2 / (2.0 * p[2] * p[2])));
      }
      d = 4.0 + pit;
      break;
    }
    case SynthKind::Steep: {
      const double r = std::hypot(north - 1000.0, east - 1000.0);
      d = std::clamp(14.0 - (r - 150.0) * std::tan(30.0 * kPi / 180.0), 4.0, 14.0);
      break;
    }
    case SynthKind::Pit: {
      const double r2 = (north - 1500.0) * (north - 1500.0) + (east - 1500.0) * (east - 1500.0);
      d = 4.0 + 8.0 * std::exp(-r2 / (200.0 * 200.0));
      break;
    }
  }
  if (roughnessM_ > 0) {
    // Three octaves of the basin's value noise, scaled to the amplitude asked for.
    double rough = 0, amp = 0.5, wave = 120.0;
    for (std::uint64_t k = 0; k < 3; ++k) {
      rough += amp * basin_.roughness(north, east, wave, 40 + k);
      amp *= 0.5;
      wave *= 0.5;
    }
    d += roughnessM_ * rough;
  }
  return std::max(0.0, d);
}

std::vector<Vertex> synthSoundings(const SynthOptions& options) {
  const SynthTerrain basin(options.kind, options.seed, options.roughnessM);
  const double northExtent = basin.northExtentM(), eastExtent = basin.eastExtentM();
  RandomStream rng = RandomStream::derive(options.seed, "synth.tracks");
  std::vector<Vertex> out;
  auto sample = [&](double n, double e) {
    if (n < 0 || e < 0 || n > northExtent || e > eastExtent) return;
    const double d = basin.depth(n, e);
    if (d <= 0 && out.size() % 3 != 0) return;  // keep a few shore points, not a flat apron
    out.push_back({std::round(n * 100.0) / 100.0, std::round(e * 100.0) / 100.0, std::round(d * 100.0) / 100.0});
  };
  // East-west survey lines at irregular spacing, each with its own gentle wander.
  // NOLINTNEXTLINE(clang-analyzer-security.FloatLoopCounter): a position walked in random steps
  for (double n0 = 5.0; n0 < northExtent; n0 += options.trackSpacingM * rng.uniform(0.75, 1.25)) {
    const double phase = rng.uniform(0.0, 2.0 * kPi);
    const double amp = rng.uniform(1.0, 6.0);
    // NOLINTNEXTLINE(clang-analyzer-security.FloatLoopCounter): a position walked in random steps
    for (double e = 0.0; e <= eastExtent; e += options.pingSpacingM * rng.uniform(0.6, 1.4)) {
      sample(n0 + amp * std::sin(e / 140.0 + phase) + rng.normal(0.0, 0.4), e);
    }
  }
  // North-south tie lines every ~200 m.
  // NOLINTNEXTLINE(clang-analyzer-security.FloatLoopCounter): a position walked in random steps
  for (double e0 = 100.0; e0 < eastExtent; e0 += 200.0 * rng.uniform(0.85, 1.15)) {
    const double phase = rng.uniform(0.0, 2.0 * kPi);
    // NOLINTNEXTLINE(clang-analyzer-security.FloatLoopCounter): a position walked in random steps
    for (double n = 0.0; n <= northExtent; n += options.pingSpacingM * rng.uniform(0.6, 1.4)) {
      sample(n, e0 + 4.0 * std::sin(n / 120.0 + phase) + rng.normal(0.0, 0.4));
    }
  }
  return out;
}

std::string synthXyz(const std::vector<Vertex>& pts, const SynthOptions& options) {
  std::string s;
  s.reserve(pts.size() * 32 + 256);
  if (options.kind == SynthKind::Basin) {
    s += "# afm synth: synthetic Charles-River-like basin, seed " + std::to_string(options.seed) + "\n";
  } else {
    s += "# afm synth: synthetic " + synthKindName(options.kind) + " terrain, seed " + std::to_string(options.seed) +
         ", roughness " + formatDouble(options.roughnessM) + " m\n";
  }
  s += "# crs: EPSG:32619\n";
  s += "# local frame of afm's example missions: north and east from the basin's south-west corner\n";
  s += "# origin: " + formatFixed(options.originX, 2) + "," + formatFixed(options.originY, 2) + "\n";
  s += "# columns: easting (m), northing (m), depth (m, positive down)\n";
  s += "x,y,depth\n";
  for (const auto& p : pts) {
    s += formatFixed(p.east + options.originX, 2);
    s += ',';
    s += formatFixed(p.north + options.originY, 2);
    s += ',';
    s += formatFixed(p.depth, 2);
    s += '\n';
  }
  return s;
}

}  // namespace afm::terrain
