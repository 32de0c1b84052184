#pragma once

#include <array>
#include <cstdint>

#include <Eigen/Core>

#include "oms/geometry/pose2.h"
#include "oms/mechanics/planar_sliding.h"
#include "oms/prediction/push_predictor.h"
#include "oms/models/box_model.h"
#include "oms/sim/sensors.h"

namespace oms::prediction {

/// What the filter believes about its sensors and its model. Defaults: the simulator's default sensors, and
/// parameters known to ±20 % (the control benchmark's mismatch). Nothing here depends on the object: the model's
/// uncertainty is computed from the object's own sensitivity to its parameters (see PoseFilter).
struct PoseFilterParams {
  PredictionInput input = PredictionInput::kFingerVelocity;
  double camera_xy_std_m = 1e-3;                            ///< camera position noise per axis [m]
  double camera_yaw_std_rad = 0.5 * 0.017453292519943295;   ///< camera yaw noise [rad]
  /// one touch measurement: the finger centre lies radius + δ off the face; finger position noise, fingertip
  /// roundness and the face's flatness [m]
  double touch_std_m = 5e-4;
  /// relative uncertainty of the believed c = m_max/f_max and μ_finger (uniform ±u: std u/√3 each)
  double parameter_uncertainty = 0.2;
  /// estimate the relative errors of the believed c and μ_finger as two more states (ε_c, ε_μ: prior std u/√3,
  /// observed while the finger pushes). A wrong parameter is a persistent model error: as a state it is learnt within
  /// the first second of a push, instead of being re-paid as process noise on every step. false: the sensitivity
  /// of the predicted twist to ±u enters the process noise instead (the filter of sessions 3–6)
  bool estimate_parameters = true;
  /// random walk of ε_c and ε_μ while pushing (the effective c changes as the pressure under the box shifts) [1/√s]
  double parameter_walk = 0.01;
  /// unmodelled motion (the limit surface's true shape, table friction variation): relative std of the predicted
  /// twist, per component
  double model_error = 0.08;
  /// the model's error is correlated over about this long (it comes from wrong parameters, not white noise) [s].
  /// Shorter, the filter believes its prediction over several frames more than it should, and a persistent model
  /// error is taken for a camera calibration error (t, φ: the camera cannot tell them from a pose error) — measured on
  /// the fusion bench: 1/15 s let the elongated cereal box's calibration estimate drift by 1.5° (24 mm at 0.9 m)
  double model_correlation_s = 0.25;
  /// random walk of a resting object (nothing pushes it; vibrations) [m/√s, rad/√s]
  double rest_walk_m = 2e-5;
  double rest_walk_rad = 2e-5;
  double bias_prior_std_m = 0.005;                          ///< camera calibration: translation, per axis [m]
  double yaw_bias_prior_std_rad = 0.5 * 0.017453292519943295;  ///< … and rotation [rad]
  double bias_walk_std_m = 2e-5;                            ///< their random walk per touch update [m]
  double face_offset_prior_std_m = 0.01;                    ///< δ, the touched face's position error [m]
  /// a touching finger (the force sensor says so) counts as on the nearest face when its centre lies within this of
  /// radius + δ̂ off it, or within 3σ of the gap the estimate predicts if that is wider [m]
  double touch_window_m = 0.01;
  /// PredictionInput::kFingerForce: the finger pushes only when its force reaches this share of the force that
  /// slides the object there (eq. 4.14: G(F_C)/m_max² ≥ share²); below it the finger rests on the object
  double pushing_force_share = 0.5;
  /// the predictor's pushing test from the fields above
  PushingTest pushing_test() const { return {touch_window_m, pushing_force_share}; }
  /// camera frames whose normalized innovation squared exceeds this are not applied (χ²₃: 1 − 1e-7); a single one
  /// is an outlier, `frames_to_reseed` consecutive ones that agree with each other mean the object jumped
  double gate_nis = 36.0;
  int frames_to_reseed = 2;

  /// @throws std::invalid_argument naming the field unless every std is finite and > 0 (walks ≥ 0),
  /// uncertainties in [0, 1), gate_nis > 0 and frames_to_reseed ≥ 1.
  void Validate() const;
};

/// Size of the PoseFilter state (x, y, θ, t_x, t_y, φ, δ, ε_c, ε_μ).
inline constexpr int kPoseFilterStateSize = 9;

/// ∂h/∂x of the filter's touch measurement h = sd(p_WF) − r − δ (sd: the finger centre's signed distance from the face
/// with outward unit normal n_W [W] of the object at `pose` (x, y, θ of X_WO)), over the PoseFilter state
/// (pose, t_x, t_y, φ, δ, ε_c, ε_μ): ∂sd/∂p = −n_W, ∂sd/∂θ = −n_W·(ẑ × (p_WF − p)), ∂h/∂δ = −1.
Eigen::Matrix<double, 1, kPoseFilterStateSize> TouchJacobian(const Eigen::Vector2d& n_W, const Eigen::Vector3d& pose,
                                          const Eigen::Vector2d& p_WF);

/// One measurement update, for the perturbation monitor: innovation ν = z − h(x̂) with covariance S = H P Hᵀ + R at
/// the measurement's time, and how the update moved the state error: e⁺ = A e (A = I − K H). `transfer` carries a
/// state error from the previous camera update's time to this one (propagation and touch updates in between).
/// The `_full` matrices act on the whole filter state (a pose error the update puts into ε_c, ε_μ comes back in the
/// next predictions); H, A and transfer are their pose blocks, for a monitor of the pose alone.
struct CameraInnovation {
  using FullH = Eigen::Matrix<double, 3, kPoseFilterStateSize>;
  using FullMatrix = Eigen::Matrix<double, kPoseFilterStateSize, kPoseFilterStateSize>;
  bool valid = false;        ///< false: the frame was not compared (not finite, too old, or the first)
  bool applied = false;      ///< false: gated out (an outlier, or the start of a jump)
  bool reseeded = false;     ///< the filter re-seeded on this frame (consecutive gated frames agreed: a jump)
  double stamp_s = 0.0;      ///< the time the frame describes [s]
  std::uint64_t sequence = 0;
  Eigen::Vector3d nu = Eigen::Vector3d::Zero();   ///< (x [m], y [m], yaw [rad]) in W
  Eigen::Matrix3d S = Eigen::Matrix3d::Identity();
  Eigen::Matrix3d H = Eigen::Matrix3d::Identity();         ///< ∂z/∂pose
  Eigen::Matrix3d A = Eigen::Matrix3d::Identity();         ///< I − K H on the pose block (I when not applied)
  Eigen::Matrix3d transfer = Eigen::Matrix3d::Identity();  ///< pose block of transfer_full
  /// whether the three below are set (PoseFilter sets them; a hand-made innovation may give the pose blocks only)
  bool full_state = false;
  FullH H_full = FullH::Zero();                            ///< ∂z/∂x over the whole state
  FullMatrix A_full = FullMatrix::Identity();              ///< I − K H (I when not applied)
  FullMatrix transfer_full = FullMatrix::Identity();       ///< state error from the previous frame's stamp to here
  double nis = 0.0;                                        ///< νᵀ S⁻¹ ν
};

/// The object's planar pose X_WO fused from the camera, the finger's touch and the planar sliding model (seed
/// sec. 4.5.2 predicts with the model between camera frames and believes each frame completely; this is the
/// Kalman filter the thesis names as its next step). Extended Kalman filter on
///   x = (x, y, θ  of X_WO;  t_x, t_y, φ  the camera's calibration error;  δ  the touched face's offset;
///        ε_c, ε_μ  the relative errors of the believed c and μ_finger: c = ĉ (1 + ε_c), μ = μ̂ (1 + ε_μ)),
/// - propagation at the finger's rate: while the finger touches a face and moves into it, X ← X ⊕ V dt with V from
///   PlanarSlidingModel (PredictionInput) at the estimated c and μ, Jacobians by finite differences (over the pose)
///   and secants of ± parameter_uncertainty (over ε); process noise model_error, correlated over
///   model_correlation_s (and, with estimate_parameters false, the twist's sensitivity to ± parameter_uncertainty);
///   at rest a small random walk;
/// - touch (the finger's centre is radius + δ off the real face: h = sd(p_F) − r − δ = 0, σ = touch_std_m);
/// - camera frames z = (R(φ) p + t, θ + φ) at the frame's stamp, which lies in the past (latency): the filter
///   keeps its recent steps, updates the one at the stamp and re-runs the steps since with their stored inputs.
///   Dropped frames simply do not come; a frame older than the history is ignored.
/// Allocation-free after construction. Frames: W the world (robot) frame, O the object frame. Units SI, radians.
class PoseFilter {
 public:
  static constexpr int kStateSize = kPoseFilterStateSize;
  using State = Eigen::Matrix<double, kStateSize, 1>;
  using Covariance = Eigen::Matrix<double, kStateSize, kStateSize>;

  /// @throws std::invalid_argument if params.Validate() does.
  PoseFilter(const models::BoxModel& believed, const PoseFilterParams& params = {});

  bool initialized() const { return initialized_; }
  /// The present estimate X̂_WO (at time()).
  geometry::Pose2 estimate() const { return geometry::Pose2(x_(0), x_(1), x_(2)); }
  /// Its 3×3 covariance (x [m²], y, θ [rad²]).
  Eigen::Matrix3d pose_covariance() const { return P_.topLeftCorner<3, 3>(); }
  const State& state() const { return x_; }
  const Covariance& covariance() const { return P_; }
  double time() const { return t_; }
  /// Camera calibration error (t̂ [m, W], φ̂ [rad]) and the touched face's offset δ̂ [m].
  Eigen::Vector2d camera_bias() const { return x_.segment<2>(3); }
  double camera_yaw_bias_rad() const { return x_(5); }
  double face_offset() const { return x_(6); }
  /// The estimated relative errors (ε_c, ε_μ) of the believed c and μ_finger (zero unless estimate_parameters).
  Eigen::Vector2d parameter_errors() const { return x_.tail<2>(); }
  /// Counters: frames applied, gated out (outliers and jump starts), re-seeds, frames too old for the history.
  int frames_applied() const { return applied_; }
  int frames_gated() const { return gated_; }
  int reseeds() const { return reseeds_; }
  int frames_stale() const { return stale_; }
  /// Whether the last propagation had the finger pushing the object (touch, on a face, moving into it).
  bool pushing() const { return pushing_; }

  /// Moves the estimate to in.t_s with the finger's readings (readings older than time() are ignored).
  /// @throws std::invalid_argument for non-finite inputs.
  void Propagate(const FingerInput& in);
  /// Fuses a camera frame (its stamp ≤ time()). Returns the innovation for the monitor.
  CameraInnovation OnCamera(const sim::CameraReading& frame);
  /// A jump of the pose detected elsewhere (the perturbation monitor): adds `jump` (x, y, θ) to the present pose
  /// and `covariance` to its covariance, and forgets the history (its frames predate the jump).
  void ApplyJump(const Eigen::Vector3d& jump, const Eigen::Matrix3d& covariance);

 private:
  struct Step {
    double t = 0.0;
    FingerInput input;
    State x = State::Zero();
    Covariance P = Covariance::Zero();
    Covariance M = Covariance::Identity();  // state error transfer of this step (propagation + touch)
  };
  static constexpr int kHistory = 64;  // 0.64 s at 100 Hz: more than any camera latency

  // one step from (x_, P_) at t_ with `in`: propagation and touch update; returns the state error transfer
  Covariance Advance(const FingerInput& in);
  // the object twist V_WO_O the model predicts for pose `pose` and `in`; false when the finger does not push
  bool PredictTwist(const mechanics::PlanarSlidingModel& sliding, double mu, const Eigen::Vector3d& pose,
                    const FingerInput& in, Eigen::Vector3d& V) const;
  void Record(const FingerInput& in, const Covariance& M);
  // the gap to the face within which a touching finger counts as on it (touch_window_m or 3σ of the predicted gap)
  double TouchWindow(const FingerInput& in) const;

  models::BoxModel model_;
  PoseFilterParams params_;
  bool initialized_ = false;
  bool pushing_ = false;
  double t_ = 0.0;
  State x_ = State::Zero();
  Covariance P_ = Covariance::Zero();
  std::array<Step, kHistory> history_{};
  int head_ = -1, size_ = 0;
  double last_frame_stamp_ = -1.0;
  int touched_edge_ = -1;
  double touch_window_m_ = 0.01;
  int consecutive_gated_ = 0;
  Eigen::Vector3d last_gated_nu_ = Eigen::Vector3d::Zero();
  int applied_ = 0, gated_ = 0, reseeds_ = 0, stale_ = 0;
};

}  // namespace oms::prediction
