#pragma once
// Helpers of the import tests: writing inputs, checking thrown afm errors, reading the
// bundled data independently of afm's readers, and checking a TIN against its inputs.

#include <gtest/gtest.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <random>
#include <string>
#include <string_view>
#include <typeinfo>
#include <utility>
#include <vector>

#include "afm/core/Error.hpp"
#include "afm/terrain/Import.hpp"
#include "afm/terrain/Terrain.hpp"
#include "afm/terrain/Tin.hpp"

namespace afm::test {

inline void writeText(const std::filesystem::path& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary | std::ios::trunc);
  f << text;
  ASSERT_TRUE(f.good()) << "cannot write " << path;
}

//! Runs `fn`, expects it to throw exactly `E` (not another afm error) and returns what().
template <typename E>
std::string thrownMessage(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const afm::Error& e) {
    EXPECT_EQ(typeid(e), typeid(E)) << "threw " << typeid(e).name() << ": " << e.what();
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "threw a non-afm exception: " << e.what();
    return e.what();
  }
  ADD_FAILURE() << "threw nothing, but " << typeid(E).name() << " was expected";
  return {};
}

//! Options for a single input.
inline terrain::ImportOptions optionsFor(const std::filesystem::path& path, const char* sourceSrs = "EPSG:32619") {
  terrain::ImportOptions o;
  o.inputs = {path.string()};
  if (sourceSrs != nullptr) o.sourceSrs = sourceSrs;
  return o;
}

//! Parses a double the plain way (from_chars: no locale, no afm code).
inline double number(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  double v = NAN;
  auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  EXPECT_TRUE(ec == std::errc() && ptr == s.data() + s.size()) << "not a number: '" << s << "'";
  return v;
}

//! The comma-separated fields of every line that is not blank and not a '#' comment.
inline std::vector<std::vector<std::string>> readCsv(const std::filesystem::path& path, bool skipHeader) {
  std::ifstream f(path);
  EXPECT_TRUE(f.good()) << "cannot open " << path;
  std::vector<std::vector<std::string>> rows;
  std::string line;
  bool header = skipHeader;
  while (std::getline(f, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line.front() == '#') continue;
    if (header) {
      header = false;
      continue;
    }
    std::vector<std::string> fields;
    std::size_t start = 0;
    for (;;) {
      const std::size_t comma = line.find(',', start);
      fields.push_back(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start));
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
    rows.push_back(std::move(fields));
  }
  return rows;
}

//! One input point in the working CRS (map coordinates) with its depth, positive down.
struct MapPoint {
  double x = 0;
  double y = 0;
  double depth = 0;
};

//! Twice the signed area of a triangle in the east-north plane (> 0 counter-clockwise).
inline double orientation(const terrain::Tin& tin, std::size_t t) {
  const auto& tri = tin.triangles[t];
  const auto& a = tin.vertices[static_cast<std::size_t>(tri[0])];
  const auto& b = tin.vertices[static_cast<std::size_t>(tri[1])];
  const auto& c = tin.vertices[static_cast<std::size_t>(tri[2])];
  return (b.east - a.east) * (c.north - a.north) - (b.north - a.north) * (c.east - a.east);
}

//! validate() passes, and beyond it: triangles are counter-clockwise and non-degenerate, every
//! vertex is used, and neighbours share the edge opposite the vertex they are stored against.
inline void expectValidTin(const terrain::Tin& tin, const std::string& what) {
  EXPECT_NO_THROW(tin.validate(what));
  ASSERT_FALSE(tin.triangles.empty()) << what;
  ASSERT_EQ(tin.neighbors.size(), tin.triangles.size()) << what;
  ASSERT_EQ(tin.mask.size(), tin.triangles.size()) << what;
  std::vector<char> used(tin.vertices.size(), 0);
  std::size_t clockwise = 0, badNeighbour = 0;
  for (std::size_t t = 0; t < tin.triangles.size(); ++t) {
    if (!(orientation(tin, t) > 0)) ++clockwise;
    const auto& tri = tin.triangles[t];
    for (std::size_t i = 0; i < 3; ++i) {
      used[static_cast<std::size_t>(tri[i])] = 1;
      const std::int32_t n = tin.neighbors[t][i];
      if (n == terrain::kNoNeighbor) continue;
      const auto& other = tin.triangles[static_cast<std::size_t>(n)];
      const std::int32_t a = tri[(i + 1) % 3];
      const std::int32_t b = tri[(i + 2) % 3];
      int shared = 0;
      for (std::int32_t v : other) shared += (v == a || v == b) ? 1 : 0;
      if (shared != 2) ++badNeighbour;
    }
  }
  EXPECT_EQ(clockwise, 0U) << what << ": triangles not counter-clockwise or degenerate";
  EXPECT_EQ(badNeighbour, 0U) << what << ": neighbours that do not share the opposite edge";
  EXPECT_EQ(std::count(used.begin(), used.end(), 0), 0) << what << ": vertices in no triangle";
}

//! The input points, and how many of them share a position with an earlier one (merged into
//! one vertex by the import).
struct ExpectedPoints {
  std::vector<MapPoint> points;  //!< every input point, in input order
  std::uint64_t merged = 0;      //!< points - distinct positions
  std::uint64_t distinct = 0;
  //! The shoalest depth of the points at (x, y): what DuplicateRule::Shoalest keeps.
  [[nodiscard]] double shoalestAt(double x, double y) const {
    double d = INFINITY;
    for (const auto& p : points) {
      if (p.x == x && p.y == y) d = std::min(d, p.depth);
    }
    return d;
  }
};

inline ExpectedPoints expectShoalest(std::vector<MapPoint> points) {
  ExpectedPoints e;
  std::vector<std::pair<double, double>> xy;
  xy.reserve(points.size());
  for (const auto& p : points) xy.emplace_back(p.x, p.y);
  std::sort(xy.begin(), xy.end());
  e.distinct = static_cast<std::uint64_t>(std::unique(xy.begin(), xy.end()) - xy.begin());
  e.merged = points.size() - e.distinct;
  e.points = std::move(points);
  return e;
}

//! The index of the TIN vertex within `tolM` of (north, east), or -1: among the corners of the
//! triangle that contains the point, else by a search of every vertex.
inline std::int64_t vertexAt(const terrain::TinTerrain& terrain, double north, double east, double tolM) {
  const terrain::Tin& tin = terrain.tin();
  terrain::TerrainHint hint;
  const std::int32_t t = terrain.locate(north, east, hint);
  std::int64_t vertex = -1;
  double best = tolM;
  auto consider = [&](std::size_t v) {
    const double d = std::hypot(tin.vertices[v].north - north, tin.vertices[v].east - east);
    if (d <= best) {
      best = d;
      vertex = static_cast<std::int64_t>(v);
    }
  };
  if (t >= 0) {
    for (std::int32_t v : tin.triangles[static_cast<std::size_t>(t)]) consider(static_cast<std::size_t>(v));
  }
  if (vertex < 0) {
    for (std::size_t v = 0; v < tin.vertices.size(); ++v) consider(v);
  }
  return vertex;
}

//! For `count` input points drawn with a seeded generator: a TIN vertex lies at the point
//! (within `positionTolM`), its depth is the expected (shoalest-merged) depth, and the TIN's
//! depth there (when the triangle found is unmasked) equals it to 1e-9 m. `viaDepthAt` counts
//! the samples also compared through depthAt.
inline void expectDepthsAtInputs(const terrain::TinTerrain& terrain, const ExpectedPoints& expected, std::uint32_t seed,
                                 int count, double positionTolM, std::size_t& viaDepthAt) {
  const terrain::Tin& tin = terrain.tin();
  std::mt19937 rng(seed);
  std::uniform_int_distribution<std::size_t> pick(0, expected.points.size() - 1);
  viaDepthAt = 0;
  for (int k = 0; k < count; ++k) {
    const std::size_t i = pick(rng);
    const MapPoint& p = expected.points[i];
    const double want = expected.shoalestAt(p.x, p.y);
    const double north = p.y - tin.frame.originY;
    const double east = p.x - tin.frame.originX;
    const std::int64_t vertex = vertexAt(terrain, north, east, positionTolM);
    ASSERT_GE(vertex, 0) << "input point " << i + 1 << " (" << p.x << ", " << p.y << ") is no vertex of the TIN";
    EXPECT_NEAR(tin.vertices[static_cast<std::size_t>(vertex)].depth, want, 1e-9) << "input point " << i + 1;
    terrain::TerrainHint hint;
    if (auto d = terrain.depthAt(north, east, hint)) {
      EXPECT_NEAR(*d, want, 1e-9) << "depthAt at input point " << i + 1;
      ++viaDepthAt;
    }
  }
}

//! Bounds of points in map coordinates.
struct Bounds {
  double minX = INFINITY, maxX = -INFINITY, minY = INFINITY, maxY = -INFINITY;
  void add(double x, double y) {
    minX = std::min(minX, x);
    maxX = std::max(maxX, x);
    minY = std::min(minY, y);
    maxY = std::max(maxY, y);
  }
};

//! The import report's bounds_map equals `b` to the report's millimetre rounding.
inline void expectBoundsMap(const nlohmann::json& report, const Bounds& b) {
  const auto& bm = report.at("bounds_map");
  EXPECT_NEAR(bm.at("x")[0].get<double>(), b.minX, 6e-4);
  EXPECT_NEAR(bm.at("x")[1].get<double>(), b.maxX, 6e-4);
  EXPECT_NEAR(bm.at("y")[0].get<double>(), b.minY, 6e-4);
  EXPECT_NEAR(bm.at("y")[1].get<double>(), b.maxY, 6e-4);
}

}  // namespace afm::test
