#include "oms/prediction/pose_filter.h"

#include <cmath>

#include <gtest/gtest.h>

#include "oms/models/object_catalog.h"
#include "oms/prediction/push_predictor.h"
#include "oms/sim/controlled_push.h"
#include "oms/sim/random.h"
#include "allocation_counter.h"  // replaces operator new: count heap allocations
#include "test_util.h"

namespace oms::prediction {
namespace {

constexpr double kDeg = 0.017453292519943295;

models::BoxModel IceTea() { return models::BoxModel(models::ResolveObject("ice-tea")); }

sim::CameraReading Frame(double stamp_s, const geometry::Pose2& X_WO, double latency_s = 0.0, std::uint64_t k = 0) {
  sim::CameraReading f;
  f.stamp_s = stamp_s;
  f.arrival_s = stamp_s + latency_s;
  f.sequence = k;
  f.X_WO = X_WO;
  return f;
}

// A finger on face −x of an object at X_WO, pushing along +x of O at `speed` through the centre: the model's push is
// a pure translation (the line of the push passes through the centre of pressure).
FingerInput CentralPush(const models::BoxModel& model, const geometry::Pose2& X_WO, double t_s, double speed,
                        double radius_m) {
  FingerInput in;
  in.t_s = t_s;
  const double half = 0.5 * model.params().dimensions_m.x();
  in.p_WF = X_WO * Eigen::Vector2d(-half - radius_m, 0.0);
  in.v_WF = X_WO.RotateToParent(Eigen::Vector2d(speed, 0.0));
  in.f_W = X_WO.RotateToParent(Eigen::Vector2d(model.sliding().f_max(), 0.0));
  in.radius_m = radius_m;
  in.touching = true;
  return in;
}

TEST(PoseFilter, ARestingObjectSeenByANoisyCameraIsEstimatedConsistently) {
  const models::BoxModel model = IceTea();
  PoseFilterParams params;
  PoseFilter filter(model, params);
  const geometry::Pose2 X_true(0.8, -0.2, 0.3);
  sim::Rng rng(7, 1);
  double nis_sum = 0.0;
  int frames = 0;
  for (int k = 0; k < 3000; ++k) {
    const double t = k / 15.0;
    FingerInput idle;
    idle.t_s = t;
    idle.p_WF = Eigen::Vector2d(0.5, 0.5);  // far away, not touching
    filter.Propagate(idle);
    const geometry::Pose2 z(X_true.x() + params.camera_xy_std_m * rng.Normal(0.0, 1.0),
                            X_true.y() + params.camera_xy_std_m * rng.Normal(0.0, 1.0),
                            X_true.theta() + params.camera_yaw_std_rad * rng.Normal(0.0, 1.0));
    const CameraInnovation inn = filter.OnCamera(Frame(t, z, 0.0, k));
    if (inn.valid) {
      nis_sum += inn.nis;
      ++frames;
    }
  }
  // the normalized innovation squared of a consistent filter averages the measurement's dimension
  EXPECT_NEAR(nis_sum / frames, 3.0, 0.2);
  // thousands of frames average the noise away from what the camera can tell: the pose seen through the estimated
  // calibration (the camera alone cannot split the two) is far better than one frame's 1 mm / 0.5°
  const Eigen::Vector2d p = filter.estimate().translation();
  const Eigen::Vector2d seen = p + filter.camera_bias() + filter.camera_yaw_bias_rad() * Eigen::Vector2d(-p.y(), p.x());
  EXPECT_LT((seen - X_true.translation()).norm(), 1e-4);
  EXPECT_LT(std::abs(geometry::WrapAngle(filter.estimate().theta() + filter.camera_yaw_bias_rad() - X_true.theta())),
            0.05 * kDeg);
  // and the pose itself lies within its reported uncertainty
  const Eigen::Matrix3d P = filter.pose_covariance();
  EXPECT_LT(std::abs(p.x() - X_true.x()), 3.0 * std::sqrt(P(0, 0)));
  EXPECT_LT(std::abs(p.y() - X_true.y()), 3.0 * std::sqrt(P(1, 1)));
}

TEST(PoseFilter, TheTouchLocatesTheFaceAlongItsNormal) {
  // the camera's first frame is 3 mm off along the pushed face's normal; the finger rests against the face (no
  // motion into it): every touch update pulls the estimate toward the pose that puts the face one radius from the
  // finger centre
  const models::BoxModel model = IceTea();
  PoseFilterParams params;
  params.face_offset_prior_std_m = 1e-4;  // the size is known: the gap measures the pose
  PoseFilter filter(model, params);
  const geometry::Pose2 X_true(0.8, -0.2, 0.0);
  filter.OnCamera(Frame(0.0, geometry::Pose2(0.803, -0.2, 0.0)));
  FingerInput in = CentralPush(model, X_true, 0.0, 0.0, 0.01);
  in.v_WF.setZero();
  for (int k = 1; k <= 200; ++k) {
    in.t_s = 0.01 * k;
    filter.Propagate(in);
  }
  EXPECT_NEAR(filter.estimate().x(), X_true.x(), 2e-4);
  // along the face the touch says nothing directly; y moves only through its prior correlation with x (both share the
  // camera's rotation error) and stays within its uncertainty
  EXPECT_LT(std::abs(filter.estimate().y() - X_true.y()), 3.0 * std::sqrt(filter.pose_covariance()(1, 1)));
  // the camera's calibration estimate took the 3 mm the frame read too far
  const Eigen::Vector2d p = filter.estimate().translation();
  EXPECT_NEAR(filter.camera_bias().x() - filter.camera_yaw_bias_rad() * p.y(), 0.003, 3e-4);
}

TEST(PoseFilter, TouchJacobianMatchesFiniteDifferences) {
  // the finger centre's signed distance from face −x of the ice tea, off centre, at a turned pose
  const models::BoxModel model = IceTea();
  const Eigen::Vector3d pose(0.8, -0.2, 0.35);
  const geometry::Pose2 X(pose.x(), pose.y(), pose.z());
  const Eigen::Vector2d p_WF = X * Eigen::Vector2d(-0.5 * model.params().dimensions_m.x() - 0.01, 0.02);
  const auto sd = [&](const Eigen::Vector3d& q) {
    const geometry::Pose2 Xq(q.x(), q.y(), q.z());
    const geometry::BoundaryPoint b = model.support_O().NearestBoundaryPoint(Xq.TransformToChild(p_WF));
    return b.inside ? -b.distance : b.distance;
  };
  const geometry::BoundaryPoint bp = model.support_O().NearestBoundaryPoint(X.TransformToChild(p_WF));
  ASSERT_GT(bp.edge_param, 0.1);
  ASSERT_LT(bp.edge_param, 0.9);
  const auto H = TouchJacobian(X.RotateToParent(bp.normal), pose, p_WF);
  constexpr double kH = 1e-6;
  for (int i = 0; i < 3; ++i) {
    Eigen::Vector3d plus = pose, minus = pose;
    plus(i) += kH;
    minus(i) -= kH;
    EXPECT_NEAR(H(i), (sd(plus) - sd(minus)) / (2.0 * kH), 1e-6) << i;
  }
  EXPECT_EQ(H(6), -1.0);
  EXPECT_EQ(H.segment<3>(3).norm(), 0.0);
}

TEST(PoseFilter, PredictsTheModelsMotionBetweenFrames) {
  const models::BoxModel model = IceTea();
  PoseFilter filter(model);
  const geometry::Pose2 X0(0.8, -0.2, 0.4);
  filter.OnCamera(Frame(0.0, X0));
  const double speed = 0.05;
  for (int k = 1; k <= 100; ++k) {
    const double t = 0.01 * k;
    const geometry::Pose2 X_t = X0.Translated(X0.RotateToParent(Eigen::Vector2d(speed * t, 0.0)));
    filter.Propagate(CentralPush(model, X_t, t, speed, 0.01));
  }
  EXPECT_TRUE(filter.pushing());
  // 1 s of pushing through the centre without a frame: 50 mm straight along the push
  const geometry::Pose2 X1 = X0.Translated(X0.RotateToParent(Eigen::Vector2d(speed * 1.0, 0.0)));
  EXPECT_NEAR((filter.estimate().translation() - X1.translation()).norm(), 0.0, 2e-4);
  EXPECT_NEAR(geometry::WrapAngle(filter.estimate().theta() - X0.theta()), 0.0, 1e-3);
  // the uncertainty grew with the motion (the model is only believed to ±20 %)
  EXPECT_GT(filter.pose_covariance().trace(), PoseFilter(model).pose_covariance().trace());
}

// mean position error of a filter tracking an object pushed at 5 cm/s and seen by a camera with 50 ms latency,
// frames stamped with `stamp_offset_s` added (0: the true capture time)
double LatencyTrackingError(double stamp_offset_s) {
  const models::BoxModel model = IceTea();
  PoseFilter filter(model);
  const geometry::Pose2 X0(0.8, -0.2, 0.0);
  const double speed = 0.05, latency = 0.05;
  double err_sum = 0.0;
  int n = 0;
  int next_frame = 0;
  // a camera noisier than the filter believes is not the point here: small noise, exact model
  for (int k = 0; k <= 300; ++k) {
    const double t = 0.01 * k;
    const auto pose_at = [&](double time) {
      return X0.Translated(Eigen::Vector2d(speed * std::max(0.0, time), 0.0));
    };
    if (k > 0) filter.Propagate(CentralPush(model, pose_at(t), t, speed, 0.01));
    // frames captured at j/15 arrive latency later
    while (next_frame / 15.0 + latency <= t + 1e-9) {
      const double stamp = next_frame / 15.0;
      filter.OnCamera(Frame(stamp + stamp_offset_s, pose_at(stamp), latency, static_cast<std::uint64_t>(next_frame)));
      ++next_frame;
    }
    if (t > 1.0) {
      err_sum += (filter.estimate().translation() - pose_at(t).translation()).norm();
      ++n;
    }
  }
  return err_sum / n;
}

TEST(PoseFilter, CompensatesTheCamerasLatency) {
  // the same frames, honestly stamped with their capture time vs. taken as if they described their arrival
  const double compensated = LatencyTrackingError(0.0);
  const double naive = LatencyTrackingError(0.05);
  EXPECT_LT(compensated, 1e-4);
  EXPECT_GT(naive, 5.0 * compensated);
}

TEST(PoseFilter, GatesAnOutlierAndReseedsOnAJump) {
  const models::BoxModel model = IceTea();
  PoseFilter filter(model);
  const geometry::Pose2 X(0.8, -0.2, 0.0);
  double t = 0.0;
  std::uint64_t k = 0;
  const auto frame = [&](const geometry::Pose2& pose) {
    t += 1.0 / 15.0;
    FingerInput idle;
    idle.t_s = t;
    filter.Propagate(idle);
    return filter.OnCamera(Frame(t, pose, 0.0, k++));
  };
  for (int i = 0; i < 20; ++i) frame(X);
  // one frame 5 cm off: held back, the estimate does not move
  const CameraInnovation outlier = frame(X.Translated(Eigen::Vector2d(0.05, 0.0)));
  EXPECT_TRUE(outlier.valid);
  EXPECT_FALSE(outlier.applied);
  EXPECT_NEAR(filter.estimate().x(), X.x(), 1e-4);
  frame(X);
  EXPECT_EQ(filter.frames_gated(), 1);
  EXPECT_EQ(filter.reseeds(), 0);
  // the object really jumped 3 cm: two frames in a row agree, the filter re-seeds there
  const geometry::Pose2 moved = X.Translated(Eigen::Vector2d(0.0, 0.03));
  EXPECT_FALSE(frame(moved).applied);
  const CameraInnovation second = frame(moved);
  EXPECT_TRUE(second.reseeded);
  EXPECT_EQ(filter.reseeds(), 1);
  EXPECT_NEAR(filter.estimate().y(), moved.y(), 1e-3);
}

// An off-centre sticking push of an object whose c is 15 % larger than believed: the truth turns more slowly than the
// believed model says (the same kinematics with m_max × 1.15, so the error is a parameter error and nothing else).
// Returns the filter's ε_c at the end and its std, and the RMS yaw error over the last 2 s.
struct LearnedC {
  double eps_c = 0.0, std_c = 0.0, rms_yaw_rad = 0.0;
};
LearnedC PushWithWrongC(double c_scale, bool estimate_parameters) {
  const models::BoxModel model = IceTea();
  const mechanics::PlanarSlidingModel truth_sliding(model.sliding().f_max(), model.sliding().m_max() * c_scale);
  PoseFilterParams params;
  params.estimate_parameters = estimate_parameters;
  PoseFilter filter(model, params);
  sim::Rng rng(11, 2);
  geometry::Pose2 X(0.8, -0.2, 0.0);
  const double radius = 0.01, speed = 0.04, half = 0.5 * model.params().dimensions_m.x();
  const double lateral = 0.35 * model.params().dimensions_m.y();  // 0.35 of the face off centre
  filter.OnCamera(Frame(0.0, X));
  double sum_sq = 0.0;
  int n = 0;
  for (int k = 1; k <= 800; ++k) {  // 8 s at 100 Hz, camera frames at 1/7 of the steps (≈ 14 fps), no latency
    const double t = 0.01 * k;
    FingerInput in;
    in.t_s = t;
    in.p_WF = X * Eigen::Vector2d(-half - radius, lateral);
    in.v_WF = X.RotateToParent(Eigen::Vector2d(speed, 0.0));
    in.radius_m = radius;
    in.touching = true;
    Eigen::Vector3d V;
    if (!PredictPushTwist(model.support_O(), truth_sliding, 10.0, PredictionInput::kFingerVelocity,
                          params.pushing_test(), X, 0.0, in, V)) {
      ADD_FAILURE() << "the finger does not push at t = " << t;
      return {};
    }
    X = X.Integrate(geometry::Twist2(V), 0.01);
    in.p_WF = X * Eigen::Vector2d(-half - radius, lateral);  // the finger sticks: it stays on the same point
    filter.Propagate(in);
    if (k % 7 == 0) {
      const geometry::Pose2 z(X.x() + params.camera_xy_std_m * rng.Normal(0.0, 1.0),
                              X.y() + params.camera_xy_std_m * rng.Normal(0.0, 1.0),
                              X.theta() + params.camera_yaw_std_rad * rng.Normal(0.0, 1.0));
      filter.OnCamera(Frame(t, z, 0.0, static_cast<std::uint64_t>(k)));
    }
    if (t > 6.0) {
      sum_sq += std::pow(geometry::WrapAngle(filter.estimate().theta() - X.theta()), 2);
      ++n;
    }
  }
  return {filter.parameter_errors()(0), std::sqrt(filter.covariance()(7, 7)), std::sqrt(sum_sq / n)};
}

TEST(PoseFilter, LearnsAWrongCharacteristicLengthWhilePushing) {
  const LearnedC wrong = PushWithWrongC(1.15, true);
  const LearnedC right = PushWithWrongC(1.0, true);
  const LearnedC not_estimated = PushWithWrongC(1.15, false);
  // the prior says ±20 % uniform (std 0.115); eight seconds of an off-centre push tell the truth's +15 % (to ±0.05)
  EXPECT_NEAR(wrong.eps_c, 0.15, 0.04);
  EXPECT_LT(wrong.std_c, 0.06);
  EXPECT_NEAR(right.eps_c, 0.0, 0.04);
  // and knowing it, the filter tracks the yaw better than one that re-pays the parameter error on every step
  // (measured: 0.30° vs 0.36° RMS over the last 2 s)
  EXPECT_LT(wrong.rms_yaw_rad, 0.9 * not_estimated.rms_yaw_rad);
  EXPECT_NEAR(not_estimated.eps_c, 0.0, 1e-12);  // not a state: stays zero
}

TEST(PoseFilter, StepsAndFramesAllocateNothing) {
  const models::BoxModel model = IceTea();
  PoseFilter filter(model);
  const geometry::Pose2 X0(0.8, -0.2, 0.4);
  filter.OnCamera(Frame(0.0, X0));
  const long before = testing::AllocationCount();
  for (int k = 1; k <= 200; ++k) {
    const double t = 0.01 * k;
    const geometry::Pose2 X_t = X0.Translated(X0.RotateToParent(Eigen::Vector2d(0.05 * t, 0.0)));
    filter.Propagate(CentralPush(model, X_t, t, 0.05, 0.01));
    if (k % 7 == 0) filter.OnCamera(Frame(t - 0.05, X0.Translated(X0.RotateToParent(Eigen::Vector2d(0.05 * (t - 0.05), 0.0)))));
  }
  EXPECT_EQ(testing::AllocationCount() - before, 0);
  EXPECT_TRUE(filter.pushing());
  EXPECT_GT(filter.frames_applied(), 20);
}

TEST(PoseFilter, RejectsBadInputWithAClearMessage) {
  const models::BoxModel model = IceTea();
  PoseFilter filter(model);
  filter.OnCamera(Frame(0.0, geometry::Pose2(0.8, -0.2, 0.0)));
  FingerInput in;
  in.t_s = 0.01;
  in.p_WF = Eigen::Vector2d(std::nan(""), 0.0);
  EXPECT_NE(testing::ThrownMessage([&] { filter.Propagate(in); }).find("not finite"), std::string::npos);
  // a NaN frame is not compared and changes nothing
  const CameraInnovation inn = filter.OnCamera(Frame(0.0, geometry::Pose2(std::nan(""), 0.0, 0.0)));
  EXPECT_FALSE(inn.valid);
  EXPECT_NEAR(filter.estimate().x(), 0.8, 1e-12);
  PoseFilterParams bad;
  bad.camera_xy_std_m = -1.0;
  EXPECT_NE(testing::ThrownMessage([&] { PoseFilter f(model, bad); }).find("camera_xy_std_m"), std::string::npos);
  bad = PoseFilterParams{};
  bad.frames_to_reseed = 0;
  EXPECT_NE(testing::ThrownMessage([&] { PoseFilter f(model, bad); }).find("frames_to_reseed"), std::string::npos);
}

TEST(PoseFilter, FusedEstimateBeatsBelievingTheCameraInASimulatedPush) {
  // a whole push in the exact world (integrated limit surface, off-centre mass, other friction than believed) with
  // the simulator's default camera: the filter runs alongside the controller, against the thesis' predictor
  sim::ControlledPushRequest q;
  q.truth = models::ResolveObject("ice-tea");
  q.believed = sim::PerturbParams(q.truth, 0.2, 11);
  q.believed_uncertainty = 0.2;
  q.start = geometry::Pose2(0.9, -0.35, 0.2);
  q.goal = geometry::Pose2(0.7, -0.15, 0.5);
  q.world = sim::TruthKind::kExact;
  q.seed = 11;
  q.check_feasibility = false;
  const models::BoxModel believed(q.believed);
  PoseFilter filter(believed);
  CameraPredictor baseline(believed);
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  double sq_filter = 0.0, sq_baseline = 0.0;
  int n = 0;
  q.observer = [&](const sim::World& world, const sim::Readings& r, const control::PushTask& task) {
    if (r.force) f = r.force->f_W - task.force_tare_N();
    if (r.camera) {
      filter.OnCamera(*r.camera);
      baseline.OnCamera(*r.camera);
    }
    if (!r.finger) return;
    const FingerInput in = MakeFingerInput(*r.finger, f, q.task.finger_radius_m, task.touching());
    filter.Propagate(in);
    baseline.Propagate(in);
    if (task.phase() == control::TaskPhase::kPush) {
      const Eigen::Vector2d p = world.truth().X_WO.translation();
      sq_filter += (filter.estimate().translation() - p).squaredNorm();
      sq_baseline += (baseline.estimate().translation() - p).squaredNorm();
      ++n;
    }
  };
  const sim::ControlledPushResult res = sim::RunControlledPush(q);
  ASSERT_GT(n, 500);
  const double rms_filter = std::sqrt(sq_filter / n), rms_baseline = std::sqrt(sq_baseline / n);
  EXPECT_LT(rms_filter, 0.7 * rms_baseline) << rms_filter << " vs " << rms_baseline;
  EXPECT_LT(rms_filter, 3e-3);
  EXPECT_GT(filter.frames_applied(), 100);
  (void)res;
}

}  // namespace
}  // namespace oms::prediction
