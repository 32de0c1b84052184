#include "oms/robot/torque_sensors.h"

#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

namespace oms::robot {
namespace {

const std::string kUrdf = std::string(OMS_SOURCE_DIR) + "/models/robot/kuka_lwr4_finger.urdf";

// the thesis' procedure in simulation: tare and loaded readings (averaged) in the three planned orientations
TorqueSensorCalibration RunCalibration(const FingerKinematics& finger, const Eigen::Vector3d& theta,
                                       SimulatedTorqueSensors& sensors, double mass_kg, int samples) {
  const auto R_WH = PlanCalibrationOrientations(finger, theta);
  std::array<Eigen::Vector3d, 3> loaded, unloaded;
  for (size_t k = 0; k < 3; ++k) {
    const Eigen::Vector3d f_H = R_WH[k].transpose() * Eigen::Vector3d(0, 0, -mass_kg * kGravity);
    const Eigen::Vector3d tau = finger.CalcJointTorques(theta, f_H);
    loaded[k].setZero();
    unloaded[k].setZero();
    for (int s = 0; s < samples; ++s) {
      loaded[k] += sensors.Read(tau) / samples;
      unloaded[k] += sensors.Read(Eigen::Vector3d::Zero()) / samples;
    }
  }
  return CalibrateTorqueSensors(finger, theta, mass_kg, R_WH, loaded, unloaded);
}

TEST(TorqueSensorsTest, PlannedOrientationsLoadOneSensorEach) {
  const auto finger = FingerKinematics::FromDefaultUrdf(kUrdf);
  const Eigen::Vector3d theta(0.0, 0.6, 0.6);
  const auto R_WH = PlanCalibrationOrientations(finger, theta);
  for (int i = 0; i < 3; ++i) {
    const Eigen::Vector3d f_H = R_WH[static_cast<size_t>(i)].transpose() * Eigen::Vector3d(0, 0, -1.0);
    const Eigen::Vector3d tau = finger.CalcJointTorques(theta, f_H);
    for (int j = 0; j < 3; ++j) {
      if (j != i) {
        EXPECT_NEAR(tau(j), 0.0, 1e-12 * std::abs(tau(i))) << i << " " << j;
      }
    }
    EXPECT_GT(std::abs(tau(i)), 1e-3);
  }
}

TEST(TorqueSensorsTest, CalibrationRecoversScaleFactorsWithinOnePercent) {
  const auto finger = FingerKinematics::FromDefaultUrdf(kUrdf);
  const Eigen::Vector3d theta(0.05, 0.6, 0.6);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> gain(0.7, 1.3), offset(-0.05, 0.05);
  double worst_clean = 0.0, worst_noisy = 0.0, worst_force = 0.0;
  for (int trial = 0; trial < 50; ++trial) {
    TorqueSensorParams p;
    p.gain = Eigen::Vector3d(gain(rng), gain(rng), gain(rng));
    p.offset_Nm = Eigen::Vector3d(offset(rng), offset(rng), offset(rng));
    SimulatedTorqueSensors clean(p, 1);
    const auto cal = RunCalibration(finger, theta, clean, 0.2, 1);
    worst_clean = std::max(worst_clean, (cal.gain.cwiseQuotient(p.gain) - Eigen::Vector3d::Ones()).cwiseAbs().maxCoeff());
    EXPECT_LT((cal.gain.cwiseQuotient(p.gain) - Eigen::Vector3d::Ones()).cwiseAbs().maxCoeff(), 0.01);
    // with noise: 2 mN·m per reading, 200 samples averaged
    p.noise_std_Nm = 0.002;
    SimulatedTorqueSensors noisy(p, 100 + trial);
    const auto cal_n = RunCalibration(finger, theta, noisy, 0.2, 200);
    const double err_n = (cal_n.gain.cwiseQuotient(p.gain) - Eigen::Vector3d::Ones()).cwiseAbs().maxCoeff();
    worst_noisy = std::max(worst_noisy, err_n);
    EXPECT_LT(err_n, 0.01);
    // the calibrated sensors then give the force back
    const Eigen::Vector3d f(1.0, -2.0, 3.0);
    const Eigen::Vector3d tau = finger.CalcJointTorques(theta, f);
    SimulatedTorqueSensors clean2(TorqueSensorParams{p.gain, p.offset_Nm, 0.0}, 2);
    const Eigen::Vector3d f_est = finger.EstimateTipForce(theta, cal.Correct(clean2.Read(tau)));
    worst_force = std::max(worst_force, (f_est - f).norm() / f.norm());
    EXPECT_LT((f_est - f).norm() / f.norm(), 0.01);
  }
  std::printf("calibration: worst gain error %.2e noise-free, %.4f with 2 mN·m noise (200 samples); "
              "force after calibration within %.2e\n", worst_clean, worst_noisy, worst_force);
}

TEST(TorqueSensorsTest, BadInputThrows) {
  const auto finger = FingerKinematics::FromDefaultUrdf(kUrdf);
  TorqueSensorParams p;
  p.gain = Eigen::Vector3d(1, 0, 1);
  EXPECT_THROW(SimulatedTorqueSensors(p, 1), std::invalid_argument);
  EXPECT_THROW(PlanCalibrationOrientations(finger, Eigen::Vector3d::Zero()), std::invalid_argument);
  const std::array<Eigen::Matrix3d, 3> R{Eigen::Matrix3d::Identity(), Eigen::Matrix3d::Identity(),
                                         Eigen::Matrix3d::Identity()};
  const std::array<Eigen::Vector3d, 3> r{Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
  EXPECT_THROW(CalibrateTorqueSensors(finger, Eigen::Vector3d(0, 0.5, 0.5), -1.0, R, r, r), std::invalid_argument);
}

}  // namespace
}  // namespace oms::robot
