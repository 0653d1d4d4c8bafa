// The one translation unit of afm that includes CGAL: it compiles slowly, so keep it small.
#include "afm/terrain/TinBuilder.hpp"

#include "afm/core/Memory.hpp"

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

namespace {

//! Triangulates vertices whose positions are distinct or not; returns false (leaving `tin`
//! untouched) when CGAL merged some, i.e. when the positions were not all distinct.
bool triangulateDistinct(const std::vector<Vertex>& vertices, Tin& tin) {
  std::vector<std::pair<Point, std::int32_t>> input;
  input.reserve(vertices.size());
  adviseHugePages(input.data(), vertices.size() * sizeof(input[0]));
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    const Vertex& v = vertices[i];
    input.emplace_back(Point(v.east, v.north, v.depth), static_cast<std::int32_t>(i));
  }
  Delaunay dt;
  dt.insert(input.begin(), input.end());
  input = {};
  if (dt.number_of_vertices() != vertices.size()) return false;
  if (dt.dimension() < 2) {
    throw GeometryError("all " + std::to_string(vertices.size()) +
                        " distinct points lie on one line, so no triangle can be formed");
  }
  std::int32_t next = 0;
  for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f) f->info() = next++;
  resizeHuge(tin.triangles, static_cast<std::size_t>(next));
  resizeHuge(tin.neighbors, static_cast<std::size_t>(next));
  resizeHuge(tin.mask, static_cast<std::size_t>(next));
  for (auto f = dt.finite_faces_begin(); f != dt.finite_faces_end(); ++f) {
    const auto t = static_cast<std::size_t>(f->info());
    for (int i = 0; i < 3; ++i) {
      tin.triangles[t][static_cast<std::size_t>(i)] = f->vertex(i)->info();
      auto n = f->neighbor(i);
      tin.neighbors[t][static_cast<std::size_t>(i)] = dt.is_infinite(n) ? kNoNeighbor : n->info();
    }
  }
  return true;
}

}  // namespace

Tin triangulate(const std::vector<Vertex>& points, DuplicateRule rule, BuildStats* stats) {
  if (stats != nullptr) {
    stats->inputPoints = points.size();
    stats->mergedDuplicates = 0;
  }
  Tin tin;
  // Most surveys repeat no position: triangulate as given, and only when CGAL reports
  // fewer vertices than points merge the repeats by the rule and triangulate again.
  if (points.size() >= 3 && triangulateDistinct(points, tin)) {
    resizeHuge(tin.vertices, points.size());
    std::copy(points.begin(), points.end(), tin.vertices.begin());
    return tin;
  }
  // Merge points sharing (east, north), so the rule is applied and counted exactly.
  // Sort compact keys rather than indices into the points: the comparisons then read
  // memory in order.
  struct Key {
    double east, north;
    std::int32_t index;
  };
  std::vector<Key> keys;
  keys.reserve(points.size());
  adviseHugePages(keys.data(), points.size() * sizeof(Key));
  for (std::size_t i = 0; i < points.size(); ++i)
    keys.push_back({points[i].east, points[i].north, static_cast<std::int32_t>(i)});
  std::sort(keys.begin(), keys.end(), [](const Key& a, const Key& b) {
    if (a.east != b.east) return a.east < b.east;
    if (a.north != b.north) return a.north < b.north;
    return a.index < b.index;
  });
  std::vector<Vertex> merged;
  merged.reserve(points.size());
  std::uint64_t count = 0;
  for (std::size_t i = 0; i < keys.size();) {
    const Vertex& p = points[static_cast<std::size_t>(keys[i].index)];
    std::size_t j = i + 1;
    double sum = p.depth;
    double shoal = p.depth;
    while (j < keys.size() && keys[j].east == p.east && keys[j].north == p.north) {
      const double d = points[static_cast<std::size_t>(keys[j].index)].depth;
      sum += d;
      shoal = std::min(shoal, d);
      ++j;
    }
    Vertex v = p;
    if (rule == DuplicateRule::Shoalest) v.depth = shoal;
    if (rule == DuplicateRule::Mean) v.depth = sum / static_cast<double>(j - i);
    count += j - i - 1;
    merged.push_back(v);
    i = j;
  }
  keys = {};
  if (stats != nullptr) stats->mergedDuplicates = count;
  if (merged.size() < 3) {
    throw GeometryError("only " + std::to_string(merged.size()) +
                        " distinct points are left, and a TIN needs at least three not on one line");
  }
  if (!triangulateDistinct(merged, tin)) throw Error("the merged points still repeat a position", ExitCode::Internal);
  tin.vertices = std::move(merged);
  return tin;
}

}  // namespace afm::terrain
