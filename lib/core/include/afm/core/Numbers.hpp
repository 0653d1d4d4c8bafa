#pragma once
//! Locale-independent number parsing and formatting: afm reads and writes '.' as the
//! decimal point whatever the user's locale.

#include <cmath>
#include <optional>
#include <string>
#include <string_view>

namespace afm {

//! Parses the whole of `text` (surrounding blanks allowed) as a decimal floating-point
//! number; nullopt when it is not one. "nan" and "inf" are accepted and returned as such.
std::optional<double> parseDouble(std::string_view text);

//! Parses the whole of `text` as a base-10 integer; nullopt when it is not one.
std::optional<long long> parseInteger(std::string_view text);

//! Shortest round-trip representation of `v` ("1.5", "0.1", "1e+20").
std::string formatDouble(double v);

//! `v` with exactly `decimals` digits after the point, correctly rounded from its exact
//! binary value as std::to_chars rounds it, and never "-0.000". A value that is not finite
//! reads "nan", "inf" or "-inf".
std::string formatFixed(double v, int decimals);

//! Appends formatFixed(v, decimals) to `out`. The writers of long tables call it for
//! every number, so it does most values itself: when |v| × 10^decimals is below 2^53 and
//! not within its rounding error of a half, the nearest integer is certain and its digits
//! are written directly; the rest (ties, large values, more than 9 decimals) go to
//! std::to_chars. The output is the same either way.
void appendFixed(std::string& out, double v, int decimals);

//! A count as a whole number ("400000000"), or as formatDouble writes it when it is beyond
//! the integers (1e18 and up), for messages about sizes.
std::string formatCount(double n);

//! The smallest number of at most two significant digits that is at least `x` (> 0): the
//! size a refusal offers ("a cell size of at least 0.51 m").
double roundUpTwoDigits(double x);

//! Trims blanks (space, tab, CR, LF) from both ends.
std::string_view trim(std::string_view s);

/// Rounds to `decimals` decimal places for reports (3 gives millimetres), so that
/// 2199.9400000000023 reads 2199.94: dividing by the power of ten yields the
/// double nearest to the decimal value.
inline double roundDecimals(double v, int decimals) {
  const double scale = std::pow(10.0, decimals);
  return std::round(v * scale) / scale;
}

//! A length in metres as a report writes it: to the millimetre.
inline double roundMm(double v) {
  return roundDecimals(v, 3);
}

}  // namespace afm
