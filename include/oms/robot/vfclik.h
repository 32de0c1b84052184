#pragma once

#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "oms/robot/kinematic_chain.h"
#include "oms/robot/vector_field.h"
#include "oms/robot/wdls_ik.h"

namespace oms::robot {

/// Mount of the arm base B in W, like TUM-Rosie's right arm: p_WB = (0.385, −0.057, 1.154) m; the base z axis
/// (joint 1) points forward-right and down (docs/robot.md, "Frames"), so the elbow-up arm reaches the table region
/// x 0.5–1.0 m, y −0.5–0.1 m.
Eigen::Isometry3d CalcRosieRightArmMount();

/// The repository's URDF (models/robot/kuka_lwr4_finger.urdf): $OMS_ROBOT_URDF if set, else the file in the
/// source tree this library was built from.
std::string DefaultRobotUrdfPath();

/// The finger's nominal actuator angles (abduction, proximal, distal) when it is the arm's tool [rad]: a slightly
/// bent finger (0, 0.35, 0.35).
Eigen::Vector3d NominalFingerTheta();

/// The arm lwr_base_link → finger_tip of the URDF, finger joints locked at θ (q = C θ), mounted at X_WB: the
/// fingertip is the tool frame T (fig. A.12). @throws as KinematicChain::FromUrdfFile.
KinematicChain LoadArmWithFinger(const std::string& urdf_path, const Eigen::Vector3d& finger_theta,
                                 const Eigen::Isometry3d& X_WB);

/// Vector-field closed-loop inverse kinematics (VFclik, sec. A.2.2, fig. A.9): each cycle, forward kinematics of
/// the current q gives the tool pose X_WT, the vector field gives the tool twist, weighted DLS gives q̇.
/// Allocates nothing per cycle (after construction).
class VfClik {
 public:
  VfClik(KinematicChain arm, VectorField field, const WdlsIkOptions& ik_options = WdlsIkOptions());

  VectorField& field() { return field_; }
  const VectorField& field() const { return field_; }
  const KinematicChain& arm() const { return arm_; }
  const WdlsIk& ik() const { return ik_; }

  /// One cycle at joint angles q: the joint velocities [rad/s] for the step dt [s] (valid until the next call).
  const Eigen::VectorXd& Step(const Eigen::VectorXd& q, double dt);
  const Eigen::Isometry3d& last_X_WT() const { return X_WT_; }  ///< tool pose at the last Step's q
  const Twist6& last_twist() const { return V_WT_; }            ///< commanded tool twist at the last Step

 private:
  KinematicChain arm_;
  VectorField field_;
  WdlsIk ik_;
  Jacobian J_W_;
  Eigen::Isometry3d X_WT_ = Eigen::Isometry3d::Identity();
  Twist6 V_WT_ = Twist6::Zero();
};

}  // namespace oms::robot
