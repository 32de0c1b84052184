#pragma once

#include <vector>

#include <Eigen/Core>

#include "oms/geometry/pose2.h"
#include "oms/geometry/twist2.h"
#include "oms/geometry/wrench2.h"
#include "oms/mechanics/coulomb_friction.h"
#include "oms/mechanics/pressure_distribution.h"
#include "oms/sim/sliding_physics.h"
#include "oms/sim/table_friction.h"

namespace oms::sim {

/// Tolerances and iteration limits of ExactSlidingPhysics::Solve.
struct ExactSlidingPhysicsOptions {
  /// Sticking: stop when |torque about C| ≤ torque_tolerance · m_ref (m_ref = Σ μ_k,i w_i |r_i|).
  double torque_tolerance = 1e-12;
  /// Sliding: stop when the residual of the 4 equations, in N, is ≤ force_tolerance · f_max_kinetic().
  double force_tolerance = 1e-11;
  int max_sticking_iterations = 60;  ///< safeguarded Newton steps in s (each halves the bracket at worst)
  int max_sliding_iterations = 20;   ///< damped Newton steps on (V, λ); 0 goes straight to the fallback
  int max_fallback_iterations = 100; ///< outer bracketing steps of the sliding fallback
};

/// The load of the exact limit surface with per-point friction and its derivative (see CalcLoad).
struct ExactLoad {
  geometry::Wrench2 W_kinetic_O;                    ///< Σ μ_k,i w_i v̂_i, torque about O [N, N·m]
  geometry::Wrench2 W_static_O;                     ///< Σ μ_s,i w_i v̂_i, same twist [N, N·m]
  Eigen::Matrix3d dW_dV = Eigen::Matrix3d::Zero();  ///< ∂W_kinetic/∂V [N·s/m, N·s, N·m·s]
};

/// The `exact` truth's physics: a point finger pushing an object whose support slides on the table by Coulomb
/// friction integrated point by point (seed eq. 4.2 with per-point friction), with what the controller's model does
/// not know: a non-uniform pressure (centre of mass off the centroid), table friction varying over the table
/// (TableFriction patches, sampled under every support point at the current pose), static vs kinetic coefficients at
/// the table and at the finger, and a finger–object friction that differs from the catalog's nominal.
///
/// All vectors in the object frame O (the model's frame: the geometric centre; the true centre of pressure may be
/// elsewhere). For a twist V = (vx, vy, ω) point i at r_i moves with v_i = D_i V = (vx − ω y_i, vy + ω x_i) and the
/// load that keeps the object sliding is
///   W(V) = Σ μ_i w_i C_i v̂_i,   C_i = D_iᵀ = [I₂; r_i⊥ᵀ]                                   (eq. 4.2, 4.11, 4.18)
///   ∂W/∂V = Σ μ_i w_i D_iᵀ (I − v̂_i v̂_iᵀ)/|v_i| D_i = Σ μ_i w_i g_i g_iᵀ/|v_i|³,  g_i = (v_iy, −v_ix, −r_i·v_i).
/// The finger at C = p_OC applies a pure force F with F_O = C(p_OC) F. Sticking: D(p_OC) V = v_F and the torque of
/// W about C vanishes. If that force leaves the finger's friction cone, the finger slips on the violated edge
/// u± = n ± μ_k t: W(V) = λ C(p_OC) u±, λ > 0, n·D V = n·v_F. Stick/slip rules and the solvers: docs/exact_truth.md.
///
/// Stateful (not thread-safe): per-point friction at the last pose, the warm start (the previous solution's twist
/// direction) and the finger's stick/slip state (static friction to stay stuck, kinetic while slipping).
/// Solve, SetPose (without patches) and CalcLoad allocate nothing.
class ExactSlidingPhysics final : public SlidingPhysics {
 public:
  /// @param pressure   normal force of the support in O (e.g. PressureDistribution::Linear for a centre-of-mass
  ///                   offset)
  /// @param table      object–table friction over the table
  /// @param mu_finger  finger–object coefficients (0 ≤ μ_k ≤ μ_s)
  /// The per-point friction starts at the pose X_WO = identity (call SetPose to place the object).
  /// @throws std::invalid_argument for invalid finger coefficients, invalid options (tolerances < 0 or not finite,
  ///         iteration limits < 0, or max_sticking_iterations < 1), or a support with all its force at O.
  ExactSlidingPhysics(mechanics::PressureDistribution pressure, TableFriction table,
                      mechanics::FrictionCoefficients mu_finger,
                      ExactSlidingPhysicsOptions options = ExactSlidingPhysicsOptions());

  /// Quasi-static contact solution at pose X_WO (per-point table friction refreshed at that pose first).
  /// Modes: kSeparating (v_F·n ≤ 0, or no sliding solution presses: zero twist, zero forces, zero slip),
  /// kSticking, kSlidingPositive/Negative (slip along ±t, force on the edge n ± μ_k t).
  /// F_C_O is the finger force at kinetic table friction, F_static_C_O the same twist's at static friction,
  /// v_slip_O = v_F − D V; iterations counts load evaluations.
  /// @throws std::invalid_argument for non-finite inputs or a zero normal.
  ContactSolution Solve(const geometry::Pose2& X_WO, const Eigen::Vector2d& p_OC, const Eigen::Vector2d& n_C_O,
                        const Eigen::Vector2d& v_F_O) override;

  /// Σ μ_k,i w_i at the current pose (the pose of the last Solve or SetPose) [N].
  double f_max_kinetic() const override { return f_kinetic_; }
  /// Σ μ_s,i w_i / Σ μ_k,i w_i at the current pose (= μ_s/μ_k for uniform friction).
  double static_to_kinetic() const override { return f_static_ / f_kinetic_; }

  /// Samples the table friction under every support point at pose X_WO. Without patches this is a no-op.
  /// @throws std::invalid_argument for a non-finite pose.
  void SetPose(const geometry::Pose2& X_WO);
  /// Forgets the warm start and the finger's slip state (the next Solve is a cold start from rest).
  void ResetWarmStart();

  /// The loads of the twist V_O at the current per-point friction, with the analytic Jacobian of the kinetic one.
  /// @throws std::invalid_argument for a zero or non-finite twist.
  ExactLoad CalcLoad(const geometry::Twist2& V_O) const;

  const mechanics::PressureDistribution& pressure() const { return pressure_; }
  const TableFriction& table() const { return table_; }
  const mechanics::FrictionCoefficients& mu_finger() const { return mu_finger_; }
  /// Kinetic and static table coefficient under support point i at the current pose.
  const std::vector<double>& mu_kinetic_per_point() const { return mu_k_; }
  const std::vector<double>& mu_static_per_point() const { return mu_s_; }

 private:
  // unchecked kinetic load and Jacobian of a twist whose largest component is O(1) (static load only for a uniform
  // table), and the static load alone
  ExactLoad Load(double vx, double vy, double w) const;
  geometry::Wrench2 StaticLoad(double vx, double vy, double w) const;
  void RefreshFriction(const geometry::Pose2& X_WO);

  mechanics::PressureDistribution pressure_;
  TableFriction table_;
  mechanics::FrictionCoefficients mu_finger_;
  ExactSlidingPhysicsOptions options_;

  // per-point friction and the products μ w the load loop reads (allocated once)
  std::vector<double> mu_k_, mu_s_, mkw_, msw_;
  double f_kinetic_ = 0.0;
  double f_static_ = 0.0;
  double m_ref_ = 0.0;  // Σ μ_k,i w_i |r_i| [N·m]
  double k_ = 0.0;      // 1/length of the bracket parametrization, f/m [1/m]
  geometry::Pose2 last_pose_;
  bool friction_valid_ = false;

  // warm start: the sticking parameter s and the last sliding twist (direction), and the finger's slip state
  bool has_stick_guess_ = false;
  double stick_s_ = 0.0;
  bool has_slide_guess_ = false;
  mechanics::ContactMode slide_mode_ = mechanics::ContactMode::kSeparating;
  Eigen::Vector3d slide_V_ = Eigen::Vector3d::Zero();
  bool finger_slipping_ = false;
};

}  // namespace oms::sim
