#include "afm/core/Random.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <vector>

namespace afm {
namespace {

std::vector<std::uint64_t> draw(RandomStream s, int n) {
  std::vector<std::uint64_t> v;
  for (int i = 0; i < n; ++i) v.push_back(s.next());
  return v;
}

TEST(Random, MatchesTheReferenceXoshiro256StarStar) {
  // Reference values of xoshiro256** seeded through splitmix64 (computed independently), so a
  // run gives the same numbers on every platform and in every afm version.
  RandomStream zero(0);
  EXPECT_EQ(zero.next(), 0x99ec5f36cb75f2b4ULL);
  EXPECT_EQ(zero.next(), 0xbf6e1f784956452aULL);
  EXPECT_EQ(zero.next(), 0x1a5f849d4933e6e0ULL);
  EXPECT_EQ(zero.next(), 0x6aa594f1262d2d2cULL);
  RandomStream answer(42);
  EXPECT_EQ(answer.next(), 0x15780b2e0c2ec716ULL);
  EXPECT_EQ(answer.next(), 0x6104d9866d113a7eULL);
}

TEST(Random, TheSameSeedGivesTheSameSequence) {
  EXPECT_EQ(draw(RandomStream(12345), 1000), draw(RandomStream(12345), 1000));
  EXPECT_NE(draw(RandomStream(12345), 1000), draw(RandomStream(12346), 1000));
  RandomStream a(99), b(99);
  for (int i = 0; i < 1000; ++i) {
    ASSERT_EQ(a.normal(), b.normal());
    ASSERT_EQ(a.uniform(), b.uniform());
  }
}

TEST(Random, DerivedStreamsDependOnSeedAndName) {
  EXPECT_EQ(draw(RandomStream::derive(5, "sonar"), 200), draw(RandomStream::derive(5, "sonar"), 200));
  const auto sonar = draw(RandomStream::derive(5, "sonar"), 200);
  const auto nav = draw(RandomStream::derive(5, "navigation"), 200);
  const auto sonar6 = draw(RandomStream::derive(6, "sonar"), 200);
  const auto empty = draw(RandomStream::derive(5, ""), 200);
  const auto plain = draw(RandomStream(5), 200);
  EXPECT_NE(sonar, nav);
  EXPECT_NE(sonar, sonar6);
  EXPECT_NE(sonar, empty);
  EXPECT_NE(empty, plain);
  // Streams of different names do not overlap in their first values either.
  for (std::size_t i = 0; i < sonar.size(); ++i) {
    for (std::size_t j = 0; j < nav.size(); ++j) ASSERT_NE(sonar[i], nav[j]);
  }
  // Names differing in one letter give unrelated streams.
  EXPECT_NE(draw(RandomStream::derive(5, "sonar1"), 50), draw(RandomStream::derive(5, "sonar2"), 50));
}

TEST(Random, UniformStaysInItsIntervalWithTheRightMean) {
  RandomStream s(2024);
  constexpr int n = 100000;
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    const double u = s.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    const double w = s.uniform(-3.0, 5.0);
    ASSERT_GE(w, -3.0);
    ASSERT_LT(w, 5.0);
  }
  // Standard error of the mean of U(0,1) is sqrt(1/12/n); allow five of them.
  EXPECT_NEAR(sum / n, 0.5, 5.0 * std::sqrt(1.0 / 12.0 / n));
}

TEST(Random, NormalHasZeroMeanAndUnitVariance) {
  RandomStream s = RandomStream::derive(7, "normal-test");
  constexpr int n = 100000;
  double sum = 0, sumSq = 0;
  int withinOne = 0, beyondThree = 0;
  std::vector<double> x(n);
  for (int i = 0; i < n; ++i) {
    x[static_cast<std::size_t>(i)] = s.normal();
    ASSERT_TRUE(std::isfinite(x[static_cast<std::size_t>(i)]));
    sum += x[static_cast<std::size_t>(i)];
  }
  const double mean = sum / n;
  for (double v : x) {
    sumSq += (v - mean) * (v - mean);
    if (std::abs(v) < 1.0) ++withinOne;
    if (std::abs(v) > 3.0) ++beyondThree;
  }
  const double var = sumSq / (n - 1);
  // Tolerances are five standard errors: sd(mean) = 1/sqrt(n), sd(var) = sqrt(2/(n-1)).
  EXPECT_NEAR(mean, 0.0, 5.0 / std::sqrt(n));
  EXPECT_NEAR(var, 1.0, 5.0 * std::sqrt(2.0 / (n - 1)));
  const double p1 = 0.6826894921370859;  // P(|Z| < 1)
  EXPECT_NEAR(static_cast<double>(withinOne) / n, p1, 5.0 * std::sqrt(p1 * (1 - p1) / n));
  const double p3 = 0.0026997960632601866;  // P(|Z| > 3)
  EXPECT_NEAR(static_cast<double>(beyondThree) / n, p3, 5.0 * std::sqrt(p3 * (1 - p3) / n));
}

TEST(Random, NormalWithMeanAndSigmaScalesTheStandardNormal) {
  RandomStream s(31);
  constexpr int n = 100000;
  double sum = 0, sumSq = 0;
  for (int i = 0; i < n; ++i) {
    const double v = s.normal(10.0, 0.5);
    sum += v;
    sumSq += v * v;
  }
  const double mean = sum / n;
  const double var = (sumSq - n * mean * mean) / (n - 1);
  EXPECT_NEAR(mean, 10.0, 5.0 * 0.5 / std::sqrt(n));
  EXPECT_NEAR(var, 0.25, 5.0 * 0.25 * std::sqrt(2.0 / (n - 1)));
  // And it is the same stream: normal(m, s) = m + s * normal().
  RandomStream a(77), b(77);
  for (int i = 0; i < 100; ++i) ASSERT_EQ(a.normal(3.0, 2.0), 3.0 + 2.0 * b.normal());
}

}  // namespace
}  // namespace afm
