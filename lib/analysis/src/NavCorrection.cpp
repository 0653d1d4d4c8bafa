#include "afm/analysis/NavCorrection.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>

#include <ceres/ceres.h>
#include <Eigen/Dense>

#include "afm/core/Error.hpp"
#include "afm/core/Numbers.hpp"

namespace afm::analysis {

namespace {

// ---------------------------------------------------------------------------------------------
// The dead reckoning as cumulative integrals. With the sample's heading and speed held until the
// next sample, U(t) = ∫ u_m (cos ψ_m, sin ψ_m) dt and S(t) = ∫ (cos ψ_m, sin ψ_m) dt are
// piecewise linear, and the whole model is p(t) = p0 + e0 + R(δψ)((1+k)U + bS) + ∫c dt.

struct Integrals {
  double u[2] = {0, 0};
  double s[2] = {0, 0};
};

class DeadReckoning {
 public:
  explicit DeadReckoning(const NavigationLog& log) : start_(log.start), navigated_(log.navigated) {
    const auto& smp = log.samples;
    const std::size_t n = smp.size();
    if (n < 2) {
      throw GeometryError("the navigation log has " + std::to_string(n) +
                          " dead-reckoning samples, but at least 2 are needed");
    }
    if (!log.navigated.empty() && log.navigated.size() != n) {
      throw ParseError("the navigation log has " + std::to_string(log.navigated.size()) + " navigated positions for " +
                       std::to_string(n) + " samples; give one per sample or none");
    }
    if (!std::isfinite(log.start.north) || !std::isfinite(log.start.east)) {
      throw ParseError("the navigation log's start position is not a finite number");
    }
    t_.resize(n);
    cum_.resize(n);
    Integrals c;
    for (std::size_t i = 0; i < n; ++i) {
      const auto& s = smp[i];
      if (!std::isfinite(s.timeS) || !std::isfinite(s.headingRad) || !std::isfinite(s.speedMps)) {
        throw ParseError("dead-reckoning sample " + std::to_string(i + 1) + " (time " + formatDouble(s.timeS) +
                         " s) has a time, heading or speed that is not a finite number");
      }
      if (i > 0) {
        const auto& p = smp[i - 1];
        if (!(s.timeS > p.timeS)) {
          throw ParseError("dead-reckoning sample " + std::to_string(i + 1) + " is at " + formatDouble(s.timeS) +
                           " s, not after sample " + std::to_string(i) + " at " + formatDouble(p.timeS) +
                           " s; sample times must increase");
        }
        // The previous sample's heading and speed held over [t_{i-1}, t_i).
        const double dt = s.timeS - p.timeS;
        const double cn = std::cos(p.headingRad) * dt, ce = std::sin(p.headingRad) * dt;
        c.u[0] += p.speedMps * cn;
        c.u[1] += p.speedMps * ce;
        c.s[0] += cn;
        c.s[1] += ce;
      }
      if (!navigated_.empty() && (!std::isfinite(navigated_[i].north) || !std::isfinite(navigated_[i].east))) {
        throw ParseError("navigated position " + std::to_string(i + 1) + " is not a finite number");
      }
      t_[i] = s.timeS;
      cum_[i] = c;
    }
  }

  [[nodiscard]] double startS() const { return t_.front(); }
  [[nodiscard]] double endS() const { return t_.back(); }
  [[nodiscard]] bool covers(double t) const { return t >= t_.front() && t <= t_.back(); }

  //! U and S at `t` (inside the span): linear between samples, as the held heading and speed make them.
  [[nodiscard]] Integrals at(double t) const {
    const std::size_t i = index(t);
    if (i + 1 >= t_.size()) return cum_.back();
    const double f = (t - t_[i]) / (t_[i + 1] - t_[i]);
    const Integrals& a = cum_[i];
    const Integrals& b = cum_[i + 1];
    Integrals c;
    for (std::size_t q = 0; q < 2; ++q) {
      c.u[q] = a.u[q] + f * (b.u[q] - a.u[q]);
      c.s[q] = a.s[q] + f * (b.s[q] - a.s[q]);
    }
    return c;
  }

  //! The navigated position at `t`: the logged one interpolated, or the integrated dead reckoning.
  [[nodiscard]] Point2 navigated(double t) const {
    if (navigated_.empty()) {
      const Integrals c = at(t);
      return {start_.north + c.u[0], start_.east + c.u[1]};
    }
    const std::size_t i = index(t);
    if (i + 1 >= t_.size()) return navigated_.back();
    const double f = (t - t_[i]) / (t_[i + 1] - t_[i]);
    const auto& a = navigated_[i];
    const auto& b = navigated_[i + 1];
    return {a.north + f * (b.north - a.north), a.east + f * (b.east - a.east)};
  }

  [[nodiscard]] const Point2& start() const { return start_; }

  template <class What>
  void requireCovers(double t, What&& what) const {
    if (!std::isfinite(t) || !covers(t)) {
      throw GeometryError(std::string(what()) + " at " + formatDouble(t) +
                          " s lies outside the navigation log's time span " + formatDouble(startS()) + "–" +
                          formatDouble(endS()) + " s");
    }
  }

 private:
  [[nodiscard]] std::size_t index(double t) const {
    auto it = std::upper_bound(t_.begin(), t_.end(), t);
    if (it == t_.begin()) return 0;
    return static_cast<std::size_t>(it - t_.begin()) - 1;
  }

  Point2 start_;
  std::vector<Point2> navigated_;
  std::vector<double> t_;
  std::vector<Integrals> cum_;
};

// Time spent in each current segment between the segment starts and `t`.
double overlap(const std::vector<double>& starts, double endS, std::size_t j, double t) {
  const double a = starts[j];
  const double b = j + 1 < starts.size() ? starts[j + 1] : endS;
  return std::clamp(t - a, 0.0, b - a);
}

// ---------------------------------------------------------------------------------------------
// Parameters: one scalar Ceres block each, so that any one can be held at zero.
constexpr std::size_t kE0n = 0, kE0e = 1, kHeading = 2, kScale = 3, kOffset = 4, kCurrent0 = 5;

// One observation: residual = M · (f·e0 + R(δψ)((1+k)ΔU + bΔS) + Σ o_j c_j − z), with M the
// whitening (rows × 2), ΔU, ΔS the integrals at t_A (minus those at t_B for a tie), f = 1 for a
// fix and 0 for a tie, and z the fix minus p0 (zero for a tie).
struct Observation {
  int rows = 2;
  double m[2][2] = {{0, 0}, {0, 0}};
  Integrals d;
  double e0Factor = 1;
  double z[2] = {0, 0};
  std::vector<std::pair<std::size_t, double>> overlaps;  // (segment, Δ time in it)
  std::vector<std::size_t> blocks;                       // parameter indices the residual uses
};

// Residual and, if `jac` is given, its derivative per block (jac[q] has `rows` entries).
void evaluate(const Observation& o, const double* const* p, double* r, double** jac) {
  const double e[2] = {*p[0], *p[1]};
  const double dpsi = *p[2], k = *p[3], b = *p[4];
  const double c = std::cos(dpsi), s = std::sin(dpsi);
  const double v[2] = {(1 + k) * o.d.u[0] + b * o.d.s[0], (1 + k) * o.d.u[1] + b * o.d.s[1]};
  double m[2] = {o.e0Factor * e[0] + c * v[0] - s * v[1] - o.z[0], o.e0Factor * e[1] + s * v[0] + c * v[1] - o.z[1]};
  for (std::size_t q = 0; q < o.overlaps.size(); ++q) {
    m[0] += o.overlaps[q].second * *p[5 + 2 * q];
    m[1] += o.overlaps[q].second * *p[6 + 2 * q];
  }
  auto whiten = [&](const double x[2], double* out) {
    for (int i = 0; i < o.rows; ++i) out[i] = o.m[i][0] * x[0] + o.m[i][1] * x[1];
  };
  whiten(m, r);
  if (jac == nullptr) return;
  const double dE0n[2] = {o.e0Factor, 0}, dE0e[2] = {0, o.e0Factor};
  const double dHead[2] = {-s * v[0] - c * v[1], c * v[0] - s * v[1]};
  const double dScale[2] = {c * o.d.u[0] - s * o.d.u[1], s * o.d.u[0] + c * o.d.u[1]};
  const double dOff[2] = {c * o.d.s[0] - s * o.d.s[1], s * o.d.s[0] + c * o.d.s[1]};
  const double* cols[5] = {dE0n, dE0e, dHead, dScale, dOff};
  for (std::size_t q = 0; q < 5; ++q) {
    if (jac[q] != nullptr) whiten(cols[q], jac[q]);
  }
  for (std::size_t q = 0; q < o.overlaps.size(); ++q) {
    const double on[2] = {o.overlaps[q].second, 0}, oe[2] = {0, o.overlaps[q].second};
    if (jac[5 + 2 * q] != nullptr) whiten(on, jac[5 + 2 * q]);
    if (jac[6 + 2 * q] != nullptr) whiten(oe, jac[6 + 2 * q]);
  }
}

class ObservationCost final : public ceres::CostFunction {
 public:
  explicit ObservationCost(const Observation& o) : o_(o) {
    set_num_residuals(o.rows);
    mutable_parameter_block_sizes()->assign(o.blocks.size(), 1);
  }
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    evaluate(o_, parameters, residuals, jacobians);
    return true;
  }

 private:
  const Observation& o_;
};

// ρ'(s) of the loss, s the squared whitened residual: the weight robust least squares gives it.
double lossWeight(RobustLoss loss, double a, double s) {
  switch (loss) {
    case RobustLoss::Huber:
      return s <= a * a ? 1.0 : a / std::sqrt(s);
    case RobustLoss::Cauchy:
      return 1.0 / (1.0 + s / (a * a));
    case RobustLoss::None:
      break;
  }
  return 1.0;
}

ceres::LossFunction* makeLoss(RobustLoss loss, double a) {
  switch (loss) {
    case RobustLoss::Huber:
      return new ceres::HuberLoss(a);
    case RobustLoss::Cauchy:
      return new ceres::CauchyLoss(a);
    case RobustLoss::None:
      break;
  }
  return nullptr;
}

struct Estimator {
  const NavCorrectionOptions& opt;
  std::vector<Observation> obs;
  std::vector<double> theta;
  std::vector<bool> free;  // estimated now
  std::size_t iterations = 0;

  [[nodiscard]] std::vector<const double*> pointers(const Observation& o) const {
    std::vector<const double*> p;
    p.reserve(o.blocks.size());
    for (std::size_t b : o.blocks) p.push_back(&theta[b]);
    return p;
  }

  void solve(RobustLoss loss) {
    ceres::Problem::Options po;
    po.loss_function_ownership = ceres::TAKE_OWNERSHIP;
    ceres::Problem problem(po);
    for (auto& o : obs) {
      std::vector<double*> p;
      for (std::size_t b : o.blocks) p.push_back(&theta[b]);
      problem.AddResidualBlock(new ObservationCost(o), makeLoss(loss, opt.robustScale), p);
    }
    bool any = false;
    for (std::size_t i = 0; i < theta.size(); ++i) {
      if (!problem.HasParameterBlock(&theta[i])) continue;
      if (free[i]) {
        any = true;
        if (i == kScale) {
          problem.SetParameterLowerBound(&theta[i], 0, -opt.maxSpeedScale);
          problem.SetParameterUpperBound(&theta[i], 0, opt.maxSpeedScale);
        }
      } else {
        problem.SetParameterBlockConstant(&theta[i]);
      }
    }
    if (!any) return;
    ceres::Solver::Options so;
    so.linear_solver_type = ceres::DENSE_QR;
    so.logging_type = ceres::SILENT;
    so.minimizer_progress_to_stdout = false;
    so.max_num_iterations = 200;
    so.function_tolerance = 1e-14;
    so.gradient_tolerance = 1e-14;
    so.parameter_tolerance = 1e-14;
    so.num_threads = 1;
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);
    iterations += summary.iterations.size();
    if (!summary.IsSolutionUsable()) {
      throw GeometryError("the navigation-bias solve failed: " + summary.message);
    }
  }

  void solveStages() {
    if (opt.loss == RobustLoss::Cauchy) solve(RobustLoss::Huber);  // a convex start for the Cauchy loss
    solve(opt.loss);
  }

  // The robustly weighted, whitened Jacobian over all parameters, columns scaled by `scale`.
  [[nodiscard]] Eigen::MatrixXd jacobian(const std::vector<double>& scale) const {
    std::size_t rows = 0;
    for (const auto& o : obs) rows += static_cast<std::size_t>(o.rows);
    Eigen::MatrixXd j = Eigen::MatrixXd::Zero(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(theta.size()));
    Eigen::Index row = 0;
    std::vector<std::array<double, 2>> cols;
    std::vector<double*> jp;
    for (const auto& o : obs) {
      cols.assign(o.blocks.size(), {0, 0});
      jp.clear();
      for (auto& c : cols) jp.push_back(c.data());
      double r[2] = {0, 0};
      const auto p = pointers(o);
      evaluate(o, p.data(), r, jp.data());
      const double w = std::sqrt(lossWeight(opt.loss, opt.robustScale, r[0] * r[0] + r[1] * r[1]));
      for (std::size_t q = 0; q < o.blocks.size(); ++q) {
        for (int i = 0; i < o.rows; ++i) {
          j(row + i, static_cast<Eigen::Index>(o.blocks[q])) +=
              w * cols[q][static_cast<std::size_t>(i)] * scale[o.blocks[q]];
        }
      }
      row += o.rows;
    }
    return j;
  }
};

Eigen::MatrixXd columns(const Eigen::MatrixXd& j, const std::vector<std::size_t>& idx) {
  Eigen::MatrixXd out(j.rows(), static_cast<Eigen::Index>(idx.size()));
  for (std::size_t c = 0; c < idx.size(); ++c)
    out.col(static_cast<Eigen::Index>(c)) = j.col(static_cast<Eigen::Index>(idx[c]));
  return out;
}

double condition(const Eigen::VectorXd& sv) {
  if (sv.size() == 0) return 0;
  const double mn = sv(sv.size() - 1);
  return mn > 0 ? sv(0) / mn : std::numeric_limits<double>::infinity();
}

// ---------------------------------------------------------------------------------------------

class ModelTrack final : public CorrectedTrack {
 public:
  ModelTrack(std::shared_ptr<const DeadReckoning> dr, NavBias bias)
      : drp_(std::move(dr)), dr_(*drp_), bias_(std::move(bias)) {}
  using CorrectedTrack::at;
  [[nodiscard]] Point2 at(double timeS) const override {
    dr_.requireCovers(timeS, [] { return "a corrected position"; });
    const Integrals c = dr_.at(timeS);
    const double cs = std::cos(bias_.headingBiasRad), sn = std::sin(bias_.headingBiasRad);
    const double k = bias_.speedScale, b = bias_.speedOffsetMps;
    const double v[2] = {(1 + k) * c.u[0] + b * c.s[0], (1 + k) * c.u[1] + b * c.s[1]};
    Point2 p{dr_.start().north + bias_.initialOffset.north + cs * v[0] - sn * v[1],
             dr_.start().east + bias_.initialOffset.east + sn * v[0] + cs * v[1]};
    for (std::size_t j = 0; j < bias_.currentMps.size(); ++j) {
      const double o = overlap(bias_.segmentStartS, dr_.endS(), j, timeS);
      p.north += o * bias_.currentMps[j].north;
      p.east += o * bias_.currentMps[j].east;
    }
    return p;
  }
  [[nodiscard]] Point2 shift(double timeS) const override {
    const Point2 p = at(timeS);
    const Point2 n = dr_.navigated(timeS);
    return {p.north - n.north, p.east - n.east};
  }

 private:
  std::shared_ptr<const DeadReckoning> drp_;
  const DeadReckoning& dr_;
  NavBias bias_;
};

class LinearTrack final : public CorrectedTrack {
 public:
  LinearTrack(const NavigationLog& log, std::span<const AbsoluteFix> fixes) : dr_(log) {
    if (fixes.empty()) throw GeometryError("the linear method needs at least one absolute fix");
    std::vector<std::pair<double, Point2>> d;
    for (std::size_t i = 0; i < fixes.size(); ++i) {
      const auto& f = fixes[i];
      if (!std::isfinite(f.position.north) || !std::isfinite(f.position.east)) {
        throw ParseError("fix " + std::to_string(i + 1) + " has a position that is not a finite number");
      }
      dr_.requireCovers(
          f.timeS, [&] { return "fix " + std::to_string(i + 1) + (f.source.empty() ? "" : " (" + f.source + ")"); });
      const Point2 n = dr_.navigated(f.timeS);
      d.push_back({f.timeS, {f.position.north - n.north, f.position.east - n.east}});
    }
    std::stable_sort(d.begin(), d.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    // Fixes at one time: their mean misfit.
    for (std::size_t i = 0; i < d.size();) {
      std::size_t j = i;
      Point2 sum;
      while (j < d.size() && d[j].first == d[i].first) {
        sum.north += d[j].second.north;
        sum.east += d[j].second.east;
        ++j;
      }
      const double n = static_cast<double>(j - i);
      times_.push_back(d[i].first);
      jumps_.push_back({sum.north / n, sum.east / n});
      i = j;
    }
  }
  using CorrectedTrack::at;
  [[nodiscard]] Point2 at(double timeS) const override {
    const Point2 s = shift(timeS);
    const Point2 n = dr_.navigated(timeS);
    return {n.north + s.north, n.east + s.east};
  }
  [[nodiscard]] Point2 shift(double timeS) const override {
    dr_.requireCovers(timeS, [] { return "a corrected position"; });
    if (timeS <= times_.front()) return jumps_.front();
    if (timeS >= times_.back()) return jumps_.back();
    const auto it = std::upper_bound(times_.begin(), times_.end(), timeS);
    const std::size_t i = static_cast<std::size_t>(it - times_.begin()) - 1;
    const double f = (timeS - times_[i]) / (times_[i + 1] - times_[i]);
    return {jumps_[i].north + f * (jumps_[i + 1].north - jumps_[i].north),
            jumps_[i].east + f * (jumps_[i + 1].east - jumps_[i].east)};
  }

 private:
  DeadReckoning dr_;
  std::vector<double> times_;
  std::vector<Point2> jumps_;
};

void validateFixes(const DeadReckoning& dr, std::span<const AbsoluteFix> fixes) {
  for (std::size_t i = 0; i < fixes.size(); ++i) {
    const auto& f = fixes[i];
    std::string what = "fix " + std::to_string(i + 1) + (f.source.empty() ? "" : " (" + f.source + ")");
    if (!std::isfinite(f.position.north) || !std::isfinite(f.position.east)) {
      throw ParseError(what + " has a position that is not a finite number");
    }
    if (!(f.sigmaM > 0) || !std::isfinite(f.sigmaM)) {
      throw ParseError(what + " has sigma " + formatDouble(f.sigmaM) + " m, but it should be a number greater than 0");
    }
    dr.requireCovers(f.timeS, [&] { return what; });
  }
}

std::array<double, 2> unitNormal(const RelocationTie& t, std::size_t i) {
  const double n = std::hypot(t.normal->north, t.normal->east);
  if (!(n > 0) || !std::isfinite(n)) {
    throw ParseError("tie " + std::to_string(i + 1) + " has a normal of zero length or not finite; give a direction");
  }
  return {t.normal->north / n, t.normal->east / n};
}

void validateTies(const DeadReckoning& dr, std::span<const RelocationTie> ties) {
  for (std::size_t i = 0; i < ties.size(); ++i) {
    const auto& t = ties[i];
    const std::string what = "tie " + std::to_string(i + 1);
    if (!(t.sigmaM > 0) || !std::isfinite(t.sigmaM)) {
      throw ParseError(what + " has sigma " + formatDouble(t.sigmaM) + " m, but it should be a number greater than 0");
    }
    dr.requireCovers(t.timeAS, [&] { return what + "'s first time"; });
    dr.requireCovers(t.timeBS, [&] { return what + "'s second time"; });
    if (t.timeB2S) {
      dr.requireCovers(*t.timeB2S, [&] { return what + "'s third time"; });
      if (!(t.fractionB >= 0 && t.fractionB <= 1)) {
        throw ParseError(what + " has the fraction " + formatDouble(t.fractionB) + ", but it should be from 0 to 1");
      }
    }
    if (t.normal) unitNormal(t, i);
  }
}

void validateOptions(const NavCorrectionOptions& o) {
  auto positive = [](double v, const char* name, const char* unit) {
    if (!(v > 0) || !std::isfinite(v)) {
      throw UsageError(std::string(name) + " is " + formatDouble(v) + ", but should be greater than 0" + unit);
    }
  };
  positive(o.robustScale, "the robust loss scale", " (in units of σ)");
  positive(o.rankTolerance, "the rank tolerance", "");
  positive(o.typicalOffsetM, "the typical offset", " m");
  positive(o.typicalHeadingRad, "the typical heading bias", " rad");
  positive(o.typicalScale, "the typical speed scale", "");
  positive(o.maxSpeedScale, "the largest speed scale", "");
  positive(o.typicalSpeedOffsetMps, "the typical speed offset", " m/s");
  positive(o.typicalCurrentMps, "the typical current", " m/s");
  if (!(o.minCurrentSegmentS >= 0) || !std::isfinite(o.minCurrentSegmentS)) {
    throw UsageError("the shortest current segment is " + formatDouble(o.minCurrentSegmentS) +
                     " s, but should be 0 s or more");
  }
  if (!o.estimateInitialOffset && !o.estimateHeadingBias && !o.estimateSpeedScale && !o.estimateSpeedOffset &&
      !o.estimateCurrent) {
    throw UsageError(
        "no parameter is to be estimated; ask for at least one of initial offset, heading bias, speed scale, speed "
        "offset and current");
  }
}

}  // namespace

std::vector<Point2> CorrectedTrack::at(std::span<const double> timesS) const {
  std::vector<Point2> out;
  out.reserve(timesS.size());
  for (double t : timesS) out.push_back(at(t));
  return out;
}

std::unique_ptr<CorrectedTrack> correctedTrack(const NavigationLog& log, const NavBias& bias) {
  if (bias.currentMps.size() != bias.segmentStartS.size()) {
    throw UsageError("the bias has " + std::to_string(bias.currentMps.size()) + " currents for " +
                     std::to_string(bias.segmentStartS.size()) + " segment starts; give one per segment");
  }
  return std::make_unique<ModelTrack>(std::make_shared<const DeadReckoning>(log), bias);
}

std::unique_ptr<CorrectedTrack> linearCorrection(const NavigationLog& log, std::span<const AbsoluteFix> fixes) {
  return std::make_unique<LinearTrack>(log, fixes);
}

ResidualStats residualStats(const CorrectedTrack& track, std::span<const AbsoluteFix> fixes,
                            std::span<const RelocationTie> ties) {
  ResidualStats st;
  st.fixes = fixes.size();
  st.ties = ties.size();
  double fix2 = 0, tie2 = 0, w2 = 0;
  std::size_t rows = 0;
  for (const auto& f : fixes) {
    const Point2 p = track.at(f.timeS);
    const double dn = p.north - f.position.north, de = p.east - f.position.east;
    fix2 += dn * dn + de * de;
    w2 += (dn * dn + de * de) / (f.sigmaM * f.sigmaM);
    rows += 2;
  }
  for (std::size_t i = 0; i < ties.size(); ++i) {
    const auto& t = ties[i];
    const Point2 a = track.at(t.timeAS);
    Point2 b = track.at(t.timeBS);
    if (t.timeB2S) {
      const Point2 b2 = track.at(*t.timeB2S);
      b = {b.north + t.fractionB * (b2.north - b.north), b.east + t.fractionB * (b2.east - b.east)};
    }
    const double dn = a.north - b.north, de = a.east - b.east;
    double m2 = dn * dn + de * de;
    if (t.normal) {
      const auto n = unitNormal(t, i);
      const double along = n[0] * dn + n[1] * de;
      m2 = along * along;
      rows += 1;
    } else {
      rows += 2;
    }
    tie2 += m2;
    w2 += m2 / (t.sigmaM * t.sigmaM);
  }
  if (!fixes.empty()) st.fixRmsM = std::sqrt(fix2 / static_cast<double>(fixes.size()));
  if (!ties.empty()) st.tieRmsM = std::sqrt(tie2 / static_cast<double>(ties.size()));
  if (rows > 0) st.whitenedRms = std::sqrt(w2 / static_cast<double>(rows));
  return st;
}

NavCorrectionResult estimateNavBias(const NavigationLog& log, std::span<const AbsoluteFix> fixes,
                                    std::span<const RelocationTie> ties, const NavCorrectionOptions& options) {
  validateOptions(options);
  const auto drp = std::make_shared<const DeadReckoning>(log);
  const DeadReckoning& dr = *drp;
  if (fixes.empty() && ties.empty()) {
    throw GeometryError(
        "there are no absolute fixes and no relocation ties to estimate the navigation bias from; give at least one");
  }
  validateFixes(dr, fixes);
  validateTies(dr, ties);

  // Current segments: one, or split at fixes at least minCurrentSegmentS from either end.
  NavBias bias;
  bias.segmentStartS.push_back(dr.startS());
  if (options.currentModel == CurrentModel::PiecewiseBetweenFixes) {
    std::vector<double> ft;
    for (const auto& f : fixes) ft.push_back(f.timeS);
    std::sort(ft.begin(), ft.end());
    for (double t : ft) {
      if (t - bias.segmentStartS.back() >= options.minCurrentSegmentS && dr.endS() - t >= options.minCurrentSegmentS &&
          t > bias.segmentStartS.back() && t < dr.endS()) {
        bias.segmentStartS.push_back(t);
      }
    }
  }
  const std::size_t nSeg = bias.segmentStartS.size();
  bias.currentMps.assign(nSeg, {});
  const std::size_t nPar = kCurrent0 + 2 * nSeg;

  Estimator est{options, {}, std::vector<double>(nPar, 0.0), std::vector<bool>(nPar, false), 0};
  est.obs.reserve(fixes.size() + ties.size());
  auto addOverlaps = [&](Observation& o, double ta, std::optional<double> tb, std::optional<double> tb2, double f) {
    for (std::size_t j = 0; j < nSeg; ++j) {
      double d = overlap(bias.segmentStartS, dr.endS(), j, ta);
      if (tb) {
        double ob = overlap(bias.segmentStartS, dr.endS(), j, *tb);
        if (tb2) ob += f * (overlap(bias.segmentStartS, dr.endS(), j, *tb2) - ob);
        d -= ob;
      }
      if (d != 0) o.overlaps.emplace_back(j, d);
    }
    o.blocks = {kE0n, kE0e, kHeading, kScale, kOffset};
    for (const auto& [j, d] : o.overlaps) {
      o.blocks.push_back(kCurrent0 + 2 * j);
      o.blocks.push_back(kCurrent0 + 2 * j + 1);
    }
  };
  for (const auto& f : fixes) {
    Observation o;
    o.rows = 2;
    o.m[0][0] = o.m[1][1] = 1.0 / f.sigmaM;
    o.d = dr.at(f.timeS);
    o.e0Factor = 1;
    o.z[0] = f.position.north - log.start.north;
    o.z[1] = f.position.east - log.start.east;
    addOverlaps(o, f.timeS, std::nullopt, std::nullopt, 0);
    est.obs.push_back(std::move(o));
  }
  for (std::size_t i = 0; i < ties.size(); ++i) {
    const auto& t = ties[i];
    Observation o;
    const Integrals a = dr.at(t.timeAS);
    Integrals b = dr.at(t.timeBS);
    if (t.timeB2S) {
      const Integrals b2 = dr.at(*t.timeB2S);
      for (int q = 0; q < 2; ++q) {
        b.u[q] += t.fractionB * (b2.u[q] - b.u[q]);
        b.s[q] += t.fractionB * (b2.s[q] - b.s[q]);
      }
    }
    for (int q = 0; q < 2; ++q) {
      o.d.u[q] = a.u[q] - b.u[q];
      o.d.s[q] = a.s[q] - b.s[q];
    }
    o.e0Factor = 0;
    if (t.normal) {
      const auto n = unitNormal(t, i);
      o.rows = 1;
      o.m[0][0] = n[0] / t.sigmaM;
      o.m[0][1] = n[1] / t.sigmaM;
    } else {
      o.rows = 2;
      o.m[0][0] = o.m[1][1] = 1.0 / t.sigmaM;
    }
    addOverlaps(o, t.timeAS, t.timeBS, t.timeB2S, t.fractionB);
    est.obs.push_back(std::move(o));
  }

  // Names, units, typical magnitudes, what is asked for, and the order in which parameters are
  // admitted: the offset first, then the current, then heading, scale and speed offset (the
  // biases a current or a scale can stand in for are the ones held when the data cannot tell).
  std::vector<std::string> names(nPar), units(nPar);
  std::vector<double> scale(nPar);
  std::vector<bool> asked(nPar, false);
  names[kE0n] = "initial offset north";
  names[kE0e] = "initial offset east";
  names[kHeading] = "heading bias";
  names[kScale] = "speed scale";
  names[kOffset] = "speed offset";
  units[kE0n] = units[kE0e] = "m";
  units[kHeading] = "rad";
  units[kScale] = "1";
  units[kOffset] = "m/s";
  scale[kE0n] = scale[kE0e] = options.typicalOffsetM;
  scale[kHeading] = options.typicalHeadingRad;
  scale[kScale] = options.typicalScale;
  scale[kOffset] = options.typicalSpeedOffsetMps;
  asked[kE0n] = asked[kE0e] = options.estimateInitialOffset;
  asked[kHeading] = options.estimateHeadingBias;
  asked[kScale] = options.estimateSpeedScale;
  asked[kOffset] = options.estimateSpeedOffset;
  std::vector<std::size_t> order = {kE0n, kE0e};
  for (std::size_t j = 0; j < nSeg; ++j) {
    const std::string seg = nSeg > 1 ? ", segment " + std::to_string(j + 1) : "";
    names[kCurrent0 + 2 * j] = "current north" + seg;
    names[kCurrent0 + 2 * j + 1] = "current east" + seg;
    for (std::size_t a = 0; a < 2; ++a) {
      units[kCurrent0 + 2 * j + a] = "m/s";
      scale[kCurrent0 + 2 * j + a] = options.typicalCurrentMps;
      asked[kCurrent0 + 2 * j + a] = options.estimateCurrent;
      order.push_back(kCurrent0 + 2 * j + a);
    }
  }
  order.insert(order.end(), {kHeading, kScale, kOffset});

  // Fewer than two absolute fixes leave the map free to rotate and scale about its one fixed
  // point (about any point, with none): the ties and that fix hold whatever δψ and k are, and at
  // a nearly constant speed b stands in for k. That is structure, not a question for the rank
  // test below, which a tie's fixed normal can bend into a spurious answer: hold them, name them.
  std::vector<bool> gauge(nPar, false);
  if (fixes.size() < 2) gauge[kHeading] = gauge[kScale] = gauge[kOffset] = true;

  // 1. Solve for everything asked for that the data can determine at all.
  est.free = asked;
  for (std::size_t i = 0; i < nPar; ++i) {
    if (gauge[i]) est.free[i] = false;
  }
  est.solveStages();

  // 2. Observability at that solution: rank and condition of the scaled Jacobian, then admit
  // parameters in order while each keeps the matrix well conditioned and every admitted 1σ
  // within its typical magnitude.
  NavCorrectionResult res;
  std::vector<std::size_t> askedIdx;
  for (std::size_t i : order) {
    if (asked[i]) askedIdx.push_back(i);
  }
  res.parametersAsked = askedIdx.size();
  const std::vector<std::size_t> askedAll = askedIdx;
  std::erase_if(askedIdx, [&](std::size_t i) { return gauge[i]; });
  {
    const Eigen::MatrixXd j = est.jacobian(scale);
    const Eigen::MatrixXd ja = columns(j, askedIdx);
    const Eigen::VectorXd sv = Eigen::JacobiSVD<Eigen::MatrixXd>(ja).singularValues();
    const double smax = sv.size() > 0 ? sv(0) : 0;
    res.rank = 0;
    for (Eigen::Index i = 0; i < sv.size(); ++i) {
      if (sv(i) > options.rankTolerance * smax) ++res.rank;
    }
    res.conditionNumberAsked = res.rank < res.parametersAsked ? std::numeric_limits<double>::infinity() : condition(sv);
    std::vector<std::size_t> chosen;
    for (std::size_t p : askedAll) {
      if (gauge[p]) {
        res.undetermined.push_back(names[p]);
        continue;
      }
      std::vector<std::size_t> cand = chosen;
      cand.push_back(p);
      const Eigen::MatrixXd jc = columns(j, cand);
      const Eigen::VectorXd s = Eigen::JacobiSVD<Eigen::MatrixXd>(jc).singularValues();
      bool ok = smax > 0 && s(s.size() - 1) > options.rankTolerance * smax;
      if (ok) {
        // Determined: its 1σ within its typical magnitude, or its estimate (all asked free)
        // that many σ from zero: holding a parameter the data put far from zero at zero
        // would bend the others to make up for it.
        const Eigen::MatrixXd cov = (jc.transpose() * jc).inverse();
        for (Eigen::Index q = 0; q < cov.rows(); ++q) {
          const double sigma = std::sqrt(cov(q, q));
          const std::size_t iq = cand[static_cast<std::size_t>(q)];
          ok = ok && (sigma <= 1.0 || std::abs(est.theta[iq] / scale[iq]) >= options.significantSigmas * sigma);
        }
      }
      if (ok) {
        chosen.push_back(p);
      } else {
        res.undetermined.push_back(names[p]);
      }
    }
    est.free.assign(nPar, false);
    for (std::size_t p : chosen) est.free[p] = true;
  }

  // 3. Re-solve with the undetermined parameters held at zero.
  for (std::size_t i = 0; i < nPar; ++i) {
    if (!est.free[i]) est.theta[i] = 0;
  }
  if (!res.undetermined.empty()) est.solveStages();
  // A speed scale on its bound is what the data cannot tell (e.g. the launch and recovery
  // fixes with relocation ties): name it, hold it at zero, solve again.
  if (est.free[kScale] &&
      std::abs(std::abs(est.theta[kScale]) - options.maxSpeedScale) < 1e-6 * options.maxSpeedScale) {
    est.free[kScale] = false;
    est.theta[kScale] = 0;
    res.undetermined.push_back(names[kScale] + " (on its bound of ±" + formatDouble(options.maxSpeedScale) + ")");
    est.solveStages();
  }

  // 4. Covariance from the solver, over the estimated parameters.
  std::vector<std::size_t> freeIdx;
  for (std::size_t i : order) {
    if (est.free[i]) freeIdx.push_back(i);
  }
  res.covariance.assign(nPar, std::vector<double>(nPar, 0.0));
  if (!freeIdx.empty()) {
    ceres::Problem::Options po;
    po.loss_function_ownership = ceres::TAKE_OWNERSHIP;
    ceres::Problem problem(po);
    for (auto& o : est.obs) {
      std::vector<double*> p;
      for (std::size_t b : o.blocks) p.push_back(&est.theta[b]);
      problem.AddResidualBlock(new ObservationCost(o), makeLoss(options.loss, options.robustScale), p);
    }
    for (std::size_t i = 0; i < nPar; ++i) {
      if (problem.HasParameterBlock(&est.theta[i]) && !est.free[i]) problem.SetParameterBlockConstant(&est.theta[i]);
    }
    ceres::Covariance::Options co;
    co.algorithm_type = ceres::DENSE_SVD;
    co.num_threads = 1;
    ceres::Covariance covariance(co);
    std::vector<std::pair<const double*, const double*>> pairs;
    for (std::size_t a = 0; a < freeIdx.size(); ++a) {
      for (std::size_t b = a; b < freeIdx.size(); ++b)
        pairs.emplace_back(&est.theta[freeIdx[a]], &est.theta[freeIdx[b]]);
    }
    if (!covariance.Compute(pairs, &problem)) {
      throw GeometryError("the covariance of the navigation bias could not be computed; the data do not determine it");
    }
    for (std::size_t a = 0; a < freeIdx.size(); ++a) {
      for (std::size_t b = a; b < freeIdx.size(); ++b) {
        double v = 0;
        covariance.GetCovarianceBlock(&est.theta[freeIdx[a]], &est.theta[freeIdx[b]], &v);
        res.covariance[freeIdx[a]][freeIdx[b]] = res.covariance[freeIdx[b]][freeIdx[a]] = v;
      }
    }
    const Eigen::MatrixXd jf = columns(est.jacobian(scale), freeIdx);
    res.conditionNumber = condition(Eigen::JacobiSVD<Eigen::MatrixXd>(jf).singularValues());
  }

  // 5. The result.
  bias.initialOffset = {est.theta[kE0n], est.theta[kE0e]};
  bias.headingBiasRad = est.theta[kHeading];
  bias.speedScale = est.theta[kScale];
  bias.speedOffsetMps = est.theta[kOffset];
  for (std::size_t j = 0; j < nSeg; ++j) {
    bias.currentMps[j] = {est.theta[kCurrent0 + 2 * j], est.theta[kCurrent0 + 2 * j + 1]};
  }
  for (std::size_t i = 0; i < nPar; ++i) {
    NavParameter p;
    p.name = names[i];
    p.unit = units[i];
    p.value = est.theta[i];
    p.sigma = std::sqrt(std::max(0.0, res.covariance[i][i]));
    p.estimated = est.free[i];
    p.undetermined = asked[i] && !est.free[i];
    res.parameters.push_back(std::move(p));
  }
  for (const auto& o : est.obs) {
    double r[2] = {0, 0};
    const auto p = est.pointers(o);
    evaluate(o, p.data(), r, nullptr);
    if (std::sqrt(r[0] * r[0] + r[1] * r[1]) > options.robustScale) ++res.downWeighted;
  }
  res.iterations = est.iterations;
  NavBias zero;
  zero.segmentStartS = bias.segmentStartS;
  zero.currentMps.assign(nSeg, {});
  res.before = residualStats(ModelTrack(drp, zero), fixes, ties);
  res.bias = std::move(bias);
  res.after = residualStats(ModelTrack(drp, res.bias), fixes, ties);
  return res;
}

namespace {

// The nearest point of the polyline `line` to `p`, as (segment, fraction along it, distance);
// segment is npos when the nearest point is an end of the polyline (no normal there).
struct Nearest {
  std::size_t segment = static_cast<std::size_t>(-1);
  double fraction = 0;
  double distanceM = std::numeric_limits<double>::infinity();
};

Nearest nearestOnPolyline(const std::vector<Point2>& line, const Point2& p) {
  Nearest best;
  bool atEnd = true;
  for (std::size_t i = 0; i + 1 < line.size(); ++i) {
    const double dn = line[i + 1].north - line[i].north, de = line[i + 1].east - line[i].east;
    const double len2 = dn * dn + de * de;
    if (!(len2 > 0)) continue;
    const double f = std::clamp(((p.north - line[i].north) * dn + (p.east - line[i].east) * de) / len2, 0.0, 1.0);
    const double d = std::hypot(line[i].north + f * dn - p.north, line[i].east + f * de - p.east);
    if (d < best.distanceM) {
      best = {i, f, d};
      atEnd = (i == 0 && f == 0.0) || (i + 2 == line.size() && f == 1.0);
    }
  }
  if (atEnd) best.segment = static_cast<std::size_t>(-1);
  return best;
}

}  // namespace

ContourTieResult estimateWithContourTies(const NavigationLog& log, std::span<const AbsoluteFix> fixes,
                                         std::span<const ContourPass> passes, const NavCorrectionOptions& options,
                                         const TieMatchOptions& match) {
  if (!(match.maxDistanceM > 0) || !std::isfinite(match.maxDistanceM)) {
    throw UsageError("the largest tie distance is " + formatDouble(match.maxDistanceM) +
                     " m, but should be greater than 0 m");
  }
  if (!(match.sigmaM > 0) || !std::isfinite(match.sigmaM)) {
    throw UsageError("the tie sigma is " + formatDouble(match.sigmaM) + " m, but should be greater than 0 m");
  }
  if (match.maxIterations < 1) {
    throw UsageError("the number of matching rounds is " + std::to_string(match.maxIterations) +
                     ", but should be at least 1");
  }
  const DeadReckoning dr(log);  // validates the log
  for (std::size_t k = 0; k < passes.size(); ++k) {
    for (std::size_t e = 0; e < passes[k].edgelTimesS.size(); ++e) {
      dr.requireCovers(passes[k].edgelTimesS[e],
                       [&] { return "edgel " + std::to_string(e + 1) + " of pass " + std::to_string(k + 1); });
    }
  }
  ContourTieResult out;
  NavBias bias;
  bias.segmentStartS = {dr.startS()};
  bias.currentMps = {{0, 0}};
  if (!fixes.empty()) {
    out.estimate = estimateNavBias(log, fixes, {}, options);
    bias = out.estimate.bias;
  }
  // (pass, edgel, other pass, segment) of each tie, to tell when the matching stops changing.
  std::vector<std::array<std::size_t, 4>> previous;
  for (int round = 1; round <= match.maxIterations; ++round) {
    const auto track = correctedTrack(log, bias);
    std::vector<std::vector<Point2>> lines(passes.size());
    for (std::size_t k = 0; k < passes.size(); ++k) lines[k] = track->at(passes[k].edgelTimesS);
    std::vector<RelocationTie> ties;
    std::vector<std::array<std::size_t, 4>> keys;
    for (std::size_t a = 0; a < passes.size(); ++a) {
      for (std::size_t e = 0; e < passes[a].edgelTimesS.size(); ++e) {
        for (std::size_t b = a + 1; b < passes.size(); ++b) {
          if (lines[b].size() < 2) continue;
          const Nearest n = nearestOnPolyline(lines[b], lines[a][e]);
          if (n.segment == static_cast<std::size_t>(-1) || n.distanceM > match.maxDistanceM) continue;
          const auto& tb = passes[b].edgelTimesS;
          const Point2& p = lines[b][n.segment];
          const Point2& q = lines[b][n.segment + 1];
          ties.push_back({passes[a].edgelTimesS[e], tb[n.segment], match.sigmaM,
                          Point2{-(q.east - p.east), q.north - p.north}, tb[n.segment + 1], n.fraction});
          keys.push_back({a, e, b, n.segment});
        }
      }
    }
    if (ties.empty() && fixes.empty()) {
      throw GeometryError("no edgel lies within " + formatDouble(match.maxDistanceM) +
                          " m of another pass's contour and there are no fixes; give fixes or a larger distance");
    }
    out.estimate = estimateNavBias(log, fixes, ties, options);
    bias = out.estimate.bias;
    out.ties = std::move(ties);
    out.iterations = round;
    if (keys == previous) {
      out.converged = true;
      break;
    }
    previous = std::move(keys);
  }
  return out;
}

}  // namespace afm::analysis
