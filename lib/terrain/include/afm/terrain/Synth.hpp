#pragma once
//! A synthetic, seeded basin like the Charles River basin of the thesis: about 2.2 km (east)
//! by 1.8 km (north), banks shoaling to 0 m, a floor 3–6 m deep, a winding main trench and a
//! north-eastern trench of two pits joined by a saddle, both 10–12 m deep, and a fractal
//! roughness of a few decimetres. Sampled along irregular survey tracks as soundings.

#include <cstdint>
#include <string>
#include <vector>

#include "afm/terrain/Tin.hpp"

namespace afm::terrain {

struct SynthOptions {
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

 private:
  [[nodiscard]] double noise(double north, double east, double wavelengthM, std::uint64_t salt) const;
  [[nodiscard]] double shoreDistance(double north, double east) const;
  std::uint64_t seed_;
};

//! Soundings along the survey tracks, in the local frame of the basin (south-west corner).
std::vector<Vertex> synthSoundings(const SynthOptions& options);

//! The soundings as XYZ text in UTM 19N (EPSG:32619) with a "# crs:" line, ready for afm import.
std::string synthXyz(const std::vector<Vertex>& soundings, const SynthOptions& options);

}  // namespace afm::terrain
