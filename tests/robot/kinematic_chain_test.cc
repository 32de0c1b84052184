#include "oms/robot/kinematic_chain.h"

#include <cmath>
#include <functional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace oms::robot {
namespace {

const std::string kUrdf = std::string(OMS_SOURCE_DIR) + "/models/robot/kuka_lwr4_finger.urdf";

ChainSpec ArmToFlange() { return {"lwr_base_link", "lwr_flange", {}}; }

ChainSpec ArmToFingertip(double proximal, double distal) {
  return {"lwr_base_link",
          "finger_tip",
          {{"finger_abduction", 0.0}, {"finger_proximal", proximal}, {"finger_distal_1", distal},
           {"finger_distal_2", distal}}};
}

std::string ThrownWhat(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "<no exception>";
}

TEST(KinematicChainTest, LoadsTheLwrWithItsLimits) {
  const auto chain = KinematicChain::FromUrdfFile(kUrdf, ArmToFlange());
  ASSERT_EQ(chain.num_joints(), 7);
  EXPECT_EQ(chain.joint_names().front(), "lwr_joint_1");
  EXPECT_EQ(chain.joint_names().back(), "lwr_joint_7");
  const double deg = M_PI / 180.0;
  for (int j = 0; j < 7; ++j) {
    const double limit = (j % 2 == 0) ? 170.0 * deg : 120.0 * deg;
    EXPECT_NEAR(chain.q_max()(j), limit, 1e-6) << j;
    EXPECT_NEAR(chain.q_min()(j), -limit, 1e-6) << j;
    EXPECT_NEAR(chain.qdot_max()(j), 1.9, 1e-12);
  }
}

TEST(KinematicChainTest, StraightArmPointsUpWithThePublishedLengths) {
  const auto flange = KinematicChain::FromUrdfFile(kUrdf, ArmToFlange());
  const Eigen::Isometry3d X = flange.CalcPose(Eigen::VectorXd::Zero(7));
  EXPECT_NEAR((X.translation() - Eigen::Vector3d(0, 0, 0.31 + 0.40 + 0.39 + 0.078)).norm(), 0.0, 1e-12);
  // elbow at 90°: the forearm and flange turn about the elbow axis (−y): the wrist goes to +x... or −x
  Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
  q(3) = M_PI / 2;
  const Eigen::Vector3d p = flange.CalcPose(q).translation();
  EXPECT_NEAR(std::abs(p.x()), 0.39 + 0.078, 1e-12);
  EXPECT_NEAR(p.z(), 0.71, 1e-12);

  // the straight finger at the flange adds the palm (0.06) and 67.8 + 30 + 29.5 + 13.5 mm
  const auto tip = KinematicChain::FromUrdfFile(kUrdf, ArmToFingertip(0.0, 0.0));
  ASSERT_EQ(tip.num_joints(), 7);
  EXPECT_NEAR(tip.CalcPose(Eigen::VectorXd::Zero(7)).translation().z(), 1.178 + 0.06 + 0.1408, 1e-12);
}

// the segment origins of a drawing: the root first, the tip pose's origin last; a straight arm is a vertical line
// whose heights grow to the published flange height
TEST(KinematicChainTest, SegmentOriginsRunFromTheRootToTheTip) {
  auto chain = KinematicChain::FromUrdfFile(kUrdf, ArmToFlange());
  Eigen::Isometry3d X_WR = Eigen::Isometry3d::Identity();
  X_WR.translation() = Eigen::Vector3d(0.1, -0.2, 0.85);
  chain.set_X_WR(X_WR);
  std::vector<Eigen::Vector3d> p_W;
  chain.CalcSegmentOrigins(Eigen::VectorXd::Zero(7), p_W);
  ASSERT_GE(p_W.size(), 8u);
  EXPECT_NEAR((p_W.front() - X_WR.translation()).norm(), 0.0, 1e-12);
  EXPECT_NEAR((p_W.back() - chain.CalcPose(Eigen::VectorXd::Zero(7)).translation()).norm(), 0.0, 1e-12);
  for (std::size_t i = 1; i < p_W.size(); ++i) {
    EXPECT_NEAR(p_W[i].x(), 0.1, 1e-12);
    EXPECT_GE(p_W[i].z(), p_W[i - 1].z() - 1e-12);
  }
  Eigen::VectorXd q = Eigen::VectorXd::Zero(7);
  q(3) = M_PI / 2;
  chain.CalcSegmentOrigins(q, p_W);
  EXPECT_NEAR((p_W.back() - chain.CalcPose(q).translation()).norm(), 0.0, 1e-12);
  EXPECT_THROW(chain.CalcSegmentOrigins(Eigen::VectorXd::Zero(3), p_W), std::invalid_argument);
}

TEST(KinematicChainTest, JacobianMatchesFiniteDifferencesOfTheMountedPose) {
  auto chain = KinematicChain::FromUrdfFile(kUrdf, ArmToFingertip(0.4, 0.3));
  Eigen::Isometry3d X_WR = Eigen::Isometry3d::Identity();
  X_WR.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  X_WR.translation() = Eigen::Vector3d(0.385, -0.057, 1.154);
  chain.set_X_WR(X_WR);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  Jacobian J(6, 7);
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::VectorXd q(7);
    for (int j = 0; j < 7; ++j) q(j) = u(rng);
    Eigen::Isometry3d X;
    chain.CalcPoseAndJacobian(q, X, J);
    EXPECT_LT((X.matrix() - chain.CalcPose(q).matrix()).norm(), 1e-14);
    const double h = 1e-6;
    for (int j = 0; j < 7; ++j) {
      Eigen::VectorXd qp = q, qm = q;
      qp(j) += h;
      qm(j) -= h;
      const Eigen::Isometry3d Xp = chain.CalcPose(qp), Xm = chain.CalcPose(qm);
      const Eigen::Vector3d v = (Xp.translation() - Xm.translation()) / (2 * h);
      // ω from the rotation difference: R(q+h) R(q−h)ᵀ ≈ exp([ω] 2h)
      const Eigen::AngleAxisd dR(Xp.linear() * Xm.linear().transpose());
      const Eigen::Vector3d w = dR.axis() * dR.angle() / (2 * h);
      EXPECT_LT((J.col(j).head<3>() - v).norm(), 1e-7) << "joint " << j;
      EXPECT_LT((J.col(j).tail<3>() - w).norm(), 1e-7) << "joint " << j;
    }
  }
}

TEST(KinematicChainTest, BadInputThrowsOneClearLine) {
  EXPECT_EQ(ThrownWhat([] { KinematicChain::FromUrdfFile("/nonexistent/arm.urdf", ArmToFlange()); }),
            "KinematicChain: cannot open URDF file '/nonexistent/arm.urdf'");
  EXPECT_EQ(ThrownWhat([] { KinematicChain::FromUrdfString("<robot name='x'><link></robot>", ArmToFlange()); }),
            "KinematicChain: malformed URDF in the given URDF text");
  EXPECT_EQ(ThrownWhat([] { KinematicChain::FromUrdfFile(kUrdf, {"lwr_base_link", "no_such_link", {}}); }),
            "KinematicChain: no chain from link 'lwr_base_link' to link 'no_such_link' in '" + kUrdf + "'");
  EXPECT_EQ(ThrownWhat([] { KinematicChain::FromUrdfFile(kUrdf, {"lwr_base_link", "lwr_flange", {{"j9", 0.0}}}); }),
            "KinematicChain: locked joint 'j9' is not a moving joint between 'lwr_base_link' and 'lwr_flange'");
  const auto chain = KinematicChain::FromUrdfFile(kUrdf, ArmToFlange());
  EXPECT_EQ(ThrownWhat([&] { chain.CalcPose(Eigen::VectorXd::Zero(6)); }),
            "KinematicChain: q has 6 entries, the chain has 7 joints");
  EXPECT_THROW(KinematicChain::FromUrdfFile(kUrdf, ArmToFlange()).CalcPose(Eigen::VectorXd::Zero(8)),
               std::invalid_argument);
}

TEST(KinematicChainTest, CopiesAreIndependent) {
  auto a = KinematicChain::FromUrdfFile(kUrdf, ArmToFlange());
  KinematicChain b = a;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(1, 2, 3);
  b.set_X_WR(X);
  const Eigen::VectorXd q = Eigen::VectorXd::Constant(7, 0.3);
  EXPECT_NEAR((b.CalcPose(q).translation() - a.CalcPose(q).translation() - Eigen::Vector3d(1, 2, 3)).norm(), 0.0,
              1e-12);
}

}  // namespace
}  // namespace oms::robot
