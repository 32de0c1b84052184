#pragma once

#include <cstdint>
#include <string>

#include "oms/geometry/pose2.h"
#include "oms/mechanics/push_height_planner.h"
#include "oms/models/box_model.h"
#include "oms/models/box_params.h"
#include "oms/sim/finger.h"
#include "oms/sim/jsonl_log.h"
#include "oms/sim/mujoco_truth.h"
#include "oms/sim/scenario.h"

namespace oms::sim {

/// The longest slide a ToppleSlideRequest asks for [m]: a longer one cannot stay in the default workspace
/// (sim::DefaultWorkspaceMin/Max: x 0–1.6 m) and is a typo, not a task.
inline constexpr double kMaxSlideDistanceM = 1.5;

/// `oms slide` / `oms topple` (seed sec. 5.1): plan the pushing height with PlanPushHeight and execute the push in a
/// simulated world. See docs/topple_slide.md, "Executing it in MuJoCo".
struct ToppleSlideRequest {
  models::BoxParams object;
  mechanics::PushMode mode = mechanics::PushMode::kSlide;
  /// Slide only: how far the finger pushes, measured from the face's initial position [m] (in (0, kMaxSlideDistanceM]).
  /// The object ends about this far from its start (less the finger's contact depth, ≈ 0.8 mm in MuJoCo).
  double distance_m = 0.1;
  /// Topple only: give up when the finger has pushed this far past the face's initial position without the box
  /// tipping over [m]; 0 picks the object's height (far more than any catalog box needs).
  double topple_max_push_m = 0.0;
  /// kMujoco for both modes; kEllipsoid / kExact are planar quasi-static truths that cannot tip: accepted for slide
  /// (tilt 0, said in `note`), rejected for topple.
  TruthKind world = TruthKind::kMujoco;
  std::uint64_t seed = 1;
  double speed_mps = 0.02;        ///< finger speed along the push (finite, > 0, ≤ finger.max_speed_mps)
  models::Face face = models::Face::kNegX;  ///< the face pushed; the push goes along its inward normal
  geometry::Pose2 initial_pose = geometry::Pose2(0.6, 0.0, 0.0);  ///< X_WO at rest at t = 0
  double gap_m = 0.005;           ///< the finger starts this far from the face (finite, ≥ 0) [m]
  /// After the push (slide: the finger reached its target; topple: the box passed its tipping angle) the finger
  /// stands still for this long, or until the tilt reaches 80° (the box's sides do not collide with the MuJoCo table,
  /// so a box lying on its side would sink through it) [s] (finite, ≥ 0).
  double settle_s = 1.0;
  FingerParams finger;            ///< the planner's finger diameter is 2 × finger.radius_m
  MujocoOptions mujoco;           ///< the MuJoCo truth's options (friction kKinetic by default, see the doc)
};

/// What was planned and what the box did. Distances and angles are read from the truth.
struct ToppleSlideResult {
  mechanics::PushMode mode = mechanics::PushMode::kSlide;
  TruthKind world = TruthKind::kMujoco;
  /// PlanPushHeight found a height. When false nothing was simulated: the measured fields stay 0 and `note` holds the
  /// planner's message (with the numbers).
  bool feasible = false;
  mechanics::PushHeightPlan plan;  ///< the planner's full answer
  double height_m = 0.0;           ///< planned pushing height (= plan.height_m) [m]
  double force_N = 0.0;            ///< planned force (= plan.force_N: the tipping threshold at height_m) [N]
  double force_low_N = 0.0, force_high_N = 0.0;  ///< the planner's force window [N]
  double finger_height_m = 0.0;    ///< height of the fingertip centre in the simulation (= height_m) [m]
  /// The static tipping angle atan(d / c_z) for this push: d the planner's lever arm (centre of mass projection to
  /// the support boundary along the push, d = force_N · height_m / (m g)), c_z the centre of mass height [deg].
  /// Past it the weight's moment about the front edge tips the box further with no push.
  double tip_angle_deg = 0.0;
  /// The box toppled: its tilt exceeded tip_angle_deg at some step. (MuJoCo's pivot lies half a support cell inside
  /// the edge, so the box there is already unstable slightly before this angle: the test is conservative.)
  bool toppled = false;
  double tilt_max_deg = 0.0;       ///< largest tilt of the object's z axis from W's z over the run [deg]
  double tilt_final_deg = 0.0;     ///< tilt at the end of the run [deg]
  /// Distance the object frame O (centre of mass projected on the table) moved, start to end, in the table plane [m].
  /// It includes the centre of mass's swing when the box tips.
  double slid_m = 0.0;
  /// Distance the base's leading edge (the tipping edge, d ahead of O along the push) moved in the table plane [m]:
  /// O's displacement plus the edge's offset (d, −c_z) turned by the tilt about an axis perpendicular to the push.
  /// Evaluated when the tilt passed tip_angle_deg if the box toppled (it says whether the box slid while it was
  /// being tipped; later the box falls and MuJoCo's pivot, half a support cell inside the edge, makes the formula
  /// drift by millimetres), otherwise at the end, where it equals slid_m up to the tilt.
  double base_slid_m = 0.0;
  double yaw_change_deg = 0.0;     ///< change of the object's yaw [deg]
  /// Finger force ON the object, horizontal part, from the truth [N]. The finger is velocity-commanded: it pushes as
  /// hard as the object needs to move at speed_mps, so this is what the object took (≈ μ m g while sliding, the
  /// tipping threshold before it tips, falling towards 0 as it tilts), not the planned force_N.
  /// Largest 0.1 s moving average, from the first touch to the end (the average smooths the contact's ringing after
  /// the first touch, period ≈ 60 ms, up to ±40 % of the steady force in MuJoCo).
  double max_force_N = 0.0;
  double impact_force_N = 0.0;  ///< largest single-step value within 0.1 s of the first touch (the box set moving)
  double mean_force_N = 0.0;    ///< mean over the steps in contact while the finger pushed
  double push_m = 0.0;             ///< how far the fingertip centre travelled along the push [m]
  double duration_s = 0.0;         ///< simulated time [s]
  std::string note;                ///< the planner's message when infeasible; otherwise what happened, in words
};

/// The scenario the push runs in: the object at request.initial_pose, the finger request.gap_m before the centre of
/// the face at `plan.height_m`, one waypoint along the face's inward normal (slide: distance_m past the face's
/// initial position; topple: topple_max_push_m), the request's truth, seed, finger and MuJoCo options, sensors at
/// their defaults. @throws std::invalid_argument like RunToppleSlide, or if the plan is infeasible.
Scenario MakeToppleSlideScenario(const ToppleSlideRequest& request, const mechanics::PushHeightPlan& plan);

/// Plans the pushing height for request.mode on request.face (PlanPushHeight on BoxModel(object).topple_slide(), the
/// object's height, the face's inward normal, finger diameter 2 × finger radius, the thesis's margins) and executes
/// it: the finger pushes the face at that height at speed_mps until (slide) it has pushed distance_m, or (topple) the
/// box tilts past tip_angle_deg or the finger has pushed topple_max_push_m; then it stands still for settle_s (or
/// until the tilt reaches 80°). With a log, World's header and per-step records are written, then one record of
/// stream "topple_slide" with the result.
/// An infeasible plan is not an error: the result has feasible = false and note = the planner's message.
/// @throws std::invalid_argument with one message for bad input: invalid object params, distance_m (slide) not
///         in (0, kMaxSlideDistanceM], topple_max_push_m < 0 or not finite, speed not finite, ≤ 0 or above the finger's limit,
///         gap_m or settle_s negative or not finite, a topple in a world other than mujoco.
/// @throws std::runtime_error if MuJoCo goes unstable.
ToppleSlideResult RunToppleSlide(const ToppleSlideRequest& request, JsonlLog* log = nullptr);

/// "slide" or "topple".
std::string_view PushModeName(mechanics::PushMode mode);

}  // namespace oms::sim
