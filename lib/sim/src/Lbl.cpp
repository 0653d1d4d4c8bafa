#include "afm/sim/Lbl.hpp"

#include <Eigen/Dense>

#include <bit>
#include <cmath>
#include <cstddef>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "afm/core/Error.hpp"

namespace afm::sim {
namespace {

//! Gauss-Newton stops once a step is shorter than this.
constexpr double kStepToleranceM = 1e-3;
//! A normal matrix whose eigenvalues differ by more than this factor has no usable inverse:
//! the weak axis would be determined 1000× worse than the strong one. Seen from 30 km, the
//! 300 m thesis array is at 8e4 (σ ≈ 300 m across the line of sight at 3 ms, long gated);
//! only beacons (nearly) on one line through the vehicle get here.
constexpr double kMaxCondition = 1e6;
//! Closer than this to a beacon, the direction to it is undefined and its row of the Jacobian
//! is left at zero.
constexpr double kMinDistanceM = 1e-9;

//! One reply: the beacon's horizontal position, the depth difference vehicle − beacon and the
//! measured slant range.
struct Range {
  double north;
  double east;
  double dz;
  double slantM;
};

struct Solution {
  FixStatus status = FixStatus::NoConvergence;
  double north = 0;
  double east = 0;
  Eigen::VectorXd residuals;  //!< ρ_i(p) − r_i at (north, east)
};

//! Residuals ρ_i(p) − r_i of the slant ranges and their Jacobian with respect to (n, e) at
//! p = (n, e), where ρ_i(p) = √(|p − b_i|² + dz_i²) with |·| horizontal: the rows are
//! (p − b_i)/ρ_i, the horizontal unit vector to the vehicle scaled by horizontal/slant range.
void linearise(const std::vector<Range>& ranges, double n, double e, Eigen::VectorXd& f, Eigen::MatrixX2d& j) {
  const auto m = static_cast<Eigen::Index>(ranges.size());
  f.resize(m);
  j.resize(m, 2);
  for (Eigen::Index i = 0; i < m; ++i) {
    const Range& r = ranges[static_cast<std::size_t>(i)];
    const double dn = n - r.north, de = e - r.east;
    const double rho = std::sqrt(dn * dn + de * de + r.dz * r.dz);
    f(i) = rho - r.slantM;
    if (rho > kMinDistanceM) {
      j(i, 0) = dn / rho;
      j(i, 1) = de / rho;
    } else {
      j(i, 0) = 0;
      j(i, 1) = 0;
    }
  }
}

//! False when the 2×2 normal matrix is singular or worse conditioned than kMaxCondition.
bool wellConditioned(const Eigen::Matrix2d& normal) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(normal, Eigen::EigenvaluesOnly);
  const double lo = eig.eigenvalues()(0), hi = eig.eigenvalues()(1);  // ascending
  return hi > 0 && lo > hi / kMaxCondition;
}

//! Gauss-Newton on Σ (ρ_i(p) − r_i)² from (n0, e0).
Solution gaussNewton(const std::vector<Range>& ranges, double n0, double e0, int maxIterations) {
  Solution s;
  s.north = n0;
  s.east = e0;
  Eigen::VectorXd f;
  Eigen::MatrixX2d j;
  bool converged = false;
  for (int it = 0; it < maxIterations && !converged; ++it) {
    linearise(ranges, s.north, s.east, f, j);
    const Eigen::Matrix2d normal = j.transpose() * j;
    if (!wellConditioned(normal)) {
      s.status = FixStatus::BadGeometry;
      s.residuals = f;
      return s;
    }
    const Eigen::Vector2d step = normal.ldlt().solve(-(j.transpose() * f));
    if (!step.allFinite()) {
      s.status = FixStatus::BadGeometry;
      s.residuals = f;
      return s;
    }
    s.north += step(0);
    s.east += step(1);
    converged = step.norm() < kStepToleranceM;
  }
  linearise(ranges, s.north, s.east, f, j);
  s.residuals = f;
  // Iterations that creep towards a point where the geometry degenerates (beacons in line with
  // the vehicle) converge only linearly and run out of iterations: that is bad geometry too.
  if (!wellConditioned(j.transpose() * j)) {
    s.status = FixStatus::BadGeometry;
  } else {
    s.status = converged ? FixStatus::Ok : FixStatus::NoConvergence;
  }
  return s;
}

double rms(const Eigen::VectorXd& v) {
  return v.size() == 0 ? 0.0 : std::sqrt(v.squaredNorm() / static_cast<double>(v.size()));
}

//! Up to this many replies, outlier rejection tries every subset of a size.
constexpr std::size_t kExhaustiveMax = 12;

//! The candidate sets of replies one smaller than `used`: every subset of that size of the
//! `n` replies when n ≤ kExhaustiveMax, otherwise `used` minus each of its members in turn.
std::vector<std::vector<std::size_t>> smallerSubsets(std::size_t n, const std::vector<std::size_t>& used) {
  std::vector<std::vector<std::size_t>> out;
  const std::size_t k = used.size() - 1;
  if (n <= kExhaustiveMax) {
    for (unsigned mask = 0; mask < (1U << n); ++mask) {
      if (static_cast<std::size_t>(std::popcount(mask)) != k) continue;
      std::vector<std::size_t> subset;
      for (std::size_t i = 0; i < n; ++i)
        if ((mask >> i) & 1U) subset.push_back(i);
      out.push_back(std::move(subset));
    }
  } else {
    for (std::size_t drop = 0; drop < used.size(); ++drop) {
      std::vector<std::size_t> subset = used;
      subset.erase(subset.begin() + static_cast<std::ptrdiff_t>(drop));
      out.push_back(std::move(subset));
    }
  }
  return out;
}

}  // namespace

double twoWayTravelTime(double north, double east, double depth, const Beacon& b, const LblParams& p) {
  const double dn = north - b.north, de = east - b.east, dd = depth - b.depth;
  return 2.0 * std::sqrt(dn * dn + de * de + dd * dd) / p.soundSpeedMps + p.turnaroundS;
}

const char* toString(FixStatus s) {
  switch (s) {
    case FixStatus::Ok:
      return "ok";
    case FixStatus::TooFewBeacons:
      return "too_few_beacons";
    case FixStatus::NoConvergence:
      return "no_convergence";
    case FixStatus::Gated:
      return "gated";
    case FixStatus::BadGeometry:
      return "bad_geometry";
  }
  return "unknown";
}

LblFix solveLblFix(const std::vector<double>& travelTimesS, const std::vector<Beacon>& beacons, double vehicleDepthM,
                   double priorNorth, double priorEast, const LblParams& p) {
  if (travelTimesS.size() != beacons.size()) {
    throw Error("solveLblFix: " + std::to_string(travelTimesS.size()) + " travel times for " +
                std::to_string(beacons.size()) + " beacons");
  }
  std::vector<Range> ranges;
  for (std::size_t i = 0; i < beacons.size(); ++i) {
    const double t = travelTimesS[i];
    if (!std::isfinite(t)) continue;  // no reply
    const double slant = 0.5 * p.soundSpeedMps * (t - p.turnaroundS);
    ranges.push_back({beacons[i].north, beacons[i].east, vehicleDepthM - beacons[i].depth, slant});
  }

  LblFix fix;
  fix.north = priorNorth;
  fix.east = priorEast;
  fix.beaconsUsed = static_cast<int>(ranges.size());
  if (ranges.size() < 3) {
    fix.status = FixStatus::TooFewBeacons;
    return fix;
  }

  Solution s = gaussNewton(ranges, priorNorth, priorEast, p.maxIterations);
  // While the residuals say a reply is bad and a spare is left, drop one more beacon: of the
  // subsets one beacon smaller, keep the one that solves with the smallest residual. Not simply
  // the beacon with the largest residual: least squares spreads one bad range over all the
  // residuals, and with one or two spare beacons the largest is often a good one. Up to
  // kExhaustiveMax beacons every subset of the size is tried (so two bad replies among five are
  // found even when dropping the wrong one first looks as good); beyond, only the current set
  // minus one. Every solve starts from the prior: the solution with a bad reply in it was
  // pulled away by it.
  std::vector<std::size_t> used(ranges.size());
  for (std::size_t i = 0; i < used.size(); ++i) used[i] = i;
  while (s.status == FixStatus::Ok && used.size() > 3 && rms(s.residuals) > p.maxResidualM) {
    std::optional<Solution> best;
    std::vector<std::size_t> bestSubset;
    for (const std::vector<std::size_t>& subset : smallerSubsets(ranges.size(), used)) {
      std::vector<Range> rest;
      rest.reserve(subset.size());
      for (std::size_t i : subset) rest.push_back(ranges[i]);
      Solution candidate = gaussNewton(rest, priorNorth, priorEast, p.maxIterations);
      if (candidate.status != FixStatus::Ok) continue;
      if (!best || candidate.residuals.squaredNorm() < best->residuals.squaredNorm()) {
        best = std::move(candidate);
        bestSubset = subset;
      }
    }
    if (!best) break;  // no smaller subset solves: keep the fix and its residual
    used = std::move(bestSubset);
    s = std::move(*best);
  }

  fix.status = s.status;
  fix.north = s.north;
  fix.east = s.east;
  fix.residualRmsM = rms(s.residuals);
  fix.beaconsUsed = static_cast<int>(used.size());
  fix.distanceFromPriorM = std::hypot(s.north - priorNorth, s.east - priorEast);
  if (fix.status == FixStatus::Ok && fix.distanceFromPriorM > p.gateM) fix.status = FixStatus::Gated;
  return fix;
}

double predictedFixRmsM(double north, double east, double depth, const std::vector<Beacon>& beacons,
                        const LblParams& p) {
  Eigen::Matrix2d normal = Eigen::Matrix2d::Zero();
  for (const Beacon& b : beacons) {
    const Eigen::Vector2d d(north - b.north, east - b.east);
    const double dz = depth - b.depth;
    const double slant = std::sqrt(d.squaredNorm() + dz * dz);
    if (slant <= kMinDistanceM) continue;
    const Eigen::Vector2d row = d / slant;  // horizontal part of the slant-range gradient
    normal += row * row.transpose();
  }
  const double det = normal.determinant();
  const double trace = normal.trace();
  if (!(det > 1e-12 * trace * trace)) return std::numeric_limits<double>::infinity();
  const double sigmaR = 0.5 * p.soundSpeedMps * p.timingNoiseS;
  return sigmaR * std::sqrt(trace / det);  // trace of the 2×2 inverse = trace / det
}

}  // namespace afm::sim
