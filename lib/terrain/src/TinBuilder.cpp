// The one translation unit of afm that includes CGAL: it compiles slowly, so keep it small.
#include "afm/terrain/TinBuilder.hpp"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Projection_traits_xy_3.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>

#include <algorithm>
#include <numeric>

#include "afm/core/Error.hpp"

namespace afm::terrain {
namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Traits = CGAL::Projection_traits_xy_3<Kernel>;
using Vb = CGAL::Triangulation_vertex_base_with_info_2<std::int32_t, Traits>;
using Fb = CGAL::Triangulation_face_base_with_info_2<std::int32_t, Traits>;
using Tds = CGAL::Triangulation_data_structure_2<Vb, Fb>;
using Delaunay = CGAL::Delaunay_triangulation_2<Traits, Tds>;
using Point = Traits::Point_2;

}  // namespace

DuplicateRule parseDuplicateRule(const std::string& text) {
  if (text == "shoalest") return DuplicateRule::Shoalest;
  if (text == "mean") return DuplicateRule::Mean;
  if (text == "first") return DuplicateRule::First;
  throw UsageError("duplicate rule '" + text + "' is not known; use shoalest, mean or first");
}

std::string toString(DuplicateRule rule) {
  switch (rule) {
    case DuplicateRule::Shoalest:
      return "shoalest";
    case DuplicateRule::Mean:
      return "mean";
    case DuplicateRule::First:
      return "first";
  }
  return "shoalest";
}

Tin triangulate(const std::vector<Vertex>& points, DuplicateRule rule, BuildStats* stats) {
  // Merge points sharing (east, north) first, so the rule is applied and counted exactly.
  std::vector<std::int32_t> order(points.size());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(), [&](std::int32_t a, std::int32_t b) {
    const Vertex& pa = points[static_cast<std::size_t>(a)];
    const Vertex& pb = points[static_cast<std::size_t>(b)];
    if (pa.east != pb.east) return pa.east < pb.east;
    if (pa.north != pb.north) return pa.north < pb.north;
    return a < b;
  });
  Tin tin;
  tin.vertices.reserve(points.size());
  std::uint64_t merged = 0;
  for (std::size_t i = 0; i < order.size();) {
    const Vertex& p = points[static_cast<std::size_t>(order[i])];
    std::size_t j = i + 1;
    double sum = p.depth;
    double shoal = p.depth;
    while (j < order.size() && points[static_cast<std::size_t>(order[j])].east == p.east &&
           points[static_cast<std::size_t>(order[j])].north == p.north) {
      const double d = points[static_cast<std::size_t>(order[j])].depth;
      sum += d;
      shoal = std::min(shoal, d);
      ++j;
    }
    Vertex v = p;
    if (rule == DuplicateRule::Shoalest) v.depth = shoal;
    if (rule == DuplicateRule::Mean) v.depth = sum / static_cast<double>(j - i);
    merged += j - i - 1;
    tin.vertices.push_back(v);
    i = j;
  }
  if (stats != nullptr) {
    stats->inputPoints = points.size();
    stats->mergedDuplicates = merged;
  }
  if (tin.vertices.size() < 3) {
    throw GeometryError("only " + std::to_string(tin.vertices.size()) +
                        " distinct points are left, and a TIN needs at least three not on one line");
  }

  std::vector<std::pair<Point, std::int32_t>> input;
  input.reserve(tin.vertices.size());
  for (std::size_t i = 0; i < tin.vertices.size(); ++i) {
    const Vertex& v = tin.vertices[i];
    input.emplace_back(Point(v.east, v.north, v.depth), static_cast<std::int32_t>(i));
  }
  Delaunay dt;
  dt.insert(input.begin(), input.end());
  if (dt.dimension() < 2) {
    throw GeometryError("all " + std::to_string(tin.vertices.size()) +
                        " distinct points lie on one line, so no triangle can be formed");
  }

  std::int32_t next = 0;
  for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f) f->info() = next++;
  tin.triangles.resize(static_cast<std::size_t>(next));
  tin.neighbors.resize(static_cast<std::size_t>(next));
  tin.mask.assign(static_cast<std::size_t>(next), 0);
  for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f) {
    const auto t = static_cast<std::size_t>(f->info());
    for (int i = 0; i < 3; ++i) {
      tin.triangles[t][static_cast<std::size_t>(i)] = f->vertex(i)->info();
      auto n = f->neighbor(i);
      tin.neighbors[t][static_cast<std::size_t>(i)] = dt.is_infinite(n) ? kNoNeighbor : n->info();
    }
  }
  return tin;
}

}  // namespace afm::terrain
