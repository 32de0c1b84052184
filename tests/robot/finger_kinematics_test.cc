#include "oms/robot/finger_kinematics.h"

#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

namespace oms::robot {
namespace {

const std::string kUrdf = std::string(OMS_SOURCE_DIR) + "/models/robot/kuka_lwr4_finger.urdf";

TEST(FingerKinematicsTest, StraightFingerHasThePublishedLengths) {
  const auto finger = FingerKinematics::FromDefaultUrdf(kUrdf);
  ASSERT_EQ(finger.num_actuators(), 3);
  EXPECT_NEAR((finger.CalcTipPosition(Eigen::Vector3d::Zero()) - Eigen::Vector3d(0, 0, 0.1408)).norm(), 0, 1e-12);
  // proximal straight, distal at 90° each (coupled): the middle phalanx turns 90°, the distal one 180°
  const Eigen::Vector3d p = finger.CalcTipPosition(Eigen::Vector3d(0, 0, M_PI / 2));
  EXPECT_NEAR(p.z(), 0.0678 - 0.043, 1e-12);
  EXPECT_NEAR(std::abs(p.x()), 0.030, 1e-12);
}

TEST(FingerKinematicsTest, CoupledJacobianMatchesFiniteDifferences) {
  const auto finger = FingerKinematics::FromDefaultUrdf(kUrdf);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> abd(-0.25, 0.25), flex(0.0, 1.5);
  for (int trial = 0; trial < 30; ++trial) {
    const Eigen::Vector3d theta(abd(rng), flex(rng), flex(rng));
    const Eigen::MatrixXd J = finger.CalcTipJacobian(theta);
    for (int a = 0; a < 3; ++a) {
      const double h = 1e-6;
      const Eigen::Vector3d dt = h * Eigen::Vector3d::Unit(a);
      const Eigen::Vector3d fd = (finger.CalcTipPosition(theta + dt) - finger.CalcTipPosition(theta - dt)) / (2 * h);
      EXPECT_LT((J.col(a) - fd).norm(), 1e-8) << trial << " actuator " << a;
    }
  }
}

TEST(FingerKinematicsTest, TipForceFromTorquesAcrossTheFingerWorkspace) {
  const auto finger = FingerKinematics::FromDefaultUrdf(kUrdf);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> abd(-0.25, 0.25), flex(0.2, 1.5), mag(0.5, 10.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  double worst_clean = 0.0, worst_noisy = 0.0, sum_noisy = 0.0;
  const double noise_Nm = 0.002;
  const int n = 1000;
  int singular = 0;
  for (int trial = 0; trial < n; ++trial) {
    const Eigen::Vector3d theta(abd(rng), flex(rng), flex(rng));
    // the finger's own singularities (tip on the abduction axis) are excluded and counted
    if (finger.CalcSigmaMin(theta) < 0.005) {
      ++singular;
      continue;
    }
    const Eigen::Vector3d f = mag(rng) * Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng)).normalized();
    const Eigen::VectorXd tau = finger.CalcJointTorques(theta, f);
    // τ = Jᵀ f by hand: the virtual work of the force through J
    EXPECT_NEAR((tau - finger.CalcTipJacobian(theta).transpose() * f).norm(), 0.0, 1e-12);
    const double clean = (finger.EstimateTipForce(theta, tau) - f).norm() / f.norm();
    Eigen::VectorXd noisy_tau = tau;
    for (int i = 0; i < 3; ++i) noisy_tau(i) += noise_Nm * gauss(rng);
    const double noisy = (finger.EstimateTipForce(theta, noisy_tau) - f).norm() / f.norm();
    worst_clean = std::max(worst_clean, clean);
    worst_noisy = std::max(worst_noisy, noisy);
    sum_noisy += noisy;
    EXPECT_LT(clean, 0.02) << theta.transpose();
  }
  std::printf("force estimate (%d of %d poses with sigma_min >= 5 mm): worst relative error %.2e noise-free; "
              "with %.3f N·m torque noise mean %.3f, worst %.3f\n",
              n - singular, n, worst_clean, noise_Nm, sum_noisy / (n - singular), worst_noisy);
  EXPECT_LT(singular, n / 5);
}

TEST(FingerKinematicsTest, NearlyStraightFingerStaysBounded) {
  // the straight finger cannot feel a force along itself: the damped estimate stays finite and small
  const auto finger = FingerKinematics::FromDefaultUrdf(kUrdf);
  const Eigen::Vector3d theta(0.0, 1e-4, 1e-4);
  const Eigen::Vector3d tau(0.0, 1e-3, -1e-3);  // a little noise on the flexion sensors
  const Eigen::Vector3d f = finger.EstimateTipForce(theta, tau);
  EXPECT_TRUE(f.allFinite());
  EXPECT_LT(f.norm(), 2.0);
  ForceEstimateOptions undamped;
  undamped.max_damping_m = 0.0;
  EXPECT_GT(finger.EstimateTipForce(theta, tau, undamped).norm(), 10.0 * f.norm());
}

TEST(FingerKinematicsTest, BadInputThrows) {
  const auto finger = FingerKinematics::FromDefaultUrdf(kUrdf);
  EXPECT_THROW(finger.EstimateTipForce(Eigen::Vector3d(0, 0.5, 0.5), Eigen::Vector2d(1, 1)), std::invalid_argument);
  EXPECT_THROW(finger.EstimateTipForce(Eigen::Vector3d(0, 0.5, 0.5), Eigen::Vector3d(NAN, 0, 0)),
               std::invalid_argument);
  EXPECT_THROW(FingerKinematics(kUrdf, "finger_base", "finger_tip", Eigen::MatrixXd::Identity(3, 3)),
               std::invalid_argument);
  EXPECT_THROW(FingerKinematics::FromDefaultUrdf("/no/such.urdf"), std::runtime_error);
}

}  // namespace
}  // namespace oms::robot
