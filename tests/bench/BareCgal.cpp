// The bare CGAL baseline: exactly what the import budget is measured against, and nothing more.
#include "BareCgal.hpp"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Projection_traits_xy_3.h>

namespace afm::bench {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Traits = CGAL::Projection_traits_xy_3<Kernel>;
using Delaunay = CGAL::Delaunay_triangulation_2<Traits>;
using Point = Traits::Point_2;  // a Point_3; the traits triangulate its (x, y) projection

}  // namespace

struct BareCgalPoints::Impl {
  std::vector<Point> points;
};

BareCgalPoints::BareCgalPoints(const std::vector<terrain::Vertex>& points) : impl_(std::make_unique<Impl>()) {
  impl_->points.reserve(points.size());
  // The same (east, north, depth) order as afm's TinBuilder gives CGAL.
  for (const auto& v : points) impl_->points.emplace_back(v.east, v.north, v.depth);
}

BareCgalPoints::~BareCgalPoints() = default;

std::size_t BareCgalPoints::size() const {
  return impl_->points.size();
}

std::size_t BareCgalPoints::triangulate() const {
  Delaunay dt;
  dt.insert(impl_->points.begin(), impl_->points.end());
  return dt.number_of_faces();
}

}  // namespace afm::bench
