#include "afm/sim/Navigator.hpp"

#include <cmath>
#include <limits>

namespace afm::sim {
namespace {

//! The covariance σr²·(HᵀH)⁻¹ of an LBL fix at (north, east, depth); false when singular.
bool fixCovariance(double north, double east, double depth, const NavigatorParams& p, std::array<double, 3>& r) {
  double a = 0, b = 0, c = 0;  // HᵀH = [[a, b], [b, c]]
  for (const auto& bc : p.beacons) {
    const double dn = north - bc.north, de = east - bc.east, dz = depth - bc.depth;
    const double slant = std::sqrt(dn * dn + de * de + dz * dz);
    if (slant < 1e-6) continue;
    const double hn = dn / slant, he = de / slant;
    a += hn * hn;
    b += hn * he;
    c += he * he;
  }
  const double det = a * c - b * b;
  if (!(det > 1e-12)) return false;
  const double sr = p.lbl.soundSpeedMps * p.lbl.timingNoiseS / 2;
  // A floor of 0.1 m keeps a noise-free array from claiming certainty.
  const double s2 = std::max(sr * sr, 0.01);
  r = {s2 * c / det, -s2 * b / det, s2 * a / det};
  return true;
}

}  // namespace

Navigator::Navigator(double north, double east, NavigatorParams params)
    : north_(north), east_(east), p_(std::move(params)) {
  const double s2 = p_.initialSigmaM * p_.initialSigmaM;
  cov_ = {s2, 0, s2};
}

double Navigator::sigmaM() const {
  return std::sqrt(cov_[0] + cov_[2]);
}

void Navigator::deadReckon(double dt, double compassHeadingRad, double speedLogMps, double pitchRad) {
  const double horizontal = speedLogMps * std::cos(pitchRad);
  north_ += horizontal * std::cos(compassHeadingRad) * dt;
  east_ += horizontal * std::sin(compassHeadingRad) * dt;
  const double q = p_.driftMps * p_.driftMps * dt;
  cov_[0] += q;
  cov_[2] += q;
}

LblFix Navigator::lblUpdate(const std::vector<double>& travelTimesS, double measuredDepthM) {
  LblParams solveParams = p_.lbl;
  solveParams.gateM = std::numeric_limits<double>::infinity();  // the filter gates statistically
  LblFix fix = solveLblFix(travelTimesS, p_.beacons, measuredDepthM, north_, east_, solveParams);
  if (!fix.ok()) return fix;
  std::array<double, 3> r{};
  if (!fixCovariance(fix.north, fix.east, measuredDepthM, p_, r)) {
    fix.status = FixStatus::BadGeometry;
    return fix;
  }
  // Innovation and its covariance S = P + R.
  const double vn = fix.north - north_, ve = fix.east - east_;
  const double sa = cov_[0] + r[0], sb = cov_[1] + r[1], sc = cov_[2] + r[2];
  const double det = sa * sc - sb * sb;
  const double ia = sc / det, ib = -sb / det, ic = sa / det;  // S⁻¹
  const double d2 = vn * (ia * vn + ib * ve) + ve * (ib * vn + ic * ve);
  if (d2 > p_.gateSigma * p_.gateSigma) {
    // Gated fixes that agree with one another, three in a row, mean the estimate is what is
    // wrong (a bad launch position, a long outage): re-initialise on the third.
    const bool agrees = gatedRun_ > 0 && std::hypot(fix.north - lastGatedNorth_, fix.east - lastGatedEast_) <
                                             p_.gateSigma * std::sqrt(r[0] + r[2]) + 1.0;
    gatedRun_ = agrees ? gatedRun_ + 1 : 1;
    lastGatedNorth_ = fix.north;
    lastGatedEast_ = fix.east;
    if (gatedRun_ < 3) {
      fix.status = FixStatus::Gated;
      return fix;
    }
    gatedRun_ = 0;
    north_ = fix.north;
    east_ = fix.east;
    cov_ = r;
    return fix;
  }
  gatedRun_ = 0;
  // K = P S⁻¹; x += K v; P = (I − K) P.
  const double ka = cov_[0] * ia + cov_[1] * ib, kb = cov_[0] * ib + cov_[1] * ic;
  const double kc = cov_[1] * ia + cov_[2] * ib, kd = cov_[1] * ib + cov_[2] * ic;
  north_ += ka * vn + kb * ve;
  east_ += kc * vn + kd * ve;
  const double pa = (1 - ka) * cov_[0] - kb * cov_[1];
  const double pb = (1 - ka) * cov_[1] - kb * cov_[2];
  const double pc = -kc * cov_[1] + (1 - kd) * cov_[2];
  cov_ = {pa, pb, pc};
  return fix;
}

void Navigator::gpsFix(double north, double east, double sigmaM) {
  north_ = north;
  east_ = east;
  cov_ = {sigmaM * sigmaM, 0, sigmaM * sigmaM};
}

}  // namespace afm::sim
