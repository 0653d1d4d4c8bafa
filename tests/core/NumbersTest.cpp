#include "afm/core/Numbers.hpp"

#include <gtest/gtest.h>

#include <array>
#include <charconv>
#include <clocale>
#include <cmath>
#include <cstdio>
#include <limits>
#include <locale>
#include <string>
#include <system_error>

#include "afm/core/Random.hpp"
#include "afm/core/ReportRounding.hpp"

namespace afm {
namespace {

TEST(Numbers, ParsesPlainDecimals) {
  EXPECT_EQ(parseDouble("3.25"), 3.25);
  EXPECT_EQ(parseDouble("-0.5"), -0.5);
  EXPECT_EQ(parseDouble("1e3"), 1000.0);
}

TEST(Numbers, RejectsDecimalCommaAndTrailingText) {
  EXPECT_FALSE(parseDouble("3,25").has_value());
  EXPECT_FALSE(parseDouble("3.25m").has_value());
  EXPECT_FALSE(parseDouble("").has_value());
}

TEST(Numbers, RoundsReportFiguresToTheNearestDecimal) {
  EXPECT_EQ(roundDecimals(2199.9400000000023, 3), 2199.94);
  EXPECT_EQ(roundDecimals(-0.0004, 3), -0.0);
}

// The checks every locale must agree on; run once in the C locale and once in a locale whose
// decimal separator is a comma.
void expectLocaleIndependentResults() {
  // parseDouble
  EXPECT_EQ(parseDouble("3.25"), 3.25);
  EXPECT_EQ(parseDouble("  3.25\t\r\n"), 3.25);
  EXPECT_EQ(parseDouble("+1.5"), 1.5);
  EXPECT_EQ(parseDouble("-1.5e-3"), -1.5e-3);
  EXPECT_EQ(parseDouble("1E+2"), 100.0);
  EXPECT_EQ(parseDouble(".5"), 0.5);
  EXPECT_EQ(parseDouble("0.1"), 0.1);
  EXPECT_EQ(parseDouble("4690400.25"), 4690400.25);
  EXPECT_FALSE(parseDouble("3,25").has_value());
  EXPECT_FALSE(parseDouble("1.000,5").has_value());
  EXPECT_FALSE(parseDouble("1 2").has_value());
  EXPECT_FALSE(parseDouble("   ").has_value());
  EXPECT_FALSE(parseDouble("+").has_value());
  EXPECT_FALSE(parseDouble("++1").has_value());
  EXPECT_FALSE(parseDouble("+-1").has_value());
  EXPECT_FALSE(parseDouble("-+1").has_value());
  EXPECT_FALSE(parseDouble("0x10").has_value());
  EXPECT_FALSE(parseDouble("1e400").has_value());
  EXPECT_FALSE(parseDouble("abc").has_value());
  const auto nan = parseDouble("nan");
  ASSERT_TRUE(nan.has_value());
  EXPECT_TRUE(std::isnan(*nan));
  EXPECT_EQ(parseDouble("inf"), std::numeric_limits<double>::infinity());
  EXPECT_EQ(parseDouble("-inf"), -std::numeric_limits<double>::infinity());

  // parseInteger
  EXPECT_EQ(parseInteger("42"), 42LL);
  EXPECT_EQ(parseInteger(" -7 "), -7LL);
  EXPECT_EQ(parseInteger("+8"), 8LL);
  EXPECT_EQ(parseInteger("9223372036854775807"), std::numeric_limits<long long>::max());
  EXPECT_FALSE(parseInteger("9223372036854775808").has_value());
  EXPECT_FALSE(parseInteger("4.0").has_value());
  EXPECT_FALSE(parseInteger("1e3").has_value());
  EXPECT_FALSE(parseInteger("1.000").has_value());
  EXPECT_FALSE(parseInteger("").has_value());
  EXPECT_FALSE(parseInteger("+").has_value());
  EXPECT_FALSE(parseInteger("+-3").has_value());
  EXPECT_FALSE(parseInteger("12abc").has_value());

  // formatDouble: shortest round-trip text with a '.'
  EXPECT_EQ(formatDouble(1.5), "1.5");
  EXPECT_EQ(formatDouble(0.1), "0.1");
  EXPECT_EQ(formatDouble(1e20), "1e+20");
  EXPECT_EQ(formatDouble(-2.0), "-2");
  EXPECT_EQ(formatDouble(4690400.25), "4690400.25");
  EXPECT_EQ(formatDouble(0.30000000000000004), "0.30000000000000004");

  // formatFixed: exactly `decimals` digits, correctly rounded, never "-0.000"
  EXPECT_EQ(formatFixed(2.5, 2), "2.50");
  EXPECT_EQ(formatFixed(1234.5678, 1), "1234.6");
  EXPECT_EQ(formatFixed(2.675, 2), "2.67");  // 2.675 is 2.67499999... in binary
  EXPECT_EQ(formatFixed(-1.75, 1), "-1.8");
  EXPECT_EQ(formatFixed(-0.0004, 3), "0.000");
  EXPECT_EQ(formatFixed(-0.0, 2), "0.00");
  EXPECT_EQ(formatFixed(-0.004, 2), "0.00");
  EXPECT_EQ(formatFixed(-0.006, 2), "-0.01");
  EXPECT_EQ(formatFixed(327600.0, 2), "327600.00");
  EXPECT_EQ(formatFixed(7.0, 0), "7");

  // trim
  EXPECT_EQ(trim("  a b \t\r\n"), "a b");
  EXPECT_EQ(trim("x"), "x");
  EXPECT_EQ(trim(""), "");
  EXPECT_EQ(trim(" \t\r\n "), "");
  EXPECT_EQ(trim("\tleft"), "left");
  EXPECT_EQ(trim("right\n"), "right");

  // Round trip of formatDouble through parseDouble, bit for bit.
  RandomStream rng(7);
  for (int i = 0; i < 2000; ++i) {
    const double v = (rng.uniform() - 0.5) * std::pow(10.0, rng.uniform(-12.0, 12.0));
    const auto back = parseDouble(formatDouble(v));
    ASSERT_TRUE(back.has_value()) << formatDouble(v);
    EXPECT_EQ(*back, v) << formatDouble(v);
  }
}

// What std::to_chars makes of `v`, as formatFixed promises it: the fast digits of
// appendFixed must give the same text for every value.
std::string toCharsFixed(double v, int decimals) {
  std::array<char, 512> buf{};
  if (v == 0.0) v = 0.0;
  auto [ptr, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), v, std::chars_format::fixed, decimals);
  EXPECT_EQ(ec, std::errc());
  std::string s(buf.data(), ptr);
  if (s.front() == '-' && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);
  return s;
}

TEST(Numbers, AppendFixedWritesWhatToCharsWrites) {
  // Ties, values just either side of a half, zeros of both signs, the limits of the fast
  // path (|v| × 10^d about 2^53) and beyond it, more decimals than it does.
  const double kTies[] = {0.125,
                          2.5,
                          -1.75,
                          0.5,
                          -0.5,
                          1.5,
                          1e-3,
                          5e-4,
                          -5e-4,
                          2.675,
                          1.005,
                          0.0,
                          -0.0,
                          9007199254.740992,
                          9007199254.740993,
                          4503599627370495.5,
                          1e15,
                          -1e15,
                          1e16,
                          1e22,
                          1e300,
                          -1e300,
                          4.9e-324,
                          123456.789e3};
  for (const double v : kTies) {
    for (int d = 0; d <= 12; ++d) {
      std::string out = "x";
      appendFixed(out, v, d);
      EXPECT_EQ(out, "x" + toCharsFixed(v, d)) << v << " with " << d << " decimals";
    }
  }
  // Values of every magnitude, and ones next to a half in the last place kept.
  RandomStream rng(11);
  for (int i = 0; i < 200000; ++i) {
    const int d = i % 10;
    double v = (rng.uniform() - 0.5) * std::pow(10.0, rng.uniform(-8.0, 17.0));
    const double half = (std::round(v * std::pow(10.0, d)) + 0.5) / std::pow(10.0, d);
    if (i % 4 == 1) v = half;
    if (i % 4 == 2) v = std::nextafter(half, 1e300);
    if (i % 4 == 3) v = std::nextafter(half, -1e300);
    std::string out;
    appendFixed(out, v, d);
    ASSERT_EQ(out, toCharsFixed(v, d)) << formatDouble(v) << " with " << d << " decimals";
  }
  // Not finite: as to_chars writes them.
  EXPECT_EQ(formatFixed(std::numeric_limits<double>::infinity(), 3), "inf");
  EXPECT_EQ(formatFixed(-std::numeric_limits<double>::infinity(), 3), "-inf");
  EXPECT_EQ(formatFixed(std::numeric_limits<double>::quiet_NaN(), 3), "nan");
}

TEST(Numbers, ParsesFormatsAndTrimsInTheCLocale) {
  expectLocaleIndependentResults();
}

// Restores the C and C++ global locales at the end of a test.
class LocaleGuard {
 public:
  LocaleGuard() : c_(std::setlocale(LC_ALL, nullptr)), cpp_() {}
  ~LocaleGuard() {
    std::locale::global(cpp_);
    std::setlocale(LC_ALL, c_.c_str());
  }
  LocaleGuard(const LocaleGuard&) = delete;
  LocaleGuard& operator=(const LocaleGuard&) = delete;

 private:
  std::string c_;
  std::locale cpp_;
};

TEST(Numbers, GivesTheSameResultsUnderAGermanLocale) {
  LocaleGuard guard;
  if (std::setlocale(LC_ALL, "de_DE.UTF-8") == nullptr) GTEST_SKIP() << "the de_DE.UTF-8 locale is not installed";
  try {
    std::locale::global(std::locale("de_DE.UTF-8"));
  } catch (const std::exception&) {
    GTEST_SKIP() << "the C++ library cannot make the de_DE.UTF-8 locale";
  }
  // The locale really is in force: the C library now writes a decimal comma.
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", 1.5);
  ASSERT_STREQ(buf, "1,5");
  expectLocaleIndependentResults();
}

}  // namespace
}  // namespace afm

namespace afm {
namespace {

TEST(ReportRounding, RoundsEveryNumberUnderAKeyEndingInMToTheMillimetre) {
  nlohmann::json j = {{"path_length_m", 22990.16649},
                      {"hits_path_m", {{1.5, 2880.23456}}},
                      {"reached", {{"0.5", {{"path_m", 2.0004}, {"t_s", 3199.43219}}}}},
                      {"recall", 0.96311475},
                      {"count_m", 3},
                      {"levels", {{{"level", 7.0}, {"length_m", 0.12345}}}}};
  roundLengths(j);
  EXPECT_DOUBLE_EQ(j["path_length_m"].get<double>(), 22990.166);
  EXPECT_DOUBLE_EQ(j["hits_path_m"][0][1].get<double>(), 2880.235);
  EXPECT_DOUBLE_EQ(j["hits_path_m"][0][0].get<double>(), 1.5);
  EXPECT_DOUBLE_EQ(j["reached"]["0.5"]["path_m"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(j["reached"]["0.5"]["t_s"].get<double>(), 3199.43219);  // a time is no length
  EXPECT_DOUBLE_EQ(j["recall"].get<double>(), 0.96311475);
  EXPECT_TRUE(j["count_m"].is_number_integer());
  EXPECT_DOUBLE_EQ(j["levels"][0]["length_m"].get<double>(), 0.123);
}

}  // namespace
}  // namespace afm
