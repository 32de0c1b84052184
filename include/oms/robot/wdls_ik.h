#pragma once

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "oms/robot/kinematic_chain.h"
#include "oms/robot/vector_field.h"

namespace oms::robot {

/// Options of WdlsIk (docs/robot.md, "Velocity IK").
struct WdlsIkOptions {
  /// Task weights: the angular rows are multiplied by this length [m], so 1 rad/s of rotation error costs as much
  /// as rotation_weight_m m/s of translation error.
  double rotation_weight_m = 0.3;
  /// Variable damping: λ² = λ_max² (1 − (σ_min/ε)²) when the smallest singular value σ_min of the weighted
  /// Jacobian is below ε, else 0 (Nakamura/Maciejewski). ε and λ_max in m/rad.
  double singular_threshold = 0.05;
  double max_damping = 0.05;
  /// Joint-limit weight profile (fig. A.11): w = 1 when the margin to the nearer limit is ≥ full_weight_margin,
  /// w = 0 when ≤ zero_weight_margin, a half cosine in between. Only joints moving toward their nearer limit
  /// are down-weighted. Radians.
  double full_weight_margin_rad = 0.35;
  double zero_weight_margin_rad = 0.03;
  /// Null-space motion toward the middle of the joint ranges: z = −k (q − q_mid)/(half range) [rad/s].
  double null_space_gain_per_s = 0.3;
};

/// Weighted damped least squares velocity IK with joint-limit weighting and null-space motion:
///   q̇ = z + W Jₓᵀ (Jₓ W Jₓᵀ + λ² I)⁻¹ (Vₓ − Jₓ z),
/// Jₓ, Vₓ the task-weighted Jacobian and twist, W = diag(w) the joint-limit weights, z the null-space motion.
/// The result is then scaled into the joint velocity limits and clipped so q + q̇ dt stays within the limits.
/// Preallocated: Solve allocates nothing.
class WdlsIk {
 public:
  /// @throws std::invalid_argument for mismatched or non-finite limits or bad options.
  WdlsIk(const Eigen::VectorXd& q_min, const Eigen::VectorXd& q_max, const Eigen::VectorXd& qdot_max,
         const WdlsIkOptions& options = WdlsIkOptions());

  /// Joint velocities [rad/s] realizing the twist V_W (v; ω of the tip, in W) with Jacobian J_W at q, for a step
  /// dt [s]. The reference stays valid until the next call.
  const Eigen::VectorXd& Solve(const Jacobian& J_W, const Twist6& V_W, const Eigen::VectorXd& q, double dt);

  double last_sigma_min() const { return sigma_min_; }  ///< σ_min of the weighted Jacobian at the last Solve
  double last_damping() const { return lambda_; }       ///< λ used at the last Solve
  const Eigen::VectorXd& last_weights() const { return w_; }

  /// The profile of fig. A.11 for one joint: margin to the nearer limit [rad] → weight in [0, 1].
  double CalcLimitWeight(double margin_rad) const;

 private:
  void SolveWeighted(const Twist6& V_x);

  WdlsIkOptions options_;
  Eigen::VectorXd q_min_, q_max_, qdot_max_, q_mid_, half_range_;
  // workspaces
  Jacobian J_x_, JW_;
  Eigen::VectorXd w_, z_, qdot_, tmp_;
  Eigen::Matrix<double, 6, 6> A_;
  Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt_;
  double sigma_min_ = 0.0, lambda_ = 0.0;
};

}  // namespace oms::robot
