#include "oms/sim/sensors.h"

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

#include "internal/format.h"

namespace oms::sim {
namespace {

// rounding slack of the world's clock when comparing it with a grid time [s]
constexpr double kClockTolerance_s = 1e-9;
// the camera's frame rate is bounded so the ring of frames in flight stays small
constexpr double kMaxCameraFps = 1000.0;

using internal::Str;

[[noreturn]] void Fail(const char* field, const char* rule, double value) {
  throw std::invalid_argument(std::string(field) + " " + rule + ", got " + Str(value));
}

void RequireFinite(const char* field, double v) {
  if (!std::isfinite(v)) Fail(field, "must be finite", v);
}
void RequirePositive(const char* field, double v) {
  if (!std::isfinite(v) || v <= 0.0) Fail(field, "must be finite and > 0", v);
}
void RequireNonNegative(const char* field, double v) {
  if (!std::isfinite(v) || v < 0.0) Fail(field, "must be finite and >= 0", v);
}
void RequireProbability(const char* field, double v) {
  if (!(v >= 0.0 && v <= 1.0)) Fail(field, "must be in [0, 1]", v);
}

// the boundary check every Sample makes: a finite clock that never runs backwards. The message is built out of
// line (cold) so that the check inlined into every Sample costs two compares
[[gnu::cold, gnu::noinline]] void ThrowBadTime(const char* sensor, double t_s, double last_t_s) {
  if (!std::isfinite(t_s)) throw std::invalid_argument(std::string(sensor) + ": t_s must be finite, got " + Str(t_s));
  throw std::invalid_argument(std::string(sensor) + ": t_s must not decrease, got " + Str(t_s) + " after " +
                              Str(last_t_s));
}

inline void CheckTime(const char* sensor, double t_s, double last_t_s) {
  if (!std::isfinite(t_s) || t_s < last_t_s) ThrowBadTime(sensor, t_s, last_t_s);
}

[[gnu::cold, gnu::noinline]] void ThrowNotFinite(const char* sensor, const char* name, const Eigen::Vector3d& v) {
  std::ostringstream s;
  s << sensor << ": " << name << " must be finite, got (" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  throw std::invalid_argument(s.str());
}

inline void CheckVector(const char* sensor, const char* name, const Eigen::Vector3d& v) {
  if (!v.allFinite()) ThrowNotFinite(sensor, name, v);
}

// the grid index to sample at world time t, if one is due: the latest k with k / rate ≤ t (advancing next_k past
// it and counting the indices jumped over), else nullopt
std::optional<std::uint64_t> DueIndex(double t_s, double rate_hz, std::uint64_t& next_k, std::uint64_t& skipped) {
  if (t_s + kClockTolerance_s < static_cast<double>(next_k) / rate_hz) return std::nullopt;
  // floor of t·rate, corrected for rounding in either direction
  auto k = static_cast<std::uint64_t>(std::floor((t_s + kClockTolerance_s) * rate_hz));
  if (k < next_k) k = next_k;
  while (k > next_k && static_cast<double>(k) / rate_hz > t_s + kClockTolerance_s) --k;
  while (static_cast<double>(k + 1) / rate_hz <= t_s + kClockTolerance_s) ++k;
  skipped += k - next_k;
  next_k = k + 1;
  return k;
}

}  // namespace

void ForceSensorParams::Validate() const {
  RequirePositive("ForceSensorParams.rate_hz", rate_hz);
  RequireNonNegative("ForceSensorParams.noise_std_N", noise_std_N);
  for (int i = 0; i < 3; ++i) RequireFinite("ForceSensorParams.bias_N", bias_N[i]);
  if (!std::isfinite(scale_error) || scale_error <= -1.0) {
    Fail("ForceSensorParams.scale_error", "must be finite and > -1", scale_error);
  }
  if (saturation_N) RequirePositive("ForceSensorParams.saturation_N", *saturation_N);
}

void FingerSensorParams::Validate() const {
  RequirePositive("FingerSensorParams.rate_hz", rate_hz);
  RequireNonNegative("FingerSensorParams.position_std_m", position_std_m);
  RequireNonNegative("FingerSensorParams.velocity_std_mps", velocity_std_mps);
}

void CameraParams::Validate() const {
  RequirePositive("CameraParams.fps", fps);
  if (fps > kMaxCameraFps) Fail("CameraParams.fps", "must be <= 1000", fps);
  RequireNonNegative("CameraParams.xy_std_m", xy_std_m);
  RequireNonNegative("CameraParams.yaw_std_rad", yaw_std_rad);
  RequireNonNegative("CameraParams.latency_s", latency_s);
  if (latency_s > 1.0) Fail("CameraParams.latency_s", "must be <= 1", latency_s);
  RequireFinite("CameraParams.calibration_offset.x", calibration_offset.x());
  RequireFinite("CameraParams.calibration_offset.y", calibration_offset.y());
  RequireFinite("CameraParams.calibration_offset.theta", calibration_offset.theta());
  RequireProbability("CameraParams.drop_probability", drop_probability);
  RequireProbability("CameraParams.outlier_probability", outlier_probability);
  RequireNonNegative("CameraParams.outlier_xy_m", outlier_xy_m);
  RequireNonNegative("CameraParams.outlier_yaw_rad", outlier_yaw_rad);
}

// ---- force ----

ForceSensor::ForceSensor(const ForceSensorParams& params, std::uint64_t scenario_seed, std::uint64_t stream_id)
    : params_((params.Validate(), params)), rng_(scenario_seed, stream_id) {}

std::optional<ForceReading> ForceSensor::Sample(double t_s, const Eigen::Vector3d& f_true_W) {
  CheckTime("ForceSensor", t_s, last_t_s_);
  CheckVector("ForceSensor", "f_true_W", f_true_W);
  last_t_s_ = t_s;
  const std::optional<std::uint64_t> k = DueIndex(t_s, params_.rate_hz, next_k_, skipped_);
  if (!k) return std::nullopt;
  // gain, bias, white noise (three draws always), then the range
  ForceReading r;
  r.stamp_s = t_s;
  r.sequence = *k;
  for (int i = 0; i < 3; ++i) {
    r.f_W[i] = (1.0 + params_.scale_error) * f_true_W[i] + params_.bias_N[i] + rng_.Normal(0.0, params_.noise_std_N);
  }
  if (params_.saturation_N) r.f_W = r.f_W.cwiseMax(-*params_.saturation_N).cwiseMin(*params_.saturation_N);
  ++taken_;
  return r;
}

// ---- finger ----

FingerSensor::FingerSensor(const FingerSensorParams& params, std::uint64_t scenario_seed, std::uint64_t stream_id)
    : params_((params.Validate(), params)), rng_(scenario_seed, stream_id) {}

std::optional<FingerReading> FingerSensor::Sample(double t_s, const Eigen::Vector3d& p_WF_true,
                                                  const Eigen::Vector3d& v_WF_true) {
  CheckTime("FingerSensor", t_s, last_t_s_);
  CheckVector("FingerSensor", "p_WF_true", p_WF_true);
  CheckVector("FingerSensor", "v_WF_true", v_WF_true);
  last_t_s_ = t_s;
  const std::optional<std::uint64_t> k = DueIndex(t_s, params_.rate_hz, next_k_, skipped_);
  if (!k) return std::nullopt;
  // position then velocity noise, six draws always
  FingerReading r;
  r.stamp_s = t_s;
  r.sequence = *k;
  for (int i = 0; i < 3; ++i) r.p_WF[i] = p_WF_true[i] + rng_.Normal(0.0, params_.position_std_m);
  for (int i = 0; i < 3; ++i) r.v_WF[i] = v_WF_true[i] + rng_.Normal(0.0, params_.velocity_std_mps);
  ++taken_;
  return r;
}

// ---- camera ----

CameraSensor::CameraSensor(const CameraParams& params, std::uint64_t scenario_seed, std::uint64_t stream_id)
    : params_((params.Validate(), params)), rng_(scenario_seed, stream_id) {
  // frames in flight: those captured within latency + one world step of now; with captures at least
  // (period − step) apart and one per step, ⌈latency·fps⌉ + 4 always suffices (docs/sensors.md)
  ring_.resize(static_cast<std::size_t>(std::ceil(params_.latency_s * params_.fps)) + 4);
}

std::optional<CameraReading> CameraSensor::Sample(double t_s, const geometry::Pose2& X_WO_true) {
  CheckTime("CameraSensor", t_s, last_t_s_);
  CheckVector("CameraSensor", "X_WO_true", X_WO_true.vector());
  last_t_s_ = t_s;

  // capture a frame when one is due; its seven draws are made whatever the parameters
  if (const std::optional<std::uint64_t> k = DueIndex(t_s, params_.fps, next_k_, skipped_)) {
    ++captured_;
    const bool dropped = rng_.Bernoulli(params_.drop_probability);
    const bool outlier = rng_.Bernoulli(params_.outlier_probability);
    const double u_direction = rng_.Uniform01();
    const double u_sign = rng_.Uniform01();
    const double nx = rng_.Normal(0.0, params_.xy_std_m);
    const double ny = rng_.Normal(0.0, params_.xy_std_m);
    const double nyaw = rng_.Normal(0.0, params_.yaw_std_rad);
    if (dropped) {
      ++dropped_;
    } else {
      // calibration on the world side, then the outlier jump, then the noise
      const geometry::Pose2 X = params_.calibration_offset * X_WO_true;
      Eigen::Vector2d p = X.translation();
      double yaw = X.theta();
      if (outlier) {
        ++outliers_;
        const double a = 2.0 * std::numbers::pi * u_direction;
        p += params_.outlier_xy_m * Eigen::Vector2d(std::cos(a), std::sin(a));
        yaw += (u_sign < 0.5 ? 1.0 : -1.0) * params_.outlier_yaw_rad;
      }
      p += Eigen::Vector2d(nx, ny);
      yaw += nyaw;
      if (size_ == ring_.size()) throw std::logic_error("CameraSensor: ring of frames in flight overflowed");
      ring_[(head_ + size_) % ring_.size()] = Frame{t_s, *k, geometry::Pose2(p, yaw)};
      ++size_;
    }
  }

  // deliver the newest frame whose arrival time has come; older arrivals in the same step are overtaken
  std::optional<CameraReading> out;
  while (size_ > 0 && ring_[head_].stamp_s + params_.latency_s <= t_s + kClockTolerance_s) {
    if (out) ++skipped_;
    const Frame& f = ring_[head_];
    out = CameraReading{f.stamp_s, f.stamp_s + params_.latency_s, f.sequence, f.X_WO};
    head_ = (head_ + 1) % ring_.size();
    --size_;
  }
  if (out) ++delivered_;
  return out;
}

}  // namespace oms::sim
