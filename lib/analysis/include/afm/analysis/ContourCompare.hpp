#pragma once
//! How far a reconstructed isobath lies from the true one: distances both ways, completeness
//! and correctness within a tolerance, and on which side of the truth the reconstruction lies.
//! Coordinates are planar map coordinates in metres (one projected CRS for both sides).

#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "afm/core/LocalFrame.hpp"
#include "afm/geo/Gdal.hpp"

namespace afm::analysis {

using Polyline = std::vector<geo::XY>;

//! The summed length of the polylines (m).
double totalLength(const std::vector<Polyline>& lines);

//! IHO S-44 (6th edition) survey orders.
enum class S44Order { Exclusive, Special, Order1a, Order1b, Order2 };

//! The order named "exclusive", "special", "1a", "1b" or "2"; throws UsageError naming the
//! accepted names otherwise.
S44Order parseS44Order(const std::string& name);
//! The name parseS44Order reads.
std::string s44OrderName(S44Order order);
//! The order's total horizontal uncertainty (95 %) at `depthM`: Exclusive 1 m, Special 2 m,
//! 1a and 1b 5 m + 5 % of the depth, 2 20 m + 10 % of the depth.
double s44HorizontalUncertaintyM(S44Order order, double depthM);

//! Distances from one polyline set to the other, over length-weighted samples.
struct DistanceStats {
  std::size_t samples = 0;  //!< densified sample points
  double lengthM = 0;       //!< length of the sampled set
  double meanM = 0;         //!< length-weighted mean distance
  double medianM = 0;       //!< length-weighted median
  double p95M = 0;          //!< length-weighted 95th percentile
  double maxM = 0;          //!< largest distance (sample points and line ends)
  double withinShare = 0;   //!< share of the length whose samples lie within the tolerance
};

//! One side of the truth.
struct SideStats {
  std::size_t samples = 0;
  double lengthM = 0;  //!< recon length on this side
  double share = 0;    //!< of the recon length
  double meanM = 0;    //!< mean distance to the truth of those samples
  double p95M = 0;
};

struct CompareOptions {
  double levelM = 0;      //!< the isobath's depth (m)
  double toleranceM = 5;  //!< T (m)
  double densifyM = 1;    //!< longest piece between samples (m), > 0
  //! The true depth at a map point, when the truth is a surface (a TIN); nullopt off the data.
  //! When given, the recon is judged only where the truth has data: its samples off the data
  //! (a survey's holes and edges, where no true isobath can be drawn) are left out of
  //! `reconToTruth` and counted apart (CompareResult::offData, offTruthLengthM).
  std::function<std::optional<double>(double x, double y)> truthDepth;
  //! Accept a recon without any line (a zone the vehicle never mapped): completeness 0, the
  //! recon-to-truth figures empty and the truth-to-recon distances infinite.
  bool allowEmptyRecon = false;
};

struct CompareResult {
  DistanceStats reconToTruth;  //!< withinShare = correctness; with a truth depth, of the recon on the truth's data
  DistanceStats truthToRecon;  //!< withinShare = completeness
  double hausdorffM = 0;       //!< max of both directions' maxM
  double lengthRatio = 0;      //!< recon length / truth length
  bool signedAvailable = false;
  //! Recon samples in water shallower than the level (claims depth that is not there: unsafe);
  //! `share` is of the recon on the truth's data, as for `deep`.
  SideStats shoal;
  SideStats deep;                    //!< recon samples in water at least as deep as the level (safe)
  std::size_t offData = 0;           //!< recon samples where the truth has no depth (not judged)
  double offTruthLengthM = 0;        //!< their length
  double offTruthShare = 0;          //!< of the whole recon's length
  std::size_t shoalViolations = 0;   //!< shoal-side samples farther than T from the truth
  double shoalViolationLengthM = 0;  //!< their length
};

//! An axis-aligned rectangle in map coordinates (m), edges included.
struct Rect {
  double minX = 0, minY = 0, maxX = 0, maxY = 0;
};

//! The parts of `lines` inside `rect`: every segment is clipped exactly to the rectangle
//! (Liang-Barsky), and consecutive clipped pieces that meet are joined, so a line that leaves
//! the rectangle and comes back gives one polyline per stay inside. Pieces of zero length (a
//! line that only touches a corner or runs outside along an edge's extension) are left out.
//! Throws UsageError when the rectangle is empty (minX >= maxX or minY >= maxY).
std::vector<Polyline> clipToRect(const std::vector<Polyline>& lines, const Rect& rect);

//! The most sample points a comparison cuts its two line sets into together (densify), or
//! one a segment for lines of more segments than that. A sample takes about 50 bytes while
//! the distances are measured and sorted (measured: 0.5 GB and 7 s for 9.9 million), so the
//! limit keeps a comparison near half a gigabyte; the default step of 1 m reaches it only
//! for 10 000 km of lines.
inline constexpr std::size_t kMaxDensifySamples = 10'000'000;

//! The number of pieces densify(lines, stepM) cuts `lines` into (a double: a tiny step may
//! ask for more than any integer holds). Nothing is allocated.
double densifyCount(const std::vector<Polyline>& lines, double stepM);

//! Splits every segment into equal pieces no longer than `stepM` and returns each piece's
//! midpoint with its length as weight (pairs of (point, weight)). Throws UsageError, before
//! anything is allocated, when that makes more than kMaxDensifySamples pieces (and more than
//! one a segment), naming densify_m and the smallest step that fits.
std::vector<std::pair<geo::XY, double>> densify(const std::vector<Polyline>& lines, double stepM);

//! Exact distances from points to the nearest segment of a polyline set, through a uniform
//! bucket grid.
class SegmentIndex {
 public:
  explicit SegmentIndex(const std::vector<Polyline>& lines);
  ~SegmentIndex();
  SegmentIndex(const SegmentIndex&) = delete;
  SegmentIndex& operator=(const SegmentIndex&) = delete;
  //! The distance from (x, y) to the nearest segment (infinity when the set has none).
  [[nodiscard]] double distance(double x, double y) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

//! Compares `recon` with `truth` (both non-empty, same CRS); with `options.truthDepth`, the
//! recon only where the truth has data (see CompareOptions::truthDepth). Throws GeometryError when either
//! has no segment of positive length, UsageError for a non-positive densify step or tolerance,
//! or a step that would cut both sets together into more than kMaxDensifySamples pieces (and
//! more than one a segment), checked before either is cut.
CompareResult compareContours(const std::vector<Polyline>& recon, const std::vector<Polyline>& truth,
                              const CompareOptions& options);

//! The result as JSON (metres rounded to mm, shares to 1e-6; a direction without samples has
//! null distances, and correctness is null without recon samples): recon_to_truth, truth_to_recon,
//! hausdorff_m, completeness, correctness, length_ratio, recon_off_truth (samples, length_m,
//! share; null without a truth depth), signed (or signed_unavailable).
nlohmann::json toJson(const CompareResult& result);

//! A set of contour lines read from a file, in the file's CRS.
struct ContourSource {
  std::string path;
  std::string kind;  //!< "vector" or "tin"
  geo::Crs crs;
  std::vector<Polyline> lines;
  std::string method;  //!< the `method` attribute chosen, "" when the file has none
  //! For a TIN: the depth at a map point of its CRS (nullopt off the data); empty otherwise.
  std::function<std::optional<double>(double x, double y)> depth;
  //! For a TIN: its local frame (CRS and origin); nullopt otherwise.
  std::optional<geo::LocalFrame> frame;
};

//! Where a comparison is judged: a search zone in the local frame (north, east in m), as
//! a mission's north_lim, south_lim, east_lim and west_lim give it.
struct ZoneSpec {
  std::string runDir;  //!< the zone of this run directory's mission (analysis::runZone); or
  Zone zone;           //!< explicit limits, when runDir is empty
};

//! Reads `--zone`: "N,S,E,W" (four numbers, north > south, east > west: limits in the local
//! frame, m) or else a run directory. Throws UsageError for four numbers out of order, or
//! for text that is neither four numbers nor an existing directory.
ZoneSpec parseZoneSpec(const std::string& text);

//! The distinct values of the `level` attribute of a vector file's lines (sorted), empty when
//! it has none or is a TIN.
std::vector<double> vectorLevels(const std::string& path);

//! Reads the lines of `path` at `levelM`: a `.afmtin` gives its isolines at the level
//! (GeometryError when the level lies outside its depths); a vector file gives its lines,
//! filtered by a `level` attribute when there is one, and by `method` (default "edgels") when
//! a `method` attribute holds several values. Throws GeometryError when no line is left.
ContourSource loadContourSource(const std::string& path, double levelM, const std::string& method, const char* role);

struct ContourCompareOptions {
  std::string reconPath, truthPath;
  std::optional<double> levelM;      //!< default: the recon's single `level` value
  std::optional<double> toleranceM;  //!< default: the S-44 THU of `order` at the level
  S44Order order = S44Order::Order1a;
  double densifyM = 1;
  std::string method;                     //!< recon method to pick; "" = edgels when several
  std::optional<double> maxP95M;          //!< fail when the larger p95 of both directions exceeds it
  std::optional<double> minCompleteness;  //!< fail when completeness falls below it
  //! Clip truth and recon to this zone before comparing. Explicit limits are in the truth
  //! TIN's local frame; a run directory's zone is in the run's frame (its CRS must be the
  //! truth's).
  std::optional<ZoneSpec> zone;
};

struct ContourCompareOutcome {
  nlohmann::json report;              //!< every figure, the tolerance and its source, the inputs
  std::vector<std::string> failures;  //!< one sentence per failed threshold; empty when all pass
};

//! Reads both files, reprojects the recon into the truth's CRS when they differ, clips both to
//! the zone when one is given, compares them. Throws CrsError when one side has a CRS and the
//! other none, the truth's CRS is not projected, or a run's zone is in another CRS than the
//! truth; UsageError when no level is given or found, or explicit zone limits come with a
//! vector truth (which has no local frame); GeometryError when the true isobath does not
//! enter the zone. A recon with no line in the zone has completeness 0.
ContourCompareOutcome compareContourFiles(const ContourCompareOptions& options);

}  // namespace afm::analysis
