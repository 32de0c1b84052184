#include "oms/models/quasi_static_push.h"

#include <cmath>

#include <gtest/gtest.h>

#include "oms/models/object_catalog.h"

namespace oms::models {
namespace {

TEST(QuasiStaticPush, ThroughTheCentreOfPressureTranslatesStraight) {
  const BoxModel m(*FindCatalogObject("ice-tea"));
  const PushRollout r = RollOutStraightPush(m, geometry::Pose2(0.5, 0.1, 0.0), Face::kNegX, 0.0, {0.05, 0.0});
  EXPECT_EQ(r.steps, 2000);
  EXPECT_NEAR(r.X_WO_final.x(), 0.6, 1e-9);
  EXPECT_NEAR(r.X_WO_final.y(), 0.1, 1e-12);
  EXPECT_NEAR(r.X_WO_final.theta(), 0.0, 1e-12);
  EXPECT_NEAR(r.slip_distance_m, 0.0, 1e-12);
  EXPECT_FALSE(r.contact_lost);
}

TEST(QuasiStaticPush, OffCentreTurnsAwayFromTheContactAndMirrorsExactly) {
  const BoxModel m(*FindCatalogObject("coffee"));
  const PushRollout left = RollOutStraightPush(m, {}, Face::kNegX, 0.01, {0.05, 0.0});
  const PushRollout right = RollOutStraightPush(m, {}, Face::kNegX, -0.01, {0.05, 0.0});
  // a contact at +y pushing +x yields a clockwise turn (τ = −r_y f_x < 0)
  EXPECT_LT(left.X_WO_final.theta(), -0.1);
  EXPECT_NEAR(left.X_WO_final.theta(), -right.X_WO_final.theta(), 1e-12);
  EXPECT_NEAR(left.X_WO_final.y(), -right.X_WO_final.y(), 1e-12);
  EXPECT_NEAR(left.X_WO_final.x(), right.X_WO_final.x(), 1e-12);
  // a rotating object moves less along the push than the finger does
  EXPECT_LT(left.X_WO_final.x(), 0.1);
}

TEST(QuasiStaticPush, StickingFingerKeepsItsMaterialPoint) {
  // while the finger sticks, the contact point it started at stays under the finger: X_WO(t) p_OC0 = p_WF(t)
  const BoxModel m(*FindCatalogObject("cereal"));
  PushRolloutOptions opt;
  opt.duration_s = 0.5;
  opt.dt_s = 1e-4;
  const PushRollout r = RollOutStraightPush(m, {}, Face::kNegX, 0.02, {0.04, 0.0}, opt);
  ASSERT_NEAR(r.slip_distance_m, 0.0, 1e-12);
  const Eigen::Vector2d p_OC0 = m.PointOnFace(Face::kNegX, 0.02, 0.0).p_OP.head<2>();
  const Eigen::Vector2d p_WF = p_OC0 + Eigen::Vector2d(0.04 * 0.5, 0.0);
  EXPECT_NEAR((r.X_WO_final * p_OC0 - p_WF).norm(), 0.0, 1e-5);
}

TEST(QuasiStaticPush, FingerSlidesOffAFaceWhenPushedSideways) {
  // a push mostly along the face is outside the motion cone: the finger slips and eventually leaves the face
  const BoxModel m(*FindCatalogObject("ice-tea"));
  PushRolloutOptions opt;
  opt.duration_s = 5.0;
  const PushRollout r = RollOutStraightPush(m, {}, Face::kNegX, 0.0, {0.01, 0.05}, opt);
  EXPECT_GT(r.slip_distance_m, 0.02);
  EXPECT_TRUE(r.contact_lost);
  EXPECT_LT(r.duration_s, 5.0);
}

TEST(QuasiStaticPush, FingerMovingAwayDoesNotPush) {
  const BoxModel m(*FindCatalogObject("ice-tea"));
  const PushRollout r = RollOutStraightPush(m, geometry::Pose2(1, 2, 0.3), Face::kNegX, 0.0, {-0.05, 0.0});
  EXPECT_TRUE(r.contact_lost);
  EXPECT_EQ(r.steps, 0);
  EXPECT_DOUBLE_EQ(r.X_WO_final.x(), 1.0);
}

}  // namespace
}  // namespace oms::models
