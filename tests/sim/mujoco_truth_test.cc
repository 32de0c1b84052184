#include "oms/sim/mujoco_truth.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "oms/models/box_model.h"
#include "oms/models/object_catalog.h"
#include "oms/models/quasi_static_push.h"

namespace oms::sim {
namespace {

using ::testing::HasSubstr;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr double kFingerRadius = 0.01;
constexpr double kDt = 1e-3;       // the world's 1 kHz step
constexpr double kSpeed = 0.02;    // push speed [m/s]
constexpr double kGap = 0.001;     // the finger starts this far from the face [m]

models::BoxParams IceTea() { return *models::FindCatalogObject("ice-tea"); }

// what a straight push along +x against face −x records
struct PushResult {
  TruthState final_state;
  double max_tilt_rad = 0.0;
  double mean_fx_sliding_N = 0.0;  // mean finger force along the push over the second half
  double mean_fz_sliding_N = 0.0;  // mean vertical finger force over the second half
  int sticking_steps = 0;
  int contact_steps = 0;
  int first_contact_step = -1;     // the step the finger first touched the face
  int steps_after_contact = 0;     // steps from 0.1 s after first contact to the end ...
  int contact_steps_after = 0;     // ... how many of them were in contact ...
  int sticking_steps_after = 0;    // ... and sticking
  double force_sd_after_N = 0.0;   // s.d. of the horizontal finger force magnitude over those steps
};

// pushes the face −x of a box resting at the origin: the finger starts kGap before the face at lateral offset
// `offset_m` and height `height_m`, moving +x at kSpeed until it has travelled `travel_m` past first contact
PushResult PushNegX(MujocoTruth& truth, const models::BoxParams& p, double offset_m, double height_m,
                    double travel_m) {
  truth.Reset(geometry::Pose2());
  FingerState finger;
  finger.radius_m = kFingerRadius;
  finger.p_WF = Eigen::Vector3d(-0.5 * p.dimensions_m.x() - kFingerRadius - kGap, offset_m, height_m);
  finger.v_WF = Eigen::Vector3d(kSpeed, 0.0, 0.0);
  const int steps = static_cast<int>(std::lround((travel_m + kGap) / (kSpeed * kDt)));
  PushResult r;
  double fx_sum = 0.0, fz_sum = 0.0;
  int fx_count = 0;
  double f_sum = 0.0, f_sum2 = 0.0;
  for (int k = 0; k < steps; ++k) {
    truth.Step(finger, kDt);
    finger.p_WF += finger.v_WF * kDt;
    const TruthState& s = truth.state();
    r.max_tilt_rad = std::max(r.max_tilt_rad, s.tilt_rad);
    if (s.in_contact) {
      ++r.contact_steps;
      if (s.mode == mechanics::ContactMode::kSticking) ++r.sticking_steps;
      if (r.first_contact_step < 0) r.first_contact_step = k;
    }
    if (r.first_contact_step >= 0 && k >= r.first_contact_step + 100) {
      ++r.steps_after_contact;
      if (s.in_contact) ++r.contact_steps_after;
      if (s.in_contact && s.mode == mechanics::ContactMode::kSticking) ++r.sticking_steps_after;
      const double f = s.f_W.head<2>().norm();
      f_sum += f;
      f_sum2 += f * f;
    }
    if (k >= steps / 2) {
      fx_sum += s.f_W.x();
      fz_sum += s.f_W.z();
      ++fx_count;
    }
  }
  r.final_state = truth.state();
  r.mean_fx_sliding_N = fx_sum / fx_count;
  r.mean_fz_sliding_N = fz_sum / fx_count;
  if (r.steps_after_contact > 1) {
    const double mean = f_sum / r.steps_after_contact;
    r.force_sd_after_N = std::sqrt(std::max(0.0, f_sum2 / r.steps_after_contact - mean * mean));
  }
  return r;
}

TEST(MujocoTruthTest, BoxAtRestStaysAtRestAndTheTableCarriesItsWeight) {
  const models::BoxParams p = IceTea();
  MujocoTruth truth(p, kFingerRadius);
  const geometry::Pose2 X_WO0(0.1, -0.2, 0.3);
  truth.Reset(X_WO0);
  FingerState finger;
  finger.p_WF = Eigen::Vector3d(1.0, 1.0, 0.05);  // far away
  for (int k = 0; k < 1000; ++k) truth.Step(finger, kDt);
  const TruthState& s = truth.state();
  EXPECT_LT((s.X_WO.translation() - X_WO0.translation()).norm(), 1e-4);
  EXPECT_NEAR(s.X_WO.theta(), 0.3, 1e-4);
  EXPECT_LT(s.tilt_rad, 1e-4);
  EXPECT_NEAR(s.lift_m, 0.0, 1e-4);
  EXPECT_FALSE(s.in_contact);
  EXPECT_FALSE(s.object_moving);
  EXPECT_EQ(s.mode, mechanics::ContactMode::kSeparating);
  EXPECT_EQ(truth.support_contact_count(), 49);
  EXPECT_NEAR(truth.support_normal_force_N(), p.weight_N(), 0.01 * p.weight_N());
  EXPECT_NEAR(truth.time_s(), 1.0, 1e-9);
  std::printf("[figure] rest drift over 1 s: %.3g m, normal sum %.5f N vs weight %.5f N\n",
              (s.X_WO.translation() - X_WO0.translation()).norm(), truth.support_normal_force_N(), p.weight_N());
}

TEST(MujocoTruthTest, ResetPutsTheCentreOfMassAboveOWithAComOffset) {
  models::BoxParams p = IceTea();
  p.com_offset_m = Eigen::Vector3d(0.01, -0.015, 0.03);
  MujocoTruth truth(p, kFingerRadius);
  const geometry::Pose2 X_WO(0.2, 0.1, 0.7);
  truth.Reset(X_WO);
  const TruthState& s = truth.state();
  EXPECT_NEAR(s.X_WO.x(), 0.2, 1e-12);
  EXPECT_NEAR(s.X_WO.y(), 0.1, 1e-12);
  EXPECT_NEAR(s.X_WO.theta(), 0.7, 1e-12);
  const Eigen::Vector3d c = truth.p_WCm();
  EXPECT_NEAR(c.x(), 0.2, 1e-12);
  EXPECT_NEAR(c.y(), 0.1, 1e-12);
  EXPECT_NEAR(c.z(), 0.5 * p.dimensions_m.z() + 0.03, 1e-4);  // the support sinks by µm only
  EXPECT_FALSE(s.in_contact);
  EXPECT_FALSE(s.object_moving);
  // the offset centre of mass still rests: the table carries the weight and nothing moves
  FingerState finger;
  finger.p_WF = Eigen::Vector3d(1.0, 1.0, 0.05);
  for (int k = 0; k < 300; ++k) truth.Step(finger, kDt);
  EXPECT_LT((truth.state().X_WO.translation() - X_WO.translation()).norm(), 1e-4);
  EXPECT_NEAR(truth.support_normal_force_N(), p.weight_N(), 0.01 * p.weight_N());
}

TEST(MujocoTruthTest, CentrePushTranslatesWithTheFingerAndFeelsKineticFriction) {
  const models::BoxParams p = IceTea();
  MujocoTruth truth(p, kFingerRadius);
  const PushResult r = PushNegX(truth, p, 0.0, 0.05, 0.2);
  const TruthState& s = r.final_state;
  std::printf("[figure] centre push 0.2 m: dx %.5f m, dy %.3g m, yaw %.4f deg, mean fx %.4f N (mu_k m g %.4f N), "
              "mean fz %.4f N\n",
              s.X_WO.x(), s.X_WO.y(), s.X_WO.theta() / kDeg, r.mean_fx_sliding_N,
              p.mu_table.mu_kinetic * p.weight_N(), r.mean_fz_sliding_N);
  // the object follows the finger: displacement = travel after contact, less the contact's small compression
  EXPECT_NEAR(s.X_WO.x(), 0.2, 2e-3);
  EXPECT_NEAR(s.X_WO.y(), 0.0, 1e-3);
  EXPECT_LT(std::abs(s.X_WO.theta()), 0.5 * kDeg);
  EXPECT_LT(r.max_tilt_rad, 1.0 * kDeg);
  EXPECT_TRUE(s.in_contact);
  EXPECT_TRUE(s.object_moving);
  EXPECT_EQ(s.mode, mechanics::ContactMode::kSticking);
  EXPECT_LT(s.slip_speed_mps, 1e-3);
  // the finger pushes the object along +x with the kinetic table friction μ_k m g
  EXPECT_NEAR(r.mean_fx_sliding_N, p.mu_table.mu_kinetic * p.weight_N(), 0.02 * p.mu_table.mu_kinetic * p.weight_N());
  EXPECT_NEAR(s.f_W.y(), 0.0, 1e-6);
  // the finger rides up and down with the face (light vertical joint, see docs/mujoco_truth.md): it does not press
  // the face down, and the finger force stays inside its own friction cone
  EXPECT_LT(std::abs(r.mean_fz_sliding_N), 0.01);
  EXPECT_LE(std::abs(s.f_W.z()), p.mu_finger.mu_kinetic * s.f_W.x() * (1.0 + 1e-6));
  // no chatter: in contact at every step once pushing, with a steady force
  EXPECT_EQ(r.contact_steps_after, r.steps_after_contact);
  EXPECT_LT(r.force_sd_after_N, 0.2);
  // the contact point is on the face −x, at the finger's height
  EXPECT_NEAR(s.p_WC.x(), s.X_WO.x() - 0.5 * p.dimensions_m.x(), 1e-3);
  EXPECT_NEAR(s.p_WC.z(), 0.05, 1e-3);
}

TEST(MujocoTruthTest, OffsetPushTurnsTheSameWayAsTheQuasiStaticModel) {
  const models::BoxParams p = IceTea();
  const double offset = 0.25 * p.dimensions_m.y();
  MujocoTruth truth(p, kFingerRadius);
  const PushResult r = PushNegX(truth, p, offset, 0.05, 0.05);
  const models::BoxModel model(p);
  models::PushRolloutOptions options;
  options.dt_s = 1e-3;
  options.duration_s = 0.05 / kSpeed;
  const models::PushRollout qs = models::RollOutStraightPush(model, geometry::Pose2(), models::Face::kNegX, offset,
                                                             Eigen::Vector2d(kSpeed, 0.0), options);
  const double yaw_mj = r.final_state.X_WO.theta();
  const double yaw_qs = qs.X_WO_final.theta();
  std::printf("[figure] offset push (+y %.4f m on face -x, 5 cm): yaw mujoco %.3f deg, quasi-static %.3f deg, "
              "difference %.3f deg; position difference %.4f m\n",
              offset, yaw_mj / kDeg, yaw_qs / kDeg, (yaw_mj - yaw_qs) / kDeg,
              (r.final_state.X_WO.translation() - qs.X_WO_final.translation()).norm());
  // a contact at +y on face −x pushing +x turns the object clockwise
  EXPECT_LT(yaw_qs, -1.0 * kDeg);
  EXPECT_LT(yaw_mj, -1.0 * kDeg);
  // not the same physics (ellipsoidal limit surface vs a soft 7×7 support with inertia): measured 3.3°, 3.5 mm
  EXPECT_NEAR(yaw_mj, yaw_qs, 5.0 * kDeg);
  EXPECT_LT((r.final_state.X_WO.translation() - qs.X_WO_final.translation()).norm(), 5e-3);
  // the finger moves in the contact (slide joints, not a mocap body): it sticks to the turning face like the
  // quasi-static model's finger, the contact does not chatter, the force is steady
  std::printf("[figure] offset push: %d of %d steps in contact, %d sticking, force s.d. %.4f N\n",
              r.contact_steps_after, r.steps_after_contact, r.sticking_steps_after, r.force_sd_after_N);
  EXPECT_EQ(r.contact_steps_after, r.steps_after_contact);
  EXPECT_GT(r.sticking_steps_after, 0.95 * r.steps_after_contact);
  EXPECT_LT(r.force_sd_after_N, 0.2);
}

TEST(MujocoTruthTest, HighPushTipsATallBoxAndALowPushDoesNot) {
  const models::BoxParams p = IceTea();
  MujocoTruth truth(p, kFingerRadius);
  const PushResult high = PushNegX(truth, p, 0.0, 0.2, 0.03);
  std::printf("[figure] ice tea pushed at 0.2 m: max tilt %.2f deg, lift %.4f m; ", high.max_tilt_rad / kDeg,
              high.final_state.lift_m);
  EXPECT_GT(high.max_tilt_rad, 5.0 * kDeg);
  EXPECT_GT(high.final_state.tilt_rad, 5.0 * kDeg);
  EXPECT_GT(high.final_state.lift_m, 1e-3);  // O, on the base under the centre of mass, rises as it tips
  const PushResult low = PushNegX(truth, p, 0.0, 0.03, 0.03);
  std::printf("at 0.03 m: max tilt %.3f deg\n", low.max_tilt_rad / kDeg);
  EXPECT_LT(low.max_tilt_rad, 0.5 * kDeg);
  EXPECT_NEAR(low.final_state.X_WO.x(), 0.03, 2e-3);
}

TEST(MujocoTruthTest, ExternalForceAboveFrictionAcceleratesTheBoxByNewtonsLaw) {
  const models::BoxParams p = IceTea();
  MujocoTruth truth(p, kFingerRadius);
  const double f_friction = p.mu_table.mu_kinetic * p.weight_N();
  truth.SetExternalForce(Eigen::Vector2d(0.0, 2.0 * f_friction));
  FingerState finger;
  finger.p_WF = Eigen::Vector3d(1.0, 1.0, 0.05);
  for (int k = 0; k < 200; ++k) truth.Step(finger, kDt);
  // a = (F − μ_k m g)/m = μ_k g, so y = ½ μ_k g t² after t = 0.2 s
  const double expected = 0.5 * p.mu_table.mu_kinetic * models::kGravity * 0.2 * 0.2;
  EXPECT_NEAR(truth.state().X_WO.y(), expected, 0.05 * expected);
  EXPECT_NEAR(truth.state().X_WO.x(), 0.0, 1e-5);
  EXPECT_TRUE(truth.state().object_moving);
  // below the friction limit it does not slide
  truth.Reset(geometry::Pose2());
  truth.SetExternalForce(Eigen::Vector2d(0.5 * f_friction, 0.0));
  for (int k = 0; k < 200; ++k) truth.Step(finger, kDt);
  EXPECT_LT(truth.state().X_WO.translation().norm(), 1e-4);
}

TEST(MujocoTruthTest, DisplacePutsTheObjectAtRestAtTheNewPose) {
  const models::BoxParams p = IceTea();
  MujocoTruth truth(p, kFingerRadius);
  truth.SetExternalForce(Eigen::Vector2d(3.0, 0.0));
  FingerState finger;
  finger.p_WF = Eigen::Vector3d(1.0, 1.0, 0.05);
  for (int k = 0; k < 100; ++k) truth.Step(finger, kDt);
  ASSERT_TRUE(truth.state().object_moving);
  truth.SetExternalForce(Eigen::Vector2d::Zero());
  truth.Displace(geometry::Pose2(-0.1, 0.05, -1.0));
  EXPECT_NEAR(truth.state().X_WO.x(), -0.1, 1e-12);
  EXPECT_NEAR(truth.state().X_WO.y(), 0.05, 1e-12);
  EXPECT_NEAR(truth.state().X_WO.theta(), -1.0, 1e-12);
  EXPECT_FALSE(truth.state().object_moving);
  for (int k = 0; k < 100; ++k) truth.Step(finger, kDt);
  EXPECT_LT((truth.state().X_WO.translation() - Eigen::Vector2d(-0.1, 0.05)).norm(), 1e-4);
}

TEST(MujocoTruthTest, IdenticalRunsGiveBitIdenticalStates) {
  const models::BoxParams p = *models::FindCatalogObject("coffee");
  MujocoTruth a(p, kFingerRadius);
  MujocoTruth b(p, kFingerRadius);
  const PushResult ra = PushNegX(a, p, 0.01, 0.04, 0.02);
  const PushResult rb = PushNegX(b, p, 0.01, 0.04, 0.02);
  const Eigen::Vector3d xa = ra.final_state.X_WO.vector(), xb = rb.final_state.X_WO.vector();
  EXPECT_EQ(std::memcmp(xa.data(), xb.data(), sizeof(double) * 3), 0);
  EXPECT_EQ(std::memcmp(ra.final_state.f_W.data(), rb.final_state.f_W.data(), sizeof(double) * 3), 0);
  EXPECT_EQ(ra.final_state.tilt_rad, rb.final_state.tilt_rad);
  EXPECT_EQ(ra.mean_fx_sliding_N, rb.mean_fx_sliding_N);
  EXPECT_GT(ra.final_state.X_WO.x(), 0.01);  // it did move
  // a Reset gives the same run again
  const PushResult rc = PushNegX(a, p, 0.01, 0.04, 0.02);
  EXPECT_EQ(rc.final_state.X_WO.x(), ra.final_state.X_WO.x());
  EXPECT_EQ(rc.final_state.X_WO.theta(), ra.final_state.X_WO.theta());
}

TEST(MujocoTruthTest, TheModelTextIsMjcfWithTheSupportGridAndEllipticCones) {
  MujocoOptions options;
  options.support_points_per_axis = 3;
  MujocoTruth truth(IceTea(), kFingerRadius, options);
  const std::string& x = truth.mjcf();
  EXPECT_THAT(x, HasSubstr("cone=\"elliptic\""));
  EXPECT_THAT(x, ::testing::Not(HasSubstr("mocap")));
  EXPECT_THAT(x, HasSubstr("<joint name=\"finger_x\" type=\"slide\" axis=\"1 0 0\""));
  EXPECT_THAT(x, HasSubstr("<joint name=\"finger_y\" type=\"slide\" axis=\"0 1 0\""));
  EXPECT_THAT(x, HasSubstr("<joint name=\"finger_z\" type=\"slide\" axis=\"0 0 1\""));
  EXPECT_THAT(x, HasSubstr("impratio=\"100\""));
  EXPECT_THAT(x, HasSubstr("mass=\"0.41899999999999998\""));
  std::size_t spheres = 0;
  for (std::size_t at = x.find("type=\"sphere\""); at != std::string::npos; at = x.find("type=\"sphere\"", at + 1)) {
    ++spheres;
  }
  EXPECT_EQ(spheres, 9u + 1u);  // the support and the fingertip
  EXPECT_NO_THROW(CheckMjcfCompiles(x));
}

TEST(MujocoTruthTest, BadInputThrowsWithTheOffendingValue) {
  const models::BoxParams p = IceTea();
  try {
    CheckMjcfCompiles("<mujoco><worldbody><geom type=\"nonsense\"/></worldbody></mujoco>");
    FAIL() << "expected a throw";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("MuJoCo failed to load the model"));
    EXPECT_THAT(e.what(), HasSubstr("nonsense"));
  }
  try {
    CheckMjcfCompiles("<mujoco><worldbody>");
    FAIL() << "expected a throw";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("MuJoCo failed to load the model"));
  }
  try {
    MujocoTruth truth(p, -0.01);
    FAIL() << "expected a throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("finger_radius_m must be finite and > 0, got -0.01"));
  }
  models::BoxParams bad = p;
  bad.mass_kg = -1.0;
  EXPECT_THROW(MujocoTruth(bad, kFingerRadius), std::invalid_argument);
  MujocoOptions options;
  options.table_solref = Eigen::Vector2d(-0.01, 1.0);
  try {
    MujocoTruth truth(p, kFingerRadius, options);
    FAIL() << "expected a throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("table_solref"));
    EXPECT_THAT(e.what(), HasSubstr("-0.01"));
  }
  options = {};
  options.support_points_per_axis = 1;
  try {
    options.Validate();
    FAIL() << "expected a throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("support_points_per_axis must be in [2, 30], got 1"));
  }
  options = {};
  options.support_sphere_radius_m = 0.01;
  EXPECT_THROW(MujocoTruth(p, kFingerRadius, options), std::invalid_argument);

  MujocoTruth truth(p, kFingerRadius);
  FingerState finger;
  try {
    truth.Step(finger, 0.0);
    FAIL() << "expected a throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("dt must be finite and > 0, got 0"));
  }
  finger.radius_m = 0.02;
  try {
    truth.Step(finger, kDt);
    FAIL() << "expected a throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("finger radius must be the model's 0.01 m, got 0.02"));
  }
  finger.radius_m = kFingerRadius;
  finger.v_WF.x() = std::nan("");
  EXPECT_THROW(truth.Step(finger, kDt), std::invalid_argument);
  EXPECT_THROW(truth.SetExternalForce(Eigen::Vector2d(std::nan(""), 0.0)), std::invalid_argument);
}

}  // namespace
}  // namespace oms::sim
