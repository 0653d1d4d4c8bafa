#pragma once
//! The downward sonar altimeter: a conical beam over the terrain (Tritech ST500 class:
//! 20° full angle, 40 m range, 5 Hz), its losses, and the moving-window filter of the
//! bottom depth (thesis §A.2). Local north-east-down frame, metres, radians.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "afm/core/Random.hpp"
#include "afm/terrain/Terrain.hpp"

namespace afm::sim {

struct AltimeterParams {
  double coneFullAngleRad = 20.0 * 3.14159265358979323846 / 180.0;  //!< 20°
  double maxRangeM = 40;
  double rangeNoiseM = 0;          //!< standard deviation added to each valid range
  double dropoutFraction = 0;      //!< share of pings lost at random
  double falseReturnFraction = 0;  //!< share of pings answered at a uniform random range in (0, max]
  bool specular = true;            //!< lose the return when the bottom normal is outside the cone
};

//! What a ping gave.
enum class PingStatus : std::uint8_t {
  Valid,       //!< a bottom return
  False,       //!< a false return (valid for the vehicle; it cannot tell)
  OutOfRange,  //!< no bottom within range, or off the terrain / over a masked triangle
  Specular,    //!< the bottom is tilted away from the beam by more than the half angle
  Dropout,     //!< lost at random
};
const char* toString(PingStatus s);

//! The exact geometry of one ping, before noise: the range to the nearest bottom point
//! within the cone and the angle between the bottom normal there and the beam axis.
struct BeamGeometry {
  double rangeM = 0;
  double incidenceRad = 0;  //!< angle between the beam axis (reversed) and the bottom normal
  terrain::Ned point;       //!< the nearest in-cone bottom point
};

//! The beam axis of an altimeter fixed along the body's down axis, on a vehicle with heading
//! ψ (clockwise from north) and pitch θ (nose up positive), without roll:
//! (north, east, down) = (sin θ·cos ψ, sin θ·sin ψ, cos θ). Unit length.
terrain::Ned beamAxis(double headingRad, double pitchRad);

//! The nearest bottom point inside the cone around `axis` from `origin`, or nullopt when the
//! cone meets no bottom within range (or the vehicle is off the terrain or over a masked
//! triangle). Over a locally planar bottom the nearest in-cone point is the foot of the
//! perpendicular when the normal lies inside the cone, and otherwise lies on the cone's edge
//! in the plane of the axis and the normal, towards −normal. The implementation casts the
//! axis, finds the plane where it lands (a level one when the axis meets nothing in range),
//! and then:
//!  - when the cone's horizontal shadow up to that range lies inside the hit triangle of a
//!    TinTerrain, answers from the plane analytically (exact: no other bottom is in reach);
//!  - otherwise casts the ray to the foot of the perpendicular (normal inside the cone) and
//!    a ring of 8 edge rays at α from the axis, the first towards −normal (the plane's
//!    in-cone nearest point when the normal is outside the cone), the others to catch a
//!    nearer wall or slope the axis does not see; each only as far as the best so far (over
//!    a TinTerrain, a ray whose path stays inside the hit triangle is solved on its plane,
//!    which is what casting it would give).
//! The nearest of these is the answer; incidenceRad is the angle between −axis and the
//! bottom normal at that point. Limits: the ring samples the cone's edge, so a nearer bottom
//! strictly inside the cone but off the axis plane, or between ring rays, is missed, and a
//! crease (ridge) nearest point is approximated by the nearest ray hit. A cone of 0° is the
//! axis alone. `hint` is left on the vehicle's triangle, ready for the next ping.
std::optional<BeamGeometry> beamGeometry(const terrain::Terrain& terrain, const terrain::Ned& origin,
                                         const terrain::Ned& axis, const AltimeterParams& p,
                                         terrain::TerrainHint& hint);

//! One ping as the vehicle receives it.
struct Ping {
  PingStatus status = PingStatus::OutOfRange;
  double slantRangeM = 0;  //!< measured range (valid and false returns)
  double trueRangeM = 0;   //!< the geometric range (0 when none)
  [[nodiscard]] bool hasRange() const { return status == PingStatus::Valid || status == PingStatus::False; }
};

//! Simulates one ping. Each ping draws from `rng`, in this order and always all three
//! whatever the outcome (so the stream's position depends only on the number of pings):
//! u₁ uniform (dropout), u₂ uniform (false return), z standard normal (range noise). The
//! outcome, first match wins:
//!  - u₁ < dropoutFraction: Dropout;
//!  - u₂ < falseReturnFraction: False, at range max·(1 − u₂/f), uniform in (0, max] (a false
//!    echo from the water column: it can answer where the bottom is out of range);
//!  - no bottom in the cone (beamGeometry gave nullopt): OutOfRange;
//!  - specular and the incidence exceeds the half angle: Specular;
//!  - otherwise Valid at max(0, range + rangeNoiseM·z).
//! trueRangeM is the geometric range whenever the cone meets the bottom, whatever the status.
//! Same stream state ⇒ same ping.
Ping simulatePing(const terrain::Terrain& terrain, const terrain::Ned& origin, double headingRad, double pitchRad,
                  const AltimeterParams& p, RandomStream& rng, terrain::TerrainHint& hint);

//! The bottom depth the vehicle rebuilds from a range: its measured depth plus the vertical
//! part of the slant range along the beam axis (range · cos θ for a vehicle pitched by θ).
double bottomDepthFromRange(double vehicleDepthM, double slantRangeM, double pitchRad);

//! The moving-window filter of §A.2: the mean of the last `window` valid samples with equal
//! weights (the thesis's n+1 samples weighted 1/(n+1) is window = n+1). Before `window`
//! samples have arrived it averages those it has; mean() is NaN when empty. Non-finite values
//! are ignored. The running sum is recomputed once per turn of the ring, so it does not
//! drift over a long mission. A window of 0 throws UsageError.
class MovingWindow {
 public:
  explicit MovingWindow(std::size_t window);
  void add(double value);
  [[nodiscard]] bool empty() const { return count_ == 0; }
  [[nodiscard]] double mean() const;
  [[nodiscard]] std::size_t size() const { return count_; }
  void clear();

 private:
  std::vector<double> buf_;
  std::size_t next_ = 0;
  std::size_t count_ = 0;
  double sum_ = 0;
};

}  // namespace afm::sim
