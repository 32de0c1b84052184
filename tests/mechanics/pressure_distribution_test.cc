#include "oms/mechanics/pressure_distribution.h"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_util.h"

namespace oms::mechanics {
namespace {

using geometry::Polygon;
using ::testing::HasSubstr;

using oms::testing::ThrownMessage;

double Sum(const std::vector<double>& v) {
  double s = 0.0;
  for (double x : v) s += x;
  return s;
}

TEST(PressureDistributionTest, UniformRectangleKeepsEveryCellWithEqualForces) {
  const Eigen::Vector2d center(0.01, -0.02);
  const auto p = PressureDistribution::Uniform(Polygon::Rectangle(0.09, 0.06, center), 4.11, 16);
  ASSERT_EQ(p.size(), 16 * 16);
  ASSERT_EQ(p.xs().size(), p.forces().size());
  ASSERT_EQ(p.ys().size(), p.forces().size());
  EXPECT_NEAR(p.total_force(), 4.11, 1e-13);
  EXPECT_NEAR(Sum(p.forces()), 4.11, 1e-13);
  for (double w : p.forces()) EXPECT_DOUBLE_EQ(w, 4.11 / 256.0);
  EXPECT_NEAR((p.CenterOfPressure() - center).norm(), 0.0, 1e-15);
  // midpoint grid: the first cell centre is half a cell in from the corner
  EXPECT_NEAR(p.xs()[0], 0.01 - 0.045 + 0.5 * 0.09 / 16, 1e-15);
  EXPECT_NEAR(p.ys()[0], -0.02 - 0.03 + 0.5 * 0.06 / 16, 1e-15);
}

TEST(PressureDistributionTest, UniformNonConvexKeepsCellsInsideAndConvergesToTheCentroid) {
  // L shape: unit square minus its upper-right quarter; area 3/4, centroid (5/12, 5/12)
  const Polygon l_shape({{0, 0}, {1, 0}, {1, 0.5}, {0.5, 0.5}, {0.5, 1}, {0, 1}});
  const auto p = PressureDistribution::Uniform(l_shape, 2.0, 40);
  EXPECT_EQ(p.size(), 40 * 40 * 3 / 4);  // cell edges align with the polygon's edges
  EXPECT_NEAR(p.total_force(), 2.0, 1e-13);
  for (int i = 0; i < p.size(); ++i) EXPECT_FALSE(p.xs()[i] > 0.5 && p.ys()[i] > 0.5);
  EXPECT_NEAR(p.CenterOfPressure().x(), 5.0 / 12.0, 1e-12);
  EXPECT_NEAR(p.CenterOfPressure().y(), 5.0 / 12.0, 1e-12);
}

TEST(PressureDistributionTest, LinearPutsTheResultantExactlyAtTheRequestedCentreOfPressure) {
  const Polygon rect = Polygon::Rectangle(0.2, 0.1);
  const Eigen::Vector2d cop(0.012, -0.005);  // |x|/l1 + |y|/l2 = 0.06 + 0.05 < 1/6
  const auto p = PressureDistribution::Linear(rect, cop, 10.0, 32);
  ASSERT_EQ(p.size(), 32 * 32);
  EXPECT_NEAR(p.total_force(), 10.0, 1e-12);
  EXPECT_NEAR((p.CenterOfPressure() - cop).norm(), 0.0, 1e-14);
  // linear and centred grid: w(r) + w(−r) = 2 f_n / n, and every force is positive
  const double mean = 10.0 / p.size();
  for (int i = 0; i < p.size(); ++i) {
    const int j = p.size() - 1 - i;  // the grid point mirrored through the centre
    ASSERT_NEAR(p.xs()[i], -p.xs()[j], 1e-15);
    ASSERT_NEAR(p.ys()[i], -p.ys()[j], 1e-15);
    EXPECT_NEAR(p.forces()[i] + p.forces()[j], 2.0 * mean, 1e-14);
    EXPECT_GT(p.forces()[i], 0.0);
  }
}

TEST(PressureDistributionTest, LinearAtTheCentroidIsUniform) {
  const Polygon l_shape({{0, 0}, {1, 0}, {1, 0.5}, {0.5, 0.5}, {0.5, 1}, {0, 1}});
  const auto uniform = PressureDistribution::Uniform(l_shape, 3.0, 20);
  const auto linear = PressureDistribution::Linear(l_shape, uniform.CenterOfPressure(), 3.0, 20);
  ASSERT_EQ(linear.size(), uniform.size());
  for (int i = 0; i < linear.size(); ++i) EXPECT_NEAR(linear.forces()[i], uniform.forces()[i], 1e-14);
}

TEST(PressureDistributionTest, LinearKernLimitMatchesTheDiscreteHandComputation) {
  // on an n-cell grid over [−l/2, l/2], Σx² = n·l²/12·(1 − 1/n²) and the outermost centre is at l/2·(1 − 1/n), so
  // the pressure first reaches zero at x_cop = (l/6)(1 + 1/n) (continuum kern: l/6)
  const double l1 = 0.2;
  const int n = 64;
  const double x_limit = l1 / 6.0 * (1.0 + 1.0 / n);
  const Polygon rect = Polygon::Rectangle(l1, 0.1);
  const auto at_limit = PressureDistribution::Linear(rect, {x_limit * (1.0 - 1e-9), 0.0}, 1.0, n);
  double min_force = 1.0;
  for (double w : at_limit.forces()) min_force = std::min(min_force, w);
  EXPECT_NEAR(min_force, 0.0, 1e-11);
  EXPECT_GE(min_force, 0.0);
  EXPECT_NEAR(at_limit.CenterOfPressure().x(), x_limit, 1e-9);

  const std::string message =
      ThrownMessage([&] { PressureDistribution::Linear(rect, {x_limit * 1.001, 0.0}, 1.0, n); });
  EXPECT_THAT(message, HasSubstr("outside the kern"));
  EXPECT_THAT(message, HasSubstr("negative"));
  // a diagonal offset: |x|/l1 + |y|/l2 = 0.1 + 0.1 > 1/6
  EXPECT_THAT(ThrownMessage([&] { PressureDistribution::Linear(rect, {0.02, 0.01}, 1.0, n); }),
              HasSubstr("outside the kern"));
}

TEST(PressureDistributionTest, PointsKeepsTheLegsAsGiven) {
  const auto p = PressureDistribution::Points({{0.0, 0.0}, {0.3, 0.0}, {0.0, 0.3}}, {1.0, 2.0, 3.0});
  ASSERT_EQ(p.size(), 3);
  EXPECT_EQ(p.point(1), Eigen::Vector2d(0.3, 0.0));
  EXPECT_DOUBLE_EQ(p.total_force(), 6.0);
  EXPECT_NEAR(p.CenterOfPressure().x(), 0.1, 1e-15);
  EXPECT_NEAR(p.CenterOfPressure().y(), 0.15, 1e-15);
  // a zero force on one leg is allowed (that leg is just unloaded)
  EXPECT_EQ(PressureDistribution::Points({{0, 0}, {1, 0}}, {0.0, 1.0}).size(), 2);
}

TEST(PressureDistributionTest, ThrowsOnBadInputWithTheOffendingValue) {
  const Polygon rect = Polygon::Rectangle(1.0, 1.0);
  EXPECT_THAT(ThrownMessage([&] { PressureDistribution::Uniform(rect, -1.5, 8); }),
              HasSubstr("normal force must be finite and > 0, got -1.5"));
  EXPECT_THAT(ThrownMessage([&] { PressureDistribution::Uniform(rect, NAN, 8); }), HasSubstr("normal force"));
  EXPECT_THAT(ThrownMessage([&] { PressureDistribution::Uniform(rect, 1.0, 0); }),
              HasSubstr("cells_per_axis must be >= 1, got 0"));
  EXPECT_THAT(ThrownMessage([&] { PressureDistribution::Linear(rect, {NAN, 0.0}, 1.0, 8); }),
              HasSubstr("centre of pressure must be finite"));
  // a thin L: the single cell centre of a 1×1 grid, (0.5, 0.5), is outside
  const Polygon sliver({{0, 0}, {1, 0}, {1, 1}, {0.9, 1}, {0.9, 0.1}, {0, 0.1}});
  EXPECT_THAT(ThrownMessage([&] { PressureDistribution::Uniform(sliver, 1.0, 1); }),
              HasSubstr("no cell centre"));
  EXPECT_THAT(ThrownMessage([] { PressureDistribution::Points({{0, 0}}, {1.0, 2.0}); }),
              HasSubstr("1 points and 2 forces"));
  EXPECT_THAT(ThrownMessage([] { PressureDistribution::Points({}, {}); }), HasSubstr("0 points and 0 forces"));
  EXPECT_THAT(ThrownMessage([] { PressureDistribution::Points({{0, 0}, {1, 0}}, {1.0, -0.25}); }),
              HasSubstr("force 1 must be finite and >= 0, got -0.25"));
  EXPECT_THAT(ThrownMessage([] { PressureDistribution::Points({{0, INFINITY}}, {1.0}); }),
              HasSubstr("point 0 must be finite"));
  EXPECT_THAT(ThrownMessage([] { PressureDistribution::Points({{0, 0}, {1, 0}}, {0.0, 0.0}); }),
              HasSubstr("forces must sum to > 0, got 0"));
}

}  // namespace
}  // namespace oms::mechanics
