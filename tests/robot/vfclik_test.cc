#include "oms/robot/vfclik.h"

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include <gtest/gtest.h>

#include "oms/robot/reach.h"

#include "allocation_counter.h"  // replaces operator new: count heap allocations

namespace oms::robot {
namespace {

const std::string kUrdf = std::string(OMS_SOURCE_DIR) + "/models/robot/kuka_lwr4_finger.urdf";

VfClik MakeClik(const Eigen::Vector3d& p_goal) {
  VectorField field;
  PoseAttractor goal;
  goal.p_WG = p_goal;
  goal.R_WG = FingerDownOrientation();
  field.Add(goal);
  SphereRepeller s;
  s.p_WO = Eigen::Vector3d(0.7, -0.3, 0.97);
  field.Add(s);
  return VfClik(LoadArmWithFinger(kUrdf, NominalFingerTheta(), CalcRosieRightArmMount()), field);
}

TEST(VfClikTest, CycleAllocatesNothing) {
  VfClik clik = MakeClik(Eigen::Vector3d(0.65, -0.4, 0.95));
  Eigen::VectorXd q = HomeJointAngles();
  clik.Step(q, 0.002);
  const long before = oms::testing::AllocationCount();
  for (int k = 0; k < 200; ++k) q += clik.Step(q, 0.002) * 0.002;
  EXPECT_EQ(oms::testing::AllocationCount() - before, 0);
}

TEST(VfClikTest, CommandedTwistIsRealizedAwayFromSingularities) {
  // at home (well conditioned, no limit near) J q̇ equals the commanded twist
  VfClik clik = MakeClik(Eigen::Vector3d(0.70, -0.25, 0.98));
  const Eigen::VectorXd q = HomeJointAngles();
  const Eigen::VectorXd qdot = clik.Step(q, 0.0);
  Jacobian J(6, 7);
  Eigen::Isometry3d X;
  clik.arm().CalcPoseAndJacobian(q, X, J);
  EXPECT_GT(clik.ik().last_sigma_min(), 0.05);
  EXPECT_EQ(clik.ik().last_damping(), 0.0);
  EXPECT_LT((J * qdot - clik.last_twist()).norm(), 1e-9 * clik.last_twist().norm() + 1e-12);
}

TEST(VfClikTest, DampingBoundsJointSpeedsAtTheStretchedArm) {
  // q = 0: the arm is stretched, joints 2, 4, 6 aligned (singular); ask for motion along the arm
  const KinematicChain arm = LoadArmWithFinger(kUrdf, Eigen::Vector3d::Zero(), Eigen::Isometry3d::Identity());
  Jacobian J(6, 7);
  Eigen::Isometry3d X;
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(7, 1e-4);
  arm.CalcPoseAndJacobian(q, X, J);
  Twist6 V = Twist6::Zero();
  V(2) = -0.1;  // 10 cm/s along the stretched arm
  WdlsIkOptions damped, undamped;
  damped.null_space_gain_per_s = undamped.null_space_gain_per_s = 0.0;
  undamped.max_damping = 0.0;
  Eigen::VectorXd big = Eigen::VectorXd::Constant(7, 1e6);
  WdlsIk ik_d(arm.q_min(), arm.q_max(), big, damped), ik_u(arm.q_min(), arm.q_max(), big, undamped);
  const Eigen::VectorXd qd_d = ik_d.Solve(J, V, q, 0.0);
  const Eigen::VectorXd qd_u = ik_u.Solve(J, V, q, 0.0);
  EXPECT_LT(ik_d.last_sigma_min(), 0.01);
  EXPECT_GT(ik_d.last_damping(), 0.04);
  EXPECT_LT(qd_d.norm(), 5.0);
  EXPECT_GT(qd_u.norm(), 100.0 * qd_d.norm());
}

TEST(VfClikTest, JointLimitWeightProfile) {
  const Eigen::VectorXd lo = Eigen::VectorXd::Constant(1, -1.0), hi = Eigen::VectorXd::Constant(1, 1.0);
  const WdlsIk ik(lo, hi, Eigen::VectorXd::Ones(1));
  const WdlsIkOptions o;
  EXPECT_EQ(ik.CalcLimitWeight(0.0), 0.0);
  EXPECT_EQ(ik.CalcLimitWeight(o.zero_weight_margin_rad), 0.0);
  EXPECT_NEAR(ik.CalcLimitWeight(0.5 * (o.zero_weight_margin_rad + o.full_weight_margin_rad)), 0.5, 1e-12);
  EXPECT_EQ(ik.CalcLimitWeight(o.full_weight_margin_rad), 1.0);
  double prev = 0.0;
  for (double m = 0.0; m < 0.5; m += 0.01) {
    EXPECT_GE(ik.CalcLimitWeight(m), prev);
    prev = ik.CalcLimitWeight(m);
  }
}

TEST(VfClikTest, FieldsFollowTheirEquations) {
  const Eigen::Isometry3d X = Eigen::Translation3d(0.3, 0.0, 0.0) * Eigen::Isometry3d::Identity();
  VectorField f1;
  f1.Add(PointAttractor{Eigen::Vector3d::Zero(), 2.0});
  EXPECT_NEAR((f1.CalcFieldSum(X).head<3>() - Eigen::Vector3d(-0.6, 0, 0)).norm(), 0.0, 1e-15);  // eq. A.1
  VectorField f2;
  PoseAttractor a;
  a.gain_per_s = 2.0;
  a.slow_down_m = 0.1;
  a.R_WG = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  f2.Add(a);
  const Twist6 V = f2.CalcFieldSum(X);  // eq. A.2: clipped to d_max = 0.1 → 0.2 m/s; ω with the same factor 1/3
  EXPECT_NEAR((V.head<3>() - Eigen::Vector3d(-0.2, 0, 0)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((V.tail<3>() - Eigen::Vector3d(0, 0, 2.0 * 0.3 / 3.0)).norm(), 0.0, 1e-12);
  // a sphere on the path: the barrier turns the approach aside, the speed toward it ≤ k_b d
  VectorField f3;
  f3.Add(PointAttractor{Eigen::Vector3d::Zero(), 2.0});
  SphereRepeller s;
  s.p_WO = Eigen::Vector3d(0.2, 0, 0);
  s.radius_m = 0.03;
  s.safety_margin_m = 0.02;
  f3.Add(s);
  const Eigen::Vector3d v = f3.CalcTwist(X).head<3>();
  const double d = 0.1 - 0.05;
  EXPECT_GE(v.x(), -VectorFieldOptions().barrier_gain_per_s * d - 1e-12);
  EXPECT_GT(std::abs(v.z()), 0.1);  // head-on: goes over
  EXPECT_THROW(f3.MoveSphere(0, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()), std::invalid_argument);
  EXPECT_THROW(f3.Add(PointAttractor{Eigen::Vector3d(NAN, 0, 0), 1.0}), std::invalid_argument);
}

TEST(VfClikTest, ReachRejectsBadInputAndFlagsOutOfReach) {
  ReachRequest r;
  r.urdf_path = kUrdf;
  r.p_WT_goal = Eigen::Vector3d(NAN, 0, 1);
  EXPECT_THROW(RunReach(r), std::invalid_argument);
  r.p_WT_goal = Eigen::Vector3d(3.0, 0, 1);
  const ReachResult far = RunReach(r);
  EXPECT_EQ(far.status, ReachStatus::kOutOfReach);
  EXPECT_FALSE(far.reached);
  r.urdf_path = "/no/such.urdf";
  EXPECT_THROW(RunReach(r), std::runtime_error);
}

}  // namespace
}  // namespace oms::robot
