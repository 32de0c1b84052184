// The information limit behind the monitor's soft-perturbation figure (docs/monitor.md, "The statistical limit"):
// with the simulator's default camera (σ = 1 mm per axis, 15 fps) no detector finds 90 % of the 2–3 mm steps within
// 3 frames at a false-alarm rate of 1e-3 per frame. Checked two ways that share nothing: the closed form of the
// non-central χ² tail (Poisson mixture of central tails) and a seeded Monte Carlo of the ideal detector.
#include <cmath>

#include <gtest/gtest.h>

#include "oms/sim/random.h"

namespace {

// P(χ²_{2m} > x) for an even number of degrees of freedom 2m: e^{−x/2} Σ_{i<m} (x/2)^i / i!
double CentralTailEven(int m, double x) {
  double term = 1.0, sum = 0.0;
  for (int i = 0; i < m; ++i) {
    if (i > 0) term *= 0.5 * x / i;
    sum += term;
  }
  return std::exp(-0.5 * x) * sum;
}

// P(χ²_2(λ) > x), non-central with 2 degrees of freedom: Σ_j Poisson(j; λ/2) P(χ²_{2+2j} > x)
double NonCentralTail2(double lambda, double x) {
  double weight = std::exp(-0.5 * lambda), sum = 0.0;
  for (int j = 0; j < 400; ++j) {
    if (j > 0) weight *= 0.5 * lambda / j;
    sum += weight * CentralTailEven(1 + j, x);
  }
  return sum;
}

// the threshold of the 2-dof test at a false-alarm probability p: e^{−x/2} = p
double Threshold2(double p) { return -2.0 * std::log(p); }

TEST(DetectionLimit, TheTwoDofTailsClosedFormMatchesMonteCarlo) {
  // a translation step b = 2 mm seen in n = 3 frames of σ = 1 mm: T = n |mean|² / σ² ~ χ²_2(λ = n b²/σ²)
  const double sigma = 1.0, b = 2.0, x = Threshold2(1e-3);
  const int n = 3, samples = 200000;
  oms::sim::Rng rng(5, 77);
  int detected = 0;
  for (int s = 0; s < samples; ++s) {
    double mx = 0.0, my = 0.0;
    for (int k = 0; k < n; ++k) {
      mx += b + sigma * rng.Normal(0.0, 1.0);
      my += sigma * rng.Normal(0.0, 1.0);
    }
    mx /= n;
    my /= n;
    if (n * (mx * mx + my * my) / (sigma * sigma) > x) ++detected;
  }
  const double mc = static_cast<double>(detected) / samples;
  const double closed = NonCentralTail2(n * b * b / (sigma * sigma), x);
  EXPECT_NEAR(mc, closed, 0.004);  // 200 000 samples: binomial std ≈ 0.0011
  EXPECT_NEAR(closed, 0.46, 0.01);  // the docs' table
  // and the null: the threshold holds the false-alarm probability
  EXPECT_NEAR(NonCentralTail2(0.0, x), 1e-3, 1e-12);
}

TEST(DetectionLimit, NoDetectorReachesNinetyPercentOfTheSoftBand) {
  // the ideal detector: it knows the pose exactly (S = R, nothing absorbed), knows the step is a translation, spends
  // the whole false-alarm budget on the 2-dof test, and sees the step in all 3 frames. Its power averaged over
  // translations uniform in 2–3 mm:
  const double x = Threshold2(1e-3);
  double mean = 0.0;
  const int steps = 1000;
  for (int i = 0; i < steps; ++i) {
    const double b = 2.0 + (i + 0.5) / steps;  // mm, σ = 1 mm
    mean += NonCentralTail2(3.0 * b * b, x) / steps;
  }
  EXPECT_NEAR(mean, 0.75, 0.02);
  // the monitor bench's soft band is half translations, half 2–3° rotations; granting every rotation detected
  // (λ = 3 (2°/0.5°)² = 48), the best any detector can do is still below the 90 %
  EXPECT_LT(0.5 * mean + 0.5 * 1.0, 0.90);
}

}  // namespace
