// The planned push: curvature capacity of a contact, the rolling contact, the plan's ends, the pushing point the
// plans choose (docs/control.md, "The planned path").
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include <gtest/gtest.h>

#include "oms/control/push_controller.h"
#include "oms/control/push_task.h"
#include "oms/models/object_catalog.h"
#include "oms/sim/controlled_push.h"
#include "oms/sim/random.h"
#include "oms/sim/world.h"

namespace oms::control {
namespace {

using geometry::Pose2;
constexpr double kDeg = std::numbers::pi / 180.0;

models::BoxModel Catalog(const char* name) { return models::BoxModel(*models::FindCatalogObject(name)); }

// The capacity is what the planar sliding model gives for a finger moving along an edge of the contact's motion
// cone (the largest sticking push): the object's turn rate per unit forward finger speed along h. Checked for
// contacts along a face of each catalog object, both turn directions; and the symmetric bound is the smaller one.
TEST(CurvatureCapacity, IsTheTurnOfAPushAlongTheMotionConeEdge) {
  for (const char* name : {"ice-tea", "coffee", "cereal"}) {
    const models::BoxModel model = Catalog(name);
    const PushController controller(model);
    // the cone's coefficient: (1 − margin)(μ_k + share (μ_s − μ_k)) (PushControllerParams)
    const auto& mu = model.params().mu_finger;
    const double mu_eff = (1.0 - controller.params().cone_margin) *
                          (mu.mu_kinetic + controller.params().cone_static_share * (mu.mu_static - mu.mu_kinetic));
    const double half_x = 0.5 * model.params().dimensions_m.x(), half_y = 0.5 * model.params().dimensions_m.y();
    for (double u : {-0.6, -0.3, 0.0, 0.3, 0.6}) {
      const Eigen::Vector2d p(u * half_x, -half_y);  // the −y face, inward normal +y
      const Eigen::Vector2d n(0.0, 1.0);
      const Eigen::Vector2d h = -p.normalized();
      const mechanics::MotionCone cone = model.sliding().CalcMotionCone(p, n, mu_eff);
      double best_left = 0.0, best_right = 0.0;
      const Eigen::Vector2d inside = (cone.edge_plus().normalized() + cone.edge_minus().normalized()).normalized();
      for (const Eigen::Vector2d& edge : {cone.edge_plus(), cone.edge_minus()}) {
        if (!(edge.dot(h) > 0.0)) continue;
        // just inside the edge so that the contact sticks
        const Eigen::Vector2d v = (0.99999 * edge.normalized() + 0.00001 * inside).normalized();
        const mechanics::PushResult push = model.sliding().CalcPush(p, n, v, mu_eff);
        ASSERT_EQ(push.mode, mechanics::ContactMode::kSticking) << name << " u " << u;
        const double kappa = push.V_WO_O.w / v.dot(h);
        best_left = std::max(best_left, kappa);
        best_right = std::max(best_right, -kappa);
      }
      EXPECT_NEAR(controller.CurvatureCapacity(p, 1), best_left, 2e-3 * (1.0 + best_left)) << name << " u " << u;
      EXPECT_NEAR(controller.CurvatureCapacity(p, -1), best_right, 2e-3 * (1.0 + best_right)) << name << " u " << u;
      EXPECT_NEAR(controller.MaxCurvature(p), std::min(best_left, best_right), 2e-3 * (1.0 + best_left));
    }
  }
}

// The ice-tea box in the own-model world (ellipsoid truth) with a finger of radius rho behind its −x face (inward
// normal +x), 15 mm off its centre towards +y: a straight push along +x turns the box.
sim::Scenario OffCentrePushOnTheIceTeaBox(double rho) {
  sim::Scenario s;
  s.object = *models::FindCatalogObject("ice-tea");
  s.truth = sim::TruthKind::kEllipsoid;
  s.initial_pose = Pose2(0.8, -0.2, 0.0);
  s.finger.radius_m = rho;
  s.finger_height_m = 0.03;
  s.duration_s = 10.0;
  const double half = 0.045;
  s.finger_start_W = Eigen::Vector2d(0.8 - half - rho - 0.002, -0.2 + 0.015);
  return s;
}

// The finger rolls on the face: pushing with a sticking contact in the simulator's own-model world (ellipsoid
// truth, a disc finger), the contact moves along t = ẑ × n by ρ Δθ, the law PlanPath predicts the goal contact
// with. An independent check of the planning model against the truth's contact.
TEST(RollingContact, MovesTheContactByTheFingerRadiusTimesTheTurn) {
  const double rho = 0.01;
  const sim::Scenario s = OffCentrePushOnTheIceTeaBox(rho);
  sim::World world(s);
  const auto contact_u = [&] {
    const Eigen::Vector2d p_OF = world.truth().X_WO.TransformToChild(world.finger().p_WF.head<2>());
    return p_OF.y();  // along the face; t = ẑ × (+x) = +y
  };
  for (int i = 0; i < 300 && !world.truth().in_contact; ++i) world.Step(Eigen::Vector3d(0.02, 0.0, 0.0));
  ASSERT_TRUE(world.truth().in_contact);
  const double u0 = contact_u(), theta0 = world.truth().X_WO.theta();
  for (int i = 0; i < 2000; ++i) world.Step(Eigen::Vector3d(0.02, 0.0, 0.0));
  ASSERT_TRUE(world.truth().in_contact);
  ASSERT_EQ(world.truth().mode, mechanics::ContactMode::kSticking);
  const double dtheta = world.truth().X_WO.theta() - theta0;
  ASSERT_GT(std::abs(dtheta), 10.0 * kDeg);  // the test needs a real turn
  EXPECT_NEAR(contact_u() - u0, rho * dtheta, 2e-4) << "turned " << dtheta / kDeg << " deg";
}

// The contact the law steers by (ContactSmoother), on the same off-centre push in the simulator's own-model world
// (its contact mechanics, not the smoother's roll): seen from the true pose it stays on the measured finger to 0.02 mm
// while the box turns more than 10°; seen from an estimate whose error wanders like a filter's (0.5 mm per axis and
// 0.3°, correlated over 0.2 s) its error along the face is under 0.3 of the raw one's; a 5 mm jump of the finger
// along the face (a slip) restarts it on the measurement; NaN input hands the measurement through.
TEST(ContactSmoother, FollowsTheRollAndAveragesTheEstimatesErrorAlongTheFace) {
  const double rho = 0.01;
  const sim::Scenario s = OffCentrePushOnTheIceTeaBox(rho);
  sim::World world(s);
  const models::BoxModel model(s.object);
  const geometry::Polygon& outline = model.support_O();
  for (int i = 0; i < 300 && !world.truth().in_contact; ++i) world.Step(Eigen::Vector3d(0.02, 0.0, 0.0));
  ASSERT_TRUE(world.truth().in_contact);
  ContactSmoother exact, noisy;
  sim::Rng rng(7, 1);
  Eigen::Vector3d e = Eigen::Vector3d::Zero();  // the estimate's error (x, y, θ): AR(1), 0.2 s, at 100 Hz
  const double keep = std::exp(-0.01 / 0.2), kick = std::sqrt(1.0 - keep * keep);
  const double theta0 = world.truth().X_WO.theta();
  double max_exact = 0.0, raw_sq = 0.0, smooth_sq = 0.0;
  int n = 0;
  for (int i = 0; i < 2500; ++i) {
    world.Step(Eigen::Vector3d(0.02, 0.0, 0.0));
    if (i % 10 != 0) continue;
    ASSERT_TRUE(world.truth().in_contact);
    const Pose2& X = world.truth().X_WO;
    const Eigen::Vector2d p_WF = world.finger().p_WF.head<2>();
    const Eigen::Vector2d along(0.0, 1.0);  // the −x face: t = ẑ × (−x) = −y, either sign measures the error
    const Eigen::Vector2d p_exact = exact.Update(world.time(), X, p_WF, true, outline, rho);
    max_exact = std::max(max_exact, std::abs(along.dot(X.TransformToChild(p_exact) - X.TransformToChild(p_WF))));
    e = keep * e + kick * Eigen::Vector3d(rng.Normal(0.0, 5e-4), rng.Normal(0.0, 5e-4), rng.Normal(0.0, 0.3 * kDeg));
    const Pose2 X_est(X.x() + e.x(), X.y() + e.y(), X.theta() + e.z());
    const Eigen::Vector2d p_smooth = noisy.Update(world.time(), X_est, p_WF, true, outline, rho);
    if (i < 500) continue;  // the smoothed one settles first
    // what the law would take as the contact, in the estimate's frame, against the true contact in the true frame
    const double truth = along.dot(X.TransformToChild(p_WF));
    raw_sq += std::pow(along.dot(X_est.TransformToChild(p_WF)) - truth, 2);
    smooth_sq += std::pow(along.dot(X_est.TransformToChild(p_smooth)) - truth, 2);
    ++n;
  }
  ASSERT_GT(std::abs(world.truth().X_WO.theta() - theta0), 10.0 * kDeg);  // the test needs a real roll
  EXPECT_LT(max_exact, 2e-5);
  const double raw_rms = std::sqrt(raw_sq / n), smooth_rms = std::sqrt(smooth_sq / n);
  EXPECT_GT(raw_rms, 3e-4);  // the estimate's error is really there
  EXPECT_LT(smooth_rms, 0.3 * raw_rms) << "raw " << raw_rms << " smoothed " << smooth_rms;
  EXPECT_EQ(exact.restarts(), 0);
  // a slip: the finger jumps 5 mm along the face
  const Pose2& X = world.truth().X_WO;
  const Eigen::Vector2d slipped = world.finger().p_WF.head<2>() + X.RotateToParent(Eigen::Vector2d(0.0, 0.005));
  const Eigen::Vector2d p_after = exact.Update(world.time() + 0.01, X, slipped, true, outline, rho);
  EXPECT_EQ(exact.restarts(), 1);
  EXPECT_NEAR((p_after - slipped).norm(), 0.0, 1e-12);
  const Eigen::Vector2d nan_finger(std::nan(""), 0.0);
  EXPECT_TRUE(exact.Update(world.time() + 0.02, X, nan_finger, true, outline, rho).hasNaN());
  const Eigen::Vector2d p_next = exact.Update(world.time() + 0.03, X, slipped, true, outline, rho);
  EXPECT_NEAR((p_next - slipped).norm(), 0.0, 1e-12);  // after the NaN: from the measurement again
  EXPECT_THROW(ContactSmoother(ContactSmoother::Params{-1.0, 0.003}), std::invalid_argument);
  EXPECT_THROW(ContactSmoother(ContactSmoother::Params{3.0, 0.0}), std::invalid_argument);
}

// The plan runs from the current contact's nonholonomic point (its pose: θ + ∠h) to the goal pose of the point
// of the contact at the goal (rolled by ρ Δθ_goal): both ends checked, and without a turn the two points agree.
TEST(PlanPath, EndsAtTheNonholonomicPointsOfTheContactNowAndAtTheGoal) {
  const models::BoxModel model = Catalog("ice-tea");
  const PushController controller(model);
  const double c2 = model.sliding().c() * model.sliding().c();
  const Eigen::Vector2d p_OC(-0.045, 0.004);  // the −x face
  const Pose2 X_WO(0.8, -0.2, 0.3), X_WG(1.05, -0.15, 0.3 + 20.0 * kDeg);
  const double rho = 0.01;
  const PushPlan plan = controller.PlanPath(X_WO, p_OC, X_WG, rho, 0.5, 0.04);
  ASSERT_TRUE(plan.valid);
  const Eigen::Vector2d h = -p_OC.normalized();
  const PathPose start = plan.path.At(0.0);
  EXPECT_NEAR((start.p - X_WO * ((c2 / p_OC.norm()) * h)).norm(), 0.0, 1e-12);
  EXPECT_NEAR(start.psi, X_WO.theta() + std::atan2(h.y(), h.x()), 1e-12);
  // the goal contact: t = ẑ × n for n = +x is +y
  const Eigen::Vector2d p_end = p_OC + rho * (20.0 * kDeg) * Eigen::Vector2d(0.0, 1.0);
  const Eigen::Vector2d h_end = -p_end.normalized();
  EXPECT_NEAR((plan.p_OP0 - (c2 / p_end.norm()) * h_end).norm(), 0.0, 1e-12);
  const PathPose end = plan.path.At(plan.path.length_m());
  EXPECT_NEAR((end.p - X_WG * plan.p_OP0).norm(), 0.0, 1e-7);
  EXPECT_NEAR(std::remainder(end.psi - (X_WG.theta() + std::atan2(h_end.y(), h_end.x())), 2.0 * std::numbers::pi),
              0.0, 1e-7);
  // the last lead-in is straight, and the radius is the share of the larger one-sided capacity
  EXPECT_EQ(plan.path.segment(plan.path.size() - 1).turn, 0);
  EXPECT_NEAR(plan.path.segment(plan.path.size() - 1).length_m, 0.04, 1e-12);
  const double kappa = 0.5 * std::max(controller.CurvatureCapacity(p_OC, 1), controller.CurvatureCapacity(p_OC, -1));
  EXPECT_NEAR(plan.path.radius_m(), 1.0 / kappa, 1e-12);
  // no turn to the goal: the end contact is the contact now
  const PushPlan straight = controller.PlanPath(X_WO, p_OC, Pose2(1.0, -0.2, 0.3), rho, 0.5, 0.04);
  EXPECT_NEAR((straight.p_OP0 - (c2 / p_OC.norm()) * h).norm(), 0.0, 1e-12);
}

// A goal straight ahead of a face, along its normal through O: the chosen point is that face's centre, and its
// plan is a straight line as long as the distance; a goal across the box picks the face that faces it.
TEST(ChoosePushingPoint, PicksTheFaceThatFacesTheGoalAndItsCentre) {
  const models::BoxModel model = Catalog("coffee");  // 0.062 × 0.093: faces of two lengths
  const PushController controller(model);
  const Pose2 X_WO(0.8, -0.2, 0.0);
  PushPlan plan;
  const PushingPoint ahead = controller.ChoosePushingPoint(X_WO, Pose2(1.1, -0.2, 0.0), 0.01, &plan);
  EXPECT_NEAR(ahead.p_OC.x(), -0.031, 1e-9);  // the −x face, pushed towards +x
  EXPECT_NEAR(ahead.p_OC.y(), 0.0, 1e-9);
  ASSERT_TRUE(plan.valid);
  EXPECT_NEAR(plan.path.length_m(), 0.3, 1e-9);
  EXPECT_NEAR(plan.turning_rad, 0.0, 1e-9);
  const PushingPoint left = controller.ChoosePushingPoint(X_WO, Pose2(0.8, 0.1, 0.0), 0.01);
  EXPECT_NEAR(left.p_OC.y(), -0.0465, 1e-9);  // the −y face, pushed towards +y
  EXPECT_NEAR(left.n_in_O.y(), 1.0, 1e-12);
}

// On a thin box the line from an off-centre contact through O leans fast (the cereal box's long face is 26 mm in front
// of O: 15 mm off the centre leans 30°, the whole cone); the task re-places the finger off a contact leaning more than
// 0.85 of the cone at the touch, so the choice offers none beyond max_contact_lean_share of it. Seen: bench trial 92
// (cereal, own-model world) chose the contact 15 mm off, was re-placed to the centre at the touch and pushed its
// plan from there, saturated the whole way and 165 mm off.
TEST(ChoosePushingPoint, OffersNoContactTheTaskWouldReplaceAtTheTouch) {
  const models::BoxModel model = Catalog("cereal");
  const auto lean_of = [](const PushingPoint& pp) { return PushLineLean(pp.p_OC, pp.n_in_O); };
  // 15 mm off the centre of the cereal box's long face, 26 mm in front of O: atan(15/26) = 30°
  EXPECT_NEAR(PushLineLean(Eigen::Vector2d(-0.026, 0.015), Eigen::Vector2d(1.0, 0.0)), std::atan2(0.015, 0.026), 1e-12);
  PushControllerParams anything;
  anything.max_contact_lean_share = 1.0;
  const PushController unlimited(model, anything);
  const PushController controller(model);
  const double replaced = PushTaskParams{}.replace_push_angle_share * controller.ConeHalfAngle();
  sim::Rng rng(7);
  int wide = 0, off_centre = 0;
  for (int i = 0; i < 60; ++i) {
    const sim::BenchPush push = sim::DrawBenchPush(rng);  // the control bench's random goals
    if (lean_of(unlimited.ChoosePushingPoint(push.start, push.goal, 0.01)) > 0.8 * controller.ConeHalfAngle()) ++wide;
    PushPlan plan;
    const PushingPoint kept = controller.ChoosePushingPoint(push.start, push.goal, 0.01, &plan);
    EXPECT_LE(lean_of(kept), 0.75 * controller.ConeHalfAngle() + 1e-12) << "goal " << i;
    EXPECT_LT(lean_of(kept), replaced);
    if (std::abs(lean_of(kept)) > 0.1) ++off_centre;
    EXPECT_TRUE(plan.valid);
  }
  EXPECT_GE(wide, 5);        // without the limit the choice leans near the cone's edge for some goals …
  EXPECT_GE(off_centre, 5);  // … and with it, off-centre contacts are still chosen where they serve
}

// A push in the own-model world with noiseless sensors (the camera's latency and calibration error as given by the
// caller), the finger 8 cm behind the pushing point pp.
sim::Scenario NoiselessPush(const models::BoxParams& truth, const Pose2& start, const PushingPoint& pp) {
  sim::Scenario s;
  s.object = truth;
  s.truth = sim::TruthKind::kEllipsoid;
  s.initial_pose = start;
  s.camera.xy_std_m = 0.0;
  s.camera.yaw_std_rad = 0.0;
  s.camera.drop_probability = 0.0;
  s.camera.outlier_probability = 0.0;
  s.finger_sensor.position_std_m = 0.0;
  s.finger_sensor.velocity_std_mps = 0.0;
  s.finger_height_m = 0.05;
  s.duration_s = 40.0;
  s.finger_start_W = start * (pp.p_OC - pp.n_in_O * 0.08);
  return s;
}

// The camera's calibration error is a rigid transform (translation and rotation of its frame); touches measure it
// as the object moves and turns. A push with the default camera error and ideal noise: the tracker ends with the
// rotation within 0.15° and the translation within 1.5 mm of the truth, where the prior was 0 ± 0.5° and ± 5 mm.
TEST(PoseTracker, LearnsTheCameraRotationAndTranslationByTouch) {
  const models::BoxParams truth = *models::FindCatalogObject("ice-tea");
  const models::BoxModel believed(truth);
  const Pose2 start(0.96, -0.28, 0.0), goal(0.7, -0.12, 0.0);
  const PushController controller(believed);
  sim::Scenario s = NoiselessPush(truth, start, controller.ChoosePushingPoint(start, goal, 0.01));
  s.seed = 5;
  s.camera.calibration_offset = Pose2(0.0015, -0.001, 0.3 * kDeg);
  sim::World world(s);
  PushTask task(believed, goal);
  sim::Readings rd;
  while (!task.done() && !world.done()) rd = world.Step(task.Update(world.time(), rd.force, rd.finger, rd.camera));
  ASSERT_TRUE(task.done());
  EXPECT_LT((world.truth().X_WO.translation() - goal.translation()).norm(), 0.002) << task.end_reason();
  EXPECT_NEAR(task.tracker().camera_yaw_bias_rad(), 0.3 * kDeg, 0.15 * kDeg) << task.tracker().camera_yaw_bias_rad() / kDeg;
  // the camera reads p + t + φ ẑ × p: the simulator's offset X_ŴW maps W to the camera frame
  const Pose2& cal = s.camera.calibration_offset;
  EXPECT_NEAR((task.tracker().camera_bias() - cal.translation()).norm(), 0.0, 0.0015)
      << task.tracker().camera_bias().transpose();
}

// The planned-path guidance drives a whole push: ideal sensors, the own-model world, a goal 30 cm away and 20° turned
// whose plan is an S (RSL, 0.9 rad of turning, within half the cone's capacity): the law tracks the plan (on_path)
// and ends within the success bounds in position and yaw.
TEST(PlannedPathGuidance, TracksThePlanToTheGoal) {
  const models::BoxParams truth = *models::FindCatalogObject("ice-tea");
  const models::BoxModel believed(truth);
  const Pose2 start(0.9, -0.3, 0.0), goal(0.6, -0.25, 20.0 * kDeg);
  PushTaskParams params;
  params.controller.guidance = Guidance::kPlannedPath;
  const PushController controller(believed, params.controller);
  sim::Scenario s = NoiselessPush(truth, start, controller.ChoosePushingPoint(start, goal, params.finger_radius_m));
  s.camera.latency_s = 0.0;
  s.camera.calibration_offset = Pose2();
  sim::World world(s);
  PushTask task(believed, goal, params);
  sim::Readings rd;
  int on_path = 0, pushing = 0;
  while (!task.done() && !world.done()) {
    rd = world.Step(task.Update(world.time(), rd.force, rd.finger, rd.camera));
    if (task.phase() == TaskPhase::kPush && task.last_command().status == PushStatus::kPushing) {
      ++pushing;
      on_path += task.last_command().on_path ? 1 : 0;
    }
  }
  ASSERT_TRUE(task.done());
  ASSERT_TRUE(task.plan().valid);
  EXPECT_GT(task.plan().turning_rad, 0.2);  // not a straight line: the plan turns
  EXPECT_GT(on_path, 0.9 * pushing);
  const Pose2& X = world.truth().X_WO;
  EXPECT_LT((X.translation() - goal.translation()).norm(), 0.005) << task.end_reason();
  EXPECT_LT(std::abs(std::remainder(X.theta() - goal.theta(), 2.0 * std::numbers::pi)), 2.0 * kDeg);
}

}  // namespace
}  // namespace oms::control
