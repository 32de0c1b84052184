#include "oms/models/cylinder_model.h"

#include <cmath>
#include <numbers>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "oms/mechanics/ellipsoidal_limit_surface.h"
#include "oms/mechanics/exact_limit_surface.h"
#include "oms/mechanics/pressure_distribution.h"
#include "oms/mechanics/push_height_planner.h"

namespace oms::models {
namespace {

using ::testing::HasSubstr;

CylinderParams Can() {
  CylinderParams p;
  p.name = "can";
  p.radius_m = 0.033;
  p.height_m = 0.122;
  p.mass_kg = 0.37;
  p.mu_table = {0.35, 0.30};
  p.mu_finger = {0.6, 0.5};
  return p;
}

// the disc's ∫|r| dA / A by a polar midpoint rule, independent of the polygon and of the closed form
double MeanDistanceOnDisc(double radius, int rings) {
  double sum = 0.0, area = 0.0;
  for (int i = 0; i < rings; ++i) {
    const double r0 = radius * i / rings, r1 = radius * (i + 1) / rings, r = 0.5 * (r0 + r1);
    const double a = std::numbers::pi * (r1 * r1 - r0 * r0);
    sum += r * a;
    area += a;
  }
  return sum / area;
}

TEST(CylinderModel, TheDiscsLimitSurfaceClosedFormMatchesTheIntegration) {
  const CylinderModel can(Can());
  const double W = can.params().weight_N(), mu = can.params().mu_table.mu_kinetic, R = can.params().radius_m;
  EXPECT_DOUBLE_EQ(can.limit_surface().f_max(), mu * W);
  EXPECT_NEAR(can.limit_surface().c(), 2.0 * R / 3.0, 1e-15);
  // the closed form c = 2R/3 against a polar integration of the disc (midpoint rule, error O(1/n²))
  EXPECT_NEAR(MeanDistanceOnDisc(R, 2000), 2.0 * R / 3.0, 5e-9);  // 1.4e-9 m off at 2000 rings
  // and against the integrated Coulomb limit surface (eq. 4.2) on a fine grid over the model's support polygon:
  // the 64-gon lies inside the circle, so its m_max is a little smaller (a polygon of N vertices on the circle has
  // mean distance (2R/3) · (1 − O(1/N²)))
  const auto pressure = mechanics::PressureDistribution::Uniform(can.support_O(), W, 400);
  const mechanics::ExactLimitSurface exact(pressure, mu);
  EXPECT_NEAR(exact.f_max(), mu * W, 1e-12 * W);
  EXPECT_NEAR(exact.m_max() / can.limit_surface().m_max(), 1.0, 2e-3);
  EXPECT_LT(exact.m_max(), can.limit_surface().m_max());
  // the polygon's exact integral converges to the disc's as the polygon refines
  std::vector<Eigen::Vector2d> fine;
  for (int k = 0; k < 4096; ++k) {
    const double a = 2.0 * std::numbers::pi * k / 4096;
    fine.emplace_back(R * std::cos(a), R * std::sin(a));
  }
  const auto poly = mechanics::EllipsoidalLimitSurface::ForPolygon(geometry::Polygon(fine), Eigen::Vector2d::Zero(),
                                                                  mu, W);
  EXPECT_NEAR(poly.c(), 2.0 * R / 3.0, 1e-6 * R);
}

TEST(CylinderModel, ItTipsAboutItsRimWhereTheClosedFormSays) {
  const CylinderModel can(Can());
  const double W = can.params().weight_N(), R = can.params().radius_m;
  // pushed horizontally at height h along +x (a vertex of the support): it tips at F = m g R / h
  for (const double h : {0.03, 0.06, 0.11}) {
    EXPECT_NEAR(can.topple_slide().CalcToppleForce({-R, 0.0, h}, {1.0, 0.0, 0.0}), W * R / h, 1e-9 * W);
  }
  // between two vertices the polygon's edge is R cos(π/N) from the centre
  const double between = std::numbers::pi / CylinderModel::kSupportVertices;
  EXPECT_NEAR(can.topple_slide().CalcToppleForce({0.0, 0.0, 0.06}, {std::cos(between), std::sin(between), 0.0}),
              W * R * std::cos(between) / 0.06, 1e-9 * W);
  EXPECT_NEAR(can.topple_slide().CalcSlideForce({1.0, 0.0, 0.0}), 0.35 * W, 1e-12 * W);
  // the planner (sec. 5.1) on the can: sliding low, toppling high; its forces follow the same thresholds
  const auto slide = mechanics::PlanPushHeight(can.topple_slide(), can.height_m(), {1.0, 0.0},
                                               mechanics::PushMode::kSlide);
  ASSERT_TRUE(slide.feasible) << slide.message;
  EXPECT_LT(slide.height_m, R / 0.35);
  const auto topple = mechanics::PlanPushHeight(can.topple_slide(), can.height_m(), {1.0, 0.0},
                                                mechanics::PushMode::kTopple);
  ASSERT_TRUE(topple.feasible) << topple.message;
  EXPECT_GT(topple.height_m, R / 0.35);
  EXPECT_NEAR(topple.force_N, W * R / topple.height_m, 1e-9 * W);
}

TEST(CylinderModel, BadParametersAndDescriptionsAreOneLineNamingTheField) {
  CylinderParams p = Can();
  p.radius_m = -0.01;
  EXPECT_THAT([&] { CylinderModel m(p); }, ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("radius_m")));
  p = Can();
  p.com_height_m = 0.2;
  EXPECT_THAT([&] { CylinderModel m(p); }, ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("com_height_m")));
  p = Can();
  p.mu_table = {0.2, 0.3};
  EXPECT_THROW(CylinderModel{p}, std::invalid_argument);
  const std::string good =
      "name: jar\nshape: cylinder\nradius_m: 0.04\nheight_m: 0.15\nmass_kg: 0.5\n"
      "mu_table: {static: 0.4, kinetic: 0.3}\nmu_finger: {static: 0.6, kinetic: 0.5}\n";
  const CylinderParams jar = ParseCylinderYaml(good, "jar.yaml");
  EXPECT_EQ(jar.name, "jar");
  EXPECT_DOUBLE_EQ(jar.radius_m, 0.04);
  EXPECT_DOUBLE_EQ(jar.com_z_m(), 0.075);
  EXPECT_THAT([&] { ParseCylinderYaml(good + "colour: red\n", "jar.yaml"); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("jar.yaml")));
  EXPECT_THAT([&] { ParseCylinderYaml("name: jar\nshape: cylinder\n", "jar.yaml"); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("radius_m")));
  EXPECT_THAT([&] { ParseCylinderYaml(good.substr(0, good.find("radius")) + "radius_m: .nan\n" +
                                          good.substr(good.find("height")), "jar.yaml"); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("radius_m")));
}

}  // namespace
}  // namespace oms::models
