#include "oms/robot/vfclik.h"

#include <cmath>
#include <cstdlib>
#include <filesystem>

namespace oms::robot {
namespace {

// the mount orientation (docs/robot.md): yaw of the base about W z, then the tilt of the base z from W z
constexpr double kMountYawRad = -60.0 * M_PI / 180.0;
constexpr double kMountTiltRad = 15.0 * M_PI / 180.0;

}  // namespace

Eigen::Isometry3d CalcRosieRightArmMount() {
  // base z (joint 1) forward-right and down: yaw about W z, then tilt of the base z away from W z
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.translation() = Eigen::Vector3d(0.385, -0.057, 1.154);
  X_WB.linear() = (Eigen::AngleAxisd(kMountYawRad, Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(kMountTiltRad, Eigen::Vector3d::UnitY()))
                      .toRotationMatrix();
  return X_WB;
}

std::string DefaultRobotUrdfPath() {
  if (const char* env = std::getenv("OMS_ROBOT_URDF"); env != nullptr && env[0] != '\0') return env;
  // this file is <source>/src/robot/vfclik.cc
  const std::filesystem::path here(__FILE__);
  return (here.parent_path().parent_path().parent_path() / "models" / "robot" / "kuka_lwr4_finger.urdf").string();
}

Eigen::Vector3d NominalFingerTheta() { return {0.0, 0.35, 0.35}; }

KinematicChain LoadArmWithFinger(const std::string& urdf_path, const Eigen::Vector3d& finger_theta,
                                 const Eigen::Isometry3d& X_WB) {
  // the finger's coupling: distal_2 follows distal_1
  ChainSpec spec{"lwr_base_link",
                 "finger_tip",
                 {{"finger_abduction", finger_theta(0)},
                  {"finger_proximal", finger_theta(1)},
                  {"finger_distal_1", finger_theta(2)},
                  {"finger_distal_2", finger_theta(2)}}};
  KinematicChain arm = KinematicChain::FromUrdfFile(urdf_path, spec);
  arm.set_X_WR(X_WB);
  return arm;
}

VfClik::VfClik(KinematicChain arm, VectorField field, const WdlsIkOptions& ik_options)
    : arm_(std::move(arm)),
      field_(std::move(field)),
      ik_(arm_.q_min(), arm_.q_max(), arm_.qdot_max(), ik_options),
      J_W_(6, arm_.num_joints()) {}

const Eigen::VectorXd& VfClik::Step(const Eigen::VectorXd& q, double dt) {
  // forward kinematics → vector field → weighted DLS
  arm_.CalcPoseAndJacobian(q, X_WT_, J_W_);
  V_WT_ = field_.CalcTwist(X_WT_);
  return ik_.Solve(J_W_, V_WT_, q, dt);
}

}  // namespace oms::robot
