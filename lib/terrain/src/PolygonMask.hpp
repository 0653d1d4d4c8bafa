#pragma once
// Point-in-polygon tests against many polygons, with edges bucketed by northing strips.

#include <vector>

#include "afm/geo/Gdal.hpp"

namespace afm::terrain {

//! A union of polygons (each an outer ring with holes) in the local frame (x = east, y = north).
class PolygonMask {
 public:
  explicit PolygonMask(const std::vector<geo::Polygon>& polygons);
  //! Whether (east, north) lies inside any polygon (even-odd rule within each polygon).
  [[nodiscard]] bool contains(double east, double north) const;

 private:
  struct Edge {
    double x0, y0, x1, y1;
    int polygon;
  };
  double minY_ = 0, stripM_ = 1;
  int strips_ = 1;
  std::vector<std::vector<Edge>> buckets_;
};

}  // namespace afm::terrain
