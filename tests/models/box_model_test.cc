#include "oms/models/box_model.h"

#include <cmath>
#include <stdexcept>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "oms/models/object_catalog.h"

namespace oms::models {
namespace {

using ::testing::HasSubstr;

// ∫∫|r| dA over an lx × ly rectangle about its centre, by a fine midpoint rule (independent of eq. 4.6)
double MeanDistanceByGrid(double lx, double ly, int n) {
  double sum = 0;
  const double hx = lx / n, hy = ly / n;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) sum += std::hypot(-0.5 * lx + (i + 0.5) * hx, -0.5 * ly + (j + 0.5) * hy);
  }
  return sum / (n * n);
}

TEST(BoxModel, LimitSurfaceUsesKineticTableFrictionAndTheBase) {
  const BoxParams p = *FindCatalogObject("cereal");
  const BoxModel m(p);
  EXPECT_DOUBLE_EQ(m.limit_surface().f_max(), 0.292 * 0.241 * 9.81);
  const double m_max = 0.292 * 0.241 * 9.81 * MeanDistanceByGrid(0.052, 0.192, 1200);
  EXPECT_NEAR(m.limit_surface().m_max(), m_max, 1e-5 * m_max);
  EXPECT_DOUBLE_EQ(m.limit_surface().c(), m.limit_surface().m_max() / m.limit_surface().f_max());
  EXPECT_DOUBLE_EQ(m.sliding().f_max(), m.limit_surface().f_max());
  EXPECT_DOUBLE_EQ(m.topple_slide().mu_static(), 0.343);
  EXPECT_DOUBLE_EQ(m.p_OCm().z(), 0.13);
  EXPECT_NEAR(m.support_O().Area(), 0.052 * 0.192, 1e-15);
}

TEST(BoxModel, CentreOfMassOffsetMovesTheFrameAndTheBase) {
  BoxParams p = *FindCatalogObject("ice-tea");
  p.com_offset_m = {0.01, -0.005, 0.02};
  const BoxModel m(p);
  // O sits at the centre of mass projection, so the base centre is at −offset
  EXPECT_TRUE(m.p_OG().isApprox(Eigen::Vector2d(-0.01, 0.005)));
  EXPECT_TRUE(m.support_O().Centroid().isApprox(Eigen::Vector2d(-0.01, 0.005), 1e-12));
  EXPECT_DOUBLE_EQ(m.p_OCm().z(), 0.115 + 0.02);
  // the pressure is linear with its resultant at O: p(u) = N/A (1 + 12 dx ux/lx² + 12 dy uy/ly²) about the base
  // centre; m_max = μ ∫ p(u) |u − d| dA by an independent midpoint sum
  const double lx = 0.09, ly = 0.09, N = 0.419 * 9.81, mu = 0.269, dx = 0.01, dy = -0.005;
  const int n = 1000;
  double m_max = 0.0;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const double ux = -0.5 * lx + (i + 0.5) * lx / n, uy = -0.5 * ly + (j + 0.5) * ly / n;
      const double p_u = N / (lx * ly) * (1 + 12 * dx * ux / (lx * lx) + 12 * dy * uy / (ly * ly));
      m_max += mu * p_u * std::hypot(ux - dx, uy - dy) * (lx / n) * (ly / n);
    }
  }
  EXPECT_NEAR(m.limit_surface().m_max(), m_max, 1e-4 * m_max);
  // more of the weight sits near the centre of mass, so the friction torque about it is smaller than when centred
  const BoxModel centred(*FindCatalogObject("ice-tea"));
  EXPECT_LT(m.limit_surface().m_max(), centred.limit_surface().m_max());
  EXPECT_NEAR(m.limit_surface().f_max(), centred.limit_surface().f_max(), 1e-12);
  // the +x face is 0.045 from the base centre
  EXPECT_NEAR(m.PointOnFace(Face::kPosX, 0.0, 0.1).p_OP.x(), -0.01 + 0.045, 1e-15);
}

TEST(BoxModel, FacePointsAndNormals) {
  const BoxModel m(*FindCatalogObject("coffee"));  // 0.062 × 0.093 × 0.18
  const FacePoint a = m.PointOnFace(Face::kNegX, 0.02, 0.05);
  EXPECT_TRUE(a.p_OP.isApprox(Eigen::Vector3d(-0.031, 0.02, 0.05)));
  EXPECT_TRUE(a.n_in_O.isApprox(Eigen::Vector2d(1, 0)));
  const FacePoint b = m.PointOnFace(Face::kPosY, -0.01, 0.1);
  EXPECT_TRUE(b.p_OP.isApprox(Eigen::Vector3d(-0.01, 0.0465, 0.1)));
  EXPECT_TRUE(b.n_in_O.isApprox(Eigen::Vector2d(0, -1)));
  EXPECT_THAT([&] { m.PointOnFace(Face::kNegX, 0.05, 0.05); }, ::testing::Throws<std::invalid_argument>());
  EXPECT_THAT([&] { m.PointOnFace(Face::kNegX, 0.0, 0.19); }, ::testing::Throws<std::invalid_argument>());
  EXPECT_EQ(ParseFace("+y"), Face::kPosY);
  EXPECT_EQ(FaceName(ParseFace("-x")), "-x");
  try {
    ParseFace("top");
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("unknown face 'top'"));
  }
}

TEST(BoxModel, RejectsInvalidParams) {
  BoxParams p = *FindCatalogObject("coffee");
  p.mass_kg = -1.2;
  try {
    BoxModel m(p);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("mass_kg must be > 0, got -1.2"));
  }
}

}  // namespace
}  // namespace oms::models
