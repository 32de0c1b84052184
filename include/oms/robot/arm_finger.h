#pragma once

#include <cstdint>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <optional>

#include "oms/robot/finger_kinematics.h"
#include "oms/robot/impedance_arm.h"
#include "oms/robot/kinematic_chain.h"
#include "oms/robot/torque_sensors.h"
#include "oms/robot/vector_field.h"
#include "oms/robot/wdls_ik.h"

namespace oms::robot {

/// Options of ArmFinger (docs/robot.md, "The push through the arm").
struct ArmFingerOptions {
  std::string urdf_path;  ///< empty: DefaultRobotUrdfPath()
  /// The finger's fixed pushing posture θ (abduction, proximal, distal) [rad]: the arm's tool and the chain the
  /// torque sensors sit on.
  Eigen::Vector3d finger_theta = Eigen::Vector3d(0.0, 0.35, 0.35);
  /// ω = K r holds the finger-down orientation (r the axis·angle of R_WG R_WTᵀ) [1/s].
  double orientation_gain_per_s = 5.0;
  WdlsIkOptions ik;
  /// The orientation held: finger down, or — where finger-down cannot reach the start (x ≳ 0.93 m, docs/robot.md) —
  /// tilted away from the shoulder by the smallest multiple of tilt_step_rad up to max_tilt_rad that reaches it
  /// (the tip is a sphere: the contact does not change; the phalanges are not checked against the object).
  double tilt_step_rad = 10.0 * 0.017453292519943295;
  double max_tilt_rad = 60.0 * 0.017453292519943295;
  /// Where holding the orientation costs tip velocity (the 6D solution falls short of the command by more than
  /// yield_shortfall × |v_cmd|: a wrist joint at its limit, the elbow stretched), the orientation yields: that
  /// step is solved for the tip velocity alone (angular rows weighted yield_rotation_weight_m, damping at most
  /// yield_max_damping) and the orientation held becomes the one reached — unless the finger is already tilted
  /// max_tilt_rad from vertical.
  double yield_shortfall = 1e-3;
  double yield_rotation_weight_m = 1e-4;
  double yield_max_damping = 1e-3;
  /// The start configuration: VFclik from HomeJointAngles() until the tip is within these of the start point …
  double start_position_tolerance_m = 1e-5;
  double start_orientation_tolerance_rad = 1e-4;
  double start_time_limit_s = 10.0;
  /// … or, at the time limit (a joint held at its limit slows the last micrometres), within these; else the start
  /// is not reachable.
  double start_accept_position_m = 1e-3;
  double start_accept_orientation_rad = 1.0 * 0.017453292519943295;
  /// Simulated finger torque sensors ("totally uncalibrated", sec. A.2.3.1): scale factors drawn uniformly from
  /// [1 − spread, 1 + spread], offsets from ±offset_spread, white noise per reading. Seeded with `seed`.
  double gain_spread = 0.3;
  double offset_spread_Nm = 0.05;
  double torque_noise_std_Nm = 0.002;
  /// Readings averaged per force estimate: the sensors sample at the arm's 1 kHz, the 100 Hz estimate averages the
  /// readings of its period (the contact force taken as constant over those 10 ms).
  int torque_readings_averaged = 10;
  /// The calibration run once at construction: a known weight at the tip in the three planned hand orientations,
  /// readings averaged over this many samples each (loaded and unloaded).
  double calibration_mass_kg = 0.2;
  int calibration_samples = 200;
  std::uint64_t seed = 1;
  /// Joint impedance (ImpedanceArm): the IK's integrated angles become the commanded angles of an arm whose joints
  /// are springs, so the contact force deflects the tip (Step's f_on_tip_W); false: the kinematic arm.
  bool joint_impedance = false;
  ImpedanceParams impedance;
};

/// The KUKA LWR 4 + finger standing between a push task and the world: the task's fingertip velocity command is
/// executed by the arm (weighted DLS velocity IK, the finger pointing down) and the fingertip force the task sees
/// is estimated from simulated, calibrated finger joint torque sensors.
///
/// Kinematic arm by default (q ← q + q̇ dt, no dynamics): the "achieved" tip velocity is the tip's displacement
/// over the step divided by dt, so a world finger commanded with it follows the arm's tip exactly (up to its own
/// lag). With ArmFingerOptions::joint_impedance the angles q are the commands of an ImpedanceArm and the tip
/// returned is the one the contact force has deflected. Frames: W the robot's world (z up, the table top at z = 0.85 m), T the fingertip centre, H the finger base.
class ArmFinger {
 public:
  /// The repository arm (LoadArmWithFinger at CalcRosieRightArmMount) with the tip brought to p_WT_start, finger
  /// down (or tilted, see ArmFingerOptions::max_tilt_rad), by VFclik from the home pose; then the torque sensors
  /// are drawn and calibrated.
  /// @throws std::runtime_error if the start is not reached (not reachable finger-down) or the URDF is missing;
  ///         std::invalid_argument for a non-finite start or bad options.
  explicit ArmFinger(const Eigen::Vector3d& p_WT_start, const ArmFingerOptions& options = ArmFingerOptions());

  /// One control cycle: the desired tip twist (v_cmd_W; K r) → WDLS → q̇ → q ← clamp(q + q̇ dt), the orientation
  /// yielding where holding it would cost tip velocity (ArmFingerOptions::yield_shortfall). Returns the tip
  /// velocity the arm achieved in W [m/s] (valid until the next call). Allocates nothing.
  /// @throws std::invalid_argument for a non-finite command or dt ≤ 0.
  const Eigen::Vector3d& Step(const Eigen::Vector3d& v_cmd_W, double dt);
  /// The same with the force the environment exerts on the tip, f_on_tip_W [N, W]: with joint_impedance the joints
  /// follow the IK's angles as springs under it and the velocity returned is the deflected tip's; without, it is
  /// ignored.
  const Eigen::Vector3d& Step(const Eigen::Vector3d& v_cmd_W, double dt, const Eigen::Vector3d& f_on_tip_W);
  /// With joint_impedance: the tip's deflection from the commanded pose, p_WT(actual) − p_WT(q()) [m]; else zero.
  Eigen::Vector3d CalcDeflection() const;

  /// The force the finger's torque sensors report: f_W_true (the force of the finger ON the object, in W [N], as
  /// sim::TruthState::f_W) loads the finger with its reaction, τ = J_θᵀ f_H; the sensors corrupt τ (scale,
  /// offset, noise), the calibration corrects it, the damped least squares estimator gives f_H back, returned in
  /// the convention of the argument (W, on the object). The sensors' noise (σ per reading / √readings averaged)
  /// shows mostly along the finger (vertical, finger down: J_θ's weakest direction, σ_min 0.028 m at the nominal
  /// posture); the horizontal part the push task uses is ~4× better. Draws noise: not const.
  Eigen::Vector3d EstimateForce(const Eigen::Vector3d& f_W_true);

  const Eigen::VectorXd& q() const { return q_; }                ///< joint angles [rad]
  const Eigen::VectorXd& last_qdot() const { return qdot_; }     ///< q̇ of the last Step [rad/s]
  const Eigen::Isometry3d& X_WT() const { return X_WT_; }        ///< tip pose at q()
  const Eigen::Vector3d& p_WT_start() const { return p_WT_start_; }
  /// The orientation held, R_WG: FingerDownOrientation() tilted by tilt_rad() away from the shoulder.
  const Eigen::Matrix3d& R_WG() const { return R_WG_; }
  double tilt_rad() const { return tilt_rad_; }  ///< the start's tilt
  /// Current angle of the finger axis (tool z) from straight down [rad].
  double CalcTilt() const;
  bool last_step_yielded() const { return yielded_; }   ///< the last Step let the orientation yield
  std::int64_t yield_steps() const { return yield_steps_; }
  /// Angle between the tip orientation and the orientation held, R_WG(), at q() [rad].
  double CalcOrientationError() const;
  /// Smallest distance of a joint to its nearer limit at q() [rad].
  double CalcJointLimitMargin() const;
  const KinematicChain& arm() const { return arm_; }
  const FingerKinematics& finger() const { return finger_; }
  const WdlsIk& ik() const { return ik_; }
  const TorqueSensorParams& sensor_params() const { return sensors_.params(); }
  const TorqueSensorCalibration& calibration() const { return calibration_; }
  const ArmFingerOptions& options() const { return options_; }

 private:
  ArmFingerOptions options_;
  KinematicChain arm_;
  FingerKinematics finger_;
  WdlsIk ik_, ik_yield_;
  Eigen::Matrix3d R_WG_;
  double tilt_rad_ = 0.0;
  Eigen::Vector3d p_WT_start_;
  // state and preallocated workspaces
  Eigen::VectorXd q_, qdot_;
  Jacobian J_W_;
  Eigen::Isometry3d X_WT_ = Eigen::Isometry3d::Identity();
  Twist6 V_WT_ = Twist6::Zero();
  Eigen::Vector3d v_achieved_ = Eigen::Vector3d::Zero();
  bool yielded_ = false;
  std::int64_t yield_steps_ = 0;
  std::optional<ImpedanceArm> impedance_;  // the deflectable arm, when options_.joint_impedance
  Eigen::Vector3d p_WT_actual_ = Eigen::Vector3d::Zero();
  // the finger at its fixed posture
  Eigen::Matrix3d R_HT_ = Eigen::Matrix3d::Identity();
  SimulatedTorqueSensors sensors_;
  TorqueSensorCalibration calibration_;
};

}  // namespace oms::robot
