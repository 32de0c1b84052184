#include "oms/mechanics/ellipsoidal_limit_surface.h"

#include <array>
#include <cmath>
#include <functional>
#include <iostream>
#include <random>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_util.h"

#include "oms/mechanics/pressure_distribution.h"

namespace oms::mechanics {
namespace {

using geometry::Polygon;
using geometry::Twist2;
using geometry::Wrench2;
using ::testing::HasSubstr;

using oms::testing::ThrownMessage;

// ∫∫|r − p| dA over a polygon by a signed triangle fan from p, each triangle integrated in polar coordinates as
// ∫ R(θ)³/3 dθ with composite 5-point Gauss–Legendre; independent of the library's closed-form edge integral
double FanGaussLegendre(const Polygon& polygon, const Eigen::Vector2d& p, int panels) {
  static constexpr std::array<double, 5> kNodes = {0.0, -0.5384693101056831, 0.5384693101056831,
                                                   -0.9061798459386640, 0.9061798459386640};
  static constexpr std::array<double, 5> kWeights = {0.5688888888888889, 0.4786286704993665, 0.4786286704993665,
                                                     0.2369268850561891, 0.2369268850561891};
  double total = 0.0;
  for (int i = 0; i < polygon.size(); ++i) {
    const Eigen::Vector2d a = polygon.vertex(i) - p;
    const Eigen::Vector2d b = polygon.vertex(i + 1) - p;
    const double cross = a.x() * b.y() - a.y() * b.x();
    if (std::abs(cross) < 1e-300) continue;
    const Eigen::Vector2d normal(b.y() - a.y(), a.x() - b.x());  // any normal of the edge's line
    const double na = normal.dot(a);
    const double theta0 = std::atan2(a.y(), a.x());
    const double sweep = std::atan2(cross, a.dot(b));  // signed angle a → b, |sweep| < π
    const double h = sweep / panels;
    for (int k = 0; k < panels; ++k) {
      const double mid = theta0 + (k + 0.5) * h;
      for (std::size_t q = 0; q < kNodes.size(); ++q) {
        const double theta = mid + 0.5 * h * kNodes[q];
        const double r = na / normal.dot(Eigen::Vector2d(std::cos(theta), std::sin(theta)));
        total += 0.5 * h * kWeights[q] * r * r * r / 3.0;
      }
    }
  }
  return std::abs(total);
}

// midpoint rule on an n × n grid over [x0, x1] × [y0, y1] of |r − p| where inside(r)
double MidpointGrid(double x0, double x1, double y0, double y1, int n, const Eigen::Vector2d& p,
                    const std::function<bool(double, double)>& inside) {
  const double dx = (x1 - x0) / n;
  const double dy = (y1 - y0) / n;
  double sum = 0.0;
  for (int j = 0; j < n; ++j) {
    const double y = y0 + (j + 0.5) * dy;
    for (int i = 0; i < n; ++i) {
      const double x = x0 + (i + 0.5) * dx;
      if (inside(x, y)) sum += std::hypot(x - p.x(), y - p.y());
    }
  }
  return sum * dx * dy;
}

TEST(EllipsoidalLimitSurfaceTest, RectangleClosedFormMatchesHandValueForTheUnitSquare) {
  // mean distance from the centre of a unit square: (√2 + asinh 1)/6
  const auto ls = EllipsoidalLimitSurface::ForRectangle(1.0, 1.0, 1.0, 1.0);
  EXPECT_NEAR(ls.m_max(), (std::sqrt(2.0) + std::asinh(1.0)) / 6.0, 1e-15);
  EXPECT_DOUBLE_EQ(ls.f_max(), 1.0);
  // μ and f_n scale both, ρ = f_n/(l1 l2) keeps m_max per unit force a pure length
  const auto scaled = EllipsoidalLimitSurface::ForRectangle(0.09, 0.09, 0.269, 0.419 * 9.81);
  EXPECT_NEAR(scaled.f_max(), 0.269 * 0.419 * 9.81, 1e-15);
  EXPECT_NEAR(scaled.c(), 0.09 * (std::sqrt(2.0) + std::asinh(1.0)) / 6.0, 1e-15);
}

TEST(EllipsoidalLimitSurfaceTest, RectangleClosedFormMatchesTwoIndependentIntegrations) {
  // eq. 4.6 with μρ/12 (the seed's "μρ/l₂" is a misread 12): for aspect ratios 1:1 to 1:20, against (a) the
  // Gauss–Legendre triangle fan and (b) a midpoint grid with one Richardson step (error O(h²) → O(h³))
  const double mu = 0.3;
  const double fn = 2.0;
  for (double aspect : {1.0, 1.5, 2.0, 4.0, 10.0, 20.0}) {
    const double l1 = 0.05 * aspect;
    const double l2 = 0.05;
    const double rho = fn / (l1 * l2);
    const double closed = EllipsoidalLimitSurface::ForRectangle(l1, l2, mu, fn).m_max();

    const double fan = mu * rho * FanGaussLegendre(Polygon::Rectangle(l1, l2), Eigen::Vector2d::Zero(), 400);
    EXPECT_NEAR(fan / closed - 1.0, 0.0, 1e-12) << "aspect " << aspect;
    std::cout << "[ m_max ] aspect 1:" << aspect << " closed form " << closed << " N·m, fan/Gauss-Legendre rel. err "
              << fan / closed - 1.0;

    const auto all = [](double, double) { return true; };
    const double coarse = MidpointGrid(-l1 / 2, l1 / 2, -l2 / 2, l2 / 2, 200, Eigen::Vector2d::Zero(), all);
    const double fine = MidpointGrid(-l1 / 2, l1 / 2, -l2 / 2, l2 / 2, 400, Eigen::Vector2d::Zero(), all);
    const double richardson = mu * rho * (4.0 * fine - coarse) / 3.0;
    EXPECT_NEAR(richardson / closed - 1.0, 0.0, 1e-6) << "aspect " << aspect;
    std::cout << ", midpoint+Richardson rel. err " << richardson / closed - 1.0 << "\n";

    // and the printed prefactor μρ/l₂ is off by 12/l₂, not a rounding matter
    EXPECT_GT(std::abs(12.0 / l2 - 1.0), 100.0);
  }
}

TEST(EllipsoidalLimitSurfaceTest, PolygonIntegralMatchesTheClosedFormForRectangles) {
  for (double aspect : {1.0, 1.5, 4.0, 20.0}) {
    const Eigen::Vector2d center(0.3, -0.7);
    const auto closed = EllipsoidalLimitSurface::ForRectangle(0.1 * aspect, 0.1, 0.4, 5.0);
    const auto polygon =
        EllipsoidalLimitSurface::ForPolygon(Polygon::Rectangle(0.1 * aspect, 0.1, center), center, 0.4, 5.0);
    EXPECT_NEAR(polygon.m_max() / closed.m_max() - 1.0, 0.0, 1e-13) << aspect;
    EXPECT_NEAR(polygon.f_max(), closed.f_max(), 1e-15);
  }
}

TEST(EllipsoidalLimitSurfaceTest, PolygonIntegralHandlesNonConvexShapesAndAnyReferencePoint) {
  // L shape: unit square minus its upper-right quarter, area 3/4
  const Polygon l_shape({{0, 0}, {1, 0}, {1, 0.5}, {0.5, 0.5}, {0.5, 1}, {0, 1}});
  const auto inside_l = [](double x, double y) { return !(x > 0.5 && y > 0.5); };
  const double rho = 1.0 / 0.75;
  // centroid, the re-entrant vertex, a point in the notch (outside), a far point, on an edge
  for (const Eigen::Vector2d& p : {Eigen::Vector2d(5.0 / 12, 5.0 / 12), Eigen::Vector2d(0.5, 0.5),
                                  Eigen::Vector2d(0.8, 0.9), Eigen::Vector2d(-2.0, 3.0), Eigen::Vector2d(0.3, 0.0)}) {
    const double m = EllipsoidalLimitSurface::ForPolygon(l_shape, p, 1.0, 1.0).m_max();
    EXPECT_NEAR(m / (rho * FanGaussLegendre(l_shape, p, 400)) - 1.0, 0.0, 1e-12) << p.transpose();
    const double coarse = MidpointGrid(0, 1, 0, 1, 200, p, inside_l);
    const double fine = MidpointGrid(0, 1, 0, 1, 400, p, inside_l);
    EXPECT_NEAR(m / (rho * (4.0 * fine - coarse) / 3.0) - 1.0, 0.0, 1e-6) << p.transpose();
  }
  // a rigid translation of shape and point changes nothing
  const Eigen::Vector2d d(10.0, -4.0);
  EXPECT_NEAR(EllipsoidalLimitSurface::ForPolygon(l_shape.Translated(d), Eigen::Vector2d(0.2, 0.3) + d, 1.0, 1.0)
                      .m_max() /
                  EllipsoidalLimitSurface::ForPolygon(l_shape, {0.2, 0.3}, 1.0, 1.0).m_max() -
              1.0,
              0.0, 1e-12);
}

TEST(EllipsoidalLimitSurfaceTest, PressureSumsConvergeToTheContinuum) {
  const Polygon rect = Polygon::Rectangle(0.2, 0.05);
  const auto discrete = EllipsoidalLimitSurface::ForPressure(PressureDistribution::Uniform(rect, 3.0, 128), 0.5);
  const auto closed = EllipsoidalLimitSurface::ForRectangle(0.2, 0.05, 0.5, 3.0);
  EXPECT_NEAR(discrete.f_max(), closed.f_max(), 1e-14);
  EXPECT_NEAR(discrete.m_max() / closed.m_max() - 1.0, 0.0, 1e-4);
  // legs by hand: (±1, 0) and (0, 2) with 1, 1, 2 N, μ = 0.5 → f_max = 2, m_max = 0.5 (1 + 1 + 4) = 3
  const auto legs = EllipsoidalLimitSurface::ForPressure(
      PressureDistribution::Points({{1, 0}, {-1, 0}, {0, 2}}, {1.0, 1.0, 2.0}), 0.5);
  EXPECT_DOUBLE_EQ(legs.f_max(), 2.0);
  EXPECT_DOUBLE_EQ(legs.m_max(), 3.0);
}

TEST(EllipsoidalLimitSurfaceTest, GradientMatchesCentralFiniteDifferences) {
  const EllipsoidalLimitSurface ls(1.3, 0.07);
  std::mt19937_64 rng(42);
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (int k = 0; k < 100; ++k) {
    const Eigen::Vector3d F(1.3 * gauss(rng), 1.3 * gauss(rng), 0.07 * gauss(rng));
    const Eigen::Vector3d grad = ls.CalcTwistDirection(Wrench2(F)).vector();
    const Eigen::Vector3d step(1e-5 * 1.3, 1e-5 * 1.3, 1e-5 * 0.07);
    for (int j = 0; j < 3; ++j) {
      Eigen::Vector3d plus = F;
      Eigen::Vector3d minus = F;
      plus[j] += step[j];
      minus[j] -= step[j];
      const double fd = (ls.Evaluate(Wrench2(plus)) - ls.Evaluate(Wrench2(minus))) / (2.0 * step[j]);
      EXPECT_NEAR(grad[j], fd, 1e-7 * grad.norm() + 1e-9) << k << " " << j;
    }
  }
}

TEST(EllipsoidalLimitSurfaceTest, CalcWrenchLiesOnTheSurfaceWithTheTwistAsItsNormal) {
  const EllipsoidalLimitSurface ls(1.1, 0.04);
  std::mt19937_64 rng(11);
  std::normal_distribution<double> gauss(0.0, 1.0);
  for (int k = 0; k < 200; ++k) {
    const Twist2 V(gauss(rng), gauss(rng), gauss(rng) / ls.c());
    const Wrench2 F = ls.CalcWrench(V);
    EXPECT_NEAR(ls.Evaluate(F), 1.0, 1e-14);
    const Eigen::Vector3d n = ls.CalcTwistDirection(F).vector();
    const Eigen::Vector3d v = V.vector();
    EXPECT_NEAR(n.normalized().cross(v.normalized()).norm(), 0.0, 1e-14);
    EXPECT_GT(n.dot(v), 0.0);
    // the load is a function of the direction only
    for (double scale : {1e-8, 0.1, 42.0, 1e8}) {
      EXPECT_NEAR((ls.CalcWrench(Twist2(scale * v)).vector() - F.vector()).norm(), 0.0, 1e-14) << scale;
    }
  }
  // the poles: pure translation gives f_max along v, pure rotation ±m_max
  EXPECT_NEAR((ls.CalcWrench(Twist2(0.0, -2.0, 0.0)).vector() - Eigen::Vector3d(0, -1.1, 0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((ls.CalcWrench(Twist2(0.0, 0.0, 5.0)).vector() - Eigen::Vector3d(0, 0, 0.04)).norm(), 0.0, 1e-15);
  EXPECT_LT(ls.Evaluate(Wrench2(0.5, 0.5, 0.01)), 1.0);  // inside: sticking
}

TEST(EllipsoidalLimitSurfaceTest, ThrowsOnBadInputWithTheOffendingValue) {
  EXPECT_THAT(ThrownMessage([] { EllipsoidalLimitSurface(0.0, 1.0); }),
              HasSubstr("f_max must be finite and > 0, got 0"));
  EXPECT_THAT(ThrownMessage([] { EllipsoidalLimitSurface(1.0, NAN); }), HasSubstr("m_max must be finite"));
  EXPECT_THAT(ThrownMessage([] { EllipsoidalLimitSurface::ForRectangle(-0.1, 1.0, 0.3, 1.0); }),
              HasSubstr("l1 must be finite and > 0, got -0.1"));
  EXPECT_THAT(ThrownMessage([] { EllipsoidalLimitSurface::ForRectangle(0.1, 0.0, 0.3, 1.0); }),
              HasSubstr("l2 must be finite and > 0, got 0"));
  EXPECT_THAT(ThrownMessage([] { EllipsoidalLimitSurface::ForRectangle(0.1, 0.1, -0.3, 1.0); }),
              HasSubstr("mu must be finite and > 0, got -0.3"));
  EXPECT_THAT(ThrownMessage([] { EllipsoidalLimitSurface::ForRectangle(0.1, 0.1, 0.3, INFINITY); }),
              HasSubstr("normal force must be finite"));
  const Polygon square = Polygon::Rectangle(1.0, 1.0);
  EXPECT_THAT(ThrownMessage([&] { EllipsoidalLimitSurface::ForPolygon(square, {NAN, 0.0}, 0.3, 1.0); }),
              HasSubstr("reference point must be finite"));
  EXPECT_THAT(ThrownMessage([&] { EllipsoidalLimitSurface::ForPolygon(square, {0.0, 0.0}, 0.3, -2.0); }),
              HasSubstr("normal force must be finite and > 0, got -2"));
  EXPECT_THAT(ThrownMessage([] {
                EllipsoidalLimitSurface::ForPressure(PressureDistribution::Points({{0, 0}}, {1.0}), 0.3);
              }),
              HasSubstr("m_max = 0"));
  const EllipsoidalLimitSurface ls(1.0, 0.1);
  EXPECT_THAT(ThrownMessage([&] { ls.CalcWrench(Twist2(0, 0, 0)); }), HasSubstr("twist must be non-zero"));
  EXPECT_THAT(ThrownMessage([&] { ls.CalcWrench(Twist2(0, NAN, 0)); }), HasSubstr("twist must be finite"));
}

}  // namespace
}  // namespace oms::mechanics
