#pragma once
//! Navigation-bias estimation after a mission: from the logged dead-reckoning samples, absolute
//! fixes and relocation ties, estimate the dead reckoning's heading bias, speed scale and offset,
//! the water current and the initial offset by robust weighted least squares, and re-integrate
//! the corrected track. Also the simple `linear` method that spreads each fix's jump back over
//! the track. Local frame: north, east in metres; heading clockwise from north in radians; time
//! in seconds since mission start. The model and the observability rule are in docs/models.md.

#include <cstddef>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "afm/core/LocalFrame.hpp"

namespace afm::analysis {

//! One dead-reckoning sample: the logged compass heading ψ_m and speed-log speed u_m, which the
//! navigator held from `timeS` until the next sample's time.
struct DeadReckoningSample {
  double timeS = 0;
  double headingRad = 0;
  double speedMps = 0;
};

//! What the vehicle logged for its dead reckoning. The navigated track is
//! p_nav(t) = start + ∫ u_m (cos ψ_m, sin ψ_m) dt from the first sample's time.
struct NavigationLog {
  std::vector<DeadReckoningSample> samples;  //!< strictly increasing times, at least two
  Point2 start;                              //!< p0: the navigated position at the first sample
  //! Optional: the navigated position the vehicle logged at each sample (empty, or one per
  //! sample). When given, corrections are shifts of these positions (an onboard filter's fix
  //! resets included); otherwise of the integrated dead reckoning.
  std::vector<Point2> navigated;
};

//! An absolute position fix (GPS at launch, surfacing, recovery; LBL) with its 1σ per axis.
struct AbsoluteFix {
  double timeS = 0;
  Point2 position;
  double sigmaM = 3.0;
  std::string source;  //!< a label for reports ("gps_launch", "lbl", ...), may be empty
};

//! A relocation tie: the true positions at `timeAS` and `timeBS` coincide (the same feature seen
//! twice) to `sigmaM`. With a normal, only the component along it is tied (an edgel of one pass
//! on the contour of another, whose normal at the matched point this is).
struct RelocationTie {
  double timeAS = 0;
  double timeBS = 0;
  double sigmaM = 1.0;
  std::optional<Point2> normal;  //!< need not be unit length; must not be zero
  //! Optional: tie to the point `fractionB` (0–1) of the way from p(timeBS) to p(timeB2S), a point
  //! on the chord between two edgels of the other pass, instead of to p(timeBS).
  std::optional<double> timeB2S;
  double fractionB = 0;
};

//! How the current is modelled.
enum class CurrentModel {
  Constant,              //!< one current over the whole track
  PiecewiseBetweenFixes  //!< constant between fixes (segments of at least minCurrentSegmentS)
};

//! The robust loss on each observation's whitened residual.
enum class RobustLoss { None, Huber, Cauchy };

//! What to estimate and how.
struct NavCorrectionOptions {
  bool estimateInitialOffset = true;  //!< e0, north and east
  bool estimateHeadingBias = true;    //!< δψ
  bool estimateSpeedScale = true;     //!< k
  bool estimateSpeedOffset = true;    //!< b
  bool estimateCurrent = true;        //!< c
  CurrentModel currentModel = CurrentModel::Constant;
  double minCurrentSegmentS = 1800.0;  //!< piecewise current: fixes closer than this open no new segment
  RobustLoss loss = RobustLoss::Cauchy;
  double robustScale = 3.0;  //!< in units of the observation's σ: residuals beyond it are down-weighted
  //! Observability: a parameter is undetermined when its direction's singular value, relative
  //! to the largest, is below this, or when its 1σ exceeds its typical magnitude (below) and
  //! its estimate lies within significantSigmas of its σ of zero.
  double rankTolerance = 1e-8;
  //! Typical magnitudes that scale the Jacobian's columns, and the largest 1σ of a parameter
  //! the data are said to determine.
  double typicalOffsetM = 100.0;
  double typicalHeadingRad = 0.0174532925199432958;  // 1°
  double typicalScale = 0.01;                        // 1 %
  //! The speed scale is sought within ±maxSpeedScale: a speed log off by more is broken, not
  //! biased, and a free scale near −1 shrinks the track to a point where every relocation tie
  //! holds. A scale that ends on this bound is named undetermined and held at zero.
  double maxSpeedScale = 0.25;
  double typicalSpeedOffsetMps = 0.01;
  double typicalCurrentMps = 0.01;
  //! A parameter whose 1σ exceeds its typical magnitude still counts as determined when its
  //! estimate lies at least this many of its σ from zero.
  double significantSigmas = 3.0;
};

//! θ = (e0, δψ, k, b, c): the true track is
//! p(t) = p0 + e0 + R(δψ)·∫((1+k)·u_m + b)(cos ψ_m, sin ψ_m) dt + ∫ c dt.
struct NavBias {
  Point2 initialOffset;  //!< e0, m
  double headingBiasRad = 0;
  double speedScale = 0;      //!< k, fraction (0.05 = the log reads 5 % slow)
  double speedOffsetMps = 0;  //!< b
  //! The current of each segment (one for a constant current), m/s as (north, east).
  std::vector<Point2> currentMps;
  //! Segment j runs from segmentStartS[j] to segmentStartS[j + 1] (the last to the track's end).
  std::vector<double> segmentStartS;
};

//! One scalar parameter of θ as estimated.
struct NavParameter {
  std::string name;  //!< "initial offset north", "heading bias", "current east, segment 2", ...
  std::string unit;  //!< "m", "rad", "1", "m/s"
  double value = 0;
  double sigma = 0;           //!< 1σ from the solver's covariance (0 when not estimated)
  bool estimated = false;     //!< asked for and determined by the data
  bool undetermined = false;  //!< asked for, but held at zero because the data cannot determine it
};

//! RMS of the whitened residuals (in σ) and of the fixes' misfit in metres.
struct ResidualStats {
  std::size_t fixes = 0;
  std::size_t ties = 0;
  double fixRmsM = 0;      //!< RMS horizontal distance between fix and track at the fix times
  double tieRmsM = 0;      //!< RMS tie misfit (distance, or along the normal)
  double whitenedRms = 0;  //!< RMS of every residual in units of its σ
};

//! A corrected track: positions at any time within the log's span.
class CorrectedTrack {
 public:
  virtual ~CorrectedTrack() = default;
  //! The corrected position at `timeS`; throws GeometryError outside the log's time span.
  [[nodiscard]] virtual Point2 at(double timeS) const = 0;
  //! The corrected minus the navigated position at `timeS`: add it to a ping or edgel
  //! logged at that time to move it onto the corrected track.
  [[nodiscard]] virtual Point2 shift(double timeS) const = 0;
  //! at() at each of `timesS`.
  [[nodiscard]] std::vector<Point2> at(std::span<const double> timesS) const;
};

//! What estimateNavBias found.
struct NavCorrectionResult {
  NavBias bias;
  std::vector<NavParameter> parameters;
  std::vector<std::string> undetermined;        //!< names of the parameters held at zero for want of data
  std::size_t rank = 0;                         //!< numerical rank of the scaled Jacobian of the asked-for parameters
  std::size_t parametersAsked = 0;              //!< how many scalar parameters were asked for
  double conditionNumber = 0;                   //!< of the scaled Jacobian of the parameters finally estimated
  double conditionNumberAsked = 0;              //!< of all asked-for parameters (infinite when rank deficient)
  std::vector<std::vector<double>> covariance;  //!< of `parameters`, in their units (zero rows when held)
  ResidualStats before;                         //!< with θ = 0: the integrated dead reckoning
  ResidualStats after;
  std::size_t downWeighted = 0;  //!< observations whose whitened residual exceeds the robust scale
  std::size_t iterations = 0;    //!< solver iterations, all stages
};

//! Estimates θ by robust weighted non-linear least squares (Ceres), checks which parameters the
//! data determine (those that are not are held at zero, re-solved and named; with fewer than
//! two fixes δψ, k and b always are, as the map's free rotation and scale), and takes the 1σ
//! from the solver's covariance. Throws ParseError for malformed samples, fixes or ties (times
//! not increasing, σ not positive, values not finite), GeometryError when there is nothing to
//! estimate from or an observation lies outside the log's time span, UsageError for bad options.
NavCorrectionResult estimateNavBias(const NavigationLog& log, std::span<const AbsoluteFix> fixes,
                                    std::span<const RelocationTie> ties, const NavCorrectionOptions& options = {});

//! The track `bias` gives: re-integrates the log with θ applied. Keeps the log's cumulative
//! integrals (and its navigated positions, if any), not the log itself.
std::unique_ptr<CorrectedTrack> correctedTrack(const NavigationLog& log, const NavBias& bias);

//! The `linear` method: the misfit d_f = fix − navigated at each fix is spread linearly in time
//! over the track since the previous fix (constant d before the first fix and after the last).
//! The corrected track meets every fix exactly; fix σ is not used. Throws as estimateNavBias.
std::unique_ptr<CorrectedTrack> linearCorrection(const NavigationLog& log, std::span<const AbsoluteFix> fixes);

//! One pass over a contour: the times of its edgels (where the vehicle crossed the contour),
//! in order along the contour; the edgel is taken to be at the vehicle's position at its time.
struct ContourPass {
  std::vector<double> edgelTimesS;
};

//! How edgels are matched to another pass's contour.
struct TieMatchOptions {
  double maxDistanceM = 50.0;  //!< an edgel farther than this from the other contour gets no tie
  double sigmaM = 1.0;         //!< 1σ of each tie along the contour's normal
  int maxIterations = 20;      //!< match and solve at most this often
};

//! What estimateWithContourTies found.
struct ContourTieResult {
  NavCorrectionResult estimate;
  std::vector<RelocationTie> ties;  //!< the point-to-line ties of the last match
  int iterations = 0;               //!< match-and-solve rounds
  bool converged = false;           //!< the last round matched every edgel to the same segment as the one before
};

//! Estimates θ from fixes and relocation ties found in contour passes: each edgel of a pass is
//! matched to the nearest point of every later pass's contour (the polyline through its edgels,
//! on the track corrected so far), within maxDistanceM and not beyond the polyline's ends, as a
//! tie along that segment's normal; then θ is estimated and the matching repeated until it no
//! longer changes. Starts from the fixes' estimate (θ = 0 without fixes). Throws as
//! estimateNavBias, and GeometryError when no edgel can be matched and there are no fixes.
ContourTieResult estimateWithContourTies(const NavigationLog& log, std::span<const AbsoluteFix> fixes,
                                         std::span<const ContourPass> passes, const NavCorrectionOptions& options = {},
                                         const TieMatchOptions& match = {});

//! Misfit statistics of `track` against fixes and ties (before/after figures, method comparison).
ResidualStats residualStats(const CorrectedTrack& track, std::span<const AbsoluteFix> fixes,
                            std::span<const RelocationTie> ties);

}  // namespace afm::analysis
