#pragma once
//! An Odyssey II class survey AUV in the horizontal plane and in depth: first-order
//! surge, yaw-rate and pitch responses behind heading and depth PID loops, a minimum
//! speed for fin authority, a finite turning radius, and the speed loss and side-slip
//! of a turn. Local north-east-down frame, metres, seconds, radians.

namespace afm::sim {

struct VehicleParams {
  double minSpeedMps = 0.5;  //!< commands below are raised to it (no hovering: the fins need flow)
  double maxSpeedMps = 2.0;
  double turnRadiusM = 8.0;    //!< tightest turn: yaw rate never exceeds speed / radius
  double surgeTauS = 5.0;      //!< speed response time constant
  double yawTauS = 1.0;        //!< yaw-rate response time constant
  double pitchTauS = 1.5;      //!< pitch response time constant
  double maxPitchRad = 0.436;  //!< 25°
  double maxRudderRad = 0.35;  //!< rudder saturation; full rudder gives the tightest turn
  double turnSpeedLoss = 0.2;  //!< share of speed lost at full rudder (linear in |yaw rate| / max)
  double sideslipRad = 0.070;  //!< side-slip at full rudder (linear), 4°
  // Heading loop (rudder rad per rad of error, per rad/s of yaw rate, per rad·s).
  double kph = 0.5, kdh = 1.5, kih = 0.0;
  // Depth loop (pitch rad per m of error, per m/s of depth rate, per m·s).
  double kpp = 1.0, kdp = 0.9, kip = 0.2;
};

struct VehicleState {
  double north = 0, east = 0, depth = 0;  //!< true position, m
  double headingRad = 0;                  //!< true heading, clockwise from north
  double pitchRad = 0;                    //!< nose up positive
  double yawRateRadS = 0;
  double speedMps = 0;                           //!< speed through the water
  double sideslipRad = 0;                        //!< course through the water = heading − side-slip
  double groundNorthMps = 0, groundEastMps = 0;  //!< velocity over ground (water + current)
  double rudderRad = 0;
};

//! What the arbiter commands.
struct Command {
  double headingRad = 0;
  double depthM = 0;
  double speedMps = 0;
};

class Vehicle {
 public:
  Vehicle(const VehicleParams& params, const VehicleState& initial);
  //! Advances the vehicle by dt under `cmd`, a water current (m/s) and a surge acceleration
  //! disturbance (m/s²). `bottomDepthM` (if finite) stops the hull at the bottom: the
  //! vehicle rests on it, level, and keeps moving horizontally.
  void step(double dt, const Command& cmd, double currentNorthMps, double currentEastMps, double surgeDisturbance,
            double bottomDepthM);
  [[nodiscard]] const VehicleState& state() const { return s_; }
  [[nodiscard]] const VehicleParams& params() const { return p_; }
  //! True while the hull is on the bottom.
  [[nodiscard]] bool grounded() const { return grounded_; }
  //! The speed through the water along the body axis (what a speed log measures): speed·cos(side-slip).
  [[nodiscard]] double surgeMps() const;

 private:
  VehicleParams p_;
  VehicleState s_;
  double headingIntegral_ = 0;
  double depthIntegral_ = 0;
  bool grounded_ = false;
};

}  // namespace afm::sim
