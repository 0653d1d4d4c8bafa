#pragma once
//! Units of measure as mission scripts and options write them, and conversions
//! between units of one dimension. afm's canonical units are SI: m, s, m/s, rad
//! inside the code (a mission key keeps the unit its name gives, see afm::mission).

#include <optional>
#include <string>
#include <string_view>

namespace afm {

//! What a unit measures; conversions happen only within one dimension.
enum class Dimension { None, Length, Time, Speed, Angle, Acceleration, Force, Frequency, Fraction, Count };

//! A unit as parsed from text such as "m/s", "mSec", "deg", "(0-1)".
struct Unit {
  std::string symbol;   //!< the canonical spelling: "m", "ms", "deg", "0-1", …
  Dimension dimension;  //!< what it measures
  double toBase;        //!< multiply by this to get the dimension's base unit (m, s, m/s, rad, …)
};

//! Parses a unit (case-insensitive aliases: "msec", "mSec" → ms; "degrees" → deg; "#", "int", "bool" → count).
//! Returns nullopt for a unit afm does not know.
std::optional<Unit> parseUnit(std::string_view text);

//! Converts `value` from `from` to `to`; nullopt when their dimensions differ.
std::optional<double> convert(double value, const Unit& from, const Unit& to);

//! The name of a dimension for messages ("a length", "a speed", …).
const char* dimensionName(Dimension d);

constexpr double kPi = 3.14159265358979323846;
constexpr double degToRad(double deg) {
  return deg * kPi / 180.0;
}
constexpr double radToDeg(double rad) {
  return rad * 180.0 / kPi;
}
//! Wraps an angle to (−π, π].
double wrapPi(double a);
//! Wraps an angle to [0, 2π).
double wrapTwoPi(double a);
//! Wraps a heading in degrees to [0, 360).
double wrap360(double deg);

}  // namespace afm
