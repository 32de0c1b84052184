#include "oms/sim/finger.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace oms::sim {

void FingerParams::Validate() const {
  auto fail = [](const char* field, double v, const char* rule) {
    std::ostringstream s;
    s << "finger." << field << " must be " << rule << ", got " << v;
    throw std::invalid_argument(s.str());
  };
  if (!std::isfinite(radius_m) || radius_m <= 0.0) fail("radius_m", radius_m, "> 0");
  if (!std::isfinite(time_constant_s) || time_constant_s < 0.0) fail("time_constant_s", time_constant_s, ">= 0");
  if (!std::isfinite(max_speed_mps) || max_speed_mps <= 0.0) fail("max_speed_mps", max_speed_mps, "> 0");
}

Finger::Finger(const FingerParams& params, const Eigen::Vector3d& p_WF0) : params_(params) {
  params_.Validate();
  if (!p_WF0.allFinite()) throw std::invalid_argument("finger start position must be finite");
  state_.p_WF = p_WF0;
  state_.radius_m = params_.radius_m;
}

FingerState Finger::Step(const Eigen::Vector3d& v_cmd_W, double dt) {
  if (!v_cmd_W.allFinite()) throw std::invalid_argument("finger velocity command must be finite");
  // clip the command to the speed limit
  Eigen::Vector3d v_cmd = v_cmd_W;
  const double speed = v_cmd.norm();
  if (speed > params_.max_speed_mps) v_cmd *= params_.max_speed_mps / speed;
  // exact first-order lag: v(t+dt) = v_cmd + (v − v_cmd) a, a = e^(−dt/τ); the mean velocity over the step is
  // v_cmd + (v − v_cmd) τ (1 − a)/dt, so the position is integrated exactly too
  const Eigen::Vector3d v0 = state_.v_WF;
  Eigen::Vector3d v_mean = v_cmd, v1 = v_cmd;
  if (params_.time_constant_s > 0.0) {
    if (dt != cached_dt_) {
      cached_dt_ = dt;
      decay_ = std::exp(-dt / params_.time_constant_s);
      mean_gain_ = params_.time_constant_s * (1.0 - decay_) / dt;
    }
    v1 = v_cmd + (v0 - v_cmd) * decay_;
    v_mean = v_cmd + (v0 - v_cmd) * mean_gain_;
  }
  FingerState moving = state_;
  moving.v_WF = v_mean;
  state_.p_WF += v_mean * dt;
  state_.v_WF = v1;
  return moving;
}

}  // namespace oms::sim
