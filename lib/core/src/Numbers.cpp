#include "afm/core/Numbers.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>

namespace afm {
namespace {

//! Drops one leading '+' (std::from_chars accepts only '-'); false when a second sign follows
//! it, so that "+-1" is rejected rather than read as -1.
bool stripPlus(std::string_view& text) {
  if (text.front() != '+') return true;
  text.remove_prefix(1);
  return text.empty() || (text.front() != '-' && text.front() != '+');
}

}  // namespace

std::string_view trim(std::string_view s) {
  const char* blanks = " \t\r\n";
  auto b = s.find_first_not_of(blanks);
  if (b == std::string_view::npos) return {};
  auto e = s.find_last_not_of(blanks);
  return s.substr(b, e - b + 1);
}

std::optional<double> parseDouble(std::string_view text) {
  text = trim(text);
  if (text.empty()) return std::nullopt;
  if (!stripPlus(text)) return std::nullopt;
  double v = 0;
  auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec == std::errc::result_out_of_range) return std::nullopt;
  if (ec != std::errc() || ptr != text.data() + text.size()) return std::nullopt;
  return v;
}

std::optional<long long> parseInteger(std::string_view text) {
  text = trim(text);
  if (text.empty()) return std::nullopt;
  if (!stripPlus(text)) return std::nullopt;
  long long v = 0;
  auto [ptr, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
  if (ec != std::errc() || ptr != text.data() + text.size()) return std::nullopt;
  return v;
}

std::string formatCount(double n) {
  return n < 1e18 ? std::to_string(static_cast<unsigned long long>(n)) : formatDouble(n);
}

double roundUpTwoDigits(double x) {
  const int e = static_cast<int>(std::floor(std::log10(x))) - 1;
  // Through a whole power of ten, so that 0.51 reads 0.51 and not 0.51000000000000001.
  if (e >= 0) return std::ceil(x / std::pow(10.0, e)) * std::pow(10.0, e);
  return std::ceil(x * std::pow(10.0, -e)) / std::pow(10.0, -e);
}

std::string formatDouble(double v) {
  std::array<char, 64> buf{};
  auto [ptr, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  (void)ec;
  return {buf.data(), ptr};
}

namespace {

//! appendFixed through std::to_chars: any value, any number of decimals.
void appendFixedSlow(std::string& out, double v, int decimals) {
  std::array<char, 512> buf{};
  if (v == 0.0) v = 0.0;  // no "-0.000"
  auto [ptr, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), v, std::chars_format::fixed, decimals);
  if (ec != std::errc()) {
    out += formatDouble(v);
    return;
  }
  std::string_view s(buf.data(), static_cast<std::size_t>(ptr - buf.data()));
  if (s.front() == '-' && s.find_first_not_of("-0.") == std::string_view::npos) s.remove_prefix(1);
  out.append(s);
}

constexpr std::array<double, 10> kPow10 = {1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9};
constexpr double kTwoTo53 = 9007199254740992.0;

}  // namespace

void appendFixed(std::string& out, double v, int decimals) {
  if (decimals < 0 || decimals >= static_cast<int>(kPow10.size()) || !std::isfinite(v)) {
    appendFixedSlow(out, v, decimals);
    return;
  }
  // v × 10^d is the exact decimal value scaled, rounded once: it is off by at most
  // |scaled| × 2^-53. Its fraction (a - floor(a), exact) decides the rounding unless it
  // lies within twice that of one half, where the exact value could be on the other side
  // or a tie; those go to to_chars, which rounds the exact value.
  const double a = std::fabs(v * kPow10[static_cast<std::size_t>(decimals)]);
  if (!(a < kTwoTo53)) {
    appendFixedSlow(out, v, decimals);
    return;
  }
  const double whole = std::floor(a);
  const double frac = a - whole;
  if (std::fabs(frac - 0.5) <= a * 0x1p-52) {
    appendFixedSlow(out, v, decimals);
    return;
  }
  auto n = static_cast<std::uint64_t>(whole) + (frac > 0.5 ? 1U : 0U);
  // The digits, least significant first, then reversed: the fraction, the point, the
  // integer part (at least one digit), the sign of a value that does not round to zero.
  std::array<char, 32> digits{};
  std::size_t len = 0;
  const bool negative = v < 0.0 && n != 0;
  for (int i = 0; i < decimals; ++i) {
    digits[len++] = static_cast<char>('0' + n % 10);
    n /= 10;
  }
  if (decimals > 0) digits[len++] = '.';
  do {
    digits[len++] = static_cast<char>('0' + n % 10);
    n /= 10;
  } while (n != 0);
  if (negative) digits[len++] = '-';
  std::reverse(digits.begin(), digits.begin() + static_cast<std::ptrdiff_t>(len));
  out.append(digits.data(), len);
}

std::string formatFixed(double v, int decimals) {
  std::string s;
  appendFixed(s, v, decimals);
  return s;
}

}  // namespace afm
