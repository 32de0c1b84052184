#pragma once

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "oms/geometry/polygon.h"
#include "oms/geometry/pose2.h"
#include "oms/prediction/push_replay.h"
#include "oms/sim/log_reader.h"

namespace oms::exploration {

/// The parameters identified from pushes (docs/identification.md): the planar sliding model's characteristic length
/// c = m_max/f_max [m] (seed eq. 4.5, 4.22), the finger–object Coulomb coefficient μ_finger, and the centre of
/// pressure O in the object's geometric frame G, p_GO [m] (G: the frame the camera tracks, the outline's frame).
struct SlidingParams {
  double c_m = 0.03;
  double mu_finger = 0.3;
  Eigen::Vector2d p_GO_m = Eigen::Vector2d::Zero();
};

/// One push as identification sees it: the outline, the fingertip path and the camera's object poses, all in W.
/// Built from readings only (never from a simulator's truth).
struct PushObservations {
  std::string name;                              ///< for reports (file name)
  geometry::Polygon outline_G = geometry::Polygon::Rectangle(0.1, 0.1);  ///< outline in G [m]
  double finger_radius_m = 0.01;                 ///< fingertip (rod) radius [m]
  std::vector<double> t_finger_s;                ///< finger sample times, increasing [s]
  std::vector<Eigen::Vector2d> p_WF;             ///< fingertip centre in W at those times [m]
  std::vector<Eigen::Vector2d> v_WF;             ///< its measured velocity [m/s]; empty: not measured
  std::vector<bool> touching;                    ///< per finger sample: the force sensor says it pushes; empty:
                                                 ///< no force stream, contact is judged from the geometry
  std::vector<double> t_camera_s;                ///< capture times of the camera frames, increasing [s]
  std::vector<geometry::Pose2> X_WG;             ///< measured poses of G in W [m, rad]
  std::vector<double> t_break_s;                 ///< the object was moved by something else (logged perturbation
                                                 ///< events): no window spans these times [s]
};

/// Settings of the identification (defaults: the simulator's default sensors, docs/identification.md).
struct IdentificationOptions {
  double window_s = 2.0;                    ///< longest contact window (each has its own free start pose) [s]
  int min_frames_per_window = 4;            ///< shorter contact windows are skipped
  double camera_xy_std_m = 1e-3;            ///< camera position noise: weight of the position residuals [m]
  double camera_yaw_std_rad = 0.5 * 0.017453292519943295;  ///< camera yaw noise: weight of the yaw residual [rad]
  double robust_scale = 3.0;                ///< Cauchy loss scale, in camera stds (a frame farther off is an outlier)
  double contact_force_N = 0.3;             ///< |f_xy − tare| above this: the finger touches [N]
  double touch_margin_m = 2e-3;             ///< without forces: touching if within radius + this of the outline [m]
  /// Finger path from position and velocity readings (when both exist): the complementary filter
  /// p̂_k = β (p̂_k−1 + v_k Δt) + (1 − β) p_k — the velocity carries the motion, the positions only remove its drift.
  double finger_velocity_blend = 0.95;
  int finger_smoothing_half_width = 2;      ///< positions only: centred moving average of ±this many samples
  double max_step_m = 0.5e-3;               ///< finger path replayed in steps no longer than this [m]
  int max_iterations = 50;                  ///< Levenberg–Marquardt iterations
  double mu_initial = 0.3;                  ///< starting μ_finger
  double c_initial_m = NAN;                 ///< starting c; NaN: uniform pressure over the outline about its centroid
  bool fit_offset = true;                   ///< false: p_GO held at the outline's centroid (e.g. MIT objects)

  /// @throws std::invalid_argument naming the field unless every value is finite where required and positive.
  void Validate() const;
};

/// One identified parameter: value, standard deviation (from the covariance of the fit, scaled by the residual
/// variance), and a status that is empty when the data determine it.
struct ParameterEstimate {
  std::string name;                                          ///< "c_m", "mu_finger", "offset_x_m", "offset_y_m"
  double value = std::numeric_limits<double>::quiet_NaN();   ///< [SI]
  double std = std::numeric_limits<double>::quiet_NaN();     ///< [SI]
  std::string status;  ///< empty: identified; "not identifiable: …", "at bound: …", "fixed: …"
  bool ok() const { return status.empty(); }
};

/// Outcome of one identification (one push, or several pushes of one object fitted jointly).
struct IdentificationResult {
  ParameterEstimate c, mu_finger, offset_x, offset_y;
  SlidingParams params;          ///< the fitted values (also where a parameter is not identifiable)
  int iterations = 0;            ///< Levenberg–Marquardt iterations
  double initial_cost = 0.0;     ///< ½ Σ ρ(|r|²) at the start (whitened residuals)
  double final_cost = 0.0;       ///< the same at the solution
  double residual_variance = 0.0;  ///< 2 final_cost/(residuals − parameters), scales the covariance
  double rms_position_m = 0.0;   ///< RMS of predicted − measured position over the inlier frames used [m]
  double rms_yaw_rad = 0.0;      ///< RMS yaw residual over the inlier frames [rad]
  int frames_used = 0;           ///< camera frames in windows with contact
  int windows_used = 0;
  int windows_skipped = 0;       ///< windows without contact or with too few frames
  int outlier_frames = 0;        ///< frames whose residual exceeds robust_scale stds (down-weighted)
  bool converged = false;
  std::string message;           ///< Ceres' termination message, or why nothing was fitted
};

/// The observations of an oms simulation log: the finger readings, touch from the force readings (|f_xy − tare| >
/// contact_force_N, tare the median of the first 10 readings: a scripted or controlled push starts off the
/// object), the camera frames at their capture stamps, and displace events as breaks. The truth stream is not read.
/// @throws std::invalid_argument if the log has fewer than 2 finger readings or 2 camera frames.
PushObservations ObservationsFromSimLog(const sim::SimLog& log, const geometry::Polygon& outline_G,
                                        const IdentificationOptions& options = {});

/// The observations of a recorded MIT push: the pusher path (rod radius `rod_radius_m`) and the object poses, which
/// stand for camera frames, subsampled to one every `frame_period_s` (no force stream: contact from the geometry).
/// @throws std::invalid_argument if the recording has fewer than 2 samples in either stream.
PushObservations ObservationsFromRecording(const prediction::PushRecording& recording,
                                           const geometry::Polygon& outline_G, double rod_radius_m,
                                           double frame_period_s = 1.0 / 15.0, const std::string& name = "");

/// The model's predicted poses of G at the camera frames first..last of `push`, starting from the pose X_WG_first
/// at frame `first` and replaying the finger path in between with the planar sliding model of `params`
/// (kinematic push, eq. 4.22–4.25, with finger slip). Frames outside the push throw.
/// @throws std::invalid_argument for bad frame indices or invalid params (c ≤ 0, μ < 0).
std::vector<geometry::Pose2> PredictFramePoses(const PushObservations& push, const SlidingParams& params,
                                               const IdentificationOptions& options, int first, int last,
                                               const geometry::Pose2& X_WG_first);

/// Fits SlidingParams to all `pushes` jointly (one object: the same outline is assumed) by robust nonlinear least
/// squares (Ceres, Levenberg–Marquardt, central numeric differences, Cauchy loss), multiple shooting over contact
/// windows with each window's start pose a nuisance parameter; bounds c ∈ (0, max radius], 0 ≤ μ ≤ 2, p_GO inside
/// the base. Uncertainty from ceres::Covariance. No contact window at all → converged false with a message, and
/// every estimate carries a status.
/// @throws std::invalid_argument for invalid options or an empty list.
IdentificationResult Identify(const std::vector<PushObservations>& pushes, const IdentificationOptions& options = {});

}  // namespace oms::exploration
