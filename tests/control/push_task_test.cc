#include "oms/control/push_task.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "oms/models/object_catalog.h"
#include "oms/sim/random.h"

namespace oms::control {
namespace {

// The finger starts on the side of the object opposite the pre-contact point: the straight way there crosses the
// object. Kinematic check (the finger follows its command exactly, a still object seen by a perfect camera): the
// finger goes round the believed outline, never closer than its radius, and reaches the pre-contact point.
TEST(PushTask, GoesAroundTheObjectToAPreContactPointOnTheFarSide) {
  const models::BoxModel model(models::ResolveObject("ice-tea"));
  const geometry::Pose2 X_WO(0.8, 0.0, 0.3);
  // pushing toward −x of W: the pushing point lies on the face that looks to +x
  const geometry::Pose2 X_WG(0.5, 0.0, 0.3);
  PushTaskParams params;
  PushTask task(model, X_WG, params);
  Eigen::Vector2d p_WF = X_WO * Eigen::Vector2d(-0.12, 0.0);  // behind the face that looks to −x
  const double dt = 0.01;
  double min_gap_m = 1.0;
  bool reached_approach = false;
  double path_m = 0.0;
  for (int k = 0; k < 3000 && !reached_approach; ++k) {  // 30 s
    const double t = k * dt;
    sim::FingerReading finger;
    finger.stamp_s = t;
    finger.sequence = static_cast<std::uint64_t>(k);  // a fresh reading: its sequence advances
    finger.p_WF = Eigen::Vector3d(p_WF.x(), p_WF.y(), 0.02);
    sim::ForceReading force;
    force.stamp_s = t;
    std::optional<sim::CameraReading> camera;
    if (k % 7 == 0) {
      camera = sim::CameraReading{t, t, static_cast<std::uint64_t>(k / 7), X_WO};
    }
    const Eigen::Vector3d command = task.Update(t, force, finger, camera);
    if (task.phase() == TaskPhase::kApproach) {
      reached_approach = true;
      break;
    }
    p_WF += command.head<2>() * dt;
    path_m += command.head<2>().norm() * dt;
    const geometry::BoundaryPoint bp = model.support_O().NearestBoundaryPoint(X_WO.TransformToChild(p_WF));
    min_gap_m = std::min(min_gap_m, bp.inside ? -bp.distance : bp.distance);
  }
  ASSERT_TRUE(reached_approach);
  // it never touched the object (the finger radius is 10 mm)
  EXPECT_GT(min_gap_m, params.finger_radius_m + 0.5 * params.standoff_m - 1e-3);
  // and arrived at the pre-contact point, on the face that looks to +x
  ASSERT_TRUE(task.pushing_point().has_value());
  const PushingPoint& pp = *task.pushing_point();
  const Eigen::Vector2d target = X_WO * (pp.p_OC - pp.n_in_O * (params.finger_radius_m + params.standoff_m));
  EXPECT_LT((p_WF - target).norm(), 2e-3);
  EXPECT_GT(X_WO.RotateToParent(-pp.n_in_O).x(), 0.5);
  // round the object, not through it: longer than the straight line, shorter than twice round the outline
  const double straight = (target - X_WO * Eigen::Vector2d(-0.12, 0.0)).norm();
  EXPECT_GT(path_m, straight + 0.01);
  EXPECT_LT(path_m, 2.0 * straight + 0.3);
}

}  // namespace
}  // namespace oms::control

namespace oms::control {
namespace {

// A push that has lost the object: once the finger touches, the object (seen by a perfect camera, the finger riding
// on its face) slides away from the goal whatever the law commands. The task stops with "leaving" when the object is
// leaving_margin_m farther than its closest approach — not before, and not pushing it on across the table.
TEST(PushTask, StopsWhenTheObjectIsLeavingTheGoal) {
  const models::BoxModel model(models::ResolveObject("ice-tea"));
  geometry::Pose2 X_WO(0.8, 0.0, 0.0);
  const geometry::Pose2 X_WG(0.6, 0.0, 0.0);  // 0.2 m to −x
  PushTaskParams params;
  // the camera-only estimate believes every frame: the scripted motion, which no push could cause, is not gated
  params.estimator = PoseEstimator::kCamera;
  // the scripted force is noise-free: it repeats exactly, which the task would take for a frozen sensor
  params.frozen_force_readings = 0;
  PushTask task(model, X_WG, params);
  const double dt = 0.01, half = 0.5 * model.params().dimensions_m.x();
  Eigen::Vector2d p_WF = X_WO * Eigen::Vector2d(0.12, 0.0);  // behind the +x face, as the scenario places it
  double closest_m = 1.0, distance_m = 1.0;
  bool touching = false;
  int k = 0;
  for (; k < 6000 && !task.done(); ++k) {  // 60 s
    const double t = k * dt;
    if (touching && task.phase() == TaskPhase::kPush) {
      // the object slides away from the goal at 5 cm/s and the finger stays on its +x face
      X_WO = geometry::Pose2(X_WO.x() + 0.05 * dt, X_WO.y(), X_WO.theta());
      p_WF = X_WO * Eigen::Vector2d(half + params.finger_radius_m, 0.0);
    }
    sim::FingerReading finger;
    finger.stamp_s = t;
    finger.sequence = static_cast<std::uint64_t>(k);  // a fresh reading: its sequence advances
    finger.p_WF = Eigen::Vector3d(p_WF.x(), p_WF.y(), 0.02);
    sim::ForceReading force;
    force.stamp_s = t;
    force.sequence = static_cast<std::uint64_t>(k);
    const geometry::BoundaryPoint bp = model.support_O().NearestBoundaryPoint(X_WO.TransformToChild(p_WF));
    touching = !bp.inside && bp.distance <= params.finger_radius_m + 1e-4;
    if (touching) force.f_W = Eigen::Vector3d(-1.0, 0.0, 0.0);
    std::optional<sim::CameraReading> camera;
    if (k % 7 == 0) camera = sim::CameraReading{t, t, static_cast<std::uint64_t>(k / 7), X_WO};
    const Eigen::Vector3d command = task.Update(t, force, finger, camera);
    if (task.phase() == TaskPhase::kPush) {
      distance_m = (X_WO.translation() - X_WG.translation()).norm();
      closest_m = std::min(closest_m, distance_m);
    } else if (!touching) {
      p_WF += command.head<2>() * dt;
    }
  }
  EXPECT_EQ(task.end_reason(), "leaving");
  // it stopped once the object was the margin farther than its closest approach (the plan's remaining length is
  // shorter than that), within 0.2 s of motion at 5 cm/s
  EXPECT_GT(distance_m - closest_m, params.leaving_margin_m - 0.002);
  EXPECT_LT(distance_m - closest_m, params.leaving_margin_m + 0.01);
  EXPECT_LT(k * dt, 20.0);
}

}  // namespace
}  // namespace oms::control

namespace oms::control {
namespace {

// A still object seen by a camera whose frames read X_ŴW · X_WO (noise-free): with the calibration measured, every
// estimator starts from the true pose; without it, from the miscalibrated one, ≈ 4 mm off here.
TEST(PushTask, CorrectsEveryFrameByTheMeasuredCameraCalibration) {
  const models::BoxModel model(models::ResolveObject("ice-tea"));
  const geometry::Pose2 X_WO(0.8, -0.3, 0.4), X_WG(0.5, -0.2, 0.4);
  const geometry::Pose2 X_hatW_W(0.0015, -0.001, 0.3 * 0.017453292519943295);
  const geometry::Pose2 Z = X_hatW_W * X_WO;  // what the camera reads
  for (const PoseEstimator estimator : {PoseEstimator::kFilter, PoseEstimator::kTracker, PoseEstimator::kCamera}) {
    for (const bool calibrated : {false, true}) {
      PushTaskParams params;
      params.estimator = estimator;
      if (calibrated) UseCameraCalibration(params, X_hatW_W, 5e-4, 0.05 * 0.017453292519943295);
      PushTask task(model, X_WG, params);
      sim::FingerReading finger;
      finger.p_WF = Eigen::Vector3d(0.6, -0.3, 0.02);
      sim::ForceReading force;
      task.Update(0.0, force, finger, sim::CameraReading{0.0, 0.0, 0, Z});
      ASSERT_TRUE(task.estimate_ready());
      const double error_m = (task.estimate().translation() - X_WO.translation()).norm();
      const double error_rad = std::abs(geometry::WrapAngle(task.estimate().theta() - X_WO.theta()));
      if (calibrated) {
        EXPECT_LT(error_m, 1e-9) << ToString(estimator);
        EXPECT_LT(error_rad, 1e-9) << ToString(estimator);
      } else {
        EXPECT_GT(error_m, 3e-3) << ToString(estimator);
        EXPECT_NEAR(error_rad, 0.3 * 0.017453292519943295, 1e-9) << ToString(estimator);
      }
    }
  }
}

TEST(PushTask, UseCameraCalibrationSetsThePriorsAndRejectsBadInput) {
  PushTaskParams params;
  UseCameraCalibration(params, geometry::Pose2(0.001, 0.002, 0.003), 4e-4, 1e-3);
  EXPECT_DOUBLE_EQ(params.camera_calibration.y(), 0.002);
  EXPECT_DOUBLE_EQ(params.filter.bias_prior_std_m, 4e-4);
  EXPECT_DOUBLE_EQ(params.filter.yaw_bias_prior_std_rad, 1e-3);
  EXPECT_DOUBLE_EQ(params.tracker.bias_prior_std_m, 4e-4);
  EXPECT_DOUBLE_EQ(params.tracker.yaw_bias_prior_std_rad, 1e-3);
  EXPECT_THROW(UseCameraCalibration(params, geometry::Pose2(std::nan(""), 0.0, 0.0), 4e-4, 1e-3),
               std::invalid_argument);
  EXPECT_THROW(UseCameraCalibration(params, geometry::Pose2(), 0.0, 1e-3), std::invalid_argument);
  EXPECT_THROW(UseCameraCalibration(params, geometry::Pose2(), 4e-4, std::nan("")), std::invalid_argument);
}

// A box that turns 1.5 times as fast as the model says, seen by a camera with the simulator's noise (σ 0.3°, 15
// fps, 50 ms latency): the estimate converges to 1.5; an outlier frame, a poke and a turn while not pushing do not
// move it; a gain beyond the clamp is clamped.
class TurnGainEstimatorTest : public ::testing::Test {
 protected:
  // runs `seconds` of 100 Hz steps from t0 with the model's rate `omega` while pushing, the true yaw turning
  // `gain` times as fast; camera frames every 1/15 s of the yaw 50 ms before, with noise
  double Run(TurnGainEstimator& e, double t0, double seconds, double omega, double gain, bool pushing = true) {
    double t = t0;
    for (int k = 0; k < static_cast<int>(std::round(seconds * 100.0)); ++k) {
      t = t0 + 0.01 * (k + 1);
      e.Propagate(t, omega, pushing);
      yaw_ += gain * omega * 0.01;
      history_[k % 16] = yaw_;
      if (k % 7 == 6) {  // ≈ 14.3 fps, the frame 5 steps (50 ms) old
        e.OnCamera(t - 0.05, history_[(k + 16 - 5) % 16] + rng_.Normal(0.0, kCameraStd));
      }
    }
    return t;
  }
  static constexpr double kCameraStd = 0.3 * 0.017453292519943295;
  double yaw_ = 0.3;
  double history_[16] = {};
  sim::Rng rng_{7};
};

TEST_F(TurnGainEstimatorTest, LearnsHowFastTheBoxReallyTurns) {
  TurnGainEstimator e;
  EXPECT_EQ(e.gain(), 1.0);
  for (double& h : history_) h = yaw_;
  double t = Run(e, 0.0, 4.0, 0.15, 1.5);  // 0.6 rad of model turn in 4 s
  EXPECT_NEAR(e.gain(), 1.5, 0.08);  // the prior and the forgetting pull it 0.02–0.04 towards 1; noise ±0.03
  EXPECT_GT(e.pairs(), 40);
  // a poke turns the box by 10° between two frames: that pair is gated out, and the gain stays
  yaw_ += 10.0 * 0.017453292519943295;
  t = Run(e, t, 1.0, 0.15, 1.5);
  EXPECT_NEAR(e.gain(), 1.5, 0.08);  // the prior and the forgetting pull it 0.02–0.04 towards 1; noise ±0.03
  EXPECT_GE(e.rejected(), 1);
  // the box turns 30° while the finger is off it: no pair spans it
  const int pairs = e.pairs();
  t = Run(e, t, 1.0, 0.0, 1.0, /*pushing=*/false);
  yaw_ += 30.0 * 0.017453292519943295;
  EXPECT_EQ(e.pairs(), pairs);
  t = Run(e, t, 1.0, 0.15, 1.5);
  EXPECT_NEAR(e.gain(), 1.5, 0.08);  // the prior and the forgetting pull it 0.02–0.04 towards 1; noise ±0.03
  // the box now turns as the model says: forgotten within a few memory time constants
  Run(e, t, 8.0, 0.15, 1.0);
  EXPECT_NEAR(e.gain(), 1.0, 0.05);
}

TEST_F(TurnGainEstimatorTest, ThePriorHoldsWithoutTurnAndTheClampHoldsBeyond) {
  TurnGainEstimator e;
  for (double& h : history_) h = yaw_;
  // pushing straight: nothing to learn from, the noise alone must not move the gain far from the prior 1
  double t = Run(e, 0.0, 5.0, 0.0, 1.0);
  EXPECT_NEAR(e.gain(), 1.0, 1e-12);
  t = Run(e, t, 5.0, 0.002, 1.0);  // 0.01 rad of model turn: 0.6°, twice the camera's noise
  EXPECT_NEAR(e.gain(), 1.0, 0.15);
  TurnGainEstimator::Params p;
  p.gate_rad = 1.0;  // a box that turns 5× as fast: learnt up to the clamp
  TurnGainEstimator fast(p);
  Run(fast, t, 4.0, 0.1, 5.0);
  EXPECT_EQ(fast.gain(), p.max_gain);
  p.min_gain = 1.2;
  EXPECT_THROW(TurnGainEstimator{p}, std::invalid_argument);
  p = TurnGainEstimator::Params{};
  p.memory_s = std::nan("");
  EXPECT_THROW(TurnGainEstimator{p}, std::invalid_argument);
  // NaN readings are ignored, not learnt from
  TurnGainEstimator nan_input;
  nan_input.Propagate(0.01, std::nan(""), true);
  nan_input.OnCamera(0.005, std::nan(""));
  EXPECT_EQ(nan_input.gain(), 1.0);
  EXPECT_EQ(nan_input.pairs(), 0);
}

// The nonholonomic point: a box pushed along h (∠h = 0.4 rad in O) whose point that moves along h only lies
// q_true × d_model ahead of O; camera frames of its pose every 1/15 s, 50 ms late, σ 0.5 mm and 0.3°.
class PointGainEstimatorTest : public ::testing::Test {
 protected:
  double Run(TurnGainEstimator& e, double t0, double seconds, double omega_model, double gain, double q_true) {
    double t = t0;
    for (int k = 0; k < static_cast<int>(std::round(seconds * 100.0)); ++k) {
      t = t0 + 0.01 * (k + 1);
      e.Propagate(t, omega_model, true, kDistance, kHAngle);
      const double omega = gain * omega_model;
      const double psi = X_.theta() + kHAngle;
      const Eigen::Vector2d h(std::cos(psi), std::sin(psi)), h_perp(-std::sin(psi), std::cos(psi));
      // O moves forward along h and sideways by −d ω (eq. 5.6: the point d ahead moves along h only)
      const Eigen::Vector2d v_O = kSpeed * h - q_true * kDistance * omega * h_perp;
      X_ = geometry::Pose2(X_.x() + 0.01 * v_O.x(), X_.y() + 0.01 * v_O.y(), X_.theta() + 0.01 * omega);
      history_[k % 16] = X_;
      if (k % 7 == 6) {
        const geometry::Pose2& old = history_[(k + 16 - 5) % 16];
        e.OnCamera(t - 0.05, geometry::Pose2(old.x() + rng_.Normal(0.0, 0.0005), old.y() + rng_.Normal(0.0, 0.0005),
                                             old.theta() + rng_.Normal(0.0, 0.3 * 0.017453292519943295)));
      }
    }
    return t;
  }
  void Start() {
    for (geometry::Pose2& h : history_) h = X_;
  }
  static constexpr double kDistance = 0.1, kHAngle = 0.4, kSpeed = 0.03;
  geometry::Pose2 X_{0.7, -0.2, 0.3};
  geometry::Pose2 history_[16];
  sim::Rng rng_{11};
};

TEST_F(PointGainEstimatorTest, LearnsWhereThePointThatMovesAlongThePushLineIs) {
  TurnGainEstimator e;
  Start();
  EXPECT_EQ(e.point_gain(), 1.0);
  // straight pushing teaches nothing: the prior holds exactly
  double t = Run(e, 0.0, 2.0, 0.0, 1.0, 0.5);
  EXPECT_EQ(e.point_gain(), 1.0);
  // turning: the point lies at 0.5 of the model's distance, and the box turns 1.4 times as fast as the model says
  t = Run(e, t, 4.0, 0.12, 1.4, 0.5);
  EXPECT_NEAR(e.point_gain(), 0.5, 0.05);
  EXPECT_NEAR(e.gain(), 1.4, 0.1);
  EXPECT_GT(e.point_pairs(), 40);
  // a poke shifts the box 10 mm sideways between two frames: the pairs across it are gated out, q̂ stays
  const int rejected = e.point_rejected();
  X_ = geometry::Pose2(X_.x() - 0.01 * std::sin(X_.theta()), X_.y() + 0.01 * std::cos(X_.theta()), X_.theta());
  t = Run(e, t, 1.5, 0.12, 1.4, 0.5);
  EXPECT_GT(e.point_rejected(), rejected);
  EXPECT_NEAR(e.point_gain(), 0.5, 0.05);
  // a poke that turns the box by 10° and shifts it sideways by just what that turn predicts (q̂ X): the lateral
  // gate cannot see it, the yaw gate drops the frame, and the pairing starts again after it — no pair for a lag
  const int gain_rejected = e.rejected(), pairs_before = e.point_pairs();
  const double jump = 10.0 * 0.017453292519943295, psi = X_.theta() + kHAngle;
  const double shift = -0.5 * kDistance * jump;  // q ΔX of the jump
  X_ = geometry::Pose2(X_.x() - shift * std::sin(psi), X_.y() + shift * std::cos(psi), X_.theta() + jump);
  t = Run(e, t, 0.5, 0.12, 1.4, 0.5);
  EXPECT_GT(e.rejected(), gain_rejected);
  EXPECT_EQ(e.point_pairs(), pairs_before);
  t = Run(e, t, 1.0, 0.12, 1.4, 0.5);
  EXPECT_GT(e.point_pairs(), pairs_before);
  EXPECT_NEAR(e.point_gain(), 0.5, 0.05);
  // now the model's point is right (and turning the other way): forgotten within a few memory time constants
  t = Run(e, t, 16.0, -0.1, 1.0, 1.0);
  EXPECT_NEAR(e.point_gain(), 1.0, 0.05);
  // beyond the clamp: the point 3 times as far ahead is learnt up to max_point_gain
  TurnGainEstimator::Params p;
  p.point_gate_m = 1.0;
  TurnGainEstimator far(p);
  Start();
  Run(far, t, 6.0, 0.12, 1.0, 3.0);
  EXPECT_EQ(far.point_gain(), p.max_point_gain);
  // bad parameters are refused; NaN poses are ignored
  p.point_lag_s = -1.0;
  EXPECT_THROW(TurnGainEstimator{p}, std::invalid_argument);
  TurnGainEstimator nan_input;
  nan_input.Propagate(0.01, 0.1, true, 0.1, 0.0);
  nan_input.Propagate(0.02, 0.1, true, std::nan(""), 0.0);
  nan_input.OnCamera(0.015, geometry::Pose2(std::nan(""), 0.0, 0.0));
  EXPECT_EQ(nan_input.point_gain(), 1.0);
  EXPECT_EQ(nan_input.point_pairs(), 0);
}

}  // namespace
}  // namespace oms::control
