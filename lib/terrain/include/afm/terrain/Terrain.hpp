#pragma once
//! The seabed as the simulator sees it. Positions are in the local frame: north, east in
//! metres from the origin, depth in metres positive down (a north-east-down frame).

#include <cstdint>
#include <memory>
#include <optional>

#include "afm/terrain/Tin.hpp"

namespace afm::terrain {

//! A vector in the local north-east-down frame (m, or unitless for directions).
struct Ned {
  double north = 0;
  double east = 0;
  double down = 0;
};

//! Where the previous query ended; pass the same hint along a track to make each query O(1).
struct TerrainHint {
  std::int32_t triangle = -1;
};

//! The bottom at a horizontal position.
struct BottomSample {
  double depth = 0;     //!< m, positive down
  Ned normal;           //!< unit normal pointing up into the water (down < 0)
  double slopeRad = 0;  //!< angle between the normal and the vertical
  std::int32_t triangle = -1;
};

//! The first point where a ray meets the bottom.
struct RayHit {
  double range = 0;  //!< m along the ray from its origin
  Ned point;         //!< where it meets the bottom
  Ned normal;        //!< unit bottom normal there, pointing up
  std::int32_t triangle = -1;
};

//! The seabed interface the simulator uses. "No data" (nullopt) outside the surface or in a
//! masked triangle.
class Terrain {
 public:
  virtual ~Terrain() = default;
  [[nodiscard]] virtual std::optional<double> depthAt(double north, double east, TerrainHint& hint) const = 0;
  [[nodiscard]] virtual std::optional<BottomSample> sampleAt(double north, double east, TerrainHint& hint) const = 0;
  //! The first intersection of the ray origin + t·direction, 0 ≤ t ≤ maxRangeM, with the
  //! bottom. `direction` need not be unit length; ranges are in metres. nullopt when the ray
  //! meets no bottom within range or reaches a masked triangle or the edge of the surface first.
  [[nodiscard]] virtual std::optional<RayHit> intersectRay(const Ned& origin, const Ned& direction, double maxRangeM,
                                                           TerrainHint& hint) const = 0;
};

//! A Terrain over a Tin, using the Tin's own adjacency (no CGAL at query time).
class TinTerrain final : public Terrain {
 public:
  explicit TinTerrain(Tin tin);
  ~TinTerrain() override;

  [[nodiscard]] const Tin& tin() const noexcept { return tin_; }
  //! The triangle that contains (north, east), or -1 outside the hull. Masked ones count.
  [[nodiscard]] std::int32_t locate(double north, double east, TerrainHint& hint) const;

  [[nodiscard]] std::optional<double> depthAt(double north, double east, TerrainHint& hint) const override;
  [[nodiscard]] std::optional<BottomSample> sampleAt(double north, double east, TerrainHint& hint) const override;
  [[nodiscard]] std::optional<RayHit> intersectRay(const Ned& origin, const Ned& direction, double maxRangeM,
                                                   TerrainHint& hint) const override;

 private:
  [[nodiscard]] std::int32_t startTriangle(double north, double east) const;
  [[nodiscard]] double interpolate(std::int32_t t, double north, double east) const;
  [[nodiscard]] Ned normalOf(std::int32_t t) const;

  Tin tin_;
  // A coarse bucket grid giving a nearby start triangle for a walk without a hint.
  double minNorth_ = 0, minEast_ = 0, bucketM_ = 1;
  int rows_ = 1, cols_ = 1;
  std::vector<std::int32_t> buckets_;
};

}  // namespace afm::terrain
