#pragma once
//! The horizontal types of the local frame (north, east, metres from the frame's origin; see
//! geo::LocalFrame for the CRS and origin that place it on a map): one point type and one zone
//! type, shared by every module, so that positions and zones pass between the mapper, the
//! behaviors, the simulator and the analyses as they are.

#include <algorithm>
#include <cmath>
#include <initializer_list>

namespace afm {

//! A horizontal point of the local frame (m); also a displacement or a direction in it
//! (a navigation bias, a normal).
struct Point2 {
  double north = 0;
  double east = 0;
};

//! A rectangular zone of the local frame (m), edges included: south ≤ north coordinate ≤
//! north, west ≤ east coordinate ≤ east. Aggregate order {south, north, west, east}, as a
//! mission's south_lim, north_lim, west_lim and east_lim. Nothing checks south ≤ north or
//! west ≤ east: an inverted zone contains no point, and each user says what it makes of one.
struct Zone {
  double south = 0, north = 0, west = 0, east = 0;
  //! True when (n, e) is inside the zone or on its edge.
  [[nodiscard]] bool contains(double n, double e) const { return n >= south && n <= north && e >= west && e <= east; }
  //! The zone's centre: the midpoint of its south and north limits and of its west and east.
  [[nodiscard]] Point2 centre() const { return {(south + north) / 2, (west + east) / 2}; }
  //! The distance from c to the zone's farthest corner: a search about c out to it covers the zone.
  [[nodiscard]] double farthestCornerFrom(Point2 c) const {
    double r = 0;
    for (double n : {south, north}) {
      for (double e : {west, east}) r = std::max(r, std::hypot(n - c.north, e - c.east));
    }
    return r;
  }
};

}  // namespace afm
