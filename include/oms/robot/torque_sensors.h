#pragma once

#include <array>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "oms/robot/finger_kinematics.h"
#include "oms/sim/random.h"

namespace oms::robot {

/// Simulated finger joint torque sensors: reading = gain ∘ τ + offset + noise, one per actuator (sec. A.2.3.1:
/// "totally uncalibrated"). N·m.
struct TorqueSensorParams {
  Eigen::Vector3d gain = Eigen::Vector3d::Ones();       ///< unknown scale factors
  Eigen::Vector3d offset_Nm = Eigen::Vector3d::Zero();  ///< unknown offsets
  double noise_std_Nm = 0.0;                            ///< white Gaussian noise per reading
};

/// Draws readings from true torques. Seeded, deterministic.
class SimulatedTorqueSensors {
 public:
  /// @throws std::invalid_argument for non-finite params, a zero gain or negative noise.
  SimulatedTorqueSensors(const TorqueSensorParams& params, unsigned seed);
  Eigen::Vector3d Read(const Eigen::Vector3d& tau_Nm);
  const TorqueSensorParams& params() const { return params_; }

 private:
  TorqueSensorParams params_;
  sim::Rng rng_;  // the simulator's generator: the same seed gives the same readings with any standard library
};

/// What the calibration found: τ = (reading − offset) / gain.
struct TorqueSensorCalibration {
  Eigen::Vector3d gain = Eigen::Vector3d::Ones();
  Eigen::Vector3d offset_Nm = Eigen::Vector3d::Zero();
  Eigen::Vector3d Correct(const Eigen::Vector3d& reading) const {
    return (reading - offset_Nm).cwiseQuotient(gain);
  }
};

/// The three hand orientations of the thesis' calibration (sec. A.2.3.1): for sensor i, the weight's force must
/// load that sensor only, f_H ∥ d_i with J_θᵀ d_i = e_i (d_i = J_θ⁻ᵀ e_i), so the hand is turned until gravity
/// points along d_i: R_WH d̂_i = −ẑ_W. Returns R_WH for i = 0, 1, 2. @throws std::invalid_argument if J_θ is
/// singular at θ (straight finger).
std::array<Eigen::Matrix3d, 3> PlanCalibrationOrientations(const FingerKinematics& finger,
                                                           const Eigen::Vector3d& theta);

/// One scale factor per sensor from a known mass at the tip: in orientation k the tip force is
/// f_H = R_WHᵀ (0, 0, −m g), the true torques τ_k = J_θᵀ f_H; offsets come from the unloaded readings (the tare)
/// and gain_i = Σ_k Δr_ik τ_ik / Σ_k τ_ik² (least squares over the three orientations; with the planned ones only
/// orientation i loads sensor i). Readings are averages over repeated samples.
/// @throws std::invalid_argument for mass ≤ 0 or a sensor no orientation loads.
TorqueSensorCalibration CalibrateTorqueSensors(const FingerKinematics& finger, const Eigen::Vector3d& theta,
                                               double mass_kg, const std::array<Eigen::Matrix3d, 3>& R_WH,
                                               const std::array<Eigen::Vector3d, 3>& loaded_readings,
                                               const std::array<Eigen::Vector3d, 3>& unloaded_readings);

constexpr double kGravity = 9.81;  ///< [m/s²]

}  // namespace oms::robot
