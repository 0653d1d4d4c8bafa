#include "afm/sim/Vehicle.hpp"

#include <algorithm>
#include <cmath>

#include "afm/core/Units.hpp"

namespace afm::sim {

Vehicle::Vehicle(const VehicleParams& params, const VehicleState& initial) : p_(params), s_(initial) {
  s_.speedMps = std::clamp(s_.speedMps, 0.0, p_.maxSpeedMps);
}

double Vehicle::surgeMps() const {
  return s_.speedMps * std::cos(s_.sideslipRad);
}

void Vehicle::step(double dt, const Command& cmd, double currentNorthMps, double currentEastMps,
                   double surgeDisturbance, double bottomDepthM) {
  // Heading loop: rudder from the heading error, its integral and the yaw rate.
  const double err = wrapPi(cmd.headingRad - s_.headingRad);
  const double iLimit = p_.kih > 0 ? p_.maxRudderRad / p_.kih : 0.0;
  headingIntegral_ = std::clamp(headingIntegral_ + err * dt, -iLimit, iLimit);
  const double rudder =
      std::clamp(p_.kph * err + p_.kih * headingIntegral_ - p_.kdh * s_.yawRateRadS, -p_.maxRudderRad, p_.maxRudderRad);
  s_.rudderRad = rudder;
  // Full rudder gives the tightest turn, whatever the speed: r = u / R.
  const double maxYawRate = s_.speedMps / p_.turnRadiusM;
  const double yawTarget = maxYawRate * rudder / p_.maxRudderRad;
  s_.yawRateRadS += (yawTarget - s_.yawRateRadS) * std::min(1.0, dt / p_.yawTauS);
  s_.yawRateRadS = std::clamp(s_.yawRateRadS, -maxYawRate, maxYawRate);
  const double turnShare = maxYawRate > 0 ? std::abs(s_.yawRateRadS) / maxYawRate : 0.0;

  // Surge: first order towards the command (within the vehicle's speed range), less the turn loss.
  const double commanded = std::clamp(cmd.speedMps, p_.minSpeedMps, p_.maxSpeedMps);
  const double target = commanded * (1.0 - p_.turnSpeedLoss * turnShare);
  s_.speedMps += (target - s_.speedMps) * std::min(1.0, dt / p_.surgeTauS) + surgeDisturbance * dt;
  s_.speedMps = std::clamp(s_.speedMps, 0.0, p_.maxSpeedMps);

  // Depth loop: pitch from the depth error (deeper wanted → nose down), its integral and the depth rate.
  const double depthRate = -s_.speedMps * std::sin(s_.pitchRad);
  const double derr = cmd.depthM - s_.depth;
  const double dLimit = p_.kip > 0 ? p_.maxPitchRad / p_.kip : 0.0;
  depthIntegral_ = std::clamp(depthIntegral_ + derr * dt, -dLimit, dLimit);
  const double pitchCmd =
      std::clamp(-(p_.kpp * derr + p_.kip * depthIntegral_) + p_.kdp * depthRate, -p_.maxPitchRad, p_.maxPitchRad);
  s_.pitchRad += (pitchCmd - s_.pitchRad) * std::min(1.0, dt / p_.pitchTauS);

  // Kinematics: the hull slips outward in a turn, so its course through the water lags the heading.
  s_.sideslipRad = p_.sideslipRad * (maxYawRate > 0 ? s_.yawRateRadS / maxYawRate : 0.0);
  const double course = s_.headingRad - s_.sideslipRad;
  const double horizontal = s_.speedMps * std::cos(s_.pitchRad);
  s_.groundNorthMps = horizontal * std::cos(course) + currentNorthMps;
  s_.groundEastMps = horizontal * std::sin(course) + currentEastMps;
  s_.north += s_.groundNorthMps * dt;
  s_.east += s_.groundEastMps * dt;
  s_.depth += -s_.speedMps * std::sin(s_.pitchRad) * dt;
  s_.headingRad = wrapTwoPi(s_.headingRad + s_.yawRateRadS * dt);

  if (s_.depth < 0) {  // at the surface
    s_.depth = 0;
    s_.pitchRad = std::min(s_.pitchRad, 0.0);
  }
  grounded_ = false;
  if (std::isfinite(bottomDepthM) && s_.depth >= bottomDepthM) {
    s_.depth = bottomDepthM;
    s_.pitchRad = std::max(s_.pitchRad, 0.0);
    grounded_ = true;
  }
}

}  // namespace afm::sim
