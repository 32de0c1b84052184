#include "oms/geometry/pose2.h"

#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

namespace oms::geometry {
namespace {

constexpr double kPi = std::numbers::pi;

void ExpectPoseNear(const Pose2& a, const Pose2& b, double tol) {
  EXPECT_NEAR(a.x(), b.x(), tol);
  EXPECT_NEAR(a.y(), b.y(), tol);
  EXPECT_NEAR(WrapAngle(a.theta() - b.theta()), 0.0, tol);
}

TEST(WrapAngle, HalfOpenRange) {
  EXPECT_NEAR(WrapAngle(0.5), 0.5, 1e-15);
  EXPECT_NEAR(WrapAngle(3.0 * kPi), kPi, 1e-12);
  EXPECT_NEAR(WrapAngle(-kPi), kPi, 1e-15);  // −π maps to π
  EXPECT_NEAR(WrapAngle(kPi), kPi, 1e-15);
  EXPECT_NEAR(WrapAngle(-0.5 - 4.0 * kPi), -0.5, 1e-12);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-50.0, 50.0);
  for (int i = 0; i < 1000; ++i) {
    const double a = u(rng), w = WrapAngle(a);
    EXPECT_GT(w, -kPi);
    EXPECT_LE(w, kPi);
    EXPECT_NEAR(std::remainder(a - w, 2.0 * kPi), 0.0, 1e-12);
  }
}

TEST(Pose2, HandComputedComposition) {
  const Pose2 X_AB(1.0, 2.0, kPi / 2);
  const Eigen::Vector2d p_AQ = X_AB * Eigen::Vector2d(1.0, 0.0);  // B's x axis is A's y axis
  EXPECT_NEAR(p_AQ.x(), 1.0, 1e-15);
  EXPECT_NEAR(p_AQ.y(), 3.0, 1e-15);
  const Pose2 X_AC = X_AB * Pose2(1.0, 0.0, kPi / 2);
  ExpectPoseNear(X_AC, Pose2(1.0, 3.0, kPi), 1e-15);
  const Eigen::Matrix2d R = X_AB.rotation();
  EXPECT_NEAR(R(0, 1), -1.0, 1e-15);
  EXPECT_NEAR(R(1, 0), 1.0, 1e-15);
  EXPECT_NEAR(Pose2(0, 0, 7.0).theta(), WrapAngle(7.0), 1e-15);  // stored wrapped
  EXPECT_EQ(X_AB.vector(), Eigen::Vector3d(1.0, 2.0, kPi / 2));
}

TEST(Pose2, InverseAndRotationsRandom) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int i = 0; i < 200; ++i) {
    const Pose2 X_AB(u(rng), u(rng), u(rng)), X_BC(u(rng), u(rng), u(rng)), X_CD(u(rng), u(rng), u(rng));
    ExpectPoseNear(X_AB * X_AB.Inverse(), Pose2(), 1e-12);
    ExpectPoseNear(X_AB.Inverse() * X_AB, Pose2(), 1e-12);
    ExpectPoseNear((X_AB * X_BC) * X_CD, X_AB * (X_BC * X_CD), 1e-12);  // associativity
    const Eigen::Vector2d p(u(rng), u(rng));
    const Eigen::Vector2d via = (X_AB * X_BC) * p, chained = X_AB * (X_BC * p);
    EXPECT_NEAR((via - chained).norm(), 0.0, 1e-12);
    EXPECT_NEAR((X_AB.RotateToChild(X_AB.RotateToParent(p)) - p).norm(), 0.0, 1e-12);
    EXPECT_NEAR((X_AB.RotateToParent(p) - X_AB.rotation() * p).norm(), 0.0, 1e-12);
    EXPECT_NEAR((X_AB.RotateToChild(p) - X_AB.rotation().transpose() * p).norm(), 0.0, 1e-12);
    // twist re-expression: linear part rotates, angular rate unchanged (eq. 4.23)
    const Twist2 V_B(u(rng), u(rng), u(rng));
    const Twist2 V_A = X_AB.TwistToParent(V_B);
    EXPECT_NEAR((V_A.v - X_AB.rotation() * V_B.v).norm(), 0.0, 1e-12);
    EXPECT_EQ(V_A.w, V_B.w);
  }
}

// the same constant body twist integrated with many small Euler steps in the parent frame
Pose2 EulerIntegrate(const Pose2& X0, const Twist2& V_B, double dt, int steps) {
  double x = X0.x(), y = X0.y(), th = X0.theta();
  const double h = dt / steps;
  for (int k = 0; k < steps; ++k) {
    // midpoint rule on θ for second-order accuracy
    const double tm = th + 0.5 * h * V_B.w;
    x += h * (std::cos(tm) * V_B.v.x() - std::sin(tm) * V_B.v.y());
    y += h * (std::sin(tm) * V_B.v.x() + std::cos(tm) * V_B.v.y());
    th += h * V_B.w;
  }
  return {x, y, th};
}

TEST(Pose2, IntegrateMatchesNumericalIntegration) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (int i = 0; i < 30; ++i) {
    const Pose2 X0(u(rng), u(rng), u(rng));
    const Twist2 V(u(rng), u(rng), u(rng));
    ExpectPoseNear(X0.Integrate(V, 0.7), EulerIntegrate(X0, V, 0.7, 20000), 1e-8);
  }
  // pure translation and a full turn about a point
  ExpectPoseNear(Pose2(1, 1, kPi / 2).Integrate(Twist2(2.0, 0.0, 0.0), 0.5), Pose2(1, 2, kPi / 2), 1e-15);
  // v = (1, 0), ω = 1: a circle of radius 1 about the body's +y point; after π it is 2 to the left, facing back
  ExpectPoseNear(Pose2().Integrate(Twist2(1.0, 0.0, 1.0), kPi), Pose2(0.0, 2.0, kPi), 1e-12);
}

// the SE(2) exponential in long double by its closed form: a reference for the double series and closed form
Pose2 ReferenceIntegrate(const Pose2& X0, const Twist2& V, double dt) {
  const long double phi = static_cast<long double>(V.w) * dt;
  const long double a = phi == 0 ? 1.0L : std::sin(phi) / phi;
  const long double b = phi == 0 ? 0.0L : 2.0L * std::sin(phi / 2) * std::sin(phi / 2) / phi;  // no cancellation
  const long double dx = static_cast<long double>(V.v.x()) * dt, dy = static_cast<long double>(V.v.y()) * dt;
  const long double c0 = std::cos(static_cast<long double>(X0.theta())), s0 = std::sin(static_cast<long double>(X0.theta()));
  const long double px = a * dx - b * dy, py = b * dx + a * dy;
  return Pose2(static_cast<double>(X0.x() + c0 * px - s0 * py), static_cast<double>(X0.y() + s0 * px + c0 * py),
               static_cast<double>(X0.theta() + phi));
}

TEST(Pose2, IntegrateSmallAngleSeriesIsContinuous) {
  // either side of the |φ| < 1e-3 switch, and deep inside the series, both branches match the long-double
  // closed form to rounding
  const Pose2 X0(0.3, -0.2, 0.4);
  for (double w : {0.999e-3, 1.001e-3, -0.999e-3, -1.001e-3, 3e-5, 1e-9, 0.0, 0.2}) {
    const Twist2 V(0.5, -0.25, w);
    ExpectPoseNear(X0.Integrate(V, 1.0), ReferenceIntegrate(X0, V, 1.0), 1e-15);
  }
}

}  // namespace
}  // namespace oms::geometry
