#include "oms/robot/arm_finger.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "oms/robot/reach.h"
#include "oms/robot/vfclik.h"
#include "oms/sim/random.h"

namespace oms::robot {
namespace {

// stream of the torque sensors' scale factors and offsets, and of their noise
constexpr std::uint64_t kSensorDrawStream = 0x746f72717565ULL;   // "torque"
constexpr std::uint64_t kSensorNoiseStream = 0x6e6f697365ULL;    // "noise"

void CheckOptions(const Eigen::Vector3d& p_WT_start, const ArmFingerOptions& o) {
  std::ostringstream msg;
  if (!p_WT_start.allFinite()) {
    msg << "ArmFinger: the start must be finite, got (" << p_WT_start.transpose() << ")";
  } else if (!o.finger_theta.allFinite()) {
    msg << "ArmFinger: the finger posture must be finite";
  } else if (!(o.orientation_gain_per_s >= 0.0) || !std::isfinite(o.orientation_gain_per_s)) {
    msg << "ArmFinger: orientation gain must be >= 0, got " << o.orientation_gain_per_s;
  } else if (!(o.gain_spread >= 0.0 && o.gain_spread < 1.0)) {
    msg << "ArmFinger: gain spread must be in [0, 1), got " << o.gain_spread;
  } else if (!(o.offset_spread_Nm >= 0.0) || !std::isfinite(o.offset_spread_Nm)) {
    msg << "ArmFinger: offset spread must be >= 0, got " << o.offset_spread_Nm;
  } else if (!(o.torque_noise_std_Nm >= 0.0) || !std::isfinite(o.torque_noise_std_Nm)) {
    msg << "ArmFinger: torque noise must be >= 0, got " << o.torque_noise_std_Nm;
  } else if (!(o.calibration_mass_kg > 0.0) || !std::isfinite(o.calibration_mass_kg) ||
             o.calibration_samples < 1 || o.torque_readings_averaged < 1) {
    msg << "ArmFinger: calibration needs a mass > 0 and >= 1 sample, got " << o.calibration_mass_kg << " kg, "
        << o.calibration_samples << " (and >= 1 torque reading per estimate)";
  }
  if (!msg.str().empty()) throw std::invalid_argument(msg.str());
}

// the unknown scale factors and offsets of the three sensors, drawn from the seed
TorqueSensorParams DrawSensorParams(const ArmFingerOptions& o) {
  sim::Rng rng(o.seed, kSensorDrawStream);
  TorqueSensorParams p;
  for (int i = 0; i < 3; ++i) p.gain(i) = 1.0 + o.gain_spread * (2.0 * rng.Uniform01() - 1.0);
  for (int i = 0; i < 3; ++i) p.offset_Nm(i) = o.offset_spread_Nm * (2.0 * rng.Uniform01() - 1.0);
  p.noise_std_Nm = o.torque_noise_std_Nm;
  return p;
}

unsigned NoiseSeed(const ArmFingerOptions& o) {
  return static_cast<unsigned>(sim::StreamSeed(o.seed, kSensorNoiseStream) & 0xffffffffULL);
}

WdlsIkOptions YieldOptions(const ArmFingerOptions& o) {
  WdlsIkOptions y = o.ik;
  y.rotation_weight_m = o.yield_rotation_weight_m;
  y.max_damping = o.yield_max_damping;
  return y;
}

KinematicChain LoadArm(const Eigen::Vector3d& p_WT_start, const ArmFingerOptions& o) {
  CheckOptions(p_WT_start, o);
  const std::string path = o.urdf_path.empty() ? DefaultRobotUrdfPath() : o.urdf_path;
  return LoadArmWithFinger(path, o.finger_theta, CalcRosieRightArmMount());
}

}  // namespace

ArmFinger::ArmFinger(const Eigen::Vector3d& p_WT_start, const ArmFingerOptions& options)
    : options_(options),
      arm_(LoadArm(p_WT_start, options)),
      finger_(FingerKinematics::FromDefaultUrdf(options.urdf_path.empty() ? DefaultRobotUrdfPath()
                                                                          : options.urdf_path)),
      ik_(arm_.q_min(), arm_.q_max(), arm_.qdot_max(), options.ik),
      ik_yield_(arm_.q_min(), arm_.q_max(), arm_.qdot_max(), YieldOptions(options)),
      R_WG_(FingerDownOrientation()),
      p_WT_start_(p_WT_start),
      qdot_(Eigen::VectorXd::Zero(arm_.num_joints())),
      J_W_(6, arm_.num_joints()),
      sensors_(DrawSensorParams(options), NoiseSeed(options)) {
  // the start configuration: VFclik from home to the start point, finger down, tightly; tilted away from the
  // shoulder where finger-down does not reach
  Eigen::Vector3d away = p_WT_start - arm_.X_WR().translation();  // from the arm's base B, horizontally
  away.z() = 0.0;
  away = away.norm() > 1e-9 ? away.normalized() : Eigen::Vector3d::UnitX();
  const Eigen::Vector3d tilt_axis = (-Eigen::Vector3d::UnitZ()).cross(away).normalized();
  ReachRequest reach;
  reach.p_WT_goal = p_WT_start;
  reach.time_limit_s = options.start_time_limit_s;
  reach.position_tolerance_m = options.start_position_tolerance_m;
  reach.orientation_tolerance_rad = options.start_orientation_tolerance_rad;
  ReachResult r;
  bool reached = false;
  const int tilts = options.tilt_step_rad > 0.0
                        ? static_cast<int>(std::floor(options.max_tilt_rad / options.tilt_step_rad + 1e-9))
                        : 0;
  for (int k = 0; k <= tilts && !reached; ++k) {
    tilt_rad_ = k * options.tilt_step_rad;
    R_WG_ = Eigen::AngleAxisd(tilt_rad_, tilt_axis).toRotationMatrix() * FingerDownOrientation();
    reach.R_WG = R_WG_;
    r = RunReachFrom(reach, arm_, HomeJointAngles());
    reached = r.reached || (r.position_error_mm <= 1e3 * options.start_accept_position_m &&
                            r.orientation_error_deg <= options.start_accept_orientation_rad * 180.0 / M_PI);
  }
  if (!reached) {
    std::ostringstream msg;
    msg << "arm: the fingertip start (" << p_WT_start.x() << ", " << p_WT_start.y() << ", " << p_WT_start.z()
        << ") m is not reachable with the finger down or tilted up to " << options.max_tilt_rad * 180.0 / M_PI
        << " deg (" << ToString(r.status) << ", " << r.position_error_mm << " mm, " << r.orientation_error_deg
        << " deg off)";
    throw std::runtime_error(msg.str());
  }
  q_ = r.q_final;
  arm_.CalcPoseAndJacobian(q_, X_WT_, J_W_);
  p_WT_actual_ = X_WT_.translation();
  if (options.joint_impedance) impedance_.emplace(arm_, q_, options.impedance);

  // the finger at its pushing posture, then the thesis' calibration with the known weight (sec. A.2.3.1)
  const Eigen::Vector3d& theta = options.finger_theta;
  R_HT_ = finger_.CalcTipPose(theta).linear();
  const std::array<Eigen::Matrix3d, 3> R_WH = PlanCalibrationOrientations(finger_, theta);
  std::array<Eigen::Vector3d, 3> loaded, unloaded;
  const double n = static_cast<double>(options.calibration_samples);
  for (size_t k = 0; k < 3; ++k) {
    const Eigen::Vector3d f_H = R_WH[k].transpose() * Eigen::Vector3d(0, 0, -options.calibration_mass_kg * kGravity);
    const Eigen::Vector3d tau = finger_.CalcJointTorques(theta, f_H);
    loaded[k].setZero();
    unloaded[k].setZero();
    for (int i = 0; i < options.calibration_samples; ++i) {
      unloaded[k] += sensors_.Read(Eigen::Vector3d::Zero()) / n;
      loaded[k] += sensors_.Read(tau) / n;
    }
  }
  calibration_ = CalibrateTorqueSensors(finger_, theta, options.calibration_mass_kg, R_WH, loaded, unloaded);
}

const Eigen::Vector3d& ArmFinger::Step(const Eigen::Vector3d& v_cmd_W, double dt) {
  return Step(v_cmd_W, dt, Eigen::Vector3d::Zero());
}

Eigen::Vector3d ArmFinger::CalcDeflection() const {
  return impedance_ ? Eigen::Vector3d(p_WT_actual_ - X_WT_.translation()) : Eigen::Vector3d::Zero();
}

const Eigen::Vector3d& ArmFinger::Step(const Eigen::Vector3d& v_cmd_W, double dt, const Eigen::Vector3d& f_on_tip_W) {
  if (!v_cmd_W.allFinite() || !f_on_tip_W.allFinite() || !(dt > 0.0) || !std::isfinite(dt)) {
    throw std::invalid_argument("ArmFinger::Step: the command must be finite and dt > 0");
  }
  // X_WT_ and J_W_ are those of the current q (from the last step or the constructor)
  const Eigen::Vector3d p_WT_before = X_WT_.translation();
  const Eigen::AngleAxisd r(R_WG_ * X_WT_.linear().transpose());
  V_WT_.head<3>() = v_cmd_W;
  V_WT_.tail<3>() = options_.orientation_gain_per_s * r.angle() * r.axis();
  qdot_ = ik_.Solve(J_W_, V_WT_, q_, dt);
  // where holding the orientation costs tip velocity, the orientation yields (position first)
  const double tol = options_.yield_shortfall * v_cmd_W.norm() + 1e-9;
  const double shortfall = (J_W_.topRows<3>() * qdot_ - v_cmd_W).norm();
  yielded_ = false;
  if (shortfall > tol && CalcTilt() < options_.max_tilt_rad) {
    const Eigen::VectorXd& qdot_yield = ik_yield_.Solve(J_W_, V_WT_, q_, dt);
    if ((J_W_.topRows<3>() * qdot_yield - v_cmd_W).norm() < shortfall) {
      qdot_ = qdot_yield;
      yielded_ = true;
      ++yield_steps_;
    }
  }
  q_ += qdot_ * dt;
  q_ = q_.cwiseMax(arm_.q_min()).cwiseMin(arm_.q_max());
  arm_.CalcPoseAndJacobian(q_, X_WT_, J_W_);
  // the velocity the tip really had over the step; a yielded orientation is held from here on
  if (impedance_) {
    // the joints follow the commanded angles as springs, under the contact force
    impedance_->Step(q_, f_on_tip_W, dt);
    const Eigen::Vector3d p_before = p_WT_actual_;
    p_WT_actual_ = impedance_->CalcTipPosition();
    v_achieved_ = (p_WT_actual_ - p_before) / dt;
  } else {
    v_achieved_ = (X_WT_.translation() - p_WT_before) / dt;
  }
  if (yielded_) R_WG_ = X_WT_.linear();
  return v_achieved_;
}

Eigen::Vector3d ArmFinger::EstimateForce(const Eigen::Vector3d& f_W_true) {
  const Eigen::Vector3d& theta = options_.finger_theta;
  // the finger base's orientation from the tip's: R_WH = R_WT R_HTᵀ; the environment pushes the tip with −f
  const Eigen::Matrix3d R_WH = X_WT_.linear() * R_HT_.transpose();
  const Eigen::Vector3d f_H_on_tip = -(R_WH.transpose() * f_W_true);
  const Eigen::Vector3d tau = finger_.CalcJointTorques(theta, f_H_on_tip);
  Eigen::Vector3d reading = Eigen::Vector3d::Zero();
  for (int i = 0; i < options_.torque_readings_averaged; ++i) reading += sensors_.Read(tau);
  const Eigen::Vector3d tau_est = calibration_.Correct(reading / static_cast<double>(options_.torque_readings_averaged));
  const Eigen::Vector3d f_H_est = finger_.EstimateTipForce(theta, tau_est);
  return -(R_WH * f_H_est);
}

double ArmFinger::CalcOrientationError() const {
  return Eigen::AngleAxisd(R_WG_ * X_WT_.linear().transpose()).angle();
}

double ArmFinger::CalcTilt() const {
  const double c = -X_WT_.linear().col(2).z();  // tool z · (−W z)
  return std::acos(std::clamp(c, -1.0, 1.0));
}

double ArmFinger::CalcJointLimitMargin() const {
  return std::min((q_ - arm_.q_min()).minCoeff(), (arm_.q_max() - q_).minCoeff());
}

}  // namespace oms::robot
