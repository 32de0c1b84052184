// The joint-impedance arm: a push on the fingertip deflects it by the compliance J K⁻¹ Jᵀ, checked by integrating
// the joint dynamics to rest; without a push it settles on the commanded angles; it allocates nothing per step.
#include "oms/robot/impedance_arm.h"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "allocation_counter.h"  // replaces operator new: count heap allocations
#include "oms/robot/reach.h"
#include "oms/robot/vfclik.h"
#include "test_util.h"

namespace oms::robot {
namespace {

const std::string kUrdf = std::string(OMS_SOURCE_DIR) + "/models/robot/kuka_lwr4_finger.urdf";

KinematicChain Arm() { return LoadArmWithFinger(kUrdf, NominalFingerTheta(), CalcRosieRightArmMount()); }

// A 5 N push on the fingertip in three directions at the home pose: after 3 s the tip has moved by C f (the closed
// form) within 2 % of the deflection, and the deflection is millimetres (linear regime).
TEST(ImpedanceArm, APushDeflectsTheTipByTheCompliance) {
  const KinematicChain chain = Arm();
  const Eigen::VectorXd q_home = HomeJointAngles();
  for (const Eigen::Vector3d& f : {Eigen::Vector3d(5.0, 0.0, 0.0), Eigen::Vector3d(0.0, -5.0, 0.0),
                                   Eigen::Vector3d(0.0, 0.0, 5.0)}) {
    ImpedanceArm arm(chain, q_home);
    const Eigen::Vector3d p0 = arm.CalcTipPosition();
    const Eigen::Vector3d predicted = arm.CalcTipCompliance() * f;
    for (int i = 0; i < 3000; ++i) arm.Step(q_home, f, 0.001);
    const Eigen::Vector3d moved = arm.CalcTipPosition() - p0;
    EXPECT_GT(predicted.norm(), 1e-4) << f.transpose();
    EXPECT_LT(predicted.norm(), 0.02) << f.transpose();
    EXPECT_NEAR((moved - predicted).norm(), 0.0, 0.02 * predicted.norm()) << "f " << f.transpose() << " moved "
                                                                          << moved.transpose() << " predicted "
                                                                          << predicted.transpose();
    EXPECT_LT(arm.qdot().norm(), 1e-6);  // at rest
    // the compliance is symmetric positive semi-definite and the tip gives way along the push
    EXPECT_GT(moved.dot(f), 0.0);
  }
}

// Without a push the arm goes to the commanded angles, critically damped: no overshoot past 1 % of the step.
TEST(ImpedanceArm, SettlesOnTheCommandWithoutOvershoot) {
  const KinematicChain chain = Arm();
  const Eigen::VectorXd q0 = HomeJointAngles();
  Eigen::VectorXd q_d = q0;
  q_d(1) += 0.05;
  q_d(3) -= 0.05;
  ImpedanceArm arm(chain, q0);
  double overshoot = 0.0;
  for (int i = 0; i < 2000; ++i) {
    arm.Step(q_d, Eigen::Vector3d::Zero(), 0.001);
    overshoot = std::max({overshoot, arm.q()(1) - q_d(1), q_d(3) - arm.q()(3)});
  }
  EXPECT_NEAR((arm.q() - q_d).norm(), 0.0, 1e-6);
  EXPECT_LT(overshoot, 0.01 * 0.05);
}

TEST(ImpedanceArm, StepAllocatesNothing) {
  const KinematicChain chain = Arm();
  const Eigen::VectorXd q_home = HomeJointAngles();
  ImpedanceArm arm(chain, q_home);
  const Eigen::Vector3d f(1.0, 2.0, 3.0);
  arm.Step(q_home, f, 0.001);
  const long before = oms::testing::AllocationCount();
  for (int i = 0; i < 200; ++i) arm.Step(q_home, f, 0.001);
  Eigen::Matrix3d C = arm.CalcTipCompliance();
  EXPECT_EQ(oms::testing::AllocationCount() - before, 0);
  EXPECT_GT(C.trace(), 0.0);
}

TEST(ImpedanceArm, RejectsBadInput) {
  const KinematicChain chain = Arm();
  const Eigen::VectorXd q_home = HomeJointAngles();
  ImpedanceParams p;
  p.stiffness_Nm_per_rad = 0.0;
  EXPECT_NE(testing::ThrownMessage([&] { ImpedanceArm(chain, q_home, p); }).find("stiffness_Nm_per_rad"),
            std::string::npos);
  EXPECT_NE(testing::ThrownMessage([&] { ImpedanceArm(chain, Eigen::VectorXd::Zero(3)); }).find("q0"),
            std::string::npos);
  ImpedanceArm arm(chain, q_home);
  EXPECT_NE(testing::ThrownMessage([&] { arm.Step(q_home, Eigen::Vector3d(std::nan(""), 0, 0), 0.001); })
                .find("finite"),
            std::string::npos);
  EXPECT_NE(testing::ThrownMessage([&] { arm.Step(q_home, Eigen::Vector3d::Zero(), 0.0); }).find("dt"),
            std::string::npos);
}

}  // namespace
}  // namespace oms::robot
