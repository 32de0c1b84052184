// The push through the arm: the fingertip velocity executed by the LWR 4's velocity IK, the force from calibrated
// finger torque sensors, and a controlled push driven through both.
#include "oms/robot/arm_finger.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <new>
#include <numbers>
#include <numeric>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "oms/models/object_catalog.h"
#include "oms/robot/reach.h"
#include "oms/sim/controlled_push.h"
#include "oms/sim/random.h"

#include "allocation_counter.h"  // replaces operator new: count heap allocations

namespace oms::robot {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kTable_m = 0.85;

// a seeded point of the table region x 0.55–0.9, y −0.45–0.05, z 3–10 cm above the table
Eigen::Vector3d RandomTablePoint(sim::Rng& rng) {
  return {0.55 + 0.35 * rng.Uniform01(), -0.45 + 0.5 * rng.Uniform01(), kTable_m + 0.03 + 0.07 * rng.Uniform01()};
}

TEST(ArmFinger, StartsAtThePointFingerDown) {
  const Eigen::Vector3d p(0.75, -0.2, kTable_m + 0.03);
  const ArmFinger arm(p);
  EXPECT_LT((arm.X_WT().translation() - p).norm(), 1e-5);
  EXPECT_LT(arm.CalcOrientationError(), 1e-4);
  EXPECT_GE(arm.CalcJointLimitMargin(), 0.0);
}

TEST(ArmFinger, AnUnreachableStartThrowsOneLine) {
  try {
    const ArmFinger arm(Eigen::Vector3d(1.3, -0.2, kTable_m + 0.03));
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("not reachable"), std::string::npos) << what;
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
  }
  EXPECT_THROW(ArmFinger(Eigen::Vector3d(std::nan(""), 0.0, 1.0)), std::invalid_argument);
}

// seeded starts over the table region, each with a command of 2–10 cm/s in a random direction for 0.2 s: where
// every joint is more than the full-weight margin from its limits, the achieved tip velocity equals the command
// within 1 % and the finger stays down within 1°
TEST(ArmFinger, AchievedVelocityEqualsTheCommandFarFromLimits) {
  sim::Rng rng(11);
  int checked_points = 0, checked_steps = 0;
  double worst_rel = 0.0, worst_angle = 0.0;
  constexpr int kPoints = 25;
  for (int i = 0; i < kPoints; ++i) {
    const Eigen::Vector3d p = RandomTablePoint(rng);
    Eigen::Vector3d v(2.0 * rng.Uniform01() - 1.0, 2.0 * rng.Uniform01() - 1.0, 2.0 * rng.Uniform01() - 1.0);
    v *= (0.02 + 0.08 * rng.Uniform01()) / v.norm();
    ArmFinger arm(p);
    bool used = false;
    for (int k = 0; k < 200; ++k) {
      const bool far = arm.CalcJointLimitMargin() > arm.options().ik.full_weight_margin_rad;
      const Eigen::Vector3d v_arm = arm.Step(v, 1e-3);
      if (!far) continue;
      used = true;
      ++checked_steps;
      worst_rel = std::max(worst_rel, (v_arm - v).norm() / v.norm());
      worst_angle = std::max(worst_angle, arm.CalcOrientationError());
    }
    if (used) ++checked_points;
  }
  std::printf("velocity: %d of %d starts, %d steps far from the limits: worst relative error %.2e, worst "
              "orientation error %.2e deg\n",
              checked_points, kPoints, checked_steps, worst_rel, worst_angle / kDeg);
  EXPECT_GE(checked_points, kPoints / 2) << "too few starts far from the joint limits";
  EXPECT_LT(worst_rel, 0.01) << checked_steps << " steps at " << checked_points << " starts";
  EXPECT_LT(worst_angle, 1.0 * kDeg);
}

// out of the finger-down workspace (x ≳ 0.93 m): the tip velocity is still realized, the finger tilts forward
TEST(ArmFinger, TheOrientationYieldsBeyondTheFingerDownWorkspace) {
  ArmFinger arm(Eigen::Vector3d(0.85, -0.3, kTable_m + 0.03));
  EXPECT_EQ(arm.tilt_rad(), 0.0);
  const Eigen::Vector3d v(0.05, 0.0, 0.0);
  double worst_rel = 0.0;
  for (int k = 0; k < 5000; ++k) worst_rel = std::max(worst_rel, (arm.Step(v, 1e-3) - v).norm() / v.norm());
  std::printf("yield: tip at x %.3f m, tilt %.1f deg, %lld yielding steps, worst relative velocity error %.2e\n",
              arm.X_WT().translation().x(), arm.CalcTilt() / kDeg, static_cast<long long>(arm.yield_steps()),
              worst_rel);
  EXPECT_NEAR(arm.X_WT().translation().x(), 0.85 + 0.25, 1e-3);
  EXPECT_LT(worst_rel, 0.01);
  EXPECT_GT(arm.yield_steps(), 0);
  EXPECT_GT(arm.CalcTilt(), 10.0 * kDeg);
  EXPECT_LE(arm.CalcTilt(), arm.options().max_tilt_rad + 1.0 * kDeg);
}

TEST(ArmFinger, StepAllocatesNothing) {
  ArmFinger arm(Eigen::Vector3d(0.7, -0.25, kTable_m + 0.05));
  const Eigen::Vector3d v(0.05, -0.02, 0.0);
  arm.Step(v, 1e-3);
  const long before = oms::testing::AllocationCount();
  for (int k = 0; k < 500; ++k) arm.Step(v, 1e-3);
  EXPECT_EQ(oms::testing::AllocationCount() - before, 0);
  // also where the orientation yields
  ArmFinger far(Eigen::Vector3d(0.85, -0.3, kTable_m + 0.03));
  const Eigen::Vector3d v_out(0.05, 0.0, 0.0);
  far.Step(v_out, 1e-3);
  const long before_far = oms::testing::AllocationCount();
  for (int k = 0; k < 5000; ++k) far.Step(v_out, 1e-3);
  EXPECT_EQ(oms::testing::AllocationCount() - before_far, 0);
  EXPECT_GT(far.yield_steps(), 0);
}

// random horizontal-ish pushing forces of 1–5 N (the object pushes back on the tip)
Eigen::Vector3d RandomForce(sim::Rng& rng) {
  const double a = 2.0 * std::numbers::pi * rng.Uniform01();
  Eigen::Vector3d f(std::cos(a), std::sin(a), 0.3 * (2.0 * rng.Uniform01() - 1.0));
  return (1.0 + 4.0 * rng.Uniform01()) * f.normalized();
}

// With joint impedance the contact force deflects the tip: holding still under 3 N, the tip settles C f away from
// the commanded pose (C = J K⁻¹ Jᵀ at that pose, ImpedanceArm's closed form), and the kinematic arm does not move.
TEST(ArmFinger, JointImpedanceGivesWayToTheContactForce) {
  ArmFingerOptions options;
  options.joint_impedance = true;
  ArmFinger arm(Eigen::Vector3d(0.7, -0.25, kTable_m + 0.05), options);
  const Eigen::Vector3d f(-3.0, 1.0, 0.0);
  const ImpedanceArm reference(arm.arm(), arm.q(), options.impedance);
  const Eigen::Vector3d predicted = reference.CalcTipCompliance() * f;
  for (int i = 0; i < 3000; ++i) arm.Step(Eigen::Vector3d::Zero(), 0.001, f);
  EXPECT_GT(predicted.norm(), 5e-4);
  EXPECT_NEAR((arm.CalcDeflection() - predicted).norm(), 0.0, 0.02 * predicted.norm())
      << arm.CalcDeflection().transpose() << " vs " << predicted.transpose();
  ArmFinger rigid(Eigen::Vector3d(0.7, -0.25, kTable_m + 0.05));
  for (int i = 0; i < 100; ++i) rigid.Step(Eigen::Vector3d::Zero(), 0.001, f);
  EXPECT_EQ(rigid.CalcDeflection().norm(), 0.0);
}

TEST(ArmFinger, ForceFromCalibratedTorqueSensorsNoiseFree) {
  ArmFingerOptions o;
  o.torque_noise_std_Nm = 0.0;
  o.seed = 5;
  ArmFinger arm(Eigen::Vector3d(0.7, -0.2, kTable_m + 0.03), o);
  // the sensors really are uncalibrated (gains drawn ±30 %), and the calibration found them
  EXPECT_GT((arm.sensor_params().gain - Eigen::Vector3d::Ones()).cwiseAbs().maxCoeff(), 0.02);
  EXPECT_LT((arm.calibration().gain - arm.sensor_params().gain).cwiseAbs().maxCoeff(), 1e-9);
  sim::Rng rng(3);
  double worst = 0.0;
  for (int i = 0; i < 200; ++i) {
    const Eigen::Vector3d f = RandomForce(rng);
    worst = std::max(worst, (arm.EstimateForce(f) - f).norm() / f.norm());
  }
  std::printf("force noise-free: worst relative error %.2e\n", worst);
  EXPECT_LT(worst, 1e-3);
}

// the default sensors (2 mN·m per reading, 10 readings averaged, gains ±30 %, offsets ±0.05 N·m) after the
// calibration, at seeded arm poses over the table: the horizontal force (what the push task uses) within 5 % of the
// true 1–5 N force every time; the 3D force within 5 % on average and in 95 % of the estimates (the noise shows
// mostly along the finger, J_θ's weakest direction)
TEST(ArmFinger, ForceFromCalibratedTorqueSensorsWithNoise) {
  sim::Rng rng(4);
  std::vector<double> e3, e2;
  for (std::uint64_t seed : {1, 2, 3, 4, 5}) {
    ArmFingerOptions o;
    o.seed = seed;
    ArmFinger arm(RandomTablePoint(rng), o);
    for (int i = 0; i < 200; ++i) {
      const Eigen::Vector3d f = RandomForce(rng);
      const Eigen::Vector3d e = arm.EstimateForce(f) - f;
      e3.push_back(e.norm() / f.norm());
      e2.push_back(e.head<2>().norm() / f.norm());
    }
  }
  const auto mean = [](const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0) / v.size(); };
  const auto pct = [](std::vector<double> v, double p) {
    std::sort(v.begin(), v.end());
    return v[static_cast<std::size_t>(p * static_cast<double>(v.size() - 1))];
  };
  std::printf("force, %zu estimates of 1-5 N, default sensors after calibration: 3D mean %.2f %%, p95 %.2f %%, worst "
              "%.2f %%; horizontal mean %.2f %%, worst %.2f %%\n",
              e3.size(), 100.0 * mean(e3), 100.0 * pct(e3, 0.95), 100.0 * pct(e3, 1.0), 100.0 * mean(e2),
              100.0 * pct(e2, 1.0));
  EXPECT_LT(pct(e2, 1.0), 0.05);
  EXPECT_LT(mean(e3), 0.05);
  EXPECT_LT(pct(e3, 0.95), 0.05);
}

TEST(ArmFinger, SameSeedSameEstimates) {
  ArmFingerOptions o;
  o.seed = 9;
  const Eigen::Vector3d p(0.7, -0.2, kTable_m + 0.04);
  ArmFinger a(p, o), b(p, o);
  o.seed = 10;
  ArmFinger c(p, o);
  const Eigen::Vector3d f(2.0, -1.0, 0.1);
  const Eigen::Vector3d fa = a.EstimateForce(f), fb = b.EstimateForce(f), fc = c.EstimateForce(f);
  EXPECT_EQ(fa, fb);
  EXPECT_NE(fa, fc);
  EXPECT_NE(a.sensor_params().gain, c.sensor_params().gain);
}

// the thesis goal pushed through the arm in the exact world, with the simulator's default sensor noise: the force
// from the torque sensors, the finger moved by the arm
TEST(ArmFinger, ControlledPushThroughTheArmReachesTheThesisGoal) {
  sim::ControlledPushRequest q;
  q.truth = *models::FindCatalogObject("ice-tea");
  q.believed = q.truth;
  q.start = geometry::Pose2(0.96, -0.28, 0.0);
  q.goal = geometry::Pose2(0.7, -0.12, 0.0);
  q.world = sim::TruthKind::kExact;
  q.seed = 3;
  q.arm = true;
  const sim::ControlledPushResult r = sim::RunControlledPush(q);
  std::printf("thesis goal through the arm: %s, %.2f mm, %.3f deg; tilt %.0f deg, max joint speed %.3f rad/s, min "
              "limit margin %.2f deg, max orientation error %.4f deg, max speed shortfall %.2e m/s, force RMS error "
              "%.3f N, max tilt %.1f deg\n",
              r.end_reason.c_str(), 1e3 * r.final_error_m, r.final_error_rad / kDeg, r.arm_tilt_deg,
              r.max_joint_speed_rad_s, r.min_joint_limit_margin_deg, r.max_orientation_error_deg,
              r.max_tip_speed_shortfall_mps, r.force_rms_error_N, r.max_tilt_deg);
  EXPECT_TRUE(r.arm_used);
  EXPECT_TRUE(r.reached) << r.end_reason << " " << r.final_error_m << " m " << r.final_error_rad / kDeg << " deg";
  EXPECT_LT(r.final_error_m, 0.005);
  EXPECT_LT(r.final_error_rad, 2.0 * kDeg);
  EXPECT_GT(r.max_joint_speed_rad_s, 0.0);
  EXPECT_GE(r.min_joint_limit_margin_deg, 0.0);
  EXPECT_LT(r.max_orientation_error_deg, 1.0);
}

// `oms bench control`'s trial (apps/oms_main.cc BenchTrial, without pokes), copied: start pose, and a goal
// 0.2–0.4 m away with a yaw within ±45° of the start
sim::ControlledPushRequest BenchTrial(const models::BoxParams& object, sim::TruthKind world, std::uint64_t seed,
                                      int trial, double mismatch) {
  sim::Rng rng(seed, 0x62656e6368000000ULL + static_cast<std::uint64_t>(trial));
  sim::ControlledPushRequest q;
  q.truth = object;
  q.world = world;
  q.seed = seed * 1000003ULL + static_cast<std::uint64_t>(trial);
  const sim::BenchPush push = sim::DrawBenchPush(rng);  // the same draws as the bench's
  q.start = push.start;
  q.goal = push.goal;
  q.believed = sim::PerturbParams(object, mismatch, q.seed);
  q.believed_uncertainty = mismatch;
  q.run_declined = true;
  return q;
}

// The measurement of docs/robot.md: `oms bench control`'s trials (ice-tea, exact, mismatch 0.2, seed 1), free
// finger and through the arm. Slow (minutes); run with --gtest_also_run_disabled_tests, OMS_ARM_TRIALS=n.
TEST(ArmFingerBench, DISABLED_BenchControlFreeFingerAndArm) {
  const char* env = std::getenv("OMS_ARM_TRIALS");
  const int trials = env != nullptr ? std::atoi(env) : 100;
  const models::BoxParams object = *models::FindCatalogObject("ice-tea");
  int free_ok = 0, arm_ok = 0, arm_errors = 0, both = 0, declined = 0;
  double max_qdot = 0.0, min_margin = 1e9, max_orient = 0.0, rms_sum = 0.0;
  for (int i = 0; i < trials; ++i) {
    sim::ControlledPushRequest q = BenchTrial(object, sim::TruthKind::kExact, 1, i, 0.2);
    const sim::ControlledPushResult f = sim::RunControlledPush(q);
    const bool f_ok = f.reached && !f.declined;
    free_ok += f_ok;
    declined += f.declined;
    // the same push through the arm; the planning is free-finger either way, so reuse its choice (what
    // RunControlledPush does with arm = true, without planning twice)
    q.arm = true;
    q.check_feasibility = false;
    q.task = f.feasibility.task;
    bool a_ok = false;
    std::string note;
    try {
      const sim::ControlledPushResult a = sim::RunControlledPush(q);
      a_ok = a.reached && !f.declined;
      max_qdot = std::max(max_qdot, a.max_joint_speed_rad_s);
      min_margin = std::min(min_margin, a.min_joint_limit_margin_deg);
      max_orient = std::max(max_orient, a.max_orientation_error_deg);
      rms_sum += a.force_rms_error_N;
      note = a.end_reason + " " + std::to_string(1e3 * a.final_error_m) + " mm, tilt " +
             std::to_string(a.arm_tilt_deg) + "/" + std::to_string(a.max_tilt_deg) + " deg, shortfall " + std::to_string(a.max_tip_speed_shortfall_mps) +
             " m/s, margin " + std::to_string(a.min_joint_limit_margin_deg) + " deg (free: " + f.end_reason + " " +
             std::to_string(1e3 * f.final_error_m) + " mm)";
    } catch (const std::runtime_error& e) {
      ++arm_errors;
      note = e.what();
    }
    arm_ok += a_ok;
    both += f_ok && a_ok;
    std::printf("trial %d free %d arm %d  %s\n", i, f_ok, a_ok, note.c_str());
  }
  std::printf("free-finger success %d/%d, arm success %d/%d (both %d, arm start unreachable %d, declined %d); "
              "arm: max joint speed %.3f rad/s, min limit margin %.2f deg, max orientation error %.3f deg, mean "
              "force RMS error %.3f N\n",
              free_ok, trials, arm_ok, trials, both, arm_errors, declined, max_qdot, min_margin, max_orient,
              rms_sum / std::max(1, trials - arm_errors));
}

}  // namespace
}  // namespace oms::robot
