#pragma once
//! The bare CGAL baseline of the import budget, kept in its own translation unit
//! (BareCgal.cpp) so that CGAL is compiled in as few places as possible.

#include <cstddef>
#include <memory>
#include <vector>

#include "afm/terrain/Tin.hpp"

namespace afm::bench {

//! The points held as CGAL points, so that the timed part is the range insert alone.
class BareCgalPoints {
 public:
  explicit BareCgalPoints(const std::vector<terrain::Vertex>& points);
  ~BareCgalPoints();
  BareCgalPoints(const BareCgalPoints&) = delete;
  BareCgalPoints& operator=(const BareCgalPoints&) = delete;

  //! Builds CGAL::Delaunay_triangulation_2<Projection_traits_xy_3<Epick>> with one range insert
  //! (dt.insert(points.begin(), points.end())), destroys it, and returns its finite face count.
  [[nodiscard]] std::size_t triangulate() const;
  [[nodiscard]] std::size_t size() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace afm::bench
