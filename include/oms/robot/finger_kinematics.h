#pragma once

#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "oms/robot/kinematic_chain.h"

namespace oms::robot {

/// Options of FingerKinematics::EstimateTipForce.
struct ForceEstimateOptions {
  /// Damped least squares f = (J Jᵀ + λ² I)⁻¹ J τ with λ² = λ_max² (1 − (σ_min/ε)²) below σ_min < ε, else 0:
  /// exact where the finger Jacobian is well conditioned, bounded near its singularities (straight finger).
  double singular_threshold_m = 0.002;  ///< ε [m] (σ of J, m per rad)
  double max_damping_m = 0.0005;        ///< λ_max [m]
};

/// The pushing finger as its own short chain at the flange (sec. A.2.3.1): abduction, proximal and two coupled
/// distal joints, 4 joints q driven by 3 actuators θ through the coupling matrix C (4 × 3), q = C θ. Frames: H the
/// finger base (root of the chain, on the hand), T the fingertip centre. Metres, radians, N, N·m.
///
/// Joint torques of a fingertip force f_H (force applied BY the environment on the tip, in H), quasi-static and
/// ignoring the finger's weight: τ = J_θᵀ f_H with J_θ = J_q,v C (3 × 3), J_q,v the position rows of the chain's
/// Jacobian. The torque sensors sit on the 3 actuated axes.
class FingerKinematics {
 public:
  /// The finger chain `root_link` → `tip_link` of the URDF file; `coupling` is C (joints × actuators).
  /// @throws std::runtime_error for a missing/malformed URDF; std::invalid_argument unless C has as many rows as
  ///         the chain has joints and 1..rows columns, all finite.
  FingerKinematics(const std::string& urdf_path, const std::string& root_link, const std::string& tip_link,
                   const Eigen::MatrixXd& coupling);

  /// The finger of models/robot/kuka_lwr4_finger.urdf: finger_base → finger_tip, C = [1 0 0; 0 1 0; 0 0 1; 0 0 1]
  /// (distal_2 = distal_1).
  static FingerKinematics FromDefaultUrdf(const std::string& urdf_path);

  int num_actuators() const { return static_cast<int>(coupling_.cols()); }
  const Eigen::MatrixXd& coupling() const { return coupling_; }  ///< C, q = C θ
  Eigen::VectorXd theta_min() const { return theta_min_; }       ///< actuator limits from the joint limits [rad]
  Eigen::VectorXd theta_max() const { return theta_max_; }

  /// Tip position p_HT for actuator angles θ.
  Eigen::Vector3d CalcTipPosition(const Eigen::VectorXd& theta) const;
  /// Tip pose X_HT (the locked-finger tool frame of the arm).
  Eigen::Isometry3d CalcTipPose(const Eigen::VectorXd& theta) const;
  /// J_θ = ∂p_HT/∂θ (3 × actuators) [m/rad].
  Eigen::MatrixXd CalcTipJacobian(const Eigen::VectorXd& theta) const;
  /// Smallest singular value of J_θ [m/rad].
  double CalcSigmaMin(const Eigen::VectorXd& theta) const;
  /// τ = J_θᵀ f_H [N·m].
  Eigen::VectorXd CalcJointTorques(const Eigen::VectorXd& theta, const Eigen::Vector3d& f_H) const;
  /// The tip force from actuator torques by (damped) least squares of τ = J_θᵀ f (see ForceEstimateOptions).
  /// @throws std::invalid_argument for non-finite or wrongly sized torques.
  /// Singular where the tip lies on the abduction axis or the finger is straight (σ_min → 0).
  Eigen::Vector3d EstimateTipForce(const Eigen::VectorXd& theta, const Eigen::VectorXd& tau,
                                   const ForceEstimateOptions& options = ForceEstimateOptions()) const;

 private:
  Eigen::VectorXd JointAngles(const Eigen::VectorXd& theta) const;

  KinematicChain chain_;
  Eigen::MatrixXd coupling_;
  Eigen::VectorXd theta_min_, theta_max_;
  mutable Jacobian J_q_;  // workspace
};

}  // namespace oms::robot
