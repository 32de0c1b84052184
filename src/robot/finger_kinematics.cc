#include "oms/robot/finger_kinematics.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <Eigen/Cholesky>

namespace oms::robot {

FingerKinematics::FingerKinematics(const std::string& urdf_path, const std::string& root_link,
                                   const std::string& tip_link, const Eigen::MatrixXd& coupling)
    : chain_(KinematicChain::FromUrdfFile(urdf_path, {root_link, tip_link, {}})), coupling_(coupling) {
  // C maps actuators to joints: as many rows as joints, at least one actuator, no more actuators than joints
  const int n = chain_.num_joints();
  if (coupling.rows() != n || coupling.cols() < 1 || coupling.cols() > n || !coupling.allFinite()) {
    std::ostringstream msg;
    msg << "FingerKinematics: coupling matrix must be finite, " << n << " × (1.." << n << "), got "
        << coupling.rows() << " × " << coupling.cols();
    throw std::invalid_argument(msg.str());
  }
  // actuator limits: the tightest bound over the joints each actuator drives alone with a positive ratio
  const auto m = coupling.cols();
  theta_min_.setConstant(m, -1e300);
  theta_max_.setConstant(m, 1e300);
  for (Eigen::Index a = 0; a < m; ++a) {
    for (int j = 0; j < n; ++j) {
      const double c = coupling(j, a);
      if (c == 0.0) continue;
      const double lo = chain_.q_min()(j) / c, hi = chain_.q_max()(j) / c;
      theta_min_(a) = std::max(theta_min_(a), std::min(lo, hi));
      theta_max_(a) = std::min(theta_max_(a), std::max(lo, hi));
    }
  }
  J_q_.resize(6, n);
}

FingerKinematics FingerKinematics::FromDefaultUrdf(const std::string& urdf_path) {
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(4, 3);
  C(0, 0) = 1.0;  // abduction
  C(1, 1) = 1.0;  // proximal
  C(2, 2) = 1.0;  // distal_1
  C(3, 2) = 1.0;  // distal_2 coupled 1:1 to distal_1
  return FingerKinematics(urdf_path, "finger_base", "finger_tip", C);
}

Eigen::VectorXd FingerKinematics::JointAngles(const Eigen::VectorXd& theta) const {
  if (theta.size() != coupling_.cols() || !theta.allFinite()) {
    throw std::invalid_argument("FingerKinematics: theta must have " + std::to_string(coupling_.cols()) +
                                " finite entries, got " + std::to_string(theta.size()));
  }
  return coupling_ * theta;
}

Eigen::Vector3d FingerKinematics::CalcTipPosition(const Eigen::VectorXd& theta) const {
  return chain_.CalcPose(JointAngles(theta)).translation();
}

Eigen::Isometry3d FingerKinematics::CalcTipPose(const Eigen::VectorXd& theta) const {
  return chain_.CalcPose(JointAngles(theta));
}

Eigen::MatrixXd FingerKinematics::CalcTipJacobian(const Eigen::VectorXd& theta) const {
  Eigen::Isometry3d X_HT;
  chain_.CalcPoseAndJacobian(JointAngles(theta), X_HT, J_q_);
  // chain rule through the coupling: ∂p/∂θ = ∂p/∂q · C
  return J_q_.topRows<3>() * coupling_;
}

double FingerKinematics::CalcSigmaMin(const Eigen::VectorXd& theta) const {
  const Eigen::MatrixXd J = CalcTipJacobian(theta);
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(J * J.transpose(), Eigen::EigenvaluesOnly);
  return std::sqrt(std::max(0.0, eig.eigenvalues()(0)));
}

Eigen::VectorXd FingerKinematics::CalcJointTorques(const Eigen::VectorXd& theta, const Eigen::Vector3d& f_H) const {
  return CalcTipJacobian(theta).transpose() * f_H;
}

Eigen::Vector3d FingerKinematics::EstimateTipForce(const Eigen::VectorXd& theta, const Eigen::VectorXd& tau,
                                                   const ForceEstimateOptions& options) const {
  if (tau.size() != coupling_.cols() || !tau.allFinite()) {
    throw std::invalid_argument("FingerKinematics: tau must have " + std::to_string(coupling_.cols()) +
                                " finite entries, got " + std::to_string(tau.size()));
  }
  const Eigen::MatrixXd J = CalcTipJacobian(theta);
  // variable damping from the smallest singular value of J (eigenvalues of J Jᵀ are σ²)
  const Eigen::Matrix3d A = J * J.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(A, Eigen::EigenvaluesOnly);
  const double sigma_min = std::sqrt(std::max(0.0, eig.eigenvalues()(0)));
  const double eps = options.singular_threshold_m;
  double lambda2 = 0.0;
  if (sigma_min < eps) lambda2 = options.max_damping_m * options.max_damping_m * (1.0 - (sigma_min / eps) * (sigma_min / eps));
  // f = (J Jᵀ + λ² I)⁻¹ J τ: the minimum of |Jᵀ f − τ|² + λ² |f|²
  return (A + lambda2 * Eigen::Matrix3d::Identity()).ldlt().solve(J * tau);
}

}  // namespace oms::robot
