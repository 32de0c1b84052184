#include "oms/mechanics/limit_surface_comparison.h"

#include <cmath>

#include <iomanip>
#include <iostream>
#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "oms/models/box_model.h"
#include "oms/models/object_catalog.h"
#include "oms/sim/exact_sliding_physics.h"
#include "test_util.h"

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

// The turn at a contact (CompareTurningAtContact) against the simulator's exact solver, an independent method on
// the same integral: a finger moving far beyond the cone slips and pushes on the cone's edge, and
// ExactSlidingPhysics::Solve finds the twist by Newton on (V, λ) with its own Jacobian. The catalog's cereal box (the
// long face, centre and 20 mm off) and ice-tea box, μ = their fingers' μ_k, both edges
TEST(LimitSurfaceComparisonTest, TurnAtTheConeEdgeMatchesTheSimulatorsExactSolver) {
  struct Case {
    const char* object;
    double offset_m;
  };
  for (const Case& k : {Case{"cereal", 0.0}, Case{"cereal", 0.02}, Case{"ice-tea", 0.0}, Case{"ice-tea", 0.03}}) {
    const models::BoxParams p = models::ResolveObject(k.object);
    const models::BoxModel model(p);
    const auto pressure = PressureDistribution::Uniform(model.support_O(), p.weight_N(), 48);
    const ExactLimitSurface exact(pressure, p.mu_table.mu_kinetic);
    const double mu = p.mu_finger.mu_kinetic;
    sim::ExactSlidingPhysics physics(pressure, sim::TableFriction(p.mu_table), FrictionCoefficients{mu, mu});
    const Eigen::Vector2d p_OC(-0.5 * p.dimensions_m.x(), k.offset_m), n(1.0, 0.0), t(0.0, 1.0);
    for (int side : {1, -1}) {
      const ContactTurning turn = CompareTurningAtContact(exact, model.limit_surface(), p_OC, n, n + side * mu * t);
      ASSERT_TRUE(turn.converged) << k.object;
      physics.ResetWarmStart();
      const sim::ContactSolution sol = physics.Solve(geometry::Pose2(), p_OC, n, 0.02 * n + side * 0.2 * t);
      ASSERT_EQ(sol.mode, side > 0 ? ContactMode::kSlidingPositive : ContactMode::kSlidingNegative) << k.object;
      const Eigen::Vector2d v_C = sol.V_WO_O.v + sol.V_WO_O.w * Eigen::Vector2d(-p_OC.y(), p_OC.x());
      const double turn_sim = sol.V_WO_O.w / v_C.dot(n);
      EXPECT_NEAR(turn.turn_exact_per_m, turn_sim, 1e-3 * std::abs(turn_sim) + 1e-6)
          << k.object << " offset " << k.offset_m << " side " << side;
      EXPECT_NEAR(turn.lateral_exact, v_C.dot(t) / v_C.dot(n), 1e-3) << k.object;
    }
  }
}

// Near a translation (a force almost along n at a face centre, F = n + ε t) the exact surface turns by
// −r ε / (hᵀJh) per metre (J the pressure's second moment, docs/limit_surface.md "Near a pure translation"), the
// ellipse by −r ε / c²: 11.7 times less on the cereal box's long face, 3.64 times less per unit of the contact's
// lateral speed (l₂). At the cone's edge the two come closer: 11.0 against 7.1 rad/m at μ = 0.72 (a scratch sweep of
// sticking pushes on ExactSlidingPhysics gave 10.9 by interpolation)
TEST(LimitSurfaceComparisonTest, TurnNearATranslationFollowsTheSecondMomentAndTheGapNarrowsAtTheConeEdge) {
  const models::BoxParams p = models::ResolveObject("cereal");
  const models::BoxModel model(p);
  const auto pressure = PressureDistribution::Uniform(model.support_O(), p.weight_N(), 64);
  const ExactLimitSurface exact(pressure, p.mu_table.mu_kinetic);
  const double r = 0.5 * p.dimensions_m.x();
  const Eigen::Vector2d p_OC(-r, 0.0), n(1.0, 0.0), t(0.0, 1.0);
  const double eps = 1e-3;
  const ContactTurning near = CompareTurningAtContact(exact, model.limit_surface(), p_OC, n, n + eps * t);
  ASSERT_TRUE(near.converged);
  const double c2_h = n.dot(model.CalcPressureSecondMoment() * n);
  const double c2 = model.limit_surface().c() * model.limit_surface().c();
  EXPECT_NEAR(near.turn_exact_per_m, -r * eps / c2_h, 0.01 * r * eps / c2_h);
  EXPECT_NEAR(near.turn_ellipsoid_per_m, -r * eps / c2, 1e-6 * r * eps / c2);
  const ContactTurning edge = CompareTurningAtContact(exact, model.limit_surface(), p_OC, n, n + 0.72 * t);
  ASSERT_TRUE(edge.converged);
  EXPECT_NEAR(edge.turn_exact_per_m, -10.9, 0.2);
  EXPECT_NEAR(edge.turn_ellipsoid_per_m, -7.1, 0.1);
  std::cout << "[ turn ] cereal long face centre, at the edge mu = 0.72: exact " << edge.turn_exact_per_m
            << " rad/m (lateral " << edge.lateral_exact << "), ellipsoid " << edge.turn_ellipsoid_per_m
            << " rad/m (lateral " << edge.lateral_ellipsoid << ")\n";
  // per unit of the contact's lateral speed (a sticking finger's command) the ratio is l₂'s, (c² + r²)/(hᵀJh + r²)
  const double per_lateral = (near.turn_exact_per_m / near.lateral_exact) /
                             (near.turn_ellipsoid_per_m / near.lateral_ellipsoid);
  EXPECT_NEAR(per_lateral, (c2 + r * r) / (c2_h + r * r), 0.01 * (c2 + r * r) / (c2_h + r * r));
  EXPECT_NEAR(per_lateral, 3.64, 0.05);
  // and the input it refuses
  EXPECT_THAT(oms::testing::ThrownMessage([&] {
                CompareTurningAtContact(exact, model.limit_surface(), p_OC, n, -n);
              }),
              HasSubstr("must press"));
}

// The per-face c² fitted at the cone's edge (CalcConeEdgeFittedC2): the ellipse with that c turns the object at the
// edge exactly as the exact surface does (both edges, each face), and on the cereal box it is 40 mm on the long faces
// and 46 mm on the short ones (the model's c: 51 mm)
TEST(LimitSurfaceComparisonTest, TheConeEdgeFitTurnsAsTheExactSurfaceAtTheEdge) {
  const models::BoxParams p = models::ResolveObject("cereal");
  const models::BoxModel model(p);
  const auto pressure = PressureDistribution::Uniform(model.support_O(), p.weight_N(), 48);
  const ExactLimitSurface exact(pressure, p.mu_table.mu_kinetic);
  const double mu = 0.72;
  const std::vector<double> c2 = CalcConeEdgeFittedC2(exact, model.limit_surface(), model.support_O(), mu);
  ASSERT_EQ(c2.size(), 4u);
  const geometry::Polygon& outline = model.support_O();
  for (int e = 0; e < 4; ++e) {
    const Eigen::Vector2d a = outline.vertex(e), b = outline.vertex(e + 1);
    const Eigen::Vector2d t_edge = (b - a).normalized();
    const Eigen::Vector2d n(-t_edge.y(), t_edge.x()), t(-n.y(), n.x());
    const Eigen::Vector2d p_OC = a + t_edge * (-a).dot(t_edge);
    const double f = model.limit_surface().f_max();
    const EllipsoidalLimitSurface fitted(f, std::sqrt(c2[static_cast<std::size_t>(e)]) * f);
    for (int side : {1, -1}) {
      const ContactTurning turn = CompareTurningAtContact(exact, fitted, p_OC, n, n + side * mu * t);
      ASSERT_TRUE(turn.converged);
      EXPECT_NEAR(turn.turn_ellipsoid_per_m, turn.turn_exact_per_m, 1e-6 * std::abs(turn.turn_exact_per_m)) << e;
    }
    const bool long_face = p_OC.norm() < 0.05;
    EXPECT_NEAR(std::sqrt(c2[static_cast<std::size_t>(e)]), long_face ? 0.0405 : 0.0463, 0.001) << e;
  }
  EXPECT_THAT(oms::testing::ThrownMessage([&] {
                CalcConeEdgeFittedC2(exact, model.limit_surface(), model.support_O(), 0.0);
              }),
              HasSubstr("mu must be"));
}

}  // namespace
}  // namespace oms::mechanics
