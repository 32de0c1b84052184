#pragma once

#include <Eigen/Core>

#include "oms/sim/truth_backend.h"

namespace oms::sim {

/// How the simulated fingertip follows its velocity command: a first-order lag (the robot's joint-level velocity
/// loop), v̇ = (v_cmd − v)/τ, discretized exactly over a step (v ← v_cmd + (v − v_cmd) e^(−dt/τ)), and a speed limit.
struct FingerParams {
  double radius_m = 0.01;         ///< fingertip sphere radius [m] (DLR/HIT-like fingertip: ~1 cm)
  double time_constant_s = 0.03;  ///< τ of the velocity lag [s]; 0 follows the command at once
  double max_speed_mps = 0.5;     ///< commands are clipped to this speed [m/s]

  /// @throws std::invalid_argument naming the field and value.
  void Validate() const;
};

/// The fingertip: a sphere moved kinematically in W by velocity commands. The object never stops it (a stiff,
/// position-controlled robot); the truths decide how the object responds.
class Finger {
 public:
  Finger(const FingerParams& params, const Eigen::Vector3d& p_WF0);

  /// Moves the finger over dt [s] under the command v_cmd_W [m/s]; returns the state at the step's start with the
  /// step's mean velocity, which is what the truth integrates against.
  FingerState Step(const Eigen::Vector3d& v_cmd_W, double dt);

  const FingerState& state() const { return state_; }
  const FingerParams& params() const { return params_; }

 private:
  FingerParams params_;
  FingerState state_;
  // e^(−dt/τ) and τ(1 − e^(−dt/τ))/dt for the last dt (steps are almost always equal)
  double cached_dt_ = -1.0;
  double decay_ = 0.0;
  double mean_gain_ = 0.0;
};

}  // namespace oms::sim
