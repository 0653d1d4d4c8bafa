#include "afm/core/Units.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

namespace afm {
namespace {

TEST(Units, ParsesEachSpellingToItsCanonicalSymbol) {
  struct Case {
    const char* text;
    const char* symbol;
    Dimension dimension;
    double toBase;
  };
  const Case cases[] = {
      {"m", "m", Dimension::Length, 1.0},
      {"metres", "m", Dimension::Length, 1.0},
      {"cm", "cm", Dimension::Length, 0.01},
      {"km", "km", Dimension::Length, 1000.0},
      {"s", "s", Dimension::Time, 1.0},
      {"mSec", "ms", Dimension::Time, 0.001},  // the thesis' spelling of real_lbl_timing_noise
      {"MS", "ms", Dimension::Time, 0.001},
      {"h", "h", Dimension::Time, 3600.0},
      {"m/s", "m/s", Dimension::Speed, 1.0},
      {"cm/s", "cm/s", Dimension::Speed, 0.01},
      {"kt", "kn", Dimension::Speed, 1852.0 / 3600.0},
      {"km/h", "km/h", Dimension::Speed, 1000.0 / 3600.0},
      {"rad", "rad", Dimension::Angle, 1.0},
      {"Degrees", "deg", Dimension::Angle, kPi / 180.0},
      {"m/s^2", "m/s^2", Dimension::Acceleration, 1.0},
      {"m/s2", "m/s^2", Dimension::Acceleration, 1.0},
      {"N", "N", Dimension::Force, 1.0},
      {"Hz", "Hz", Dimension::Frequency, 1.0},
      {"0-1", "0-1", Dimension::Fraction, 1.0},
      {"%", "%", Dimension::Fraction, 0.01},
      {"#", "#", Dimension::Count, 1.0},
      {"int", "int", Dimension::Count, 1.0},
      {"bool", "bool", Dimension::Count, 1.0},
  };
  for (const auto& c : cases) {
    const auto u = parseUnit(c.text);
    ASSERT_TRUE(u.has_value()) << c.text;
    EXPECT_EQ(u->symbol, c.symbol) << c.text;
    EXPECT_EQ(u->dimension, c.dimension) << c.text;
    EXPECT_DOUBLE_EQ(u->toBase, c.toBase) << c.text;
  }
}

TEST(Units, IgnoresCaseAndBlanksAroundOperators) {
  for (const char* t : {" M / S ", "m/ s", "m / s ^ 2", "0 - 1"}) {
    EXPECT_TRUE(parseUnit(t).has_value()) << "'" << t << "'";
  }
  EXPECT_EQ(parseUnit(" M / S ")->symbol, "m/s");
  EXPECT_EQ(parseUnit("m / s ^ 2")->symbol, "m/s^2");
  // A blank between two letters is not dropped: "m s" is not milliseconds.
  EXPECT_FALSE(parseUnit("m s").has_value());
  EXPECT_FALSE(parseUnit("k m").has_value());
}

TEST(Units, UnknownSpellingsAreRefused) {
  for (const char* t : {"", "furlong", "m/s/s", "degs", "m s", "cm/h", "(m)", "1"}) {
    EXPECT_FALSE(parseUnit(t).has_value()) << "'" << t << "'";
  }
}

TEST(Units, ConvertsWithinADimension) {
  const auto m = *parseUnit("m"), cm = *parseUnit("cm"), km = *parseUnit("km");
  EXPECT_DOUBLE_EQ(*convert(250, cm, m), 2.5);
  EXPECT_DOUBLE_EQ(*convert(2.5, m, cm), 250);
  EXPECT_DOUBLE_EQ(*convert(1.5, km, cm), 150000);
  EXPECT_DOUBLE_EQ(*convert(15, *parseUnit("cm/s"), *parseUnit("m/s")), 0.15);
  EXPECT_DOUBLE_EQ(*convert(1, *parseUnit("kn"), *parseUnit("m/s")), 1852.0 / 3600.0);
  EXPECT_DOUBLE_EQ(*convert(3, *parseUnit("mSec"), *parseUnit("s")), 0.003);
  EXPECT_DOUBLE_EQ(*convert(2, *parseUnit("h"), *parseUnit("min")), 120);
  EXPECT_DOUBLE_EQ(*convert(180, *parseUnit("deg"), *parseUnit("rad")), kPi);
  EXPECT_DOUBLE_EQ(*convert(50, *parseUnit("%"), *parseUnit("0-1")), 0.5);
  // The same unit returns the value untouched, bit for bit.
  EXPECT_EQ(*convert(0.1, m, m), 0.1);
  // bool, int and # are all counts.
  EXPECT_EQ(*convert(4, *parseUnit("#"), *parseUnit("int")), 4);
}

TEST(Units, RefusesToConvertAcrossDimensions) {
  EXPECT_FALSE(convert(1, *parseUnit("m"), *parseUnit("s")).has_value());
  EXPECT_FALSE(convert(1, *parseUnit("m/s"), *parseUnit("m/s^2")).has_value());
  EXPECT_FALSE(convert(1, *parseUnit("deg"), *parseUnit("0-1")).has_value());
  EXPECT_FALSE(convert(1, *parseUnit("0-1"), *parseUnit("#")).has_value());  // a fraction is never a count
}

TEST(Units, DimensionNamesReadInASentence) {
  EXPECT_STREQ(dimensionName(Dimension::Length), "a length");
  EXPECT_STREQ(dimensionName(Dimension::Speed), "a speed");
  EXPECT_STREQ(dimensionName(Dimension::Angle), "an angle");
  EXPECT_STREQ(dimensionName(Dimension::Acceleration), "an acceleration");
  EXPECT_STREQ(dimensionName(Dimension::Count), "a count");
}

TEST(Units, DegreesAndRadians) {
  EXPECT_DOUBLE_EQ(degToRad(90), kPi / 2);
  EXPECT_DOUBLE_EQ(radToDeg(kPi / 4), 45);
  EXPECT_DOUBLE_EQ(radToDeg(degToRad(-1.88)), -1.88);
}

TEST(Units, WrapPiLandsInTheHalfOpenInterval) {
  // (−π, π]: π stays, −π becomes π.
  EXPECT_DOUBLE_EQ(wrapPi(kPi), kPi);
  EXPECT_DOUBLE_EQ(wrapPi(-kPi), kPi);
  EXPECT_DOUBLE_EQ(wrapPi(3 * kPi), kPi);
  EXPECT_DOUBLE_EQ(wrapPi(0), 0);
  EXPECT_NEAR(wrapPi(2 * kPi + 0.5), 0.5, 1e-12);
  EXPECT_NEAR(wrapPi(-2 * kPi - 0.5), -0.5, 1e-12);
  EXPECT_NEAR(wrapPi(degToRad(350)), degToRad(-10), 1e-12);
  for (double a = -20; a <= 20; a += 0.37) {
    const double w = wrapPi(a);
    EXPECT_GT(w, -kPi) << a;
    EXPECT_LE(w, kPi) << a;
    EXPECT_NEAR(std::remainder(w - a, 2 * kPi), 0, 1e-12) << a;
  }
}

TEST(Units, WrapTwoPiLandsInTheHalfOpenInterval) {
  // [0, 2π): 2π becomes 0, and a negative angle too small to move 2π does not give 2π.
  EXPECT_DOUBLE_EQ(wrapTwoPi(0), 0);
  EXPECT_DOUBLE_EQ(wrapTwoPi(2 * kPi), 0);
  EXPECT_NEAR(wrapTwoPi(-0.5), 2 * kPi - 0.5, 1e-12);
  EXPECT_NEAR(wrapTwoPi(degToRad(370)), degToRad(10), 1e-12);
  EXPECT_LT(wrapTwoPi(-1e-18), 2 * kPi);
  EXPECT_GE(wrapTwoPi(-1e-18), 0);
  for (double a = -20; a <= 20; a += 0.37) {
    const double w = wrapTwoPi(a);
    EXPECT_GE(w, 0) << a;
    EXPECT_LT(w, 2 * kPi) << a;
    EXPECT_NEAR(std::remainder(w - a, 2 * kPi), 0, 1e-12) << a;
  }
}

}  // namespace
TEST(Units, Wrap360LandsInTheHalfOpenIntervalOfDegrees) {
  // A heading of −1e-14° is 360 − 1e-14, which rounds to 360 itself: it must read 0.
  EXPECT_EQ(wrap360(0), 0);
  EXPECT_EQ(wrap360(360), 0);
  EXPECT_EQ(wrap360(-1e-14), 0);
  EXPECT_EQ(wrap360(-90), 270);
  EXPECT_EQ(wrap360(725), 5);
  EXPECT_EQ(wrap360(359.5), 359.5);
  for (double a = -1000; a <= 1000; a += 7.3) {
    const double w = wrap360(a);
    EXPECT_GE(w, 0) << a;
    EXPECT_LT(w, 360) << a;
    EXPECT_NEAR(std::remainder(w - a, 360), 0, 1e-9) << a;
  }
}

}  // namespace afm
