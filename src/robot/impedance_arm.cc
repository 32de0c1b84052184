#include "oms/robot/impedance_arm.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "internal/format.h"

namespace oms::robot {
namespace {

void RequirePositive(const char* field, double v) {
  if (!(v > 0.0) || !std::isfinite(v)) {
    throw std::invalid_argument(std::string("ImpedanceParams.") + field + " must be finite and > 0, got " +
                                internal::Str(v));
  }
}

void RequireJoints(const char* what, const Eigen::VectorXd& v, int n) {
  if (v.size() != n || !v.allFinite()) {
    throw std::invalid_argument(std::string("impedance arm: ") + what + " must be " + std::to_string(n) +
                                " finite joint values, got " + std::to_string(v.size()));
  }
}

}  // namespace

void ImpedanceParams::Validate() const {
  RequirePositive("stiffness_Nm_per_rad", stiffness_Nm_per_rad);
  RequirePositive("inertia_kgm2", inertia_kgm2);
  RequirePositive("damping_ratio", damping_ratio);
}

ImpedanceArm::ImpedanceArm(const KinematicChain& chain, const Eigen::VectorXd& q0, const ImpedanceParams& params)
    : chain_(chain), params_(params) {
  params_.Validate();
  const int n = chain_.num_joints();
  RequireJoints("q0", q0, n);
  if ((q0.array() < chain_.q_min().array()).any() || (q0.array() > chain_.q_max().array()).any()) {
    throw std::invalid_argument("impedance arm: q0 lies outside the joint limits");
  }
  q_ = q0;
  qdot_ = Eigen::VectorXd::Zero(n);
  tau_ = Eigen::VectorXd::Zero(n);
  J_ = Jacobian::Zero(6, n);
  damping_ = 2.0 * params_.damping_ratio * std::sqrt(params_.stiffness_Nm_per_rad * params_.inertia_kgm2);
}

void ImpedanceArm::Step(const Eigen::VectorXd& q_d, const Eigen::Vector3d& f_W, double dt_s) {
  RequireJoints("q_d", q_d, chain_.num_joints());
  if (!f_W.allFinite() || !(dt_s > 0.0) || !std::isfinite(dt_s)) {
    throw std::invalid_argument("impedance arm: the force must be finite and dt > 0");
  }
  chain_.CalcPoseAndJacobian(q_, X_WT_, J_);
  // joint torques: the spring and damper of the joint controller plus the external force through the Jacobian
  tau_.noalias() = J_.topRows<3>().transpose() * f_W;
  tau_ += params_.stiffness_Nm_per_rad * (q_d - q_) - damping_ * qdot_;
  qdot_ += (dt_s / params_.inertia_kgm2) * tau_;
  q_ += dt_s * qdot_;
  for (int i = 0; i < q_.size(); ++i) {
    // a joint at its limit stops there
    if (q_(i) < chain_.q_min()(i) || q_(i) > chain_.q_max()(i)) {
      q_(i) = std::clamp(q_(i), chain_.q_min()(i), chain_.q_max()(i));
      qdot_(i) = 0.0;
    }
  }
}

Eigen::Vector3d ImpedanceArm::CalcTipPosition() const {
  chain_.CalcPoseAndJacobian(q_, X_WT_, J_);
  return X_WT_.translation();
}

Eigen::Matrix3d ImpedanceArm::CalcTipCompliance() const {
  chain_.CalcPoseAndJacobian(q_, X_WT_, J_);
  return J_.topRows<3>() * J_.topRows<3>().transpose() / params_.stiffness_Nm_per_rad;
}

}  // namespace oms::robot
