// The one translation unit of afm that includes CGAL: it compiles slowly, so keep it small.
#include "afm/terrain/TinBuilder.hpp"

#include "afm/core/Memory.hpp"

#include <CGAL/Delaunay_triangulation_2.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Projection_traits_xy_3.h>
#include <CGAL/Spatial_sort_traits_adapter_2.h>
#include <CGAL/Triangulation_face_base_with_info_2.h>
#include <CGAL/Triangulation_vertex_base_with_info_2.h>
#include <CGAL/spatial_sort.h>

#include <algorithm>
#include <numeric>
#include <utility>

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

//! Reads input point i as CGAL's point (east, north, depth) straight from afm's vertices,
//! so that sorting and inserting need no copy of the survey.
struct VertexPointMap {
  using key_type = std::int32_t;
  using value_type = Point;
  using reference = Point;
  using category = boost::readable_property_map_tag;
  const Vertex* vertices = nullptr;
  friend Point get(const VertexPointMap& m, std::int32_t i) {
    const Vertex& v = m.vertices[static_cast<std::size_t>(i)];
    return {v.east, v.north, v.depth};
  }
};
using SortTraits = CGAL::Spatial_sort_traits_adapter_2<Traits, VertexPointMap>;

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

Tin triangulate(std::vector<Vertex> points, DuplicateRule rule, BuildStats* stats) {
  if (stats != nullptr) {
    stats->inputPoints = points.size();
    stats->mergedDuplicates = 0;
  }
  // Every point inserted once, in CGAL's spatial order (what its range insert does), each
  // vertex carrying its input index. CGAL keeps one vertex per (east, north): a repeated
  // position returns the vertex already there, whose input index it is merged into.
  const std::size_t n = points.size();
  std::vector<std::int32_t> order(n);
  std::iota(order.begin(), order.end(), 0);
  CGAL::spatial_sort(order.begin(), order.end(), SortTraits(VertexPointMap{points.data()}, Traits()));
  Delaunay dt;
  Delaunay::Face_handle hint;
  std::vector<std::int32_t> group;  // input index -> kept input index; filled at the first repeat
  for (const std::int32_t i : order) {
    const Vertex& p = points[static_cast<std::size_t>(i)];
    const std::size_t before = dt.number_of_vertices();
    const auto v = dt.insert(Point(p.east, p.north, p.depth), hint);
    if (dt.number_of_vertices() == before) {
      if (group.empty()) {
        group.assign(n, -1);
        for (auto u = dt.finite_vertices_begin(); u != dt.finite_vertices_end(); ++u)
          group[static_cast<std::size_t>(u->info())] = u->info();
      }
      group[static_cast<std::size_t>(i)] = v->info();
    } else {
      v->info() = i;
      if (!group.empty()) group[static_cast<std::size_t>(i)] = i;
    }
    hint = v->face();
  }
  order = {};
  const std::size_t kept = dt.number_of_vertices();
  if (kept < 3) {
    throw GeometryError("only " + std::to_string(kept) +
                        " distinct points are left, and a TIN needs at least three not on one line");
  }
  if (dt.dimension() < 2) {
    throw GeometryError("all " + std::to_string(kept) +
                        " distinct points lie on one line, so no triangle can be formed");
  }

  Tin tin;
  if (kept == points.size()) {
    // The usual case: no position repeats, the vertices are the points as given.
    tin.vertices = std::move(points);
  } else {
    // Some positions repeat: merge each dropped point's depth into its kept vertex by the
    // rule, and number the kept vertices in input order.
    std::vector<Delaunay::Vertex_handle> handle(points.size());
    for (auto v = dt.finite_vertices_begin(); v != dt.finite_vertices_end(); ++v) {
      handle[static_cast<std::size_t>(v->info())] = v;
    }
    struct Merge {
      double sum = 0, shoal = 0;
      std::int32_t count = 0, first = 0;
    };
    std::vector<Merge> merge(points.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (group[i] == static_cast<std::int32_t>(i))
        merge[i] = {points[i].depth, points[i].depth, 1, static_cast<std::int32_t>(i)};
    }
    std::uint64_t merged = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (group[i] == static_cast<std::int32_t>(i)) continue;
      Merge& m = merge[static_cast<std::size_t>(group[i])];
      m.sum += points[i].depth;
      m.shoal = std::min(m.shoal, points[i].depth);
      m.first = std::min(m.first, static_cast<std::int32_t>(i));
      ++m.count;
      ++merged;
    }
    if (stats != nullptr) stats->mergedDuplicates = merged;
    resizeHuge(tin.vertices, kept);
    std::int32_t next = 0;
    for (std::size_t k = 0; k < points.size(); ++k) {
      if (group[k] != static_cast<std::int32_t>(k)) continue;
      const Merge& m = merge[k];
      Vertex v = points[k];
      if (rule == DuplicateRule::Shoalest) v.depth = m.shoal;
      if (rule == DuplicateRule::Mean) v.depth = m.sum / m.count;
      if (rule == DuplicateRule::First) v.depth = points[static_cast<std::size_t>(m.first)].depth;
      tin.vertices[static_cast<std::size_t>(next)] = v;
      handle[k]->info() = next++;
    }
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
      const auto across = f->neighbor(i);
      tin.neighbors[t][static_cast<std::size_t>(i)] = dt.is_infinite(across) ? kNoNeighbor : across->info();
    }
  }
  return tin;
}

}  // namespace afm::terrain
