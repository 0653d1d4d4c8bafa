#include "afm/core/Units.hpp"

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>

namespace afm {
namespace {

struct Alias {
  const char* spelling;
  const char* symbol;
  Dimension dimension;
  double toBase;
};

// Base units: m, s, m/s, rad, m/s^2, N, Hz; fractions and counts are unitless.
constexpr std::array kUnits = {
    Alias{"m", "m", Dimension::Length, 1.0},
    Alias{"meter", "m", Dimension::Length, 1.0},
    Alias{"meters", "m", Dimension::Length, 1.0},
    Alias{"metre", "m", Dimension::Length, 1.0},
    Alias{"metres", "m", Dimension::Length, 1.0},
    Alias{"cm", "cm", Dimension::Length, 0.01},
    Alias{"mm", "mm", Dimension::Length, 0.001},
    Alias{"km", "km", Dimension::Length, 1000.0},
    Alias{"s", "s", Dimension::Time, 1.0},
    Alias{"sec", "s", Dimension::Time, 1.0},
    Alias{"second", "s", Dimension::Time, 1.0},
    Alias{"seconds", "s", Dimension::Time, 1.0},
    Alias{"ms", "ms", Dimension::Time, 0.001},
    Alias{"msec", "ms", Dimension::Time, 0.001},
    Alias{"min", "min", Dimension::Time, 60.0},
    Alias{"h", "h", Dimension::Time, 3600.0},
    Alias{"hr", "h", Dimension::Time, 3600.0},
    Alias{"m/s", "m/s", Dimension::Speed, 1.0},
    Alias{"cm/s", "cm/s", Dimension::Speed, 0.01},
    Alias{"km/h", "km/h", Dimension::Speed, 1000.0 / 3600.0},
    Alias{"kn", "kn", Dimension::Speed, 1852.0 / 3600.0},
    Alias{"kt", "kn", Dimension::Speed, 1852.0 / 3600.0},
    Alias{"knots", "kn", Dimension::Speed, 1852.0 / 3600.0},
    Alias{"rad", "rad", Dimension::Angle, 1.0},
    Alias{"deg", "deg", Dimension::Angle, kPi / 180.0},
    Alias{"degree", "deg", Dimension::Angle, kPi / 180.0},
    Alias{"degrees", "deg", Dimension::Angle, kPi / 180.0},
    Alias{"m/s^2", "m/s^2", Dimension::Acceleration, 1.0},
    Alias{"m/s2", "m/s^2", Dimension::Acceleration, 1.0},
    Alias{"n", "N", Dimension::Force, 1.0},
    Alias{"hz", "Hz", Dimension::Frequency, 1.0},
    Alias{"0-1", "0-1", Dimension::Fraction, 1.0},
    Alias{"%", "%", Dimension::Fraction, 0.01},
    Alias{"bool", "bool", Dimension::Count, 1.0},
    Alias{"int", "int", Dimension::Count, 1.0},
    Alias{"#", "#", Dimension::Count, 1.0},
};

}  // namespace

std::optional<Unit> parseUnit(std::string_view text) {
  // Blanks at the ends and around '/', '^' and '-' are dropped ("m / s^2"); a blank between
  // two letters is kept, so "m s" is not read as "ms".
  std::string t;
  const auto joins = [](char c) { return c == '/' || c == '^' || c == '-'; };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == ' ') {
      std::size_t j = i;
      while (j < text.size() && text[j] == ' ') ++j;
      if (t.empty() || j == text.size() || joins(t.back()) || joins(text[j])) continue;
    }
    t.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  }
  for (const auto& a : kUnits) {
    if (t == a.spelling) return Unit{a.symbol, a.dimension, a.toBase};
  }
  return std::nullopt;
}

std::optional<double> convert(double value, const Unit& from, const Unit& to) {
  if (from.dimension != to.dimension) {
    // bool, int and # are all counts; a fraction is never a count.
    return std::nullopt;
  }
  if (from.symbol == to.symbol) return value;
  return value * from.toBase / to.toBase;
}

const char* dimensionName(Dimension d) {
  switch (d) {
    case Dimension::None:
      return "a plain number";
    case Dimension::Length:
      return "a length";
    case Dimension::Time:
      return "a time";
    case Dimension::Speed:
      return "a speed";
    case Dimension::Angle:
      return "an angle";
    case Dimension::Acceleration:
      return "an acceleration";
    case Dimension::Force:
      return "a force";
    case Dimension::Frequency:
      return "a frequency";
    case Dimension::Fraction:
      return "a fraction";
    case Dimension::Count:
      return "a count";
  }
  return "a quantity";
}

double wrapPi(double a) {
  a = std::fmod(a + kPi, 2.0 * kPi);
  if (a <= 0.0) a += 2.0 * kPi;
  return a - kPi;
}

double wrapTwoPi(double a) {
  a = std::fmod(a, 2.0 * kPi);
  if (a < 0.0) a += 2.0 * kPi;
  // A negative angle smaller than half an ulp of 2π rounds up to 2π itself, which is 0.
  return a < 2.0 * kPi ? a : 0.0;
}

double wrap360(double deg) {
  deg = std::fmod(deg, 360.0);
  if (deg < 0.0) deg += 360.0;
  return deg < 360.0 ? deg : 0.0;  // as wrapTwoPi: −1e-17 + 360 rounds to 360
}

}  // namespace afm
