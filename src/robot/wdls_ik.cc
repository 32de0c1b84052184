#include "oms/robot/wdls_ik.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include <Eigen/Eigenvalues>

namespace oms::robot {

WdlsIk::WdlsIk(const Eigen::VectorXd& q_min, const Eigen::VectorXd& q_max, const Eigen::VectorXd& qdot_max,
               const WdlsIkOptions& options)
    : options_(options), q_min_(q_min), q_max_(q_max), qdot_max_(qdot_max) {
  // limits: same size, finite, ordered; options positive
  const auto n = q_min.size();
  if (n < 1 || q_max.size() != n || qdot_max.size() != n || !q_min.allFinite() || !q_max.allFinite() ||
      !((q_max - q_min).array() > 0.0).all() || !(qdot_max.array() > 0.0).all()) {
    std::ostringstream msg;
    msg << "WdlsIk: joint limits must be finite with q_min < q_max and qdot_max > 0, sizes " << q_min.size() << ", "
        << q_max.size() << ", " << qdot_max.size();
    throw std::invalid_argument(msg.str());
  }
  if (!(options.rotation_weight_m > 0.0) || !(options.singular_threshold > 0.0) || !(options.max_damping >= 0.0) ||
      !(options.full_weight_margin_rad > options.zero_weight_margin_rad) ||
      !(options.zero_weight_margin_rad >= 0.0) || !(options.null_space_gain_per_s >= 0.0)) {
    throw std::invalid_argument(
        "WdlsIk: options need rotation_weight_m > 0, singular_threshold > 0, max_damping >= 0, "
        "full_weight_margin_rad > zero_weight_margin_rad >= 0, null_space_gain_per_s >= 0");
  }
  q_mid_ = 0.5 * (q_min + q_max);
  half_range_ = 0.5 * (q_max - q_min);
  J_x_.resize(6, n);
  JW_.resize(6, n);
  tmp_.setZero(n);
  w_.setOnes(n);
  z_.setZero(n);
  qdot_.setZero(n);
}

double WdlsIk::CalcLimitWeight(double margin_rad) const {
  const double m0 = options_.zero_weight_margin_rad, m1 = options_.full_weight_margin_rad;
  if (margin_rad <= m0) return 0.0;
  if (margin_rad >= m1) return 1.0;
  return 0.5 * (1.0 - std::cos(M_PI * (margin_rad - m0) / (m1 - m0)));
}

void WdlsIk::SolveWeighted(const Twist6& V_x) {
  // A = Jₓ W Jₓᵀ; its eigenvalues are the squared singular values of Jₓ W^½
  JW_.noalias() = J_x_ * w_.asDiagonal();
  A_.noalias() = JW_ * J_x_.transpose();
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, 6, 6>> eig(A_, Eigen::EigenvaluesOnly);
  sigma_min_ = std::sqrt(std::max(0.0, eig.eigenvalues()(0)));
  // variable damping below the singular threshold
  const double eps = options_.singular_threshold;
  double lambda2 = 0.0;
  if (sigma_min_ < eps) {
    lambda2 = options_.max_damping * options_.max_damping * (1.0 - (sigma_min_ / eps) * (sigma_min_ / eps));
  }
  lambda_ = std::sqrt(lambda2);
  A_.diagonal().array() += lambda2;
  ldlt_.compute(A_);
  // q̇ = z + W Jₓᵀ A⁻¹ (Vₓ − Jₓ z)
  Twist6 rhs = V_x;
  rhs.noalias() -= J_x_ * z_;
  const Twist6 y = ldlt_.solve(rhs);
  tmp_.noalias() = J_x_.transpose() * y;
  qdot_ = z_ + w_.cwiseProduct(tmp_);
}

const Eigen::VectorXd& WdlsIk::Solve(const Jacobian& J_W, const Twist6& V_W, const Eigen::VectorXd& q, double dt) {
  const auto n = q_min_.size();
  if (J_W.cols() != n || q.size() != n) {
    throw std::invalid_argument("WdlsIk: J_W has " + std::to_string(J_W.cols()) + " columns and q " +
                                std::to_string(q.size()) + " entries, expected " + std::to_string(n));
  }
  // task weighting: angular rows in metres
  const double rho = options_.rotation_weight_m;
  J_x_.topRows<3>() = J_W.topRows<3>();
  J_x_.bottomRows<3>() = rho * J_W.bottomRows<3>();
  Twist6 V_x = V_W;
  V_x.tail<3>() *= rho;

  // null-space motion toward mid-range; joint-limit weights from the margins (fig. A.11)
  z_ = -options_.null_space_gain_per_s * ((q - q_mid_).array() / half_range_.array()).matrix();
  for (Eigen::Index j = 0; j < n; ++j) {
    w_(j) = CalcLimitWeight(std::min(q(j) - q_min_(j), q_max_(j) - q(j)));
  }
  SolveWeighted(V_x);
  // joints moving away from their nearer limit get their full weight back, then solve again
  bool changed = false;
  for (Eigen::Index j = 0; j < n; ++j) {
    const bool upper_nearer = q_max_(j) - q(j) < q(j) - q_min_(j);
    const bool away = upper_nearer ? qdot_(j) < 0.0 : qdot_(j) > 0.0;
    if (w_(j) < 1.0 && away) {
      w_(j) = 1.0;
      changed = true;
    }
  }
  if (changed) SolveWeighted(V_x);

  // velocity limits: scale the whole vector (keeps the direction of the motion)
  double scale = 1.0;
  for (Eigen::Index j = 0; j < n; ++j) scale = std::min(scale, qdot_max_(j) / std::max(std::abs(qdot_(j)), 1e-300));
  qdot_ *= scale;
  // position limits: never step beyond a limit
  if (dt > 0.0) {
    for (Eigen::Index j = 0; j < n; ++j) {
      qdot_(j) = std::clamp(qdot_(j), (q_min_(j) - q(j)) / dt, (q_max_(j) - q(j)) / dt);
    }
  }
  return qdot_;
}

}  // namespace oms::robot
