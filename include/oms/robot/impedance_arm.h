#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "oms/robot/kinematic_chain.h"

namespace oms::robot {

/// Joint impedance of a simulated arm: each joint i a spring K_i and damper D_i pulling it to its commanded angle,
/// with an effective inertia I_i (the LWR 4 runs such a joint impedance controller; the thesis pushed with it).
/// Units: N·m/rad, N·m·s/rad, kg·m².
struct ImpedanceParams {
  double stiffness_Nm_per_rad = 1000.0;
  double inertia_kgm2 = 0.5;
  /// the damping ratio ζ: D_i = 2 ζ √(K_i I_i) (1: critically damped)
  double damping_ratio = 1.0;
  /// @throws std::invalid_argument naming the field unless each value is finite and > 0.
  void Validate() const;
};

/// A joint-level simulated arm that a push or a hand can deflect: I q̈ = K (q_d − q) − D q̇ + J_vᵀ f, with q_d the
/// commanded joint angles (e.g. the IK's integrated solution) and f an external force at the tip (W). Integrated by
/// semi-implicit Euler; the joints stop at their limits. Step and CalcTipCompliance allocate nothing.
class ImpedanceArm {
 public:
  /// @throws std::invalid_argument for a q0 of the wrong size, non-finite, or outside the limits, or bad params.
  ImpedanceArm(const KinematicChain& chain, const Eigen::VectorXd& q0, const ImpedanceParams& params = {});

  /// One step of `dt_s` towards the commanded angles q_d under the tip force f_W [N].
  /// @throws std::invalid_argument for a wrong size, non-finite input or dt ≤ 0.
  void Step(const Eigen::VectorXd& q_d, const Eigen::Vector3d& f_W, double dt_s);

  const Eigen::VectorXd& q() const { return q_; }
  const Eigen::VectorXd& qdot() const { return qdot_; }
  /// Tip position p_WT [m] at the current angles.
  Eigen::Vector3d CalcTipPosition() const;
  /// The tip's static compliance at the current angles, C = J_v K⁻¹ J_vᵀ [m/N]: a small constant force f moves the
  /// tip by C f once the arm has settled.
  Eigen::Matrix3d CalcTipCompliance() const;

 private:
  KinematicChain chain_;
  ImpedanceParams params_;
  Eigen::VectorXd q_, qdot_;
  double damping_;
  mutable Jacobian J_;
  mutable Eigen::Isometry3d X_WT_;
  Eigen::VectorXd tau_;
};

}  // namespace oms::robot
