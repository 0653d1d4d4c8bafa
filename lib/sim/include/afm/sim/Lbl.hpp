#pragma once
//! Long-baseline acoustic navigation: two-way travel times from the vehicle to
//! fixed beacons, and the position fix a navigator solves from them. Local
//! frame (north, east, depth positive down), metres, seconds.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace afm::sim {

struct Beacon {
  double north = 0;
  double east = 0;
  double depth = 0;
};

struct LblParams {
  double soundSpeedMps = 1480;  //!< used both to simulate and to solve (the navigator knows it)
  double turnaroundS = 0.010;   //!< beacon reply delay, known and subtracted
  double timingNoiseS = 0.003;  //!< standard deviation of each two-way travel time
  double gateM = 15;            //!< a fix farther than this from the prior is rejected
  double maxResidualM = 3;      //!< a solution with a worse RMS range residual drops a beacon (if one is spare)
  int maxIterations = 20;       //!< Gauss-Newton iterations (near a beacon 10 are too few) per solve
};

//! The exact two-way travel time from a vehicle at (north, east, depth) to `b` and back,
//! including the turn-around delay: 2·|p − b| / c + turnaround. The vehicle is assumed
//! still during the exchange (at 1.5 m/s over 1 km it moves ≈ 2 m).
double twoWayTravelTime(double north, double east, double depth, const Beacon& b, const LblParams& p);

//! Why a fix was or was not accepted.
enum class FixStatus : std::uint8_t { Ok, TooFewBeacons, NoConvergence, Gated, BadGeometry };
const char* toString(FixStatus s);

struct LblFix {
  FixStatus status = FixStatus::TooFewBeacons;
  double north = 0;
  double east = 0;
  double residualRmsM = 0;        //!< RMS of the slant-range residuals at the solution
  int beaconsUsed = 0;            //!< replies in the final solve (after any dropped)
  double distanceFromPriorM = 0;  //!< |fix − prior| (0 for TooFewBeacons)
  [[nodiscard]] bool ok() const { return status == FixStatus::Ok; }
};

//! Solves a horizontal fix from measured two-way travel times (one per beacon; NaN or ±inf =
//! no reply) by Gauss-Newton least squares (Eigen), starting from `prior` (the dead-reckoned
//! position) and using the vehicle's measured depth. Each reply gives a slant range
//! r = c·(t − turnaround)/2, and the fix (n, e) minimises Σ (ρ_i − r_i)² with
//! ρ_i = √(|(n, e) − b_i|² + (depth − b_i.depth)²): the maximum-likelihood fix for equal,
//! independent timing noise, whose linearised error is what predictedFixRmsM gives. (Fitting
//! horizontal ranges √(r² − dz²) instead is the same far from the beacons, but amplifies and
//! biases the noise near one: over a beacon 8.5 m down, 24 % more RMS error and more than
//! twice the non-converged fixes with 3 ms noise.) Iterations stop when a step is under
//! 1 mm; `NoConvergence` when `maxIterations` pass first; `BadGeometry` when the normal
//! matrix is singular or has a condition number above 1e6 during the iterations or at
//! their end (beacons in line with the vehicle).
//!
//! If the RMS residual exceeds `maxResidualM` and more than 3 beacons replied, one beacon
//! is dropped and the fix solved again, from the prior, once per spare beacon while the
//! residual stays too large: of the subsets one smaller, the one whose solution has the
//! smallest residual is kept (every subset up to 12 replies, else the current set minus
//! each one). The beacon with the largest residual is often not the bad one: least squares
//! spreads a bad range over all residuals. With 3 replies nothing is dropped; the residual
//! is reported for the caller to judge.
//!
//! A fix farther than `gateM` from the prior is `Gated` (its position is still returned).
//! Needs at least 3 replies (2 give two mirror solutions): `TooFewBeacons` returns the prior
//! as the position. `NoConvergence` and `BadGeometry` return the last iterate, not to be
//! used. With all beacons on one line the fix is on the prior's side of it (the mirror image
//! fits as well). Throws afm::Error when the two vectors differ in length (a bug).
LblFix solveLblFix(const std::vector<double>& travelTimesS, const std::vector<Beacon>& beacons, double vehicleDepthM,
                   double priorNorth, double priorEast, const LblParams& p);

//! The RMS horizontal error (m) a fix at (north, east, depth) should have with timing noise
//! σt: each range has σr = c·σt/2 (two-way time halved), and the least-squares position
//! covariance is σr²·(HᵀH)⁻¹, where the rows of H are the horizontal unit vectors from the
//! beacons to the vehicle scaled by horizontal/slant range (the horizontal part of the
//! slant-range gradient). The RMS error is σr·√trace((HᵀH)⁻¹) (σr × HDOP). Infinite when
//! HᵀH is singular (fewer than 2 beacons, or all in line with the vehicle).
double predictedFixRmsM(double north, double east, double depth, const std::vector<Beacon>& beacons,
                        const LblParams& p);

}  // namespace afm::sim
