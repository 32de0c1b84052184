#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "oms/control/push_controller.h"
#include "oms/geometry/polygon.h"
#include "oms/geometry/pose2.h"
#include "oms/models/box_model.h"
#include "oms/prediction/pose_filter.h"
#include "oms/sim/sensors.h"

namespace oms::control {

/// The object's pose between camera frames: the planar sliding model driven by the measured finger motion, corrected
/// by each camera frame at the time the frame describes (its stamp; the frame arrives `latency` later). A fixed-gain
/// complementary filter with an outlier gate; the Kalman filter of the prediction issue can replace it.
///
/// The camera's calibration error — a rigid transform of its frame, so a frame reads p + t + φ ẑ × p and θ + φ —
/// is estimated by touch: while the force sensor says the finger touches, the finger centre (proprioception, in W)
/// lies one radius off the face, so the estimate's gap g measures the error along the face normal n at the
/// object's position p, and how far the real face lies outside the believed one (δ, a size error):
/// g = δ − δ̂ − (b(p) − b̂(p))·n. A 4-state Kalman filter on (t, φ, δ) takes these as the object moves and turns
/// (n and p sweep in W while δ stays with the face), corrects every frame by −b̂(p), −φ̂ and hands δ̂ to the law
/// (docs/control.md).
class PoseTracker {
 public:
  struct Params {
    double position_gain = 0.35;        ///< share of a camera innovation applied (0…1]
    double yaw_gain = 0.35;
    double gate_position_m = 0.012;     ///< innovations beyond these are outliers …
    double gate_yaw_rad = 0.12;
    int outliers_to_reset = 3;          ///< … unless this many come in a row (the object really moved: re-seed)
    double bias_prior_std_m = 0.005;    ///< prior std of the camera's position bias per axis [m]
    double yaw_bias_prior_std_rad = 0.5 * 0.017453292519943295;  ///< prior std of its rotation error [rad]
    double bias_touch_std_m = 0.003;    ///< std of one touch measurement of it [m] (includes the estimate's own noise)
    double bias_walk_std_m = 2e-5;      ///< random walk of the bias per touch update [m]
    double face_offset_prior_std_m = 0.01;  ///< prior std of δ (believed half-size error) [m]
  };
  PoseTracker(const models::BoxModel& model, const Params& params);
  PoseTracker(const models::BoxModel& model) : PoseTracker(model, Params{}) {}

  bool initialized() const { return initialized_; }
  const geometry::Pose2& estimate() const { return X_; }
  double time() const { return t_; }
  int outliers_rejected() const { return rejected_; }
  /// Estimated camera calibration error: translation t̂ [m, W] and rotation φ̂ [rad] of the camera's frame (a
  /// frame's position p reads p + t + φ ẑ × p, its yaw θ + φ).
  Eigen::Vector2d camera_bias() const { return state_.head<2>(); }
  double camera_yaw_bias_rad() const { return state_(2); }
  /// Estimated offset δ̂ of the touched face: the real face lies this far outside the believed one [m].
  double face_offset() const { return state_(3); }
  int resets() const { return resets_; }

  /// Moves the estimate to time t_s with the finger (centre p_WF, velocity v_WF, radius) pushing if `touching`;
  /// `face_edge` >= 0: the face it pushes (FingerInput::face_edge).
  void Propagate(double t_s, const Eigen::Vector2d& p_WF, const Eigen::Vector2d& v_WF, double radius_m, bool touching,
                 int face_edge = -1);
  /// Corrects with a camera frame (its stamp is in the past).
  void OnCamera(const sim::CameraReading& frame);

 private:
  struct Entry {
    double t = 0.0;
    geometry::Pose2 X;
    Eigen::Vector4d state = Eigen::Vector4d::Zero();  // the calibration estimate X was corrected with
  };
  // X corrected with calibration estimate `from`, re-expressed with `to`
  static geometry::Pose2 Recorrected(const geometry::Pose2& X, const Eigen::Vector4d& from, const Eigen::Vector4d& to);
  static constexpr int kHistory = 256;  // 2.56 s at 100 Hz, more than any latency
  models::BoxModel model_;
  Params params_;
  bool initialized_ = false;
  double t_ = 0.0;
  geometry::Pose2 X_;
  std::array<Entry, kHistory> history_{};
  int head_ = 0, size_ = 0;
  int consecutive_outliers_ = 0, rejected_ = 0, resets_ = 0;
  Eigen::Vector4d state_ = Eigen::Vector4d::Zero();  // (t̂_x, t̂_y, φ̂, δ̂)
  Eigen::Matrix4d cov_ = Eigen::Matrix4d::Zero();
  int face_edge_ = -1;  // the face δ̂ belongs to
};

/// How fast the object really turns against the law's model, learnt from the camera during the push (adaptive
/// control, certainty equivalence): the turn gain ĝ of PushController::set_turn_gain. The model's turn rate
/// ω_p (PushController::ModelTurnRate, the measured finger velocity at the estimated contact) is integrated between
/// robot steps; each camera frame's yaw increment since the previous frame of the same push stretch, Δθ_m, is
/// regressed on the predicted increment Δθ_p over the same interval (at the frames' stamps: latency does not
/// matter, the camera's rotation error cancels):
///   ĝ = (w₀ + Σ λ Δθ_m Δθ_p) / (w₀ + Σ λ Δθ_p²),
/// with a prior ĝ = 1 ± prior_gain_std (w₀ = 2 σ_yaw²/prior_gain_std², the camera's yaw noise σ_yaw), old pairs forgotten
/// with time constant `memory_s`, increments further than `gate_rad` from ĝ Δθ_p ignored (camera outliers, pokes),
/// clamped to [min_gain, max_gain]. Why: the box's believed size sets its c; with the cereal box's long side believed
/// 18 % too long it turns 1.8–1.9 times as fast as the law expects, 17 % too short 0.75–0.8 times (docs/control.md,
/// "Session 15"). Allocation-free.
class TurnGainEstimator {
 public:
  struct Params {
    /// the prior ĝ = 1 ± prior_gain_std against a frame-to-frame yaw increment's noise (√2 × the camera's yaw
    /// noise): w₀ = 2 yaw_noise_std² / prior_gain_std²
    double prior_gain_std = 0.5;
    double yaw_noise_std_rad = 0.3 * 0.017453292519943295;
    double memory_s = 2.0;         ///< forgetting time constant [s]
    double gate_rad = 0.04;        ///< an increment this far off ĝ Δθ_p is an outlier [rad]
    double min_gain = 0.5, max_gain = 2.5;
    /// The nonholonomic point (OnCamera with a pose): the prior q̂ = 1 ± prior_point_std against the noise of a
    /// pair's lateral travel, lateral_noise_std_m (w₀ = lateral_noise_std² / prior_point_std² [m²]; 2 mm: the
    /// camera's 0.5 mm per axis, √2 for the pair, and the pairs overlap, each frame being in about 9 of them)
    double prior_point_std = 0.3;
    double lateral_noise_std_m = 0.002;
    double point_memory_s = 4.0;     ///< forgetting time constant of the point's regression [s]
    double point_lag_s = 0.6;        ///< each camera frame is paired with the newest one at least this much older [s]
    double point_gate_m = 0.004;     ///< a pair's lateral travel this far off q̂ X is not used (a poke) [m]
    double min_point_gain = 0.4, max_point_gain = 2.0;
  };
  TurnGainEstimator() : TurnGainEstimator(Params{}) {}
  explicit TurnGainEstimator(const Params& params);
  /// At robot time t_s: the model's turn rate ω_p [rad/s] held since the last call, and whether the finger is
  /// pushing (touching, the law commanding). A stretch not pushing ends the current pairing of frames.
  /// `point_distance_m` and `h_angle_rad`: the model's distance c²/r of the nonholonomic point ahead of O along
  /// the push direction h, and ∠h in O, at the estimated contact (PushController::ModelPointDistance) — what the
  /// point's regression (OnCamera with a pose) needs. Non-finite values: not pushing.
  void Propagate(double t_s, double omega_model_radps, bool pushing, double point_distance_m = 0.0,
                 double h_angle_rad = 0.0);
  /// A camera frame's yaw [rad] at its stamp [s] (in the past, within the last 2.5 s of Propagate calls).
  void OnCamera(double stamp_s, double yaw_rad);
  /// A camera frame's pose at its stamp: the yaw as above, and the nonholonomic point. The point P = O + d h moves
  /// along h only (eq. 5.6): O moves sideways by −d per radian the object turns. Along a push stretch the lateral
  /// travel of O, Y = Σ ΔO · h⊥ (between frames, h at their mean yaw), and the model's for the measured turn,
  /// X = −Σ d_model Δθ, are accumulated; each frame is paired with the newest one at least point_lag_s older and
  /// ΔY = q ΔX is fitted by instrumental variables (the instrument Z = −Σ d_model Δθ_p, the model's own turn, free
  /// of the camera's yaw noise, which would shrink a least-squares q towards 0 when the object turns little):
  ///   q̂ = (w₀ + Σ λ ΔZ ΔY)/(w₀ + Σ λ ΔZ ΔX), clamped to [min_point_gain, max_point_gain].
  /// q̂ is where the object really turns about against the model's c²/r (PushController::set_point_gain): in the
  /// exact (Coulomb) world the cereal box's long faces give q̂ 0.4 and below (docs/control.md, "Session 16").
  void OnCamera(double stamp_s, const geometry::Pose2& X_WO);
  /// Forgets the anchor frames (after a poke, a re-placement): the next frames start new pairings; ĝ and q̂ are kept.
  void Interrupt() {
    anchor_valid_ = false;
    point_frames_ = 0;
  }
  double gain() const { return gain_; }
  int pairs() const { return pairs_; }
  int rejected() const { return rejected_; }
  /// q̂: the nonholonomic point's distance from O against the model's (1 until a pose frame teaches otherwise).
  double point_gain() const { return point_gain_; }
  int point_pairs() const { return point_pairs_; }
  /// pairs gated out (their lateral travel point_gate_m off q̂ X)
  int point_rejected() const { return point_rejected_; }

 private:
  struct Entry {
    double t = 0.0, integral = 0.0;
    int stretch = 0;
    double point_distance = 0.0, h_angle = 0.0;
  };
  // the integral of ω_p at time t and the pushing stretch it belongs to (−1: not pushing or not in the history);
  // `entry` (if given) the later of the two entries around t
  bool Lookup(double t, double& integral, int& stretch, const Entry** entry = nullptr) const;
  static constexpr int kHistory = 256;
  Params params_;
  std::array<Entry, kHistory> history_{};
  int head_ = 0, size_ = 0;
  double t_ = 0.0, integral_ = 0.0;
  bool pushing_ = false;
  int stretch_ = 0;
  bool anchor_valid_ = false;
  double anchor_t_ = 0.0, anchor_yaw_ = 0.0, anchor_integral_ = 0.0;
  int anchor_stretch_ = -1;
  double s_pp_ = 0.0, s_mp_ = 0.0;
  double gain_ = 1.0;
  int pairs_ = 0, rejected_ = 0;
  // the point's regression: the recent frames with their running Y, X, Z along the stretch
  struct PointFrame {
    double t = 0.0, y = 0.0, x = 0.0, z = 0.0;
    int stretch = -1;
  };
  static constexpr int kPointFrames = 32;
  std::array<PointFrame, kPointFrames> point_ring_{};
  int point_head_ = 0, point_frames_ = 0, point_stretch_ = -1;
  double point_t_ = -std::numeric_limits<double>::infinity(), point_yaw_ = 0.0, point_integral_ = 0.0;
  double point_pair_t_ = 0.0;
  Eigen::Vector2d point_p_ = Eigen::Vector2d::Zero();
  double szx_ = 0.0, szy_ = 0.0;
  double point_gain_ = 1.0;
  int point_pairs_ = 0, point_rejected_ = 0;
};

/// Where the finger touches the face, as the law sees it. The contact's position along the face comes from the
/// finger (proprioception) seen from the estimated object frame, so every error of the estimate along the face is an
/// error of the contact offset e, and the law's push direction h turns by e/r (r = |p_OC|): on the cereal box's long
/// faces (r = 2.6 cm) the estimate's 0.5 mm along the face are 1.1° of h, while the camera's yaw noise leaves 0.3°
/// in the estimate. The law's goal frame turns with h, so its lateral error picks up x e/r (x the distance still to
/// go along the push): 2 mm at 10 cm (docs/control.md, "Session 17"). But a sticking fingertip only rolls: seen from
/// the object, a sphere of radius ρ at rest in W moves along the face by −ρ Δθ t (t = ẑ × n, n the face's outward
/// normal) when the object turns by Δθ. This predicts the finger centre in O by that roll and corrects it towards
/// the measurement with a time constant; the component along n stays the measurement's (the touch and the gap need
/// it). The prediction restarts where the finger is measured whenever it stops touching, changes face, or the two
/// part by more than snap_m (the finger slipped, the estimate jumped).
class ContactSmoother {
 public:
  struct Params {
    double time_constant_s = 3.0;  ///< how fast the prediction follows the measurement [s]; 0: no smoothing
    double snap_m = 0.003;         ///< restart when the prediction is this far from the measurement along the face [m]
  };
  ContactSmoother() : ContactSmoother(Params{}) {}
  /// @throws std::invalid_argument unless time_constant_s >= 0 and snap_m > 0, both finite.
  explicit ContactSmoother(const Params& params);
  /// At robot time t_s: the estimate X_WO, the measured finger centre p_WF (W) and whether it touches. Returns the
  /// finger centre for the law, in W: the measurement itself when not touching, at a restart, or for non-finite
  /// input (which also restarts).
  /// `edge` >= 0: the face the finger pushes (Polygon::NearestPointOnEdge), else the nearest edge.
  Eigen::Vector2d Update(double t_s, const geometry::Pose2& X_WO, const Eigen::Vector2d& p_WF, bool touching,
                         const geometry::Polygon& outline, double finger_radius_m, int edge = -1);
  /// Forget the prediction: the next Update starts from the measurement.
  void Reset() { valid_ = false; }
  int restarts() const { return restarts_; }

 private:
  Params params_;
  bool valid_ = false;
  int edge_ = -1;
  double t_ = 0.0, theta_ = 0.0;
  Eigen::Vector2d p_OF_ = Eigen::Vector2d::Zero();
  int restarts_ = 0;
};

/// Phases of one push, in order.
/// kBackOff: the contact left the usable part of the face (a poke, slip towards a corner): back off along the face
/// normal, then go to a new pre-contact point on the same face and approach again.
enum class TaskPhase { kWaitForCamera, kToPreContact, kApproach, kPush, kBackOff, kRetreat, kDone };
const char* ToString(TaskPhase phase);

/// The pose estimate the law runs on.
enum class PoseEstimator {
  kTracker,  ///< PoseTracker: complementary filter, camera calibration learnt by touch
  kFilter,   ///< prediction::PoseFilter: Kalman fusion of camera, touch and the sliding model, latency compensated
  kCamera,   ///< prediction::CameraPredictor: each arriving frame believed, the model in between (seed sec. 4.5.2)
};
/// "tracker", "filter", "camera".
const char* ToString(PoseEstimator estimator);
/// Parses ToString's names. @throws std::invalid_argument naming the value otherwise.
PoseEstimator ParsePoseEstimator(const std::string& name);

/// How to push on a given face: what a planner that simulates candidate pushes picks (sim::CheckFeasibility).
struct FaceChoice {
  double push_angle_rad = 0.0;  ///< the push line's lean from the face normal (CalcPushingPointOnFace)
  double homing_gain = 2.5;     ///< PushControllerParams::homing_gain
  Guidance guidance = Guidance::kAuxiliaryDirection;
  /// what the chooser predicts for it (the simulator's planner: on its own model, from the estimate): whether it
  /// reaches the goal within the success bounds, and its final error [m], [rad]
  bool predicted_reached = true;
  double predicted_error_m = 0.0;
  double predicted_error_rad = 0.0;
};

struct PushTaskParams {
  PushControllerParams controller;
  PoseTracker::Params tracker;
  /// The estimate the law runs on; all three run on the same readings, this decides which one the law reads.
  PoseEstimator estimator = PoseEstimator::kFilter;
  prediction::PoseFilterParams filter;
  /// The camera's extrinsic calibration error as measured (X̂_ŴW, e.g. exploration::RunCameraCalibration): every
  /// frame is corrected by its inverse before any estimator sees it. Identity: no correction (the estimators'
  /// priors then cover the whole error). UseCameraCalibration sets it with the priors.
  geometry::Pose2 camera_calibration;
  double finger_radius_m = 0.01;      ///< the robot's fingertip radius [m]
  double standoff_m = 0.02;           ///< pre-contact point: this far from the face along its normal [m]
  double travel_speed_mps = 0.08;     ///< to the pre-contact point [m/s]
  double approach_speed_mps = 0.015;  ///< straight approach until touch [m/s]
  double touch_force_N = 0.2;         ///< |f − tare| above this is touch [N]
  double lost_contact_s = 0.3;        ///< no touch this long while pushing: approach again
  /// … straight back to the face where the finger is, unless it is farther than this from the face (shoved away):
  /// then re-place it as after a poke — back off, a new pushing point and plan for the object's pose, approach [m]
  double replace_after_loss_gap_m = 0.01;
  double retreat_m = 0.02;            ///< back off this far after stopping [m]
  double time_limit_s = 60.0;
  /// stop ("leaving") when the object is this much farther from the goal than it has been during the push, and
  /// farther than the planned path still to go by as much (a planned loop may lead away; the plan counts only while
  /// the box is within this of it) [m]
  double leaving_margin_m = 0.15;
  int max_reapproaches = 3;
  /// re-place the finger when the push line through O leans more than this share of atan μ_eff from the normal
  double replace_push_angle_share = 0.85;
  int max_replacements = 3;
  /// Guidance::kPlannedPath: plan again when the tracking errors exceed these (a poke the tracker rode through)
  double replan_lateral_m = 0.015;
  double replan_heading_rad = 0.25;
  int max_replans = 5;
  /// … and every this often while the path's end is still ahead of the lead-in [s]: from the current estimate and
  /// contact (the contact rolls on the finger and its estimate improves as the camera bias is learnt by touch)
  double replan_period_s = 0.25;
  /// Where to push: −1 takes the seed's line from the goal through O (CalcInitialPushingPoint); an outline edge
  /// index takes that face with the push line at `push_angle_rad` from its normal (CalcPushingPointOnFace) — what
  /// the planner that tries candidates on the controller's own model chooses.
  int face_edge = -1;
  /// with face_edge −1: choose the face and the contact by the cost of their planned paths
  /// (PushController::ChoosePushingPoint) also when the law does not track the plan (Guidance::kAuxiliaryDirection)
  bool choose_point_by_plan = true;
  double push_angle_rad = 0.0;
  /// After a disturbance (the estimator re-seeded: a poke) the finger is re-placed on the same face; when set, this
  /// is asked, with the estimate X_WO and the face's edge, how to push from there (the simulator's planner sets it
  /// to its own-model search on that face). nullopt keeps the present choice. Not called for the re-placements
  /// that only re-centre a leaning push line.
  std::function<std::optional<FaceChoice>(const geometry::Pose2& X_WO, int edge)> choose_on_face;

  /// Safety (docs/faults.md). A reading with a NaN or infinite value, or a camera frame not newer than the last one
  /// accepted (a frozen or replayed camera), is rejected at the boundary and counted (readings_rejected()).
  /// The watchdogs stop the push (end_reason "camera_stale", "force_stale") when, once the finger moves toward
  /// the object, no fresh camera frame has been accepted for camera_watchdog_s, or no fresh force reading for
  /// force_watchdog_s [s]. A force reading is not fresh when its sequence does not advance, or when it repeats
  /// the previous value exactly for frozen_force_readings readings in a row (a noisy sensor never does; 0: off,
  /// for ideal sensors).
  double camera_watchdog_s = 1.0;
  double force_watchdog_s = 0.2;
  int frozen_force_readings = 25;
  /// A camera frame stamped more than this after the robot's time is from a clock that jumped ahead: rejected [s].
  double max_camera_lead_s = 0.05;
  /// A finger reading whose sequence does not advance is stale: rejected, and when none is fresh for this long
  /// once the finger moves toward the object, the push stops (end_reason "finger_stale") where the finger is,
  /// without the retreat: a move needs to know where the finger is [s].
  double finger_watchdog_s = 0.2;
  /// The finger's workspace in W [m]: the rectangle workspace_min_W_m – workspace_max_W_m on the table. When the
  /// finger, going on with its command for workspace_lookahead_s, would leave it, the push stops there (end_reason
  /// "workspace_limit"; a retreat under way just stops): no retreat, which might lead further out. Unbounded by
  /// default; the simulator sets sim::DefaultWorkspace's.
  Eigen::Vector2d workspace_min_W_m = Eigen::Vector2d::Constant(-std::numeric_limits<double>::infinity());
  Eigen::Vector2d workspace_max_W_m = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  double workspace_lookahead_s = 0.05;
  /// Learn the object's turn gain from the camera during the push and let the law use it (TurnGainEstimator,
  /// PushController::set_turn_gain). Off: the law turns by its model alone.
  bool adapt_turn_gain = true;
  /// Learn where the object's nonholonomic point really is (TurnGainEstimator::point_gain,
  /// PushController::set_point_gain) and let the law steer that point. Needs adapt_turn_gain.
  bool adapt_point = true;
  TurnGainEstimator::Params turn_gain;
  /// The contact the law steers by: the finger centre predicted by its roll on the face and corrected towards the
  /// measurement (ContactSmoother). time_constant_s 0: the measurement as it comes.
  ContactSmoother::Params contact_smoothing;
  /// The push stops (end_reason "force_limit") when the measured force, tare removed, exceeds this [N]; +inf: no
  /// limit (the simulator sets one per object: sim::ForceLimit).
  double max_force_N = std::numeric_limits<double>::infinity();
  /// The retreat after a force_limit stop goes at this speed, not at the slow retreat's [m/s]: with the finger's
  /// velocity lag (τ = 30 ms) a slow retreat takes 30 ms to stop pressing, a fast one 5 ms.
  double force_limit_retreat_speed_mps = 0.3;
};

/// Corrects the task's camera frames by the measured calibration X̂_ŴW and shrinks the tracker's and the filter's
/// priors on the calibration error to what is left of it: residual_std_m per axis [m] and residual_std_rad [rad].
/// @throws std::invalid_argument unless the pose is finite and both stds are finite and > 0.
void UseCameraCalibration(PushTaskParams& params, const geometry::Pose2& X_hatW_W, double residual_std_m,
                          double residual_std_rad);

/// The whole push as a robot runs it — wait for the camera, go to the pre-contact point, approach until the force
/// sensor says touch, push with the law, stop, retreat — from sensor readings only. Call Update at every robot
/// step with the readings that arrived; it returns the fingertip velocity command (W).
class PushTask {
 public:
  PushTask(const models::BoxModel& believed, const geometry::Pose2& X_WG, const PushTaskParams& params = {});

  Eigen::Vector3d Update(double t_s, const std::optional<sim::ForceReading>& force,
                         const std::optional<sim::FingerReading>& finger,
                         const std::optional<sim::CameraReading>& camera);

  TaskPhase phase() const { return phase_; }
  bool done() const { return phase_ == TaskPhase::kDone; }
  /// Why the push ended: "reached", "passed" (the goal line was crossed outside tolerance), "time_limit",
  /// "lost_contact", "leaving" (the object moved PushTaskParams::leaving_margin_m farther from the goal than its
  /// closest approach, and than the plan still to go); empty while running.
  const std::string& end_reason() const { return end_reason_; }
  /// How often PushTaskParams::choose_on_face changed how the finger pushes (after disturbances).
  int face_choices() const { return face_choices_; }
  /// The last choice PushTaskParams::choose_on_face made (nullopt: none yet).
  const std::optional<FaceChoice>& last_face_choice() const { return last_face_choice_; }
  const PoseTracker& tracker() const { return tracker_; }
  const prediction::PoseFilter& filter() const { return filter_; }
  /// The estimate the law runs on (PushTaskParams::estimator).
  geometry::Pose2 estimate() const {
    switch (params_.estimator) {
      case PoseEstimator::kFilter: return filter_.estimate();
      case PoseEstimator::kCamera: return camera_.estimate();
      case PoseEstimator::kTracker: break;
    }
    return tracker_.estimate();
  }
  const PushCommand& last_command() const { return last_; }
  /// The turn gain learnt so far (PushTaskParams::adapt_turn_gain).
  const TurnGainEstimator& turn_gain() const { return turn_gain_; }
  const std::optional<PushingPoint>& pushing_point() const { return point_; }
  /// The planned path of the current push (Guidance::kPlannedPath; invalid before the touch).
  const PushPlan& plan() const { return plan_; }
  int replans() const { return replans_; }
  /// Distinct faces (outline edges) the finger pushed on.
  int faces_touched() const;
  double push_time_s() const { return push_time_s_; }
  /// Whether the last force reading, tare removed, said touch (|f − tare| above touch_force_N).
  bool touching() const { return touching_; }
  /// The estimate the law runs on has been initialized (by the first camera frame): before, estimate() means nothing.
  bool estimate_ready() const { return EstimatorReady(); }
  /// Readings rejected at the boundary: non-finite values, camera frames not newer than the last accepted.
  int readings_rejected() const { return readings_rejected_; }
  /// The force sensor's tare, averaged while the finger was surely free [N, W].
  const Eigen::Vector3d& force_tare_N() const { return tare_N_; }

 private:
  void Finish(const std::string& reason, double t_s);
  // whether the finger centre can go straight from `from_W` to `to_W` keeping half the standoff off the believed
  // outline at X (the way to the pre-contact point may cross the object)
  bool TransitIsClear(const geometry::Pose2& X, const Eigen::Vector2d& from_W, const Eigen::Vector2d& to_W) const;
  // unit velocity [W] around the believed outline toward `target_W` at the pre-contact point's distance
  Eigen::Vector2d DetourVelocity(const geometry::Pose2& X, const Eigen::Vector2d& p_WF, const Eigen::Vector2d& target_W);

  models::BoxModel model_;
  geometry::Pose2 X_WG_;
  PushTaskParams params_;
  PushController controller_;
  PoseTracker tracker_;
  prediction::PoseFilter filter_;
  prediction::CameraPredictor camera_;
  TurnGainEstimator turn_gain_;
  geometry::Pose2 X_WWhat_;  // inverse of params_.camera_calibration: corrects every frame
  Eigen::Vector3d force_N_ = Eigen::Vector3d::Zero();  // last force reading, tare removed
  bool EstimatorReady() const {
    return params_.estimator == PoseEstimator::kFilter   ? filter_.initialized()
           : params_.estimator == PoseEstimator::kCamera ? camera_.initialized()
                                                         : tracker_.initialized();
  }
  // the camera predictor knows no face offset and never re-seeds (it believes every frame)
  double FaceOffset() const {
    return params_.estimator == PoseEstimator::kFilter   ? filter_.face_offset()
           : params_.estimator == PoseEstimator::kCamera ? 0.0
                                                         : tracker_.face_offset();
  }
  int EstimatorResets() const {
    return params_.estimator == PoseEstimator::kFilter   ? filter_.reseeds()
           : params_.estimator == PoseEstimator::kCamera ? 0
                                                         : tracker_.resets();
  }
  TaskPhase phase_ = TaskPhase::kWaitForCamera;
  int face_choices_ = 0;  // how often choose_on_face changed the push
  std::optional<FaceChoice> last_face_choice_;
  std::string end_reason_;
  std::optional<PushingPoint> point_;
  Eigen::Vector3d p_WF_ = Eigen::Vector3d::Zero(), v_WF_ = Eigen::Vector3d::Zero();
  bool have_finger_ = false;
  Eigen::Vector3d tare_N_ = Eigen::Vector3d::Zero();
  int tare_samples_ = 0;
  static constexpr int kTareSettleSamples = 10;  // the first readings set the tare unconditionally
  bool touching_ = false;
  double last_touch_s_ = 0.0;
  double phase_start_s_ = 0.0;
  double push_time_s_ = 0.0, last_t_ = 0.0;
  // the boundary and the watchdogs
  int readings_rejected_ = 0;
  double last_camera_stamp_s_ = -std::numeric_limits<double>::infinity();
  std::uint64_t last_finger_sequence_ = 0;
  bool have_finger_sequence_ = false;
  double last_finger_fresh_s_ = 0.0;
  double last_camera_accept_s_ = 0.0, last_force_fresh_s_ = 0.0;
  std::uint64_t last_force_sequence_ = 0;
  bool have_force_sequence_ = false;
  Eigen::Vector3d last_force_raw_ = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
  int force_repeats_ = 0;
  Eigen::Vector2d retreat_from_W_ = Eigen::Vector2d::Zero(), retreat_dir_W_ = Eigen::Vector2d::Zero();
  Eigen::Vector3d command_ = Eigen::Vector3d::Zero();
  PushCommand last_;
  unsigned faces_mask_ = 0;
  int reapproaches_ = 0;
  int replacements_ = 0;
  int tracker_resets_seen_ = 0;
  Eigen::Vector2d back_off_from_W_ = Eigen::Vector2d::Zero(), back_off_dir_W_ = Eigen::Vector2d::Zero();
  int detour_sign_ = 0;  // to the pre-contact point around the object: +1 counter-clockwise, −1 clockwise, 0 not yet
  ContactSmoother contact_;  // the contact the law steers by
  double min_goal_distance_m_ = 1e9;  // the estimate's closest approach to the goal during the push [m]
  void Replace(int edge, double t_s, bool disturbed = false);
  void Plan(double t_s, bool keep_unless_no_longer = false);
  static constexpr double kReplanSlack_m = 0.01;
  PushPlan plan_;
  double path_s_ = 0.0;
  double plan_time_s_ = 0.0;
  int replans_ = 0;
};

}  // namespace oms::control
