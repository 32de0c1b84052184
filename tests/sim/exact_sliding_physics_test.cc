#include "oms/sim/exact_sliding_physics.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_util.h"

#include "oms/geometry/polygon.h"
#include "oms/mechanics/contact_kinematics_solver.h"
#include "oms/mechanics/ellipsoidal_limit_surface.h"
#include "oms/mechanics/exact_limit_surface.h"
#include "oms/mechanics/planar_sliding.h"
#include "oms/mechanics/pressure_distribution.h"
#include "oms/models/box_model.h"
#include "oms/models/object_catalog.h"

namespace oms::sim {
namespace {

using geometry::Polygon;
using geometry::Pose2;
using geometry::Twist2;
using mechanics::ContactMode;
using mechanics::FrictionCoefficients;
using mechanics::PressureDistribution;
using ::testing::HasSubstr;

// the ice-tea base: 0.09 m square, 0.419 kg
constexpr double kSide = 0.09;
constexpr double kHalf = 0.5 * kSide;
constexpr double kWeight = 0.419 * 9.81;
constexpr FrictionCoefficients kTableMu{0.298, 0.269};
constexpr FrictionCoefficients kStickyFinger{50.0, 50.0};

PressureDistribution UniformBase(int cells = 24) {
  return PressureDistribution::Uniform(Polygon::Rectangle(kSide, kSide), kWeight, cells);
}

ExactSlidingPhysics Physics(FrictionCoefficients finger, PressureDistribution pressure = UniformBase(),
                            TableFriction table = TableFriction(kTableMu)) {
  return ExactSlidingPhysics(std::move(pressure), std::move(table), finger);
}

using oms::testing::ThrownMessage;

// the finger pushes on the face x = −l/2, inward normal +x
const Eigen::Vector2d kNormal(1.0, 0.0);
Eigen::Vector2d OnFace(double y) { return {-kHalf, y}; }
Eigen::Vector2d Dir(double angle_rad, double speed = 0.02) {
  return speed * Eigen::Vector2d(std::cos(angle_rad), std::sin(angle_rad));
}
double TorqueAbout(const geometry::Wrench2& W, const Eigen::Vector2d& r) {
  return W.tau - (r.x() * W.fy() - r.y() * W.fx());
}

TEST(ExactSlidingPhysicsTest, StickingMatchesTheBracketedSolverAndIsCloseToTheEllipsoid) {
  // uniform pressure, uniform friction, a finger that never slips: the exact solution must equal
  // mechanics::SolveStickingTwist on an ExactLimitSurface of the same points
  const PressureDistribution pressure = UniformBase();
  ExactSlidingPhysics physics = Physics(kStickyFinger, pressure);
  const mechanics::ExactLimitSurface exact(pressure, kTableMu.mu_kinetic);
  const mechanics::PlanarSlidingModel ellipse(mechanics::EllipsoidalLimitSurface::ForPressure(pressure,
                                                                                              kTableMu.mu_kinetic));
  const double c = ellipse.c();
  double worst_deg = 0.0, worst_y = 0.0, worst_a = 0.0, sum_deg = 0.0;
  for (double y : {-0.04, -0.0225, -0.009, 0.0, 0.0045, 0.02, 0.043}) {
    for (double a : {-0.9, -0.5, -0.2, 0.0, 0.3, 0.6, 0.9}) {
      const Eigen::Vector2d v_F = Dir(a);
      physics.ResetWarmStart();
      const ContactSolution sol = physics.Solve(Pose2(), OnFace(y), kNormal, v_F);
      ASSERT_EQ(sol.mode, ContactMode::kSticking) << "y=" << y << " a=" << a;
      ASSERT_TRUE(sol.converged);
      const auto ref = mechanics::SolveStickingTwist(exact, OnFace(y), v_F);
      ASSERT_EQ(ref.status, mechanics::ContactSolveStatus::kConverged);
      EXPECT_NEAR(sol.V_WO_O.vx(), ref.V_WO_O.vx(), 1e-8) << "y=" << y << " a=" << a;
      EXPECT_NEAR(sol.V_WO_O.vy(), ref.V_WO_O.vy(), 1e-8) << "y=" << y << " a=" << a;
      EXPECT_NEAR(sol.V_WO_O.w, ref.V_WO_O.w, 1e-8) << "y=" << y << " a=" << a;
      EXPECT_NEAR((sol.F_C_O - ref.F_C_O).norm(), 0.0, 1e-8);
      EXPECT_NEAR(sol.v_slip_O.norm(), 0.0, 1e-12);
      // angle between (v, c ω) of the exact twist and of the ellipsoid's M v_F
      const Eigen::Vector3d Ve(sol.V_WO_O.vx(), sol.V_WO_O.vy(), c * sol.V_WO_O.w);
      const Eigen::Vector3d Vm0 = ellipse.CalcM(OnFace(y)) * v_F;
      const Eigen::Vector3d Vm(Vm0.x(), Vm0.y(), c * Vm0.z());
      const double deg = std::acos(std::clamp(Ve.dot(Vm) / (Ve.norm() * Vm.norm()), -1.0, 1.0)) * 180.0 /
                         std::numbers::pi;
      if (deg > worst_deg) {
        worst_deg = deg;
        worst_y = y;
        worst_a = a;
      }
      sum_deg += deg;
    }
  }
  std::printf("[figure] exact vs ellipsoid sticking twist (v, c*w), 24x24, 49 pushes: mean %.3f deg, max %.3f deg "
              "(at y = %.4f m, push angle %.2f rad)\n",
              sum_deg / 49.0, worst_deg, worst_y, worst_a);
  EXPECT_LT(worst_deg, 8.0);
  EXPECT_GT(worst_deg, 0.01);  // they are different models
}

TEST(ExactSlidingPhysicsTest, PushThroughTheCentreOfPressureTranslates) {
  // uniform: the centre of pressure is O
  {
    ExactSlidingPhysics physics = Physics(kStickyFinger);
    const ContactSolution sol = physics.Solve(Pose2(0.3, -0.2, 0.7), OnFace(0.0), kNormal, {0.02, 0.0});
    EXPECT_EQ(sol.mode, ContactMode::kSticking);
    EXPECT_NEAR(sol.V_WO_O.vx(), 0.02, 1e-14);
    EXPECT_NEAR(sol.V_WO_O.vy(), 0.0, 1e-14);
    EXPECT_NEAR(sol.V_WO_O.w, 0.0, 1e-12);
    // pure translation: the force is the full kinetic friction μ_k m g along the push
    EXPECT_NEAR(sol.F_C_O.x(), kTableMu.mu_kinetic * kWeight, 1e-12);
    EXPECT_NEAR(sol.F_C_O.y(), 0.0, 1e-12);
  }
  // a centre of mass 1 cm towards +y: pushing along x on the line y = 0.01 translates
  {
    const auto pressure = PressureDistribution::Linear(Polygon::Rectangle(kSide, kSide), {0.0, 0.01}, kWeight, 24);
    ExactSlidingPhysics physics = Physics(kStickyFinger, pressure);
    const ContactSolution sol = physics.Solve(Pose2(), OnFace(0.01), kNormal, {0.02, 0.0});
    EXPECT_EQ(sol.mode, ContactMode::kSticking);
    EXPECT_NEAR(sol.V_WO_O.vx(), 0.02, 1e-14);
    EXPECT_NEAR(sol.V_WO_O.vy(), 0.0, 1e-13);
    EXPECT_NEAR(sol.V_WO_O.w, 0.0, 1e-11);
  }
}

TEST(ExactSlidingPhysicsTest, JacobianMatchesCentralDifferences) {
  // a patch under part of the base so that μ varies per point
  const TableFriction table(kTableMu, {{Polygon::Rectangle(0.05, 0.2, {0.02, 0.0}), {0.6, 0.5}}});
  const ExactSlidingPhysics physics = Physics(kStickyFinger, UniformBase(16), table);
  ASSERT_NE(physics.mu_kinetic_per_point().front(), physics.mu_kinetic_per_point().back());
  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double worst = 0.0;
  for (int trial = 0; trial < 40; ++trial) {
    const Eigen::Vector3d V(0.03 * u(rng), 0.03 * u(rng), 0.8 * u(rng));
    const ExactLoad L = physics.CalcLoad(Twist2(V));
    // symmetric, and J V = 0 (the load depends on the direction only)
    EXPECT_NEAR((L.dW_dV - L.dW_dV.transpose()).norm(), 0.0, 1e-12 * L.dW_dV.norm());
    EXPECT_NEAR((L.dW_dV * V).norm(), 0.0, 1e-12 * L.dW_dV.norm() * V.norm());
    for (int j = 0; j < 3; ++j) {
      const double h = 1e-6 * V.norm();
      Eigen::Vector3d Vp = V, Vm = V;
      Vp(j) += h;
      Vm(j) -= h;
      const Eigen::Vector3d fd = (physics.CalcLoad(Twist2(Vp)).W_kinetic_O.vector() -
                                  physics.CalcLoad(Twist2(Vm)).W_kinetic_O.vector()) / (2.0 * h);
      const double err = (fd - L.dW_dV.col(j)).norm() / L.dW_dV.norm();
      worst = std::max(worst, err);
      EXPECT_LT(err, 1e-6) << "trial " << trial << " column " << j;
    }
  }
  std::printf("[figure] Jacobian vs central differences: worst relative error %.2e\n", worst);
}

TEST(ExactSlidingPhysicsTest, LoadsMatchTheExactLimitSurfaceAndScaleWithFriction) {
  const PressureDistribution pressure = UniformBase();
  const ExactSlidingPhysics physics = Physics(kStickyFinger, pressure);
  const mechanics::ExactLimitSurface exact(pressure, kTableMu.mu_kinetic);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const Twist2 V(0.02 * u(rng), 0.02 * u(rng), 0.5 * u(rng));
    const ExactLoad L = physics.CalcLoad(V);
    EXPECT_NEAR((L.W_kinetic_O.vector() - exact.CalcWrench(V).vector()).norm(), 0.0, 1e-12);
    // static/kinetic ratio of the loads is μ_s/μ_k for uniform friction
    EXPECT_NEAR((L.W_static_O.vector() - (kTableMu.mu_static / kTableMu.mu_kinetic) * L.W_kinetic_O.vector()).norm(),
                0.0, 1e-12);
  }
  EXPECT_NEAR(physics.f_max_kinetic(), kTableMu.mu_kinetic * kWeight, 1e-12);
  EXPECT_NEAR(physics.static_to_kinetic(), kTableMu.mu_static / kTableMu.mu_kinetic, 1e-13);
}

TEST(ExactSlidingPhysicsTest, StaticForceIsTheKineticTimesTheRatioForUniformFriction) {
  ExactSlidingPhysics physics = Physics(kStickyFinger);
  for (double y : {-0.03, 0.0, 0.015}) {
    physics.ResetWarmStart();
    const ContactSolution sol = physics.Solve(Pose2(), OnFace(y), kNormal, Dir(0.2));
    ASSERT_EQ(sol.mode, ContactMode::kSticking);
    EXPECT_NEAR((sol.F_static_C_O - (0.298 / 0.269) * sol.F_C_O).norm(), 0.0, 1e-12);
    EXPECT_GT(sol.F_C_O.x(), 0.0);
  }
}

TEST(ExactSlidingPhysicsTest, SlidingForceIsOnTheConeEdgeAndSlipIsTangential) {
  // a slippery finger (μ = 0.2/0.15) pushing straight in, 3 cm off centre: the sticking force would tilt far from
  // the normal, so the finger slips
  const FrictionCoefficients finger{0.2, 0.15};
  for (double y : {0.03, -0.03}) {
    ExactSlidingPhysics physics = Physics(finger);
    const ContactSolution sol = physics.Solve(Pose2(), OnFace(y), kNormal, {0.02, 0.0});
    ASSERT_TRUE(sol.converged);
    const Eigen::Vector2d t(0.0, 1.0);
    const double Fn = sol.F_C_O.dot(kNormal), Ft = sol.F_C_O.dot(t);
    EXPECT_GT(Fn, 0.0);
    EXPECT_NEAR(std::abs(Ft), finger.mu_kinetic * Fn, 1e-9 * Fn);
    // slip along the face, none along the normal; friction on the object follows the finger's slip
    EXPECT_NEAR(sol.v_slip_O.dot(kNormal), 0.0, 1e-12);
    EXPECT_GT(std::abs(sol.v_slip_O.dot(t)), 1e-4);
    EXPECT_GT(sol.v_slip_O.dot(t) * Ft, 0.0);
    // contact at +y: the push's torque about O, −r_y F_x, turns the object CW; the sticking force would lean
    // towards −t (B⁻¹ v_F of the ellipsoid: F_y ∝ r_x r_y < 0), beyond the cone: the finger slips along −t
    EXPECT_EQ(sol.mode, y > 0 ? ContactMode::kSlidingNegative : ContactMode::kSlidingPositive);
    EXPECT_EQ(sol.V_WO_O.w < 0.0, y > 0.0);
    // the load is a pure force at C
    const ExactLoad L = physics.CalcLoad(sol.V_WO_O);
    EXPECT_NEAR(TorqueAbout(L.W_kinetic_O, OnFace(y)), 0.0, 1e-10);
    EXPECT_NEAR((L.W_kinetic_O.f - sol.F_C_O).norm(), 0.0, 1e-12);
  }
}

TEST(ExactSlidingPhysicsTest, NewtonAndFallbackAgreeOnSliding) {
  const FrictionCoefficients finger{0.3, 0.3};
  ExactSlidingPhysicsOptions no_newton;
  no_newton.max_sliding_iterations = 0;
  for (double y : {-0.04, -0.02, 0.01, 0.035}) {
    for (double a : {-0.3, 0.0, 0.4}) {
      ExactSlidingPhysics newton = Physics(finger);
      ExactSlidingPhysics fallback(UniformBase(), TableFriction(kTableMu), finger, no_newton);
      const ContactSolution s1 = newton.Solve(Pose2(), OnFace(y), kNormal, Dir(a));
      const ContactSolution s2 = fallback.Solve(Pose2(), OnFace(y), kNormal, Dir(a));
      ASSERT_EQ(s1.mode, s2.mode) << "y=" << y << " a=" << a;
      EXPECT_TRUE(s1.converged);
      EXPECT_TRUE(s2.converged);
      EXPECT_NEAR((s1.V_WO_O.vector() - s2.V_WO_O.vector()).norm(), 0.0, 1e-9) << "y=" << y << " a=" << a;
      EXPECT_NEAR((s1.F_C_O - s2.F_C_O).norm(), 0.0, 1e-8);
    }
  }
}

TEST(ExactSlidingPhysicsTest, StickAndSlipMeetContinuouslyAtTheConeBoundary) {
  // μ_s = μ_k so that there is no stick–slip jump; turn the push direction until the finger starts to slip and
  // compare the two sides of the boundary
  const FrictionCoefficients finger{0.4, 0.4};
  const Eigen::Vector2d p = OnFace(0.02);
  const auto solve = [&](double a) {
    ExactSlidingPhysics physics = Physics(finger);
    return physics.Solve(Pose2(), p, kNormal, Dir(a));
  };
  // at a = −0.8 (pushing down the face) it slips (−), at a = 0.2 it sticks: bisect on the mode
  double stick = 0.2, slip = -0.8;
  ASSERT_EQ(solve(stick).mode, ContactMode::kSticking);
  ASSERT_EQ(solve(slip).mode, ContactMode::kSlidingNegative);
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (stick + slip);
    (solve(mid).mode == ContactMode::kSticking ? stick : slip) = mid;
  }
  const ContactSolution a = solve(stick), b = solve(slip);
  EXPECT_EQ(a.mode, ContactMode::kSticking);
  EXPECT_EQ(b.mode, ContactMode::kSlidingNegative);
  EXPECT_NEAR((a.V_WO_O.vector() - b.V_WO_O.vector()).norm(), 0.0, 1e-9);
  EXPECT_NEAR((a.F_C_O - b.F_C_O).norm(), 0.0, 1e-8);
  EXPECT_NEAR(b.v_slip_O.norm(), 0.0, 1e-9);
  // on the boundary the sticking force lies on the cone edge
  EXPECT_NEAR(a.F_C_O.y(), -finger.mu_static * a.F_C_O.x(), 1e-8);
}

TEST(ExactSlidingPhysicsTest, StaticFingerFrictionHoldsUntilItBreaksThenKineticUntilItSticks) {
  // μ_s = 0.5, μ_k = 0.3: from rest a push whose sticking force needs |F_t|/F_n = 0.4 sticks; once slipping (after
  // a push that needs more than 0.5) the same push keeps slipping on the μ_k edge
  const FrictionCoefficients finger{0.5, 0.3};
  const Eigen::Vector2d p = OnFace(0.02);
  ExactSlidingPhysics sticky = Physics(kStickyFinger);
  const auto ratio = [&](double a) {
    const ContactSolution s = sticky.Solve(Pose2(), p, kNormal, Dir(a));
    return s.F_C_O.y() / s.F_C_O.x();
  };
  // the ratio grows with a (the force turns with the push); find a_04 with ratio −0.4
  double lo = -1.0, hi = 0.8;
  const double a_in = 0.45;
  ASSERT_LT(ratio(lo), -0.5);
  ASSERT_GT(ratio(hi), 0.0);
  ASSERT_LT(std::abs(ratio(a_in)), 0.25);
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (ratio(mid) < -0.4 ? lo : hi) = mid;
  }
  const double a_04 = 0.5 * (lo + hi);
  ExactSlidingPhysics physics = Physics(finger);
  EXPECT_EQ(physics.Solve(Pose2(), p, kNormal, Dir(a_04)).mode, ContactMode::kSticking);
  const ContactSolution breaking = physics.Solve(Pose2(), p, kNormal, Dir(-1.0));
  EXPECT_EQ(breaking.mode, ContactMode::kSlidingNegative);
  EXPECT_NEAR(breaking.F_C_O.y(), -0.3 * breaking.F_C_O.x(), 1e-9);
  const ContactSolution still = physics.Solve(Pose2(), p, kNormal, Dir(a_04));
  EXPECT_EQ(still.mode, ContactMode::kSlidingNegative);
  EXPECT_NEAR(still.F_C_O.y(), -0.3 * still.F_C_O.x(), 1e-9);
  // a push well inside the kinetic cone sticks again
  EXPECT_EQ(physics.Solve(Pose2(), p, kNormal, Dir(a_in)).mode, ContactMode::kSticking);
}

TEST(ExactSlidingPhysicsTest, HighFrictionPatchUnderOneHalfTurnsTheObjectTowardIt) {
  // hand argument: pushing the face centre along +x, the half on the sticky patch drags more, its friction
  // torque about O, −y·f_x with f_x < 0, is positive for y > 0: the object turns towards the sticky side
  // (CCW, ω > 0, for a patch under y > 0; CW for y < 0). The patch's boundary y = 0 falls between grid rows.
  for (double side : {1.0, -1.0}) {
    const TableFriction table(kTableMu, {{Polygon::Rectangle(1.0, 0.5, {0.0, side * 0.25}), {0.6, 0.55}}});
    ExactSlidingPhysics physics = Physics(kStickyFinger, UniformBase(), table);
    const ContactSolution sol = physics.Solve(Pose2(), OnFace(0.0), kNormal, {0.02, 0.0});
    EXPECT_EQ(sol.mode, ContactMode::kSticking);
    EXPECT_GT(side * sol.V_WO_O.w, 0.05) << "side " << side;
    // break-away and kinetic friction are the half-and-half averages
    EXPECT_NEAR(physics.f_max_kinetic(), 0.5 * (0.269 + 0.55) * kWeight, 1e-12);
    EXPECT_NEAR(physics.static_to_kinetic(), (0.298 + 0.6) / (0.269 + 0.55), 1e-12);
  }
  // the patch is in W: moving the object off it restores the uniform answer
  const TableFriction table(kTableMu, {{Polygon::Rectangle(1.0, 0.5, {0.0, 0.25}), {0.6, 0.55}}});
  ExactSlidingPhysics physics = Physics(kStickyFinger, UniformBase(), table);
  const ContactSolution off = physics.Solve(Pose2(0.0, -0.5, 0.3), OnFace(0.0), kNormal, {0.02, 0.0});
  EXPECT_NEAR(off.V_WO_O.w, 0.0, 1e-12);
  EXPECT_NEAR(physics.f_max_kinetic(), 0.269 * kWeight, 1e-12);
}

TEST(ExactSlidingPhysicsTest, CentreOfMassOffsetTurnsAGeometricCentrePush) {
  // weight shifted to +y: the push at the face centre passes below the centre of pressure, torque about it
  // (r − p_cop) × F = −(−0.01)·F_x > 0: the object turns CCW, as the friction argument of the patch test says
  for (double offset : {0.01, -0.01}) {
    const auto pressure = PressureDistribution::Linear(Polygon::Rectangle(kSide, kSide), {0.0, offset}, kWeight, 24);
    ExactSlidingPhysics physics = Physics(kStickyFinger, pressure);
    const ContactSolution sol = physics.Solve(Pose2(), OnFace(0.0), kNormal, {0.02, 0.0});
    EXPECT_EQ(sol.mode, ContactMode::kSticking);
    EXPECT_GT((offset > 0 ? 1.0 : -1.0) * sol.V_WO_O.w, 0.02) << "offset " << offset;
  }
}

TEST(ExactSlidingPhysicsTest, WarmStartGivesTheColdStartAnswer) {
  // a slowly turning push sweeping through sticking and both sliding sides; μ_s = μ_k so the finger's slip state
  // does not matter
  const FrictionCoefficients finger{0.35, 0.35};
  ExactSlidingPhysics warm = Physics(finger);
  int sticking = 0, sliding = 0;
  int warm_evals = 0, cold_evals = 0;
  for (int k = 0; k < 120; ++k) {
    const double y = 0.035 * std::sin(0.05 * k);
    const double a = 0.5 * std::cos(0.07 * k);
    const Pose2 X_WO(0.001 * k, 0.0, 0.01 * k);
    ExactSlidingPhysics cold = Physics(finger);
    const ContactSolution sw = warm.Solve(X_WO, OnFace(y), kNormal, Dir(a));
    const ContactSolution sc = cold.Solve(X_WO, OnFace(y), kNormal, Dir(a));
    ASSERT_EQ(sw.mode, sc.mode) << "k=" << k;
    EXPECT_TRUE(sw.converged);
    EXPECT_NEAR((sw.V_WO_O.vector() - sc.V_WO_O.vector()).norm(), 0.0, 1e-9) << "k=" << k;
    EXPECT_NEAR((sw.F_C_O - sc.F_C_O).norm(), 0.0, 1e-8) << "k=" << k;
    (sw.mode == ContactMode::kSticking ? sticking : sliding)++;
    warm_evals += sw.iterations;
    cold_evals += sc.iterations;
  }
  EXPECT_GT(sticking, 10);
  EXPECT_GT(sliding, 10);
  EXPECT_LT(warm_evals, cold_evals);
  std::printf("[figure] load evaluations per solve over 120 steps: warm %.2f, cold %.2f\n", warm_evals / 120.0,
              cold_evals / 120.0);
}

TEST(ExactSlidingPhysicsTest, RandomPushesSatisfyTheContactLaws) {
  // over seeded random contacts and finger velocities: every solution is a pure force at C inside (sticking) or
  // on the edge of (sliding) the finger's cone, pressing, with the contact point moving with the finger or
  // slipping along the face
  const FrictionCoefficients finger{0.6, 0.5};
  const auto pressure = PressureDistribution::Linear(Polygon::Rectangle(kSide, kSide), {0.004, -0.006}, kWeight, 20);
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  int counts[4] = {0, 0, 0, 0};
  for (int trial = 0; trial < 200; ++trial) {
    ExactSlidingPhysics physics = Physics(finger, pressure);
    const Eigen::Vector2d p = OnFace(0.044 * u(rng));
    const Eigen::Vector2d v_F = Dir(1.5 * u(rng), 0.01 + 0.02 * std::abs(u(rng)));
    const ContactSolution sol = physics.Solve(Pose2(), p, kNormal, v_F);
    counts[static_cast<int>(sol.mode)]++;
    if (sol.mode == ContactMode::kSeparating) continue;
    ASSERT_TRUE(sol.converged) << "trial " << trial;
    const double Fn = sol.F_C_O.x(), Ft = sol.F_C_O.y();
    EXPECT_GT(Fn, 0.0);
    const ExactLoad L = physics.CalcLoad(sol.V_WO_O);
    EXPECT_NEAR(TorqueAbout(L.W_kinetic_O, p), 0.0, 1e-10) << "trial " << trial;
    EXPECT_NEAR(sol.v_slip_O.x(), 0.0, 1e-12);
    if (sol.mode == ContactMode::kSticking) {
      EXPECT_LE(std::abs(Ft), finger.mu_static * Fn * (1 + 1e-12));
      EXPECT_NEAR(sol.v_slip_O.norm(), 0.0, 1e-12);
    } else {
      const double sign = sol.mode == ContactMode::kSlidingPositive ? 1.0 : -1.0;
      EXPECT_NEAR(Ft, sign * finger.mu_kinetic * Fn, 1e-9 * Fn);
      EXPECT_GE(sign * sol.v_slip_O.y(), 0.0);
    }
  }
  EXPECT_EQ(counts[0], 0);  // every push presses
  EXPECT_GT(counts[1], 20);
  EXPECT_GT(counts[2], 20);
  EXPECT_GT(counts[3], 20);
}

TEST(ExactSlidingPhysicsTest, NotPressingSeparates) {
  ExactSlidingPhysics physics = Physics(kStickyFinger);
  for (const Eigen::Vector2d& v_F : {Eigen::Vector2d(-0.02, 0.0), Eigen::Vector2d(0.0, 0.02),
                                    Eigen::Vector2d(0.0, 0.0)}) {
    const ContactSolution sol = physics.Solve(Pose2(), OnFace(0.01), kNormal, v_F);
    EXPECT_EQ(sol.mode, ContactMode::kSeparating);
    EXPECT_EQ(sol.V_WO_O.vector(), Eigen::Vector3d::Zero());
    EXPECT_EQ(sol.F_C_O, Eigen::Vector2d::Zero());
    EXPECT_EQ(sol.iterations, 0);
  }
}

TEST(ExactSlidingPhysicsTest, BadInputsThrowWithValues) {
  ExactSlidingPhysics physics = Physics(kStickyFinger);
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_THAT(ThrownMessage([&] { physics.Solve(Pose2(), {inf, 0.0}, kNormal, {0.02, 0.0}); }),
              HasSubstr("p_OC = (inf, 0)"));
  EXPECT_THAT(ThrownMessage([&] { physics.Solve(Pose2(), OnFace(0.0), {0.0, 0.0}, {0.02, 0.0}); }),
              HasSubstr("n_C_O = (0, 0)"));
  EXPECT_THAT(ThrownMessage([&] { physics.Solve(Pose2(std::nan(""), 0.0, 0.0), OnFace(0.0), kNormal, {0.02, 0}); }),
              HasSubstr("X_WO = (nan, 0, 0)"));
  EXPECT_THAT(ThrownMessage([&] { physics.CalcLoad(Twist2(0.0, 0.0, 0.0)); }),
              HasSubstr("non-zero, got (0, 0, 0)"));
  EXPECT_THAT(ThrownMessage([] { Physics({0.3, 0.4}); }),
              HasSubstr("mu_finger: mu_kinetic must be <= mu_static, got mu_static=0.3, mu_kinetic=0.4"));
  EXPECT_THAT(ThrownMessage([] {
                ExactSlidingPhysicsOptions o;
                o.torque_tolerance = -1.0;
                ExactSlidingPhysics(UniformBase(), TableFriction(kTableMu), kStickyFinger, o);
              }),
              HasSubstr("torque_tolerance=-1"));
  EXPECT_THAT(ThrownMessage([] {
                ExactSlidingPhysicsOptions o;
                o.max_sticking_iterations = 0;
                ExactSlidingPhysics(UniformBase(), TableFriction(kTableMu), kStickyFinger, o);
              }),
              HasSubstr("max_sticking_iterations=0"));
  EXPECT_THAT(ThrownMessage([] {
                Physics(kStickyFinger, PressureDistribution::Points({Eigen::Vector2d(0.0, 0.0)}, {4.0}));
              }),
              HasSubstr("must not have all its force at O"));
  EXPECT_THAT(ThrownMessage([&] { physics.SetPose(Pose2(0.0, inf, 0.0)); }), HasSubstr("pose must be finite"));
}


// Near a pure translation along a unit h the exact surface's torque grows as m = μ f_n (hᵀ J h) ω/v, J the pressure's
// second moment about O (BoxModel::CalcPressureSecondMoment): point i moves along h + (ω/v)(h·ρ_i) h⊥ to first order,
// and its force's moment about O is μ w_i (ρ_i × h + (ω/v)(h·ρ_i)²). The closed form against a central difference of
// the integrated load, for the catalog's boxes (uniform pressure) and one with its centre of mass off the centre
// (linear pressure)
TEST(ExactSlidingPhysics, TorqueNearATranslationIsTheSecondMomentAlongIt) {
  std::vector<models::BoxParams> boxes;
  for (const char* name : {"ice-tea", "coffee", "cereal"}) boxes.push_back(models::ResolveObject(name));
  models::BoxParams offset = models::ResolveObject("cereal");
  offset.com_offset_m = Eigen::Vector3d(0.005, -0.003, 0.0);
  boxes.push_back(offset);
  for (const models::BoxParams& p : boxes) {
    const models::BoxModel model(p);
    const PressureDistribution pressure =
        p.com_offset_m.head<2>().isZero()
            ? PressureDistribution::Uniform(model.support_O(), p.weight_N(), 200)
            : PressureDistribution::Linear(model.support_O(), Eigen::Vector2d::Zero(), p.weight_N(), 200);
    const ExactSlidingPhysics physics(pressure, TableFriction(kTableMu), kStickyFinger);
    const Eigen::Matrix2d j = model.CalcPressureSecondMoment();
    for (double angle : {0.0, 0.4, 1.1, std::numbers::pi / 2, 2.5}) {
      const Eigen::Vector2d h(std::cos(angle), std::sin(angle));
      const double eps = 1e-4;  // ω/v [1/m]
      const double dm = (physics.CalcLoad(Twist2(h, eps)).W_kinetic_O.tau -
                         physics.CalcLoad(Twist2(h, -eps)).W_kinetic_O.tau) / (2.0 * eps);
      const double c2 = h.dot(j * h);
      EXPECT_NEAR(dm / physics.f_max_kinetic(), c2, 2e-3 * c2) << p.name << " angle " << angle;
    }
  }
  // and the two lengths differ: on the cereal box's long face the ellipsoid's c² is 12 times the exact one's
  const models::BoxModel cereal(models::ResolveObject("cereal"));
  const double c = cereal.sliding().c();
  const double short_side = std::min(cereal.params().dimensions_m.x(), cereal.params().dimensions_m.y());
  EXPECT_GT(c * c, 10.0 * short_side * short_side / 12.0);
}

// So a sticking finger at a face centre, pushing with a little lateral speed v_l, turns the box at
// ω = −l₂ v_l with l₂ = r/(hᵀJh + r²) on the exact surface, where the ellipsoid says r/(c² + r²)
// (docs/limit_surface.md, "Near a pure translation")
TEST(ExactSlidingPhysics, StickingTurnAtAFaceCentreFollowsTheSecondMoment) {
  for (const char* name : {"ice-tea", "coffee", "cereal"}) {
    const models::BoxParams p = models::ResolveObject(name);
    const models::BoxModel model(p);
    ExactSlidingPhysics physics(PressureDistribution::Uniform(model.support_O(), p.weight_N(), 160),
                                TableFriction(kTableMu), kStickyFinger);
    for (int axis = 0; axis < 2; ++axis) {
      // the finger on the −x (axis 0) or −y face centre, pushing along +x or +y
      const double r = 0.5 * p.dimensions_m[axis];
      const Eigen::Vector2d n = axis == 0 ? Eigen::Vector2d(1.0, 0.0) : Eigen::Vector2d(0.0, 1.0);
      const Eigen::Vector2d t(-n.y(), n.x());
      const double v_l = 0.02 * 0.05;  // s = 0.05 per unit forward speed
      physics.ResetWarmStart();
      const ContactSolution sol = physics.Solve(Pose2(), -r * n, n, 0.02 * n + v_l * t);
      ASSERT_EQ(sol.mode, ContactMode::kSticking) << name;
      const double c2_exact = n.dot(model.CalcPressureSecondMoment() * n);
      const double l2_exact = r / (c2_exact + r * r);
      EXPECT_NEAR(-sol.V_WO_O.w / v_l, l2_exact, 0.02 * l2_exact) << name << " axis " << axis;
    }
  }
}

}  // namespace
}  // namespace oms::sim
