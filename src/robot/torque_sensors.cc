#include "oms/robot/torque_sensors.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/LU>

namespace oms::robot {

SimulatedTorqueSensors::SimulatedTorqueSensors(const TorqueSensorParams& params, unsigned seed)
    : params_(params), rng_(seed) {
  if (!params.gain.allFinite() || !params.offset_Nm.allFinite() || (params.gain.array() == 0.0).any() ||
      !(params.noise_std_Nm >= 0.0) || !std::isfinite(params.noise_std_Nm)) {
    std::ostringstream msg;
    msg << "SimulatedTorqueSensors: gains must be finite and nonzero, offsets finite, noise >= 0; got gain ("
        << params.gain.transpose() << "), noise " << params.noise_std_Nm;
    throw std::invalid_argument(msg.str());
  }
}

Eigen::Vector3d SimulatedTorqueSensors::Read(const Eigen::Vector3d& tau_Nm) {
  Eigen::Vector3d r = params_.gain.cwiseProduct(tau_Nm) + params_.offset_Nm;
  for (int i = 0; i < 3; ++i) r(i) += rng_.Normal(0.0, params_.noise_std_Nm);
  return r;
}

std::array<Eigen::Matrix3d, 3> PlanCalibrationOrientations(const FingerKinematics& finger,
                                                           const Eigen::Vector3d& theta) {
  const Eigen::Matrix3d J = finger.CalcTipJacobian(theta);
  const Eigen::FullPivLU<Eigen::Matrix3d> lu(J.transpose());
  if (!lu.isInvertible() || std::abs(J.determinant()) < 1e-9) {
    throw std::invalid_argument("PlanCalibrationOrientations: the finger Jacobian is singular at this theta");
  }
  std::array<Eigen::Matrix3d, 3> R_WH;
  for (int i = 0; i < 3; ++i) {
    // the force direction that loads sensor i only, then the hand turned so gravity points along it
    const Eigen::Vector3d d = lu.solve(Eigen::Vector3d::Unit(i)).normalized();
    R_WH[static_cast<size_t>(i)] = Eigen::Quaterniond::FromTwoVectors(d, -Eigen::Vector3d::UnitZ()).toRotationMatrix();
  }
  return R_WH;
}

TorqueSensorCalibration CalibrateTorqueSensors(const FingerKinematics& finger, const Eigen::Vector3d& theta,
                                               double mass_kg, const std::array<Eigen::Matrix3d, 3>& R_WH,
                                               const std::array<Eigen::Vector3d, 3>& loaded_readings,
                                               const std::array<Eigen::Vector3d, 3>& unloaded_readings) {
  if (!(mass_kg > 0.0) || !std::isfinite(mass_kg)) {
    throw std::invalid_argument("CalibrateTorqueSensors: mass must be > 0, got " + std::to_string(mass_kg));
  }
  TorqueSensorCalibration cal;
  Eigen::Vector3d num = Eigen::Vector3d::Zero(), den = Eigen::Vector3d::Zero(), offset = Eigen::Vector3d::Zero();
  for (size_t k = 0; k < 3; ++k) {
    // the weight's force on the tip in H, and the torques it causes
    const Eigen::Vector3d f_H = R_WH[k].transpose() * Eigen::Vector3d(0, 0, -mass_kg * kGravity);
    const Eigen::Vector3d tau = finger.CalcJointTorques(theta, f_H);
    const Eigen::Vector3d delta = loaded_readings[k] - unloaded_readings[k];
    num += delta.cwiseProduct(tau);
    den += tau.cwiseProduct(tau);
    offset += unloaded_readings[k] / 3.0;
  }
  for (int i = 0; i < 3; ++i) {
    if (!(den(i) > 1e-12)) {
      throw std::invalid_argument("CalibrateTorqueSensors: no orientation loads sensor " + std::to_string(i));
    }
    cal.gain(i) = num(i) / den(i);
  }
  cal.offset_Nm = offset;
  return cal;
}

}  // namespace oms::robot
