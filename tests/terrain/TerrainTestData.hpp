#pragma once
// Analytic point sets for the terrain tests, built with afm's own seeded random stream so
// every run sees the same points.
#include <cmath>
#include <cstdint>
#include <functional>
#include <numbers>
#include <vector>

#include "afm/core/Random.hpp"
#include "afm/terrain/Tin.hpp"

namespace afm::terrain::test {

using DepthFn = std::function<double(double north, double east)>;

//! A grid over [n0, n1] x [e0, e1] with `spacing`, interior points jittered by up to
//! `jitter` (a fraction of the spacing) in each direction. Points on the border move only
//! along it, so the convex hull is exactly the rectangle.
inline std::vector<Vertex> jitteredGrid(double n0, double n1, double e0, double e1, double spacing, double jitter,
                                        std::uint64_t seed, const DepthFn& depth) {
  RandomStream rng(seed);
  const int rows = static_cast<int>(std::lround((n1 - n0) / spacing));
  const int cols = static_cast<int>(std::lround((e1 - e0) / spacing));
  std::vector<Vertex> pts;
  for (int i = 0; i <= rows; ++i) {
    for (int j = 0; j <= cols; ++j) {
      double n = n0 + (n1 - n0) * i / rows;
      double e = e0 + (e1 - e0) * j / cols;
      const double dn = rng.uniform(-jitter, jitter) * spacing;
      const double de = rng.uniform(-jitter, jitter) * spacing;
      const bool cornerOrEdgeN = i == 0 || i == rows;
      const bool cornerOrEdgeE = j == 0 || j == cols;
      if (!cornerOrEdgeN) n += dn;
      if (!cornerOrEdgeE) e += de;
      pts.push_back({n, e, depth(n, e)});
    }
  }
  return pts;
}

//! Rings of radius k * dr (k = 1..rings) around (0, 0) plus the centre, each ring with about
//! one point per `spacing` of its circumference and a random rotation.
inline std::vector<Vertex> polarRings(int rings, double dr, double spacing, std::uint64_t seed, const DepthFn& depth) {
  RandomStream rng(seed);
  std::vector<Vertex> pts;
  pts.push_back({0.0, 0.0, depth(0.0, 0.0)});
  for (int k = 1; k <= rings; ++k) {
    const double r = k * dr;
    const int count = std::max(6, static_cast<int>(std::lround(2.0 * std::numbers::pi * r / spacing)));
    const double phase = rng.uniform(0.0, 2.0 * std::numbers::pi);
    for (int i = 0; i < count; ++i) {
      const double a = phase + 2.0 * std::numbers::pi * i / count;
      const double n = r * std::sin(a);
      const double e = r * std::cos(a);
      pts.push_back({n, e, depth(n, e)});
    }
  }
  return pts;
}

//! Twice the signed area of (a, b, p) in the east-north plane (> 0: p left of a->b).
inline double orient2(double an, double ae, double bn, double be, double pn, double pe) {
  return (be - ae) * (pn - an) - (bn - an) * (pe - ae);
}

}  // namespace afm::terrain::test
