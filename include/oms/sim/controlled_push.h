#pragma once

#include <cstdint>
#include <functional>
#include <array>
#include <string>
#include <vector>

#include "oms/control/push_task.h"
#include "oms/geometry/polygon.h"
#include "oms/geometry/pose2.h"
#include "oms/models/box_params.h"
#include "oms/robot/arm_finger.h"
#include "oms/sim/faults.h"
#include "oms/sim/jsonl_log.h"
#include "oms/sim/scenario.h"
#include "oms/sim/world.h"

namespace oms::sim {

/// What the controller believes: every parameter of `truth` (dimensions, mass, the four friction coefficients)
/// scaled by an independent factor drawn uniformly from [1 − F, 1 + F] (seeded), kept valid (μ_k ≤ μ_s).
/// @throws std::invalid_argument unless 0 ≤ F < 1.
models::BoxParams PerturbParams(const models::BoxParams& truth, double mismatch, std::uint64_t seed);

/// Which parameter groups PerturbParams perturbs. The draws are the same whatever is chosen (a group left out keeps
/// the truth's value), so the cost of each group's error can be measured on the same goals.
struct MismatchGroups {
  std::array<bool, 3> dimensions = {true, true, true};  ///< the side lengths lx, ly, lz
  bool mass = true;
  bool mu_table = true;    ///< μ_s and μ_k of the table
  bool mu_finger = true;   ///< μ_s and μ_k of the finger
};
/// Parses a comma-separated list of "dimensions" (all three), "lx", "ly", "lz", "mass", "mu-table", "mu-finger" or
/// "all".
/// @throws std::invalid_argument naming the first unknown item, or for an empty list.
MismatchGroups ParseMismatchGroups(const std::string& list);
/// PerturbParams perturbing only the chosen groups.
models::BoxParams PerturbParams(const models::BoxParams& truth, double mismatch, std::uint64_t seed,
                                const MismatchGroups& groups);

/// The default workspace of the finger [m, W]: a table 1.6 m deep and 2.4 m wide in front of the robot, its near
/// edge at the arm's base (x from 0 to 1.6 m, y from −1.2 to 1.2 m). It holds every push of the benchmarks.
inline Eigen::Vector2d DefaultWorkspaceMin() { return {0.0, -1.2}; }
inline Eigen::Vector2d DefaultWorkspaceMax() { return {1.6, 1.2}; }

/// One push of the main job: the object `truth` starts at `start` (W) and is to be brought to `goal` (the pose of
/// O in W) in the world `world`, by a controller that believes `believed`.
struct ControlledPushRequest {
  models::BoxParams truth;
  /// What the controller believes. Its com_offset_m may differ from the truth's: the camera reports the truth's
  /// frame O (with a hidden offset, the box's centre), the controller's model has O at the believed centre of
  /// pressure, so camera poses and the goal are re-expressed in it (the offsets' difference, axes aligned).
  models::BoxParams believed;
  /// How uncertain the believed parameters are (relative, like PerturbParams' F): sets the tracker's prior on the
  /// size error of the pushed face (F × the larger half-size / √3, the std of a uniform error), at least 0.1 mm.
  double believed_uncertainty = 0.0;
  geometry::Pose2 start, goal;
  /// Where the truth's centre of pressure really is, off the origin of O that the camera sees and the controller
  /// believes [m] (in O): the `exact` world's hidden offset (ExactTruthParams::com_offset_m, a linear pressure
  /// about it). The other worlds ignore it. Zero: none.
  Eigen::Vector2d true_cop_offset_m = Eigen::Vector2d::Zero();
  TruthKind world = TruthKind::kExact;
  std::uint64_t seed = 1;
  control::PushTaskParams task;
  bool check_feasibility = true;  ///< simulate on the controller's own model first and decline if it fails
  bool plan_candidates = true;    ///< … trying several pushing points and homing gains there, keeping the best
  bool run_declined = false;      ///< push even when declined (to check that declining was honest)
  /// The planner's own-model runs set this: their `ellipsoid` world turns the object by the controller's turn model
  /// (control::CalcTurnModelFaceC2 of the believed object: one c² per face under kConeEdgeFit, empty: one c), so
  /// that the law and its world agree. Leave it empty: the `ellipsoid` truth is the model's one ellipsoid.
  std::vector<double> own_model_face_c2_m2;
  /// … and under kExactLocal its table (the controller's turning_table); null: unused
  std::shared_ptr<const control::ExactTurningTable> own_model_turning_table;
  bool sensor_noise = true;       ///< false: ideal sensors (no noise, bias, latency, drops, outliers, offset)
  ForceSensorParams force_sensor;    ///< the sensors when sensor_noise (defaults: the simulator's)
  FingerSensorParams finger_sensor;
  CameraParams camera;
  std::vector<Perturbation> perturbations;
  /// Faults injected between the sensors, the controller and the finger of the real push (not of the planner's
  /// own-model runs), times from the push's start (sim/faults.h, docs/faults.md).
  std::vector<Fault> faults;
  /// The fingertip force limit the controller enforces (PushTaskParams::max_force_N) [N]; 0: ForceLimit(believed).
  double max_force_N = 0.0;
  /// The finger's workspace the controller keeps (PushTaskParams::workspace_min_W_m, _max_W_m) [m, W]; the
  /// planner's own-model runs keep it too, so a goal whose push would leave it is declined.
  Eigen::Vector2d workspace_min_W_m = DefaultWorkspaceMin();
  Eigen::Vector2d workspace_max_W_m = DefaultWorkspaceMax();
  /// the planner's own-model runs must end within this share of the success bounds (the real world does worse)
  double plan_margin = 1.0;
  /// The planner re-runs this many of its best passing candidates (ideal sensors) on the exact limit surface of the
  /// believed object — its support's Coulomb friction integrated point by point, uniform pressure, the believed
  /// parameters — instead of the ellipsoid the law is derived on, and pushes the one whose worse score of the two
  /// models is lowest. The own model alone still decides whether a goal is declined. 0: the own model alone chooses (docs/control.md,
  /// "Session 8").
  int plan_exact_checks = 3;
  /// … and runs those candidates this many more times on the own model with the request's sensors (seeds of the
  /// planner's own), judging each by the worst of its runs: one noisy run may be a lucky one, and the elongated
  /// boxes' long faces end far apart on different noise (docs/control.md, "Session 21"). Needs plan_exact_checks > 0
  /// and sensor_noise; 0: the one noisy run of the first pass.
  int plan_noise_checks = 2;
  /// When no candidate passes on the own model, the planner runs this many of the best (ideal sensors) on the exact
  /// limit surface of the believed object too, and pushes the best of them that is reached there instead of
  /// declining (0: decline; docs/control.md, "Session 16"; 3 until session 21: 8 leave the cereal box 2.5 % of its
  /// goals declined, 4.5 % with 3, and reach as many). The own model's "how much farther" stays the own model's.
  int plan_exact_rescues = 8;
  /// The planner ranks its passing candidates, and judges them on both models, by score + this × the share of the
  /// push the law spent clipped to the motion cone (ControlledPushResult::cone_limited_fraction): a push that needs
  /// the whole cone for long has no curvature in reserve for what its model does not know. The score is the final
  /// error over the success bounds (1 = at the bound). 0: by the final error alone (docs/control.md, "Session 9").
  /// It ranks only where there is a choice: with plan_exact_checks > 0 and at least two passing candidates.
  double plan_saturation_weight = 1.0;
  /// … and by + this × how far the push swings the object away from its goal yaw beyond its start's error
  /// (ControlledPushResult::yaw_excursion_rad, in radians): of two pushes that both end well, the one that never turns
  /// the box far from its goal has more room left when a disturbance comes late. 0 (the default): not ranked by it;
  /// at 1 pokes were survived a little more often and the undisturbed goals a little less (docs/control.md,
  /// "Session 19"). Like plan_saturation_weight it ranks only where there is a choice.
  double plan_excursion_weight = 0.0;
  /// After a disturbance (a poke: the estimator re-seeds) the task re-places the finger on the same face; with this
  /// the planner first searches that face's push lines, homing gains and guidance again on its own model from the
  /// new estimate (PushTaskParams::choose_on_face). Needs check_feasibility and plan_candidates.
  bool replan_after_disturbance = true;
  double success_position_m = 0.005;  ///< success: final error within these, one face, within the time limit
  double success_yaw_rad = 2.0 * 0.017453292519943295;
  /// Push through the arm (robot::ArmFinger): the fingertip velocity the task commands is executed by the KUKA
  /// LWR 4's velocity IK and the world's finger follows the velocity the arm achieved; the force the task sees is
  /// estimated from the arm's simulated, calibrated finger torque sensors (from the truth's contact force, at the
  /// world force reading's stamps) instead of the world's force sensor. The arm's tip starts at the scenario's
  /// finger start: the simulator's z = 0 is the table top, the arm's W has the table top at z = 0.85 m, so the
  /// arm's tip is at (finger_start_W, 0.85 + finger_height_m). The own-model planning (CheckFeasibility) stays
  /// free-finger. @throws std::runtime_error from RunControlledPush if the start is not reachable finger-down.
  bool arm = false;
  /// The arm's options; its seed is replaced by one derived from `seed`, its torque noise by 0 without
  /// sensor_noise.
  robot::ArmFingerOptions arm_options;
  /// Called after every world step of the real push (not of the own-model planning runs) with the world, the
  /// readings the step produced and the task: for estimators and monitors that run alongside the controller and
  /// for metrics (the world's truth is for metrics only).
  std::function<void(const World&, const Readings&, const control::PushTask&)> observer;
};

/// Height of the table top in the arm's world frame W (the simulator's z = 0) [m].
inline constexpr double kArmTableHeight_m = 0.85;

/// The feasibility check's verdict.
struct Feasibility {
  bool feasible = true;
  std::string reason;               ///< why not, in words
  double predicted_error_m = 0.0;   ///< the nominal run's final error
  double predicted_error_rad = 0.0;
  double extra_distance_m = 0.0;    ///< how much farther from the goal (along goal → start) the start would need to be
  control::PushTaskParams task;     ///< the task parameters chosen (face, push angle, homing gain)
  int candidates_tried = 0;
  double predicted_late_turn_rad = 0.0;  ///< the nominal run's late_turn_rad
  double predicted_yaw_excursion_rad = 0.0;  ///< the nominal run's yaw_excursion_rad
};

struct ControlledPushResult {
  bool reached = false;    ///< the success criterion of the request held
  bool declined = false;
  Feasibility feasibility;
  std::string end_reason;  ///< PushTask::end_reason, or "declined"
  geometry::Pose2 final_pose;
  double final_error_m = 0.0, final_error_rad = 0.0;
  double duration_s = 0.0;
  /// the faces of the real object the finger touched (the truth: the face nearest the finger centre in the true
  /// object's frame, at every step in contact, except while it backs off or retreats, when a poke may shove another
  /// face onto it; the corner of a face already touched does not count as the other face, WithTouchedFace)
  int faces_touched = 0;
  /// … and the faces the task believes it pushed (PushTask::faces_touched, on the believed outline)
  int faces_touched_estimated = 0;
  double finger_slip_fraction = 0.0;  ///< share of the pushing steps in which the truth's finger slipped
  /// share of the pushing steps in which the law's command was clipped to the motion cone (the push had no
  /// curvature in reserve)
  double cone_limited_fraction = 0.0;
  /// how far the object turned after it first came within 6 cm of its goal (the truth's yaw, during the push) [rad]:
  /// a push that leaves a big turn to its last centimetres has little room for what its model does not know
  double late_turn_rad = 0.0;
  /// how much farther from its goal yaw the object turned during the push than it started (the truth's yaw; 0: it
  /// never was farther) [rad]: a push that swings the box away from its goal yaw leaves the turn back to the rest of
  /// the way, and a disturbance there leaves it too little room
  double yaw_excursion_rad = 0.0;
  double push_time_s = 0.0;
  int face_choices = 0;  ///< how often the planner re-chose how to push on the face after a disturbance
  /// The last re-choice after a disturbance found no push on the face that its own model (or the exact surface of
  /// the belief, for a rescue) predicts to reach the goal from the estimate: the disturbance left the goal out of
  /// one-shot reach. The task goes on with the best push it found; this is what to tell the high level. Its
  /// prediction: replan_predicted_error_m, _rad (0 without a re-choice).
  bool disturbed_beyond_reach = false;
  double replan_predicted_error_m = 0.0;
  double replan_predicted_error_rad = 0.0;
  /// the turn gain the law had learnt by the end (control::TurnGainEstimator; 1: not adapting or nothing learnt)
  double turn_gain = 1.0;
  int turn_gain_pairs = 0;  ///< camera frame pairs it rests on
  /// the nonholonomic point's distance against the model's the law had learnt by the end
  /// (control::TurnGainEstimator::point_gain; 1: not adapting or nothing learnt), and the frames it rests on
  double point_gain = 1.0;
  int point_gain_pairs = 0;
  int camera_outliers_rejected = 0;  ///< frames the law's estimate did not apply (filter: gated, tracker: outliers)
  /// with ControlledPushRequest::arm: the arm's figures over the run (else 0)
  bool arm_used = false;
  double arm_tilt_deg = 0.0;                    ///< the finger's tilt from vertical at the start (0: finger down)
  double max_tilt_deg = 0.0;                    ///< … and its maximum over the run (the orientation yielded)
  double max_joint_speed_rad_s = 0.0;          ///< max |q̇_i| over the run and joints
  double min_joint_limit_margin_deg = 0.0;     ///< min distance of a joint to its nearer limit
  double max_orientation_error_deg = 0.0;      ///< max angle of the tip from the orientation held
  double max_tip_speed_shortfall_mps = 0.0;    ///< max |v_cmd − v_achieved| (the arm could not follow)
  double force_rms_error_N = 0.0;              ///< RMS of |f_estimated − f_true| over the force readings in contact
  double max_arm_deflection_mm = 0.0;          ///< with joint impedance: the tip's largest deflection by the contact
  /// safety, from the truth: the largest force of the finger on the object [N], its largest speed [m/s]; the limits
  /// the run was held to; the readings the controller rejected at its boundary; the faults that acted; and whether
  /// a command was ever not finite (never expected: an unhandled outcome)
  double max_contact_force_N = 0.0;
  double max_finger_speed_mps = 0.0;
  double force_limit_N = 0.0;
  /// how long the truth's force stayed above force_limit_N in one stretch, at most [s]
  double force_over_limit_s = 0.0;
  /// how far the true fingertip centre went outside the workspace, at most [m] (0: never)
  double workspace_exceeded_m = 0.0;
  int readings_rejected = 0;
  int faults_applied = 0;
  bool nonfinite_command = false;
};

/// The fingertip force limit for an object: twice the force that slides it on the table, μ_s m g, with 2 N at
/// least [N]. A push needs at most μ_s m g to slide a box (less when it turns), so the limit is never reached in a
/// normal push (measured: docs/faults.md); a stuck object or a finger driven into it reaches it.
double ForceLimit(const models::BoxParams& object);

/// The scenario a controlled push runs in: the truth object at `start`, sensors at their defaults (or ideal), the
/// finger 5 cm behind the controller's pre-contact point at the sliding height planned for the believed object.
Scenario MakeControlledScenario(const ControlledPushRequest& request);

/// Simulates the push on the controller's own model (the `ellipsoid` truth with the believed parameters, ideal
/// sensors) for each candidate — the seed's pushing line, and the two faces that face the goal best with the push
/// line at 0 and ±½ of the usable cone, each with homing gains 2, 2.5 and 3 — and keeps the one with the smallest
/// predicted error. If even that fails, tries starts moved away from the goal to say how much farther it would
/// need to start (up to 0.5 m).
Feasibility CheckFeasibility(const ControlledPushRequest& request);

/// `faces` (one bit per outline edge) with the face of a finger contact added: the edge of `nearest`, the finger
/// centre's nearest boundary point on the true outline of `n_edges` edges. A contact at a vertex adds nothing when
/// a face that meets there is already in `faces`: the finger at the corner of the face it pushes has not touched
/// the other face (a knock turns the box under the finger and brings its corner there before the task sees it).
std::uint32_t WithTouchedFace(std::uint32_t faces, const geometry::BoundaryPoint& nearest, int n_edges);

/// The whole pipeline — feasibility, approach, push, stop, retreat — in the simulator; metrics read the truth.
/// @throws std::invalid_argument / std::runtime_error from the scenario or the truth, std::invalid_argument for a
/// plan_saturation_weight that is negative or not finite.
ControlledPushResult RunControlledPush(const ControlledPushRequest& request, JsonlLog* log = nullptr);

class Rng;

/// The random push of the benches (control, fusion, monitor): a start pose at x 0.6–0.9 m, y −0.4 to −0.1 m (W) with
/// any yaw, and a goal 0.2–0.4 m away in any direction with a yaw within ±45° of the start's. Five draws from `rng`,
/// in this order: the start's yaw, y, x (the order GCC gave the three when they were drawn inside one call), then
/// the goal's distance, direction and yaw change — one per statement, so every compiler draws the same push.
struct BenchPush {
  geometry::Pose2 start, goal;
};
BenchPush DrawBenchPush(Rng& rng);

/// A `controlled: true` scenario: the controller (believing the scenario's object exactly) pushes from the
/// scenario's finger start to its goal in the scenario's world — its truth, sensors and perturbations. The push is
/// planned on the controller's own model first; a goal it declines is still pushed (the scenario asks for the run)
/// and `declined` says so. @throws std::invalid_argument unless the scenario is controlled with a goal.
ControlledPushResult RunControlledScenario(const Scenario& scenario, JsonlLog* log = nullptr);

}  // namespace oms::sim
