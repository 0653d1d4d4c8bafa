#pragma once
//! A synthetic, seeded basin like the Charles River basin of the thesis: about 2.2 km (east)
//! by 1.8 km (north), banks shoaling to 0 m, a floor 3–6 m deep, a winding main trench and a
//! north-eastern trench of two pits joined by a saddle, both 10–12 m deep, and a fractal
//! roughness of a few decimetres. Sampled along irregular survey tracks as soundings.

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "afm/terrain/Tin.hpp"

namespace afm::terrain {

//! The shapes afm synth can make. Basin is the Charles-River-like basin below; the others are
//! 2 km × 2 km open-water charts (no banks), each a different shape of feature for the 7 m
//! isobath, with the same seeded roughness:
//!  - Trench: one straight trench from the south-west to the north-east, 12 m on its axis
//!    (the line north = east) in a 4 m floor, Gaussian across (σ 45 m): the 7 m isobath is
//!    two parallel lines 2 σ √(2 ln(8/3)) ≈ 126.1 m apart.
//!  - Ridge: a shoal ridge, the inverse: a 12 m floor rising to 3 m on the axis north = east
//!    (σ 60 m): the feature (shallower than 7 m) lies between two lines 2 σ √(2 ln 1.8) ≈ 130.0 m
//!    apart.
//!  - Features: four separate Gaussian pits of different sizes in a 4 m floor.
//!  - Steep: one flat-floored pit 14 m deep and 150 m in radius about (1000, 1000), its walls
//!    at 30° (steeper than the altimeter's 10° half beam) up to the 4 m floor: the 7 m isobath
//!    is the circle of radius 150 + 7 / tan 30° ≈ 162.1 m.
//!  - Rings: sixteen small pits (σ 22–30 m, 8–10 m deep) seeded over the chart: the 7 m level
//!    is many small rings.
//!  - Pit: one Gaussian pit 12 m deep (σ 200 m) about (1500, 1500) in a 4 m floor: the 7 m
//!    isobath is the circle of radius 200 √ln(8/3) ≈ 198.1 m.
enum class SynthKind { Basin, Trench, Ridge, Features, Steep, Rings, Pit };

//! "basin", "trench", "ridge", "features", "steep", "rings" or "pit"; throws UsageError naming them.
SynthKind parseSynthKind(const std::string& name);
std::string synthKindName(SynthKind kind);

struct SynthOptions {
  SynthKind kind = SynthKind::Basin;
  double roughnessM = 0.2;  //!< amplitude of the roughness of the kinds other than Basin (m), ≥ 0
  std::uint64_t seed = 1;
  double trackSpacingM = 20;  //!< mean spacing of the east-west survey lines
  double pingSpacingM = 4;    //!< mean spacing of soundings along a line
  double originX = 327600;    //!< UTM 19N easting of the basin's south-west corner
  double originY = 4690400;   //!< UTM 19N northing of the basin's south-west corner
};

//! The analytic depth field of the basin (the surface the soundings sample).
class SynthBasin {
 public:
  explicit SynthBasin(std::uint64_t seed);
  static constexpr double kNorthExtentM = 1800;
  static constexpr double kEastExtentM = 2200;
  //! Depth in m (positive down) at a local position; 0 on and beyond the banks.
  [[nodiscard]] double depth(double north, double east) const;
  //! The basin's value noise in [-1, 1] at one wavelength (m), salted: its roughness.
  [[nodiscard]] double roughness(double north, double east, double wavelengthM, std::uint64_t salt) const {
    return noise(north, east, wavelengthM, salt);
  }

 private:
  [[nodiscard]] double noise(double north, double east, double wavelengthM, std::uint64_t salt) const;
  [[nodiscard]] double shoreDistance(double north, double east) const;
  std::uint64_t seed_;
};

//! The analytic depth field of any kind (Basin: SynthBasin).
class SynthTerrain {
 public:
  SynthTerrain(SynthKind kind, std::uint64_t seed, double roughnessM);
  [[nodiscard]] double northExtentM() const;
  [[nodiscard]] double eastExtentM() const;
  //! Depth in m (positive down) at a local position inside the extent.
  [[nodiscard]] double depth(double north, double east) const;

 private:
  SynthKind kind_;
  double roughnessM_;
  SynthBasin basin_;
  std::vector<std::array<double, 4>> pits_;  //!< north, east, sigma, amplitude (Features, Rings)
};

//! Soundings along the survey tracks, in the local frame of the basin (south-west corner).
std::vector<Vertex> synthSoundings(const SynthOptions& options);

//! The soundings as XYZ text in UTM 19N (EPSG:32619) with a "# crs:" line, ready for afm import.
std::string synthXyz(const std::vector<Vertex>& soundings, const SynthOptions& options);

}  // namespace afm::terrain
