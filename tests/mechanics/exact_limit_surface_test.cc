#include "oms/mechanics/exact_limit_surface.h"

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_util.h"

#include "oms/geometry/polygon.h"
#include "oms/mechanics/ellipsoidal_limit_surface.h"
#include "oms/mechanics/pressure_distribution.h"

namespace oms::mechanics {
namespace {

using geometry::Polygon;
using geometry::Twist2;
using geometry::Wrench2;
using ::testing::HasSubstr;

using oms::testing::ThrownMessage;

Twist2 RandomTwist(std::mt19937_64& rng, double c) {
  std::normal_distribution<double> gauss(0.0, 1.0);
  return {gauss(rng), gauss(rng), gauss(rng) / c};
}

// ice-tea base of the seed: 0.09 m × 0.09 m, 0.419 kg, μ = 0.269
constexpr double kNormalForce = 0.419 * 9.81;
constexpr double kMu = 0.269;

TEST(ExactLimitSurfaceTest, SquarePureTranslationHasNoTorqueAndFullForce) {
  const ExactLimitSurface ls(PressureDistribution::Uniform(Polygon::Rectangle(0.09, 0.09), kNormalForce, 64), kMu);
  EXPECT_NEAR(ls.f_max(), kMu * kNormalForce, 1e-14);
  for (double angle : {0.0, 0.3, 1.0, 2.5, -2.0}) {
    const Eigen::Vector2d dir(std::cos(angle), std::sin(angle));
    const Wrench2 F = ls.CalcWrench(Twist2(0.02 * dir, 0.0));
    EXPECT_NEAR((F.f - ls.f_max() * dir).norm(), 0.0, 1e-12) << angle;
    EXPECT_NEAR(F.tau, 0.0, 1e-15) << angle;
  }
}

TEST(ExactLimitSurfaceTest, SquarePureRotationHasNoForceAndFullTorque) {
  const ExactLimitSurface ls(PressureDistribution::Uniform(Polygon::Rectangle(0.09, 0.09), kNormalForce, 64), kMu);
  const Wrench2 ccw = ls.CalcWrench(Twist2(0.0, 0.0, 0.7));
  EXPECT_NEAR(ccw.f.norm(), 0.0, 1e-14);
  EXPECT_NEAR(ccw.tau, ls.m_max(), 1e-15);
  const Wrench2 cw = ls.CalcWrench(Twist2(0.0, 0.0, -3.0));
  EXPECT_NEAR(cw.tau, -ls.m_max(), 1e-15);
  // m_max of the grid converges to the continuum closed form (eq. 4.6, corrected) at O(h²)
  const auto closed = EllipsoidalLimitSurface::ForRectangle(0.09, 0.09, kMu, kNormalForce);
  EXPECT_NEAR(ls.m_max() / closed.m_max() - 1.0, 0.0, 1e-4);
}

TEST(ExactLimitSurfaceTest, LoadDependsOnlyOnTheTwistDirection) {
  const ExactLimitSurface ls(
      PressureDistribution::Linear(Polygon::Rectangle(0.2, 0.05), {0.01, 0.002}, 3.0, 32), 0.4);
  std::mt19937_64 rng(7);
  for (int k = 0; k < 50; ++k) {
    const Twist2 V = RandomTwist(rng, 0.05);
    const Wrench2 F = ls.CalcWrench(V);
    for (double scale : {1e-6, 0.5, 13.0, 1e5}) {
      const Wrench2 Fs = ls.CalcWrench(Twist2(scale * V.vector()));
      EXPECT_NEAR((Fs.vector() - F.vector()).norm(), 0.0, 1e-13) << scale;
    }
  }
}

TEST(ExactLimitSurfaceTest, EveryLoadIsMaximalWorkAndInsideTheBounds) {
  // maximum-work principle: V·F(V) = μ Σ w_i |v_i| ≥ μ Σ w_i v_i·v̂'_i = V·F(V') for every other twist V'; so each
  // CalcWrench lies on its own (convex) surface with V as the outward normal
  const ExactLimitSurface ls(
      PressureDistribution::Linear(Polygon({{0, 0}, {0.1, 0}, {0.1, 0.05}, {0.05, 0.05}, {0.05, 0.1}, {0, 0.1}}),
                                   {0.04, 0.04}, 2.0, 48),
      0.3);
  const double c = ls.m_max() / ls.f_max();
  std::mt19937_64 rng(20261214);
  int strict = 0;
  for (int k = 0; k < 400; ++k) {
    const Twist2 V = RandomTwist(rng, c);
    const Twist2 V_other = RandomTwist(rng, c);
    const Eigen::Vector3d v = V.vector();
    const Wrench2 F = ls.CalcWrench(V);
    const double own = v.dot(F.vector());
    const double other = v.dot(ls.CalcWrench(V_other).vector());
    EXPECT_GE(own, other - 1e-12 * std::abs(own)) << k;
    if (own > other + 1e-6 * std::abs(own)) ++strict;
    // the work rate is the friction power μ Σ w_i |v_i| > 0
    EXPECT_GT(own, 0.0);
    EXPECT_LE(F.f.norm(), ls.f_max() * (1.0 + 1e-12));
    EXPECT_LE(std::abs(F.tau), ls.m_max() * (1.0 + 1e-12));
  }
  EXPECT_GT(strict, 390);  // the inequality is not trivially an equality
}

TEST(ExactLimitSurfaceTest, ThreeLegsWithTheCentreOfRotationOnALegMatchHandComputation) {
  // legs (1, 0), (−1, 0), (0, 1), 1 N each, μ = 0.5; V = (1, 0, 1) rotates about (0, 1), so that leg is at rest.
  // (1, 0): v = (1, 1), (−1, 0): v = (1, −1) → F = 0.5 (√2, 0) and τ = 0.5 (1/√2 + 1/√2) = 1/√2
  const ExactLimitSurface ls(PressureDistribution::Points({{1, 0}, {-1, 0}, {0, 1}}, {1.0, 1.0, 1.0}), 0.5);
  const Wrench2 F = ls.CalcWrench(Twist2(1.0, 0.0, 1.0));
  EXPECT_NEAR(F.fx(), 1.0 / std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(F.fy(), 0.0, 1e-15);
  EXPECT_NEAR(F.tau, 1.0 / std::sqrt(2.0), 1e-15);
  EXPECT_DOUBLE_EQ(ls.f_max(), 1.5);
  EXPECT_DOUBLE_EQ(ls.m_max(), 1.5);
}

TEST(ExactLimitSurfaceTest, FourLegsRotatingAboutOneLegMatchHandComputation) {
  // legs (±1, ±1), 2 N each, μ = 0.25; rotation ω = 1 about the leg (1, 1): V_O = (ω r0y, −ω r0x, ω) = (1, −1, 1).
  // unit velocities: (−1, 1) → (0, −1); (−1, −1) → (1, −1)/√2; (1, −1) → (1, 0); (1, 1) at rest.
  // F = μw (1 + 1/√2)(1, −1);  τ = μw (1 + √2 + 1)
  const double mu_w = 0.25 * 2.0;
  const ExactLimitSurface ls(
      PressureDistribution::Points({{1, 1}, {-1, 1}, {-1, -1}, {1, -1}}, {2.0, 2.0, 2.0, 2.0}), 0.25);
  const Wrench2 F = ls.CalcWrench(Twist2(1.0, -1.0, 1.0));
  EXPECT_NEAR(F.fx(), mu_w * (1.0 + 1.0 / std::sqrt(2.0)), 1e-15);
  EXPECT_NEAR(F.fy(), -mu_w * (1.0 + 1.0 / std::sqrt(2.0)), 1e-15);
  EXPECT_NEAR(F.tau, mu_w * (2.0 + std::sqrt(2.0)), 1e-15);
  EXPECT_DOUBLE_EQ(ls.f_max(), 4.0 * mu_w);
  EXPECT_NEAR(ls.m_max(), 4.0 * mu_w * std::sqrt(2.0), 1e-15);
  // translation along +y: every leg pushes with μw along +y, the torques cancel
  const Wrench2 Fy = ls.CalcWrench(Twist2(0.0, 1e-3, 0.0));
  EXPECT_NEAR((Fy.vector() - Eigen::Vector3d(0.0, 4.0 * mu_w, 0.0)).norm(), 0.0, 1e-15);
}

TEST(ExactLimitSurfaceTest, BlockedLoopAndRemainderAgreeWithAPlainSum) {
  // 7 points: one block of 4 and a remainder of 3; compare with a straightforward evaluation of eq. 4.2
  const std::vector<Eigen::Vector2d> pts = {{0.1, 0.2}, {-0.3, 0.05}, {0.2, -0.1}, {0.0, 0.0},
                                            {-0.15, -0.25}, {0.3, 0.3}, {0.05, -0.4}};
  const std::vector<double> ws = {0.5, 1.0, 0.2, 0.7, 1.3, 0.1, 0.9};
  const double mu = 0.6;
  const ExactLimitSurface ls(PressureDistribution::Points(pts, ws), mu);
  std::mt19937_64 rng(3);
  for (int k = 0; k < 20; ++k) {
    const Twist2 V = RandomTwist(rng, 0.2);
    Eigen::Vector3d expected = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < pts.size(); ++i) {
      const Eigen::Vector2d f = mu * ws[i] * V.VelocityAt(pts[i]).normalized();
      expected += Wrench2::FromForceAt(pts[i], f).vector();
    }
    EXPECT_NEAR((ls.CalcWrench(V).vector() - expected).norm(), 0.0, 1e-14);
  }
}

// Near pure translation along x, the exact surface's torque grows as dτ/dω = μ Σ w_i x_i² / |v| — the second
// moment of the pressure ALONG the push — while the ellipsoid's grows as m_max²/f_max = μ N c². For a rectangle
// l1 × l2 pushed along l1 that is μ N l1²/12 against μ N c², so the exact surface resists turning less and an
// almost-centred push turns the part faster than the ellipsoid predicts (docs/simulator.md, truth comparison).
TEST(ExactLimitSurfaceTest, RotationalStiffnessNearPureTranslationIsTheSecondMomentAlongThePush) {
  const double l1 = 0.062, l2 = 0.093, N = 5.0031, mu = 0.24;
  const ExactLimitSurface exact(PressureDistribution::Uniform(geometry::Polygon::Rectangle(l1, l2), N, 400), mu);
  const double v = 0.02, w = 1e-6;  // a 2 cm/s push turning slowly
  const double dtau_dw = (exact.CalcWrench({v, 0.0, w}).tau - exact.CalcWrench({v, 0.0, -w}).tau) / (2 * w);
  const double predicted = mu * N * (l1 * l1 / 12.0) / v;
  EXPECT_NEAR(dtau_dw, predicted, 2e-4 * predicted);
  const auto ellipse = EllipsoidalLimitSurface::ForRectangle(l1, l2, mu, N);
  const double ellipse_dtau_dw = (ellipse.CalcWrench({v, 0.0, w}).tau - ellipse.CalcWrench({v, 0.0, -w}).tau) / (2 * w);
  EXPECT_NEAR(ellipse_dtau_dw, mu * N * ellipse.c() * ellipse.c() / v, 1e-6 * ellipse_dtau_dw);
  // coffee base pushed on its short side: the ellipsoid is ~2.6 times stiffer in rotation
  EXPECT_NEAR(ellipse_dtau_dw / dtau_dw, ellipse.c() * ellipse.c() / (l1 * l1 / 12.0), 1e-3);
  EXPECT_GT(ellipse_dtau_dw / dtau_dw, 2.5);
}

TEST(ExactLimitSurfaceTest, ThrowsOnBadInputWithTheOffendingValue) {
  const auto pressure = PressureDistribution::Uniform(Polygon::Rectangle(0.1, 0.1), 1.0, 4);
  EXPECT_THAT(ThrownMessage([&] { ExactLimitSurface(pressure, -0.2); }),
              HasSubstr("mu must be finite and > 0, got -0.2"));
  EXPECT_THAT(ThrownMessage([&] { ExactLimitSurface(pressure, NAN); }), HasSubstr("mu must be finite"));
  const ExactLimitSurface ls(pressure, 0.3);
  EXPECT_THAT(ThrownMessage([&] { ls.CalcWrench(Twist2(0.0, 0.0, 0.0)); }), HasSubstr("twist must be non-zero"));
  EXPECT_THAT(ThrownMessage([&] { ls.CalcWrench(Twist2(1.0, NAN, 0.0)); }), HasSubstr("twist must be finite"));
  EXPECT_THAT(ThrownMessage([&] { ls.CalcWrench(Twist2(INFINITY, 0.0, 0.0)); }), HasSubstr("twist must be finite"));
}

}  // namespace
}  // namespace oms::mechanics
