#include "oms/mechanics/limit_surface_comparison.h"

#include <iomanip>
#include <iostream>
#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace oms::mechanics {
namespace {

using geometry::Polygon;
using ::testing::HasSubstr;

// ice-tea base of the seed (0.09 m wide), 0.419 kg, μ = 0.269; the second side is aspect × 0.09 m
LimitSurfaceDeviation MeasureRectangle(double aspect, int cells, int samples, const std::string& name) {
  const auto pressure = PressureDistribution::Uniform(Polygon::Rectangle(0.09 * aspect, 0.09), 0.419 * 9.81, cells);
  const ExactLimitSurface exact(pressure, 0.269);
  const auto ellipse = EllipsoidalLimitSurface::ForPressure(pressure, 0.269);
  const LimitSurfaceDeviation d = CompareLimitSurfaces(exact, ellipse, samples);
  std::cout << std::fixed << std::setprecision(3) << "[ deviation ] " << name << " " << cells << "x" << cells
            << " grid, " << d.samples << " twists: mean " << d.mean_deg << " deg, p95 " << d.p95_deg
            << " deg, max " << d.max_deg << " deg\n";
  ::testing::Test::RecordProperty(name + "_mean_deg", std::to_string(d.mean_deg));
  ::testing::Test::RecordProperty(name + "_p95_deg", std::to_string(d.p95_deg));
  ::testing::Test::RecordProperty(name + "_max_deg", std::to_string(d.max_deg));
  return d;
}

TEST(LimitSurfaceComparisonTest, SquareDeviatesByAFewDegrees) {
  const LimitSurfaceDeviation d = MeasureRectangle(1.0, 64, 2000, "square");
  EXPECT_EQ(d.samples, 2000);
  // measured 5.08 / 8.57 / 9.90 deg; 32² to 128² cells move them by < 0.01 deg, 500 to 8000 samples move the
  // p95 and max by up to 0.2 deg (the sampled maximum approaches the true one from below)
  EXPECT_NEAR(d.mean_deg, 5.08, 0.05);
  EXPECT_NEAR(d.p95_deg, 8.57, 0.1);
  EXPECT_NEAR(d.max_deg, 9.90, 0.1);
  EXPECT_LE(d.mean_deg, d.p95_deg);
  EXPECT_LE(d.p95_deg, d.max_deg);
}

TEST(LimitSurfaceComparisonTest, ElongatedRectangleDeviatesMoreThanTheSquare) {
  const LimitSurfaceDeviation square = MeasureRectangle(1.0, 64, 2000, "square");
  const LimitSurfaceDeviation oblong = MeasureRectangle(4.0, 64, 2000, "rect_1x4");
  // measured 6.51 / 14.04 / 20.29 deg
  EXPECT_NEAR(oblong.mean_deg, 6.51, 0.05);
  EXPECT_NEAR(oblong.p95_deg, 14.04, 0.15);
  EXPECT_NEAR(oblong.max_deg, 20.29, 0.15);
  // Howe & Cutkosky's caveat, quoted in the seed: the ellipsoid worsens for elongated supports
  EXPECT_GT(oblong.mean_deg, square.mean_deg + 1.0);
  EXPECT_GT(oblong.max_deg, square.max_deg + 5.0);
}

TEST(LimitSurfaceComparisonTest, PureTranslationSampleHasNoDeviation) {
  // one sample lands on the equator of the Fibonacci sphere at φ = 0: u = (1, 0, 0), a pure translation; the
  // exact load is (f_max, 0, 0) by symmetry and the ellipse maps it back to the same twist
  const auto pressure = PressureDistribution::Uniform(Polygon::Rectangle(0.2, 0.05), 1.0, 16);
  const LimitSurfaceDeviation d =
      CompareLimitSurfaces(ExactLimitSurface(pressure, 0.5), EllipsoidalLimitSurface::ForPressure(pressure, 0.5), 1);
  EXPECT_EQ(d.samples, 1);
  EXPECT_NEAR(d.max_deg, 0.0, 1e-12);
  EXPECT_NEAR(d.mean_deg, 0.0, 1e-12);
}

TEST(LimitSurfaceComparisonTest, ThrowsWithoutSamples) {
  const auto pressure = PressureDistribution::Uniform(Polygon::Rectangle(0.1, 0.1), 1.0, 4);
  const ExactLimitSurface exact(pressure, 0.5);
  const auto ellipse = EllipsoidalLimitSurface::ForPressure(pressure, 0.5);
  try {
    CompareLimitSurfaces(exact, ellipse, 0);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("samples must be >= 1, got 0"));
  }
}

}  // namespace
}  // namespace oms::mechanics
