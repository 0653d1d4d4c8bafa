#include "afm/core/Numbers.hpp"

#include <array>
#include <charconv>
#include <cmath>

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

std::string formatDouble(double v) {
  std::array<char, 64> buf{};
  auto [ptr, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  (void)ec;
  return {buf.data(), ptr};
}

std::string formatFixed(double v, int decimals) {
  std::array<char, 512> buf{};
  if (v == 0.0) v = 0.0;  // no "-0.000"
  auto [ptr, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), v, std::chars_format::fixed, decimals);
  if (ec != std::errc()) return formatDouble(v);
  std::string s(buf.data(), ptr);
  if (s.front() == '-' && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);
  return s;
}

}  // namespace afm
