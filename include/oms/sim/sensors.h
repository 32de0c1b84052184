#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "oms/geometry/pose2.h"
#include "oms/sim/random.h"

namespace oms::sim {

/// Default stream ids: each sensor draws from Rng(scenario seed, stream id), so adding, removing or re-parametrizing
/// one sensor never changes another's numbers. Two sensors of the same kind need distinct ids.
inline constexpr std::uint64_t kForceStreamId = 1;
inline constexpr std::uint64_t kFingerStreamId = 2;
inline constexpr std::uint64_t kCameraStreamId = 3;

// ---------------------------------------------------------------------------------------------------------------
// Timing shared by the sensors. A sensor of rate r samples on the fixed grid t_k = k / r, k = 0, 1, 2, … from
// t = 0, counted with an integer k (no accumulated floating-point period, so no drift). The world calls
// Sample(t, truth) once per world step; the sample k is taken at the first call with t ≥ t_k (a tolerance of 1 ns
// absorbs rounding in the world's own clock), so a reading's stamp is that call's t: it lags t_k by less than
// one world step. If one world step spans several grid points (a step longer than the period), only the latest
// is taken and the others are counted as skipped.
// ---------------------------------------------------------------------------------------------------------------

/// Fingertip force sensor (a fingertip F/T or a force estimated from joint torques). Measured force, per reading:
///   f_meas = sat( (1 + scale_error) · f_true + bias + n ),  n ~ N(0, noise_std² I₃),
/// with sat clipping each axis to ±saturation_N when set. Units: N, Hz.
struct ForceSensorParams {
  double rate_hz = 100.0;     ///< sampling rate (real sensors here: 60–120 Hz) [Hz]
  double noise_std_N = 0.03;  ///< white noise std per axis [N]
  Eigen::Vector3d bias_N = Eigen::Vector3d(0.05, -0.04, 0.03);  ///< constant offset (imperfect tare) [N], in W
  double scale_error = 0.02;  ///< gain error (dimensionless): the sensor reads (1 + scale_error)·f
  std::optional<double> saturation_N = 20.0;  ///< per-axis range ±saturation_N [N]; nullopt: unlimited

  /// @throws std::invalid_argument naming the field and its value unless every value is finite, rate_hz > 0,
  /// noise_std_N >= 0, scale_error > −1 and saturation_N (if set) > 0.
  void Validate() const;
};

/// Fingertip position and velocity as the robot reports them (joint encoders through forward kinematics,
/// velocity filtered): p_meas = p_true + n_p, v_meas = v_true + n_v, white, per axis. Units: m, m/s, Hz.
struct FingerSensorParams {
  double rate_hz = 100.0;             ///< sampling rate [Hz]
  double position_std_m = 2e-4;       ///< position noise std per axis [m]
  double velocity_std_mps = 1e-3;     ///< velocity noise std per axis [m/s]

  /// @throws std::invalid_argument naming the field and its value unless every value is finite, rate_hz > 0 and
  /// the stds are >= 0.
  void Validate() const;
};

/// Overhead camera tracking the object's planar pose X_WO = (x, y, θ). Per frame k (capture at t_k = k / fps):
///   1. dropped with probability drop_probability (the frame never arrives);
///   2. calibration: X_cal * X_WO_true — the offset is composed on the LEFT (world side): it is the camera's
///      extrinsic calibration error, X_ŴW, the true world frame as seen in the camera's believed world frame Ŵ.
///      Its translation shifts every reading by the same (dx, dy) in W; its angle rotates readings about W's
///      origin and adds to every yaw;
///   3. outlier with probability outlier_probability: a jump of exactly outlier_xy_m in a uniformly random
///      direction and of ±outlier_yaw_rad (random sign) — a mismatched marker, a reflection;
///   4. white noise N(0, xy_std_m²) on x and y, N(0, yaw_std_rad²) on θ (θ wrapped to (−π, π]).
/// The frame arrives latency_s after its capture. Units: m, rad, s, Hz.
struct CameraParams {
  double fps = 15.0;                     ///< frame rate [Hz]
  double xy_std_m = 1e-3;                ///< position noise std per axis [m]
  double yaw_std_rad = 0.5 * 0.017453292519943295;  ///< yaw noise std [rad] (0.5°)
  double latency_s = 0.05;               ///< capture-to-arrival delay [s], in [0, 1]
  geometry::Pose2 calibration_offset = geometry::Pose2(0.0015, -0.001, 0.3 * 0.017453292519943295);  ///< X_ŴW
  double drop_probability = 0.05;        ///< probability that a frame is lost
  double outlier_probability = 0.01;     ///< probability that a delivered frame is an outlier
  double outlier_xy_m = 0.05;            ///< outlier position jump [m] (5 cm)
  double outlier_yaw_rad = 10.0 * 0.017453292519943295;  ///< outlier yaw jump [rad] (10°)

  /// @throws std::invalid_argument naming the field and its value unless every value is finite, fps > 0, the stds
  /// and outlier sizes are >= 0, 0 <= latency_s <= 1 and both probabilities lie in [0, 1].
  void Validate() const;
};

/// One force reading.
struct ForceReading {
  double stamp_s = 0.0;        ///< time the force was measured [s]
  std::uint64_t sequence = 0;  ///< grid index k (t_k = k / rate_hz ≤ stamp_s)
  Eigen::Vector3d f_W = Eigen::Vector3d::Zero();  ///< measured force, in W [N]
};

/// One fingertip reading.
struct FingerReading {
  double stamp_s = 0.0;
  std::uint64_t sequence = 0;
  Eigen::Vector3d p_WF = Eigen::Vector3d::Zero();  ///< fingertip centre in W [m]
  Eigen::Vector3d v_WF = Eigen::Vector3d::Zero();  ///< its velocity in W [m/s]
};

/// One camera frame as it arrives.
struct CameraReading {
  double stamp_s = 0.0;        ///< capture time: the time the pose describes [s]
  double arrival_s = 0.0;      ///< arrival time = stamp_s + latency_s [s] (delivered at the first step ≥ this)
  std::uint64_t sequence = 0;  ///< frame index k (gaps mean dropped or skipped frames)
  geometry::Pose2 X_WO;        ///< measured object pose in W
};

/// Fingertip force sensor; see ForceSensorParams for the model and the class comment above for the timing.
class ForceSensor {
 public:
  /// @throws std::invalid_argument if params.Validate() does.
  ForceSensor(const ForceSensorParams& params, std::uint64_t scenario_seed,
              std::uint64_t stream_id = kForceStreamId);

  /// Called once per world step with the world time and the true force to measure (in W [N]; the World decides
  /// which force the sensor sees). Returns a reading when one is due, else nullopt. Allocates nothing.
  /// Draws three normals per reading, whatever the parameters.
  /// @throws std::invalid_argument if t_s or f_true_W is not finite or t_s is earlier than the previous call.
  std::optional<ForceReading> Sample(double t_s, const Eigen::Vector3d& f_true_W);

  const ForceSensorParams& params() const { return params_; }
  std::uint64_t samples_taken() const { return taken_; }      ///< readings returned so far
  std::uint64_t samples_skipped() const { return skipped_; }  ///< grid points passed inside one world step

 private:
  ForceSensorParams params_;
  Rng rng_;
  double last_t_s_ = -1.0;
  std::uint64_t next_k_ = 0;
  std::uint64_t taken_ = 0;
  std::uint64_t skipped_ = 0;
};

/// Fingertip position/velocity sensor; see FingerSensorParams.
class FingerSensor {
 public:
  /// @throws std::invalid_argument if params.Validate() does.
  FingerSensor(const FingerSensorParams& params, std::uint64_t scenario_seed,
               std::uint64_t stream_id = kFingerStreamId);

  /// Called once per world step with the world time and the true fingertip centre p_WF [m] and velocity v_WF [m/s]
  /// in W. Returns a reading when one is due. Allocates nothing; draws six normals per reading.
  /// @throws std::invalid_argument if an input is not finite or t_s is earlier than the previous call.
  std::optional<FingerReading> Sample(double t_s, const Eigen::Vector3d& p_WF_true, const Eigen::Vector3d& v_WF_true);

  const FingerSensorParams& params() const { return params_; }
  std::uint64_t samples_taken() const { return taken_; }
  std::uint64_t samples_skipped() const { return skipped_; }

 private:
  FingerSensorParams params_;
  Rng rng_;
  double last_t_s_ = -1.0;
  std::uint64_t next_k_ = 0;
  std::uint64_t taken_ = 0;
  std::uint64_t skipped_ = 0;
};

/// Camera tracking the object's planar pose, with latency; see CameraParams for the corruption model.
/// Frames are captured on the fps grid (the timing comment above), corrupted at capture and held in a fixed-size
/// ring buffer (sized in the constructor for latency_s·fps frames in flight; nothing is allocated per step) until
/// stamp + latency_s; the call with t ≥ arrival delivers the frame. If several arrive in one call (a world step
/// longer than the frame period) the newest is delivered and the older ones are counted as skipped.
/// Every captured frame consumes the same seven draws (drop, outlier, its direction and sign, three normals), so
/// changing one probability leaves the other frames' noise unchanged.
class CameraSensor {
 public:
  /// @throws std::invalid_argument if params.Validate() does.
  CameraSensor(const CameraParams& params, std::uint64_t scenario_seed, std::uint64_t stream_id = kCameraStreamId);

  /// Called once per world step with the world time and the true object pose X_WO. Returns the frame that arrives
  /// at this step, if any. Allocates nothing.
  /// @throws std::invalid_argument if t_s or the pose is not finite or t_s is earlier than the previous call.
  std::optional<CameraReading> Sample(double t_s, const geometry::Pose2& X_WO_true);

  const CameraParams& params() const { return params_; }
  std::uint64_t frames_captured() const { return captured_; }    ///< frames taken on the grid
  std::uint64_t frames_dropped() const { return dropped_; }      ///< lost (never delivered)
  std::uint64_t frames_outliers() const { return outliers_; }    ///< delivered-or-pending frames made outliers
  std::uint64_t frames_delivered() const { return delivered_; }  ///< readings returned
  std::uint64_t frames_skipped() const { return skipped_; }      ///< grid points or arrivals overtaken in one step

 private:
  struct Frame {
    double stamp_s = 0.0;
    std::uint64_t sequence = 0;
    geometry::Pose2 X_WO;
  };

  CameraParams params_;
  Rng rng_;
  std::vector<Frame> ring_;  // frames in flight, sized once in the constructor
  std::size_t head_ = 0;     // oldest frame in flight
  std::size_t size_ = 0;
  double last_t_s_ = -1.0;
  std::uint64_t next_k_ = 0;
  std::uint64_t captured_ = 0;
  std::uint64_t dropped_ = 0;
  std::uint64_t outliers_ = 0;
  std::uint64_t delivered_ = 0;
  std::uint64_t skipped_ = 0;
};

}  // namespace oms::sim
