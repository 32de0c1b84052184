#include "oms/sim/random.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace oms::sim {
namespace {

using ::testing::HasSubstr;

// expected values below come from an independent Python implementation of MT19937-64 (Matsumoto & Nishimura's
// reference algorithm) and SplitMix64, which reproduces the standard's check value for seed 5489

TEST(Rng, EngineMatchesTheStandardsCheckValue) {
  // [rand.predef]: the 10000th output of a default-seeded mt19937_64 is 9981545732273789042
  Rng rng(5489);
  EXPECT_EQ(rng.NextU64(), 14514284786278117030ULL);
  for (int i = 1; i < 9999; ++i) rng.NextU64();
  EXPECT_EQ(rng.NextU64(), 9981545732273789042ULL);
}

TEST(Rng, FirstValuesForSeed42AreFixed) {
  Rng a(42);
  EXPECT_EQ(a.Uniform01(), 0.75515553295453897);  // (13930160852258120406 >> 11) · 2⁻⁵³, exact
  EXPECT_EQ(a.Uniform01(), 0.63903139385469743);
  EXPECT_EQ(a.Uniform01(), 0.7521452007480266);
  EXPECT_EQ(a.Uniform01(), 0.13627268363243705);
  // Box–Muller on the first two uniforms: u₁ = 1 − 0.755…, u₂ = 0.639…
  Rng b(42);
  EXPECT_NEAR(b.Normal(0.0, 1.0), -1.0771745442782885, 1e-15);
  EXPECT_NEAR(b.Normal(0.0, 1.0), -1.2860634502166481, 1e-15);  // the pair's sine half, no new draw
  // the third normal starts a new pair from draws 3 and 4
  Rng c(42);
  c.Normal(0, 1);
  c.Normal(0, 1);
  Rng d(42);
  for (int i = 0; i < 2; ++i) d.NextU64();
  EXPECT_EQ(c.Uniform01(), d.Uniform01());
  // mean and std act affinely on the same z
  Rng e(42);
  EXPECT_NEAR(e.Normal(2.0, 0.5), 2.0 + 0.5 * -1.0771745442782885, 1e-15);
}

TEST(Rng, StreamSeedsAreFixedAndDistinct) {
  EXPECT_EQ(StreamSeed(7, 3), 4238918330347504235ULL);
  EXPECT_EQ(StreamSeed(7, 4), 14753976388793613839ULL);
  Rng s(7, 3);
  EXPECT_EQ(s.Uniform01(), 0.38774041425023797);
  // swapping seed and id gives another stream
  EXPECT_NE(StreamSeed(3, 7), StreamSeed(7, 3));
}

TEST(Rng, SameSeedSameSequenceAndCopiesContinueIt) {
  Rng a(123), b(123);
  for (int i = 0; i < 1000; ++i) {
    ASSERT_EQ(a.Normal(0, 1), b.Normal(0, 1));
    ASSERT_EQ(a.Bernoulli(0.4), b.Bernoulli(0.4));
  }
  a.Normal(0, 1);  // leaves a spare behind
  Rng c = a;
  for (int i = 0; i < 10; ++i) EXPECT_EQ(a.Normal(0, 1), c.Normal(0, 1));
}

TEST(Rng, StreamsOfOneScenarioAreUncorrelated) {
  // Pearson correlation of two streams' normals over n samples: |r| < 4/√n unless they are related
  constexpr int n = 100000;
  Rng a(99, 1), b(99, 2);
  double sab = 0, saa = 0, sbb = 0;
  for (int i = 0; i < n; ++i) {
    const double x = a.Normal(0, 1), y = b.Normal(0, 1);
    sab += x * y;
    saa += x * x;
    sbb += y * y;
  }
  EXPECT_LT(std::abs(sab / std::sqrt(saa * sbb)), 4.0 / std::sqrt(n));
}

TEST(Rng, UniformIsInTheHalfOpenUnitIntervalWithTheRightMoments) {
  constexpr int n = 100000;
  Rng rng(2024);
  double sum = 0, sum2 = 0, lo = 1, hi = 0;
  for (int i = 0; i < n; ++i) {
    const double u = rng.Uniform01();
    sum += u;
    sum2 += u * u;
    lo = std::min(lo, u);
    hi = std::max(hi, u);
  }
  EXPECT_GE(lo, 0.0);
  EXPECT_LT(hi, 1.0);
  // mean 1/2 with std 1/√(12n); variance 1/12
  EXPECT_NEAR(sum / n, 0.5, 4.0 / std::sqrt(12.0 * n));
  EXPECT_NEAR(sum2 / n - (sum / n) * (sum / n), 1.0 / 12.0, 2e-3);
}

TEST(Rng, NormalsHaveTheRequestedMomentsAndShape) {
  constexpr int n = 100000;
  constexpr double mean = 2.0, std = 3.0;
  Rng rng(31337);
  std::vector<double> z(n);
  double sum = 0;
  for (double& v : z) sum += (v = rng.Normal(mean, std));
  const double m = sum / n;
  double m2 = 0, m3 = 0, m4 = 0;
  int within_1sigma = 0;
  for (double v : z) {
    const double d = v - m;
    m2 += d * d;
    m3 += d * d * d;
    m4 += d * d * d * d;
    if (std::abs(v - mean) < std) ++within_1sigma;
  }
  m2 /= n;
  m3 /= n;
  m4 /= n;
  const double s = std::sqrt(m2);
  // 4-sigma bounds: σ/√n on the mean, σ/√(2n) on the std, √(6/n) on skewness, √(24/n) on kurtosis
  EXPECT_NEAR(m, mean, 4.0 * std / std::sqrt(n));
  EXPECT_NEAR(s, std, 4.0 * std / std::sqrt(2.0 * n));
  EXPECT_NEAR(m3 / (s * s * s), 0.0, 4.0 * std::sqrt(6.0 / n));
  EXPECT_NEAR(m4 / (m2 * m2), 3.0, 4.0 * std::sqrt(24.0 / n));
  // P(|z| < 1) = erf(1/√2) = 0.682689…, binomial std √(p(1−p)/n)
  const double p1 = std::erf(1.0 / std::sqrt(2.0));
  EXPECT_NEAR(static_cast<double>(within_1sigma) / n, p1, 4.0 * std::sqrt(p1 * (1 - p1) / n));
}

TEST(Rng, NormalWithZeroStdIsTheMeanAndStillDraws) {
  Rng a(5), b(5);
  EXPECT_EQ(a.Normal(1.25, 0.0), 1.25);
  b.NextU64();
  b.NextU64();
  a.Normal(0, 0);  // the spare: no draw
  EXPECT_EQ(a.Uniform01(), b.Uniform01());
}

TEST(Rng, BernoulliRateAndEdges) {
  constexpr int n = 100000;
  Rng rng(77);
  int hits = 0;
  for (int i = 0; i < n; ++i) hits += rng.Bernoulli(0.3);
  EXPECT_NEAR(static_cast<double>(hits) / n, 0.3, 4.0 * std::sqrt(0.3 * 0.7 / n));
  int zeros = 0, ones = 0;
  for (int i = 0; i < 10000; ++i) {
    zeros += rng.Bernoulli(0.0);
    ones += rng.Bernoulli(1.0);
  }
  EXPECT_EQ(zeros, 0);
  EXPECT_EQ(ones, 10000);
  // one draw per call whatever p is
  Rng a(8), b(8);
  a.Bernoulli(0.0);
  b.NextU64();
  EXPECT_EQ(a.NextU64(), b.NextU64());
}

TEST(Rng, BadArgumentsThrowWithTheValue) {
  Rng rng(1);
  auto message = [](auto&& f) {
    try {
      f();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("no throw");
  };
  EXPECT_THAT(message([&] { rng.Normal(0.0, -1.5); }), HasSubstr("std must be >= 0, got -1.5"));
  EXPECT_THAT(message([&] { rng.Normal(0.0, std::numeric_limits<double>::infinity()); }), HasSubstr("got inf"));
  EXPECT_THAT(message([&] { rng.Normal(std::nan(""), 1.0); }), HasSubstr("mean must be finite"));
  EXPECT_THAT(message([&] { rng.Bernoulli(1.5); }), HasSubstr("p must be in [0, 1], got 1.5"));
  EXPECT_THAT(message([&] { rng.Bernoulli(std::nan("")); }), HasSubstr("got nan"));
}

}  // namespace
}  // namespace oms::sim
