#pragma once
//! What the vehicle believes about its position: dead reckoning from the compass and
//! the speed log, corrected by LBL fixes through a position Kalman filter, and reset by
//! surface GPS fixes. The behaviors see only this estimate.
//!
//! The filter's state is the horizontal position. Dead reckoning grows its covariance by
//! q·dt per axis (q = drift², the unknown drift rate of dead reckoning — currents, biases).
//! A fix has the covariance σr²·(HᵀH)⁻¹ of the least-squares solution (σr = c·σt/2); it is
//! rejected when its innovation's Mahalanobis distance exceeds the gate, and three
//! consecutive rejected fixes that agree with one another re-initialise the filter.

#include <array>
#include <vector>

#include "afm/sim/Lbl.hpp"

namespace afm::sim {

struct NavigatorParams {
  bool useLbl = false;
  std::vector<Beacon> beacons;
  LblParams lbl;
  double driftMps = 0.2;     //!< assumed dead-reckoning drift rate (process noise), m/s
  double gateSigma = 3.7;    //!< innovation gate, in standard deviations (χ², 2 dof, ≈ 99.9 %)
  double initialSigmaM = 3;  //!< launch position uncertainty (a GPS fix), per axis
};

class Navigator {
 public:
  Navigator(double north, double east, NavigatorParams params);
  //! Dead reckoning over dt with the measured heading (rad), speed through the water (m/s)
  //! and pitch (rad): the speed along the hull, projected onto the horizontal.
  void deadReckon(double dt, double compassHeadingRad, double speedLogMps, double pitchRad = 0);
  //! Solves an LBL fix from travel times and, unless gated, blends it into the estimate.
  LblFix lblUpdate(const std::vector<double>& travelTimesS, double measuredDepthM);
  //! A surface GPS fix with standard deviation sigma per axis replaces the estimate.
  void gpsFix(double north, double east, double sigmaM);
  [[nodiscard]] double north() const { return north_; }
  [[nodiscard]] double east() const { return east_; }
  [[nodiscard]] bool usesLbl() const { return p_.useLbl; }
  //! The 1σ horizontal uncertainty the navigator claims, √trace(P).
  [[nodiscard]] double sigmaM() const;

 private:
  double north_, east_;
  NavigatorParams p_;
  std::array<double, 3> cov_;  // P = [[nn, ne], [ne, ee]] stored as nn, ne, ee
  int gatedRun_ = 0;
  double lastGatedNorth_ = 0, lastGatedEast_ = 0;
};

}  // namespace afm::sim
