#include "oms/sim/controlled_push.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <vector>

#include "internal/format.h"
#include "oms/mechanics/push_height_planner.h"
#include "oms/models/box_model.h"
#include "oms/sim/random.h"
#include "oms/sim/world.h"
#include "oms/version.h"

namespace oms::sim {
namespace {

// stream of the parameter mismatch draws (sensors use their own streams of the same seed)
constexpr std::uint64_t kMismatchStream = 0x6d69736d61746368ULL;  // "mismatch"
// ControlledPushResult::late_turn_rad counts the turn from this distance to the goal on [m]
constexpr double kLateTurnDistance_m = 0.06;
// the finger starts this far behind the pre-contact point [m]
constexpr double kFingerStartBehind_m = 0.05;
// stream of the arm's torque sensors
constexpr std::uint64_t kArmStream = 0x61726dULL;  // "arm"

void MakeIdeal(Scenario& s) {
  s.force_sensor.noise_std_N = 0.0;
  s.force_sensor.bias_N.setZero();
  s.force_sensor.scale_error = 0.0;
  s.finger_sensor.position_std_m = 0.0;
  s.finger_sensor.velocity_std_mps = 0.0;
  s.camera.xy_std_m = 0.0;
  s.camera.yaw_std_rad = 0.0;
  s.camera.latency_s = 0.0;
  s.camera.calibration_offset = geometry::Pose2();
  s.camera.drop_probability = 0.0;
  s.camera.outlier_probability = 0.0;
}

// the arm's extremes over a run
struct ArmStats {
  double max_joint_speed = 0.0;
  double min_margin = std::numeric_limits<double>::infinity();
  double max_orientation_error = 0.0;
  double max_tilt = 0.0;
  double max_shortfall = 0.0;
  double force_error_sq = 0.0;
  std::int64_t force_samples = 0;
  double max_deflection = 0.0;

  void Observe(const robot::ArmFinger& arm, const Eigen::Vector3d& v_cmd, const Eigen::Vector3d& v_arm) {
    max_joint_speed = std::max(max_joint_speed, arm.last_qdot().cwiseAbs().maxCoeff());
    min_margin = std::min(min_margin, arm.CalcJointLimitMargin());
    max_orientation_error = std::max(max_orientation_error, arm.CalcOrientationError());
    max_tilt = std::max(max_tilt, arm.CalcTilt());
    max_shortfall = std::max(max_shortfall, (v_cmd - v_arm).norm());
    max_deflection = std::max(max_deflection, arm.CalcDeflection().norm());
  }
  void ObserveForce(const Eigen::Vector3d& error) {
    force_error_sq += error.squaredNorm();
    ++force_samples;
  }
  void Report(const robot::ArmFinger& arm, ControlledPushResult& out) const {
    constexpr double kDeg = 57.29577951308232;
    out.arm_used = true;
    out.arm_tilt_deg = arm.tilt_rad() * kDeg;
    out.max_tilt_deg = max_tilt * kDeg;
    out.max_joint_speed_rad_s = max_joint_speed;
    out.min_joint_limit_margin_deg = min_margin * kDeg;
    out.max_orientation_error_deg = max_orientation_error * kDeg;
    out.max_tip_speed_shortfall_mps = max_shortfall;
    out.max_arm_deflection_mm = 1e3 * max_deflection;
    out.force_rms_error_N =
        force_samples > 0 ? std::sqrt(force_error_sq / static_cast<double>(force_samples)) : 0.0;
  }
};

bool Success(const ControlledPushRequest& q, const ControlledPushResult& r) {
  return r.final_error_m <= q.success_position_m && r.final_error_rad <= q.success_yaw_rad && r.faces_touched == 1 &&
         r.end_reason != "time_limit" && r.end_reason != "lost_contact";
}

// how to push on face `edge` from the estimate X_WO to the goal X_WG (both in the believed object's frame): the
// planner's search on that face, on its own model (defined with the planner below)
std::optional<control::FaceChoice> ChooseOnFace(const ControlledPushRequest& q, const geometry::Pose2& X_WO,
                                                const geometry::Pose2& X_WG, int edge);

// the task in the world of scenario `s` (q gives the goal, the belief and the success bounds; its own scenario
// fields are not used)
ControlledPushResult RunInScenario(const Scenario& s, const ControlledPushRequest& q, JsonlLog* log) {
  const models::BoxModel believed(q.believed);
  control::PushTaskParams task_params = q.task;
  const double half = 0.5 * std::max(q.believed.dimensions_m.x(), q.believed.dimensions_m.y());
  task_params.tracker.face_offset_prior_std_m = std::max(1e-4, q.believed_uncertainty * half / std::sqrt(3.0));
  task_params.filter.face_offset_prior_std_m = task_params.tracker.face_offset_prior_std_m;
  if (!q.sensor_noise) {
    // ideal sensors: the filter believes them (nearly) exact
    task_params.filter.camera_xy_std_m = 1e-5;
    task_params.filter.camera_yaw_std_rad = 1e-5;
    task_params.filter.bias_prior_std_m = 1e-5;
    task_params.filter.yaw_bias_prior_std_rad = 1e-5;
    // … and a measured calibration has nothing to correct: the ideal camera has no calibration error
    task_params.camera_calibration = geometry::Pose2();
    // … and an ideal force sensor repeats its value exactly while the finger is free: that is not a frozen sensor
    task_params.frozen_force_readings = 0;
  }
  // the camera reports the truth's frame O_t (the box, when its centre of pressure is hidden); the controller's
  // model has its O_b at the believed centre of pressure: camera poses and the goal are re-expressed in O_b,
  // X_WOb = X_WOt · X_OtOb (axes aligned, X_OtOb = the believed minus the truth's own centre-of-mass offset)
  const Eigen::Vector2d d_OtOb = (q.believed.com_offset_m - s.object.com_offset_m).head<2>();
  const geometry::Pose2 X_OtOb(d_OtOb.x(), d_OtOb.y(), 0.0);
  const bool reexpress = !d_OtOb.isZero();
  if (q.replan_after_disturbance && q.check_feasibility && q.plan_candidates) {
    task_params.choose_on_face = [q, X_WG = q.goal * X_OtOb](const geometry::Pose2& X_WO, int edge) {
      return ChooseOnFace(q, X_WO, X_WG, edge);
    };
  }
  task_params.max_force_N = q.max_force_N > 0.0 ? q.max_force_N : ForceLimit(q.believed);
  task_params.workspace_min_W_m = q.workspace_min_W_m;
  task_params.workspace_max_W_m = q.workspace_max_W_m;
  control::PushTask task(believed, q.goal * X_OtOb, task_params);
  FaultInjector faults(q.faults, q.seed);
  // the log's header names the goal (a replay draws it)
  Scenario logged = s;
  logged.goal = q.goal;
  World world(logged);
  world.SetLog(log);
  ControlledPushResult out;
  // through the arm: its tip at the world finger's start, the table top at z = kArmTableHeight_m in the arm's W
  std::optional<robot::ArmFinger> arm;
  ArmStats arm_stats;
  if (q.arm) {
    robot::ArmFingerOptions options = q.arm_options;
    options.seed = StreamSeed(q.seed, kArmStream);
    if (!q.sensor_noise) options.torque_noise_std_Nm = 0.0;
    arm.emplace(Eigen::Vector3d(s.finger_start_W.x(), s.finger_start_W.y(), kArmTableHeight_m + s.finger_height_m),
                options);
    arm_stats.Observe(*arm, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero());
  }
  // GCC 12 at -O2/-O3 reports the copied optional<CameraReading> of `r` below as maybe uninitialized once Scenario
  // holds one more vector (a false positive: std::optional's payload is read only when engaged)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
  const auto step_world = [&](const Eigen::Vector3d& v_cmd) -> Readings {
    if (!arm) return world.Step(v_cmd);
    // the object pushes the tip back with −f (f: the finger's force on the object); a joint-impedance arm gives way
    const Eigen::Vector3d v_arm = arm->Step(v_cmd, s.dt_s, -world.truth().f_W);
    arm_stats.Observe(*arm, v_cmd, v_arm);
    Readings r = world.Step(v_arm);
    if (r.force) {
      // the task sees the torque sensors' estimate of the contact force, at the world sensor's stamp
      const Eigen::Vector3d& f_true = world.truth().f_W;
      r.force->f_W = arm->EstimateForce(f_true);
      if (world.truth().in_contact) arm_stats.ObserveForce(r.force->f_W - f_true);
    }
    return r;
  };
#pragma GCC diagnostic pop
  std::int64_t push_steps = 0, slip_steps = 0, cone_steps = 0;
  std::vector<Eigen::Vector3d> arm_points_W;  // logged arm drawing (joint origins)
  Readings readings;
  double over_limit_since = -1.0;
  double late_yaw = std::numeric_limits<double>::quiet_NaN();  // the truth's yaw where it came within 6 cm
  const double start_yaw_error = std::abs(geometry::WrapAngle(q.start.theta() - q.goal.theta()));
  const models::BoxModel truth_model(s.object);
  std::uint32_t true_faces = 0;  // the real object's faces the finger touched, one bit per outline edge
  while (!task.done() && !world.done()) {
    const Eigen::Vector3d v_task = task.Update(world.time(), readings.force, readings.finger, readings.camera);
    if (!v_task.allFinite()) out.nonfinite_command = true;
    if (task.phase() == control::TaskPhase::kPush) faults.StartPush(world.time());
    const Eigen::Vector3d v_cmd = faults.ApplyToCommand(world.time(), v_task.allFinite() ? v_task
                                                                                         : Eigen::Vector3d::Zero());
    faults.ApplyToWorld(world.time(), world);
    readings = step_world(v_cmd);
    faults.ApplyToReadings(world.time(), readings);
    // safety figures from the truth
    const double f_truth = world.truth().f_W.head<2>().norm();
    out.max_contact_force_N = std::max(out.max_contact_force_N, f_truth);
    out.max_finger_speed_mps = std::max(out.max_finger_speed_mps, world.finger().v_WF.head<2>().norm());
    const Eigen::Vector2d p_WF = world.finger().p_WF.head<2>();
    const Eigen::Vector2d outside = (q.workspace_min_W_m - p_WF).cwiseMax(p_WF - q.workspace_max_W_m).cwiseMax(0.0);
    out.workspace_exceeded_m = std::max(out.workspace_exceeded_m, outside.norm());
    if (f_truth > task_params.max_force_N) {
      if (over_limit_since < 0.0) over_limit_since = world.time();
      out.force_over_limit_s = std::max(out.force_over_limit_s, world.time() - over_limit_since);
    } else {
      over_limit_since = -1.0;
    }
    if (reexpress && readings.camera) readings.camera->X_WO = readings.camera->X_WO * X_OtOb;
    if (q.observer) q.observer(world, readings, task);
    if (log != nullptr && arm && readings.camera) {
      // the arm's joint origins at the camera's rate, in the simulator's W (table top at z = 0)
      arm->arm().CalcSegmentOrigins(arm->q(), arm_points_W);
      for (auto& p : arm_points_W) p.z() -= kArmTableHeight_m;
      log->Begin(world.time(), "arm").Points3("points_m", arm_points_W.front().data(), arm_points_W.size()).End();
    }
    if (log != nullptr && readings.finger && task.estimate_ready()) {
      // the estimate the law runs on, at the finger sensor's rate, in the camera's frame: what a replay shows next
      // to truth and camera
      const geometry::Pose2 X = reexpress ? task.estimate() * X_OtOb.Inverse() : task.estimate();
      log->Begin(world.time(), "estimate").Field("x_m", X.x()).Field("y_m", X.y()).Field("yaw_rad", X.theta())
          .Field("estimator", control::ToString(task_params.estimator)).Field("phase", control::ToString(task.phase()))
          .End();
    }
    if (task.phase() == control::TaskPhase::kPush) {
      const double yaw_error = std::abs(geometry::WrapAngle(world.truth().X_WO.theta() - q.goal.theta()));
      out.yaw_excursion_rad = std::max(out.yaw_excursion_rad, yaw_error - start_yaw_error);
    }
    if (task.phase() == control::TaskPhase::kPush && std::isnan(late_yaw) &&
        (world.truth().X_WO.translation() - q.goal.translation()).norm() < kLateTurnDistance_m) {
      late_yaw = world.truth().X_WO.theta();
    }
    // not while the finger backs off or retreats: a poke may then shove another face onto it
    const control::TaskPhase phase = task.phase();
    if (world.truth().in_contact && phase != control::TaskPhase::kBackOff && phase != control::TaskPhase::kRetreat &&
        phase != control::TaskPhase::kDone) {
      const Eigen::Vector2d p_OF = world.truth().X_WO.TransformToChild(world.finger().p_WF.head<2>());
      true_faces = WithTouchedFace(true_faces, truth_model.support_O().NearestBoundaryPoint(p_OF),
                                   truth_model.support_O().size());
    }
    if (task.phase() == control::TaskPhase::kPush && world.truth().in_contact) {
      ++push_steps;
      if (task.last_command().status == control::PushStatus::kPushing && task.last_command().cone_limited) {
        ++cone_steps;
      }
      const auto mode = world.truth().mode;
      if (mode == mechanics::ContactMode::kSlidingPositive || mode == mechanics::ContactMode::kSlidingNegative) {
        ++slip_steps;
      }
    }
  }
  // let the truth come to rest with the finger still (MuJoCo: inertia) before reading the final pose
  for (int i = 0; i < 200 && !world.done(); ++i) step_world(Eigen::Vector3d::Zero());
  out.end_reason = task.done() ? task.end_reason() : "time_limit";
  out.face_choices = task.face_choices();
  if (const auto& c = task.last_face_choice()) {
    out.disturbed_beyond_reach = !c->predicted_reached;
    out.replan_predicted_error_m = c->predicted_error_m;
    out.replan_predicted_error_rad = c->predicted_error_rad;
  }
  out.turn_gain = task.turn_gain().gain();
  out.turn_gain_pairs = task.turn_gain().pairs();
  out.point_gain = task.turn_gain().point_gain();
  out.point_gain_pairs = task.turn_gain().point_pairs();
  out.final_pose = world.truth().X_WO;
  out.final_error_m = (out.final_pose.translation() - q.goal.translation()).norm();
  out.final_error_rad = std::abs(geometry::WrapAngle(out.final_pose.theta() - q.goal.theta()));
  out.late_turn_rad = std::isnan(late_yaw) ? 0.0 : std::abs(geometry::WrapAngle(out.final_pose.theta() - late_yaw));
  out.duration_s = world.time();
  out.faces_touched = std::popcount(true_faces);
  out.faces_touched_estimated = task.faces_touched();
  out.finger_slip_fraction = push_steps > 0 ? static_cast<double>(slip_steps) / static_cast<double>(push_steps) : 0.0;
  out.cone_limited_fraction =
      push_steps > 0 ? static_cast<double>(cone_steps) / static_cast<double>(push_steps) : 0.0;
  out.push_time_s = task.push_time_s();
  // the frames the estimate the law ran on did not apply (the camera predictor believes every frame)
  switch (task_params.estimator) {
    case control::PoseEstimator::kFilter: out.camera_outliers_rejected = task.filter().frames_gated(); break;
    case control::PoseEstimator::kTracker: out.camera_outliers_rejected = task.tracker().outliers_rejected(); break;
    case control::PoseEstimator::kCamera: out.camera_outliers_rejected = 0; break;
  }
  out.reached = Success(q, out);
  out.force_limit_N = task_params.max_force_N;
  out.readings_rejected = task.readings_rejected();
  out.faults_applied = faults.faults_applied();
  if (arm) arm_stats.Report(*arm, out);
  return out;
}


ControlledPushResult Run(const ControlledPushRequest& q, JsonlLog* log) {
  return RunInScenario(MakeControlledScenario(q), q, log);
}

}  // namespace

models::BoxParams PerturbParams(const models::BoxParams& truth, double mismatch, std::uint64_t seed) {
  return PerturbParams(truth, mismatch, seed, MismatchGroups{});
}

MismatchGroups ParseMismatchGroups(const std::string& list) {
  MismatchGroups g{{false, false, false}, false, false, false};
  std::size_t from = 0;
  bool any = false;
  while (from <= list.size()) {
    const std::size_t comma = std::min(list.find(',', from), list.size());
    const std::string item = list.substr(from, comma - from);
    if (item == "all") {
      g = MismatchGroups{};
    } else if (item == "dimensions") {
      g.dimensions = {true, true, true};
    } else if (item == "lx" || item == "ly" || item == "lz") {
      g.dimensions[static_cast<std::size_t>(item[1] - 'x')] = true;
    } else if (item == "mass") {
      g.mass = true;
    } else if (item == "mu-table") {
      g.mu_table = true;
    } else if (item == "mu-finger") {
      g.mu_finger = true;
    } else {
      throw std::invalid_argument("mismatch parameters: unknown group '" + item +
                                  "' (dimensions, lx, ly, lz, mass, mu-table, mu-finger, all)");
    }
    any = true;
    from = comma + 1;
  }
  if (!any) throw std::invalid_argument("mismatch parameters: empty list");
  return g;
}

models::BoxParams PerturbParams(const models::BoxParams& truth, double mismatch, std::uint64_t seed,
                                const MismatchGroups& groups) {
  if (!(mismatch >= 0.0 && mismatch < 1.0)) {
    throw std::invalid_argument("mismatch must be in [0, 1), got " + internal::Str(mismatch));
  }
  models::BoxParams p = truth;
  Rng rng(seed, kMismatchStream);
  // every factor is drawn, in the same order, whether its group is perturbed or not
  const auto factor = [&](bool use) {
    const double f = 1.0 + mismatch * (2.0 * rng.Uniform01() - 1.0);
    return use ? f : 1.0;
  };
  for (int i = 0; i < 3; ++i) p.dimensions_m[i] *= factor(groups.dimensions[static_cast<std::size_t>(i)]);
  p.mass_kg *= factor(groups.mass);
  p.mu_table.mu_static *= factor(groups.mu_table);
  p.mu_table.mu_kinetic *= factor(groups.mu_table);
  p.mu_finger.mu_static *= factor(groups.mu_finger);
  p.mu_finger.mu_kinetic *= factor(groups.mu_finger);
  p.mu_table.mu_kinetic = std::min(p.mu_table.mu_kinetic, p.mu_table.mu_static);
  p.mu_finger.mu_kinetic = std::min(p.mu_finger.mu_kinetic, p.mu_finger.mu_static);
  p.com_offset_m = p.com_offset_m.cwiseMin(0.49 * p.dimensions_m).cwiseMax(-0.49 * p.dimensions_m);
  p.Validate();
  return p;
}

Scenario MakeControlledScenario(const ControlledPushRequest& q) {
  Scenario s;
  s.source = "push:" + q.truth.name;
  s.object = q.truth;
  s.initial_pose = q.start;
  s.truth = q.world;
  s.seed = q.seed;
  s.controlled = true;
  s.finger.radius_m = q.task.finger_radius_m;
  s.perturbations = q.perturbations;
  s.duration_s = q.task.time_limit_s + 5.0;
  s.force_sensor = q.force_sensor;
  s.finger_sensor = q.finger_sensor;
  s.camera = q.camera;
  s.exact.com_offset_m = q.true_cop_offset_m;
  if (!q.sensor_noise) MakeIdeal(s);
  // the believed object decides the height (sec. 5.1) and where the finger waits: behind the pre-contact point the
  // controller will choose (from the true start here; the controller itself only sees the camera)
  const models::BoxModel believed(q.believed);
  const auto plan = mechanics::PlanPushHeight(believed.topple_slide(), q.believed.dimensions_m.z(),
                                              Eigen::Vector2d::UnitX(), mechanics::PushMode::kSlide);
  s.finger_height_m = plan.feasible ? plan.height_m : 0.3 * q.believed.dimensions_m.z();
  s.finger_height_m = std::min(s.finger_height_m, 0.9 * q.truth.dimensions_m.z());
  const control::PushController controller(believed, q.task.controller);
  if (q.world == TruthKind::kEllipsoid) {
    s.ellipsoid_face_c2_m2 = q.own_model_face_c2_m2;
    s.ellipsoid_turning_table = q.own_model_turning_table;
  }
  const control::PushingPoint pp =
      q.task.face_edge >= 0 ? control::CalcPushingPointOnFace(believed.support_O(), q.task.face_edge,
                                                              q.task.push_angle_rad, q.task.controller.corner_margin_m)
                            : (q.task.controller.guidance == control::Guidance::kPlannedPath || q.task.choose_point_by_plan
                                   ? controller.ChoosePushingPoint(q.start, q.goal, q.task.finger_radius_m)
                                   : controller.InitialPushingPoint(q.start, q.goal.translation()));
  const Eigen::Vector2d behind_O =
      pp.p_OC - pp.n_in_O * (q.task.finger_radius_m + q.task.standoff_m + kFingerStartBehind_m);
  s.finger_start_W = q.start * behind_O;
  s.goal = q.goal;  // perturbations at a share of the way need it
  s.Validate();
  return s;
}

namespace {

// the push lines × homing gains the planner tries on face `edge` (beta: the usable half-cone)
void AddFaceCandidates(const ControlledPushRequest& q, int edge, double beta,
                       std::vector<control::PushTaskParams>& out) {
  // the push lines: along the normal, and leaning by half and the whole of the usable half-cone either way (the
  // whole added in session 17: a goal off the face's normal needs no S-turn on a leaning line; on 200 cereal goals
  // in the own-model world the declines fell from 6.5 to 2.5 %, docs/control.md, "Session 17")
  for (double share : {0.0, -0.5, 0.5, -1.0, 1.0}) {
    for (double k : {2.0, 2.5, 3.0}) {
      control::PushTaskParams t = q.task;
      t.face_edge = edge;
      t.push_angle_rad = share * beta;
      t.controller.homing_gain = k;
      out.push_back(t);
    }
  }
}

// the candidates the planner tries: the request's own task first, then faces × push angles × homing gains
std::vector<control::PushTaskParams> Candidates(const ControlledPushRequest& q, int only_edge = -1) {
  std::vector<control::PushTaskParams> out;
  if (only_edge >= 0) {
    // one face (a re-placement after a disturbance): its push lines × homing gains on the auxiliary direction, and
    // the planned path
    const control::PushController controller(models::BoxModel(q.believed), q.task.controller);
    AddFaceCandidates(q, only_edge, 2.0 * controller.MaxPushAngle(), out);
    for (control::PushTaskParams& t : out) t.controller.guidance = control::Guidance::kAuxiliaryDirection;
    control::PushTaskParams t = q.task;
    t.face_edge = only_edge;
    t.push_angle_rad = 0.0;
    t.controller.guidance = control::Guidance::kPlannedPath;
    out.push_back(t);
    return out;
  }
  out.push_back(q.task);
  if (!q.plan_candidates) return out;
  {
    // the other guidance on the request's own choice of face and contact (the planned path does better on some
    // goals, the auxiliary direction on others: the own-model runs decide)
    control::PushTaskParams t = q.task;
    t.controller.guidance = q.task.controller.guidance == control::Guidance::kPlannedPath
                                ? control::Guidance::kAuxiliaryDirection
                                : control::Guidance::kPlannedPath;
    out.push_back(t);
  }
  const models::BoxModel believed(q.believed);
  const control::PushController controller(believed, q.task.controller);
  const geometry::Polygon& outline = believed.support_O();
  // faces by how well their inward normal (in W at the start) points at the goal
  Eigen::Vector2d to_goal = q.goal.translation() - q.start.translation();
  if (!(to_goal.norm() > 1e-9)) to_goal = q.start.RotateToParent(Eigen::Vector2d(1.0, 0.0));
  to_goal.normalize();
  std::vector<std::pair<double, int>> faces;
  for (int e = 0; e < outline.size(); ++e) {
    const Eigen::Vector2d edge = outline.vertex(e + 1) - outline.vertex(e);
    const Eigen::Vector2d n_in_O = Eigen::Vector2d(-edge.y(), edge.x()).normalized();
    faces.emplace_back(-q.start.RotateToParent(n_in_O).dot(to_goal), e);
  }
  std::sort(faces.begin(), faces.end());
  const double beta = 2.0 * controller.MaxPushAngle();  // the whole usable half-cone (share 0.5 of atan μ_eff ×2)
  for (int f = 0; f < static_cast<int>(faces.size()); ++f) {
    if (faces[f].first > 0.75) continue;  // a face whose push leads away from the goal
    AddFaceCandidates(q, faces[f].second, beta, out);
  }
  return out;
}

// how far the nominal run is from success: < 1 means within half the success bounds
double Score(const ControlledPushRequest& nominal, const ControlledPushResult& r) {
  double s = std::max(r.final_error_m / nominal.success_position_m, r.final_error_rad / nominal.success_yaw_rad);
  if (r.faces_touched != 1 || r.end_reason == "time_limit" || r.end_reason == "lost_contact") s += 100.0;
  return s;
}

// the controller's own model as the world; `sensor_noise` keeps the request's (the planner then checks each
// candidate with ideal sensors and with the request's sensors); the run it judges by is the ideal one
ControlledPushRequest Nominal(const ControlledPushRequest& q) {
  ControlledPushRequest nominal = q;
  nominal.truth = q.believed;
  nominal.world = TruthKind::kEllipsoid;
  // the law's own surface: one c, or one per face
  nominal.own_model_face_c2_m2 = control::CalcTurnModelFaceC2(models::BoxModel(q.believed), q.task.controller);
  nominal.own_model_turning_table = q.task.controller.turn_model == control::TurnModel::kExactLocal
                                        ? q.task.controller.turning_table
                                        : nullptr;
  nominal.perturbations.clear();
  nominal.faults.clear();
  nominal.arm = false;  // the planner's own model has a free finger
  nominal.observer = nullptr;  // observers watch the real push only (its contract), not the planner's runs
  nominal.replan_after_disturbance = false;  // the planner's runs have no pokes to re-plan after
  // the own-model run must do clearly better than the success bounds to leave room for the real world
  nominal.success_position_m = q.plan_margin * q.success_position_m;
  nominal.success_yaw_rad = q.plan_margin * q.success_yaw_rad;
  return nominal;
}

// the best candidate for this start; its nominal result in `best`
control::PushTaskParams BestCandidate(const ControlledPushRequest& nominal, ControlledPushResult& best, int& tried,
                                      int only_edge = -1) {
  control::PushTaskParams chosen = nominal.task;
  double best_score = std::numeric_limits<double>::infinity();
  const double w_sat = nominal.plan_saturation_weight;
  const double w_exc = nominal.plan_excursion_weight;
  struct Passing {
    double rank;  // the own-model score + w_sat × the share of the push clipped to the cone + w_exc × the excursion
    int order;  // in the candidate list (ties keep it)
    control::PushTaskParams task;
    ControlledPushResult result;
  };
  std::vector<Passing> passing;  // the candidates whose own-model runs succeed
  std::vector<Passing> failing;  // … and the others, for a rescue on the exact surface
  for (const control::PushTaskParams& t : Candidates(nominal, only_edge)) {
    ControlledPushRequest c = nominal;
    c.task = t;
    c.sensor_noise = false;
    const ControlledPushResult r = Run(c, nullptr);
    ++tried;
    double score = Score(nominal, r) + 1e-3 * r.push_time_s / 60.0;  // ties: the quicker push
    if (score < best_score && nominal.sensor_noise) {
      // the same push with the request's sensors (their noise, a seed of the planner's own): a candidate must also
      // survive what the controller will really see
      ControlledPushRequest noisy = c;
      noisy.sensor_noise = true;
      noisy.seed = c.seed ^ 0x706c616eULL;  // "plan"
      score = std::max(score, Score(nominal, Run(noisy, nullptr)));
    }
    if (score < 1.0) {
      passing.push_back({score + w_sat * r.cone_limited_fraction + w_exc * r.yaw_excursion_rad,
                         static_cast<int>(passing.size()), t, r});
    } else if (nominal.plan_exact_rescues > 0 && score < 100.0) {
      failing.push_back({score, static_cast<int>(failing.size()), t, r});
    }
    if (score < best_score) {
      best_score = score;
      best = r;
      chosen = t;
    }
  }
  // Of the best passing candidates, push the one that ends best on the worse of the own model and the exact limit
  // surface of the believed object: on the ice tea box 92.4 % → 96.8 % of exact ±20 % goals (docs/control.md,
  // "Session 8"). The own-model runs often end within a millimetre for several candidates; some of them use the
  // whole cone in a last big turn, which the real surface (7 % less turn at the cone's edge on the cereal box's
  // short face, 3.6× more at its long face's centre) does not give.
  if (passing.empty() && !failing.empty()) {
    // none passes on the own model: the exact surface of the believed object may turn the box as the push needs
    // (near a translation it turns the elongated boxes several times as fast as the ellipsoid says)
    std::sort(failing.begin(), failing.end(), [](const Passing& a, const Passing& b) {
      return a.rank < b.rank || (a.rank == b.rank && a.order < b.order);
    });
    double best_exact = 1.0;
    const int n = std::min(nominal.plan_exact_rescues, static_cast<int>(failing.size()));
    for (int i = 0; i < n; ++i) {
      ControlledPushRequest c = nominal;
      c.task = failing[i].task;
      c.world = TruthKind::kExact;
      c.true_cop_offset_m.setZero();
      c.sensor_noise = false;
      const ControlledPushResult rx = Run(c, nullptr);
      ++tried;
      const double score = Score(nominal, rx) + w_sat * rx.cone_limited_fraction;
      if (score < best_exact && rx.reached) {
        best_exact = score;
        chosen = failing[i].task;
        best = rx;
      }
    }
    return chosen;
  }
  if (nominal.plan_exact_checks > 0 && passing.size() > 1) {
    // std::sort with the list order as tie-break, not std::stable_sort: GCC 12's temporary buffer for it frees with
    // the wrong deallocator under AddressSanitizer (alloc-dealloc-mismatch)
    std::sort(passing.begin(), passing.end(), [](const Passing& a, const Passing& b) {
      return a.rank < b.rank || (a.rank == b.rank && a.order < b.order);
    });
    double best_exact = std::numeric_limits<double>::infinity();
    const int n = std::min(nominal.plan_exact_checks, static_cast<int>(passing.size()));
    for (int i = 0; i < n; ++i) {
      ControlledPushRequest c = nominal;
      c.task = passing[i].task;
      c.world = TruthKind::kExact;
      c.true_cop_offset_m.setZero();  // the believed object: uniform pressure (the hidden offset is the truth's)
      c.sensor_noise = false;
      // a candidate is as good as the worse of its two models (ties: the own model's order)
      const ControlledPushResult rx = Run(c, nullptr);
      double score = std::max(Score(nominal, rx) + w_sat * rx.cone_limited_fraction, passing[i].rank);
      ++tried;
      // … and of its own-model runs on other noise: the first pass ran one
      for (int k = 0; nominal.sensor_noise && k < nominal.plan_noise_checks && score < best_exact; ++k) {
        ControlledPushRequest noisy = nominal;
        noisy.task = passing[i].task;
        noisy.seed = nominal.seed ^ (0x706c616eULL + 0x9e3779b97f4a7c15ULL * static_cast<std::uint64_t>(k + 1));
        const ControlledPushResult rn = Run(noisy, nullptr);
        score = std::max(score, Score(nominal, rn) + w_sat * rn.cone_limited_fraction);
        ++tried;
      }
      score += 1e-3 * i;
      if (score < best_exact) {
        best_exact = score;
        chosen = passing[i].task;
        best = passing[i].result;
      }
    }
  }
  return chosen;
}

std::optional<control::FaceChoice> ChooseOnFace(const ControlledPushRequest& q, const geometry::Pose2& X_WO,
                                                const geometry::Pose2& X_WG, int edge) {
  ControlledPushRequest nominal = Nominal(q);
  nominal.start = X_WO;
  nominal.goal = X_WG;
  ControlledPushResult r;
  int tried = 0;
  const control::PushTaskParams t = BestCandidate(nominal, r, tried, edge);
  // the own model's bounds are plan_margin × the request's: reached on them is the goal still in reach
  return control::FaceChoice{t.push_angle_rad, t.controller.homing_gain, t.controller.guidance, r.reached,
                             r.final_error_m, r.final_error_rad};
}

}  // namespace

Feasibility CheckFeasibility(const ControlledPushRequest& q) {
  const ControlledPushRequest nominal = Nominal(q);
  Feasibility f;
  ControlledPushResult r;
  f.task = BestCandidate(nominal, r, f.candidates_tried);
  f.predicted_error_m = r.final_error_m;
  f.predicted_error_rad = r.final_error_rad;
  f.predicted_late_turn_rad = r.late_turn_rad;
  f.predicted_yaw_excursion_rad = r.yaw_excursion_rad;
  if (r.reached) return f;
  f.feasible = false;
  f.reason = "the best of " + std::to_string(f.candidates_tried) +
             " pushes predicted on the controller's own model ends " + internal::Str(1e3 * r.final_error_m) +
             " mm and " + internal::Str(r.final_error_rad * 57.29577951308232) + " deg from the goal (" +
             r.end_reason + ")";
  // how much farther would do: move the start away from the goal along goal → start
  Eigen::Vector2d away = q.start.translation() - q.goal.translation();
  if (!(away.norm() > 1e-9)) away = q.start.RotateToParent(Eigen::Vector2d(-1.0, 0.0));
  away.normalize();
  f.extra_distance_m = -1.0;
  for (double extra = 0.05; extra <= 0.5 + 1e-9; extra += 0.05) {
    ControlledPushRequest farther = nominal;
    farther.start = q.start.Translated(away * extra);
    farther.plan_exact_checks = 0;  // only whether some candidate passes matters here
    farther.plan_exact_rescues = 0;
    ControlledPushResult rf;
    int tried = 0;
    BestCandidate(farther, rf, tried);
    if (rf.reached) {
      f.extra_distance_m = extra;
      break;
    }
  }
  f.reason += f.extra_distance_m > 0.0
                  ? "; starting " + internal::Str(f.extra_distance_m) + " m farther from the goal would do"
                  : "; no start up to 0.5 m farther does";
  return f;
}

std::uint32_t WithTouchedFace(std::uint32_t faces, const geometry::BoundaryPoint& nearest, int n_edges) {
  if (nearest.edge < 0 || n_edges <= 0) return faces;
  const auto bit = [n_edges](int edge) {
    return 1u << static_cast<unsigned>(((edge % n_edges) + n_edges) % n_edges % 32);
  };
  if (nearest.edge_param <= 0.0 || nearest.edge_param >= 1.0) {
    // at the vertex shared with the previous edge (param 0) or the next one (param 1)
    const int other = nearest.edge_param <= 0.0 ? nearest.edge - 1 : nearest.edge + 1;
    if ((faces & (bit(nearest.edge) | bit(other))) != 0u) return faces;
  }
  return faces | bit(nearest.edge);
}

BenchPush DrawBenchPush(Rng& rng) {
  const double yaw = std::numbers::pi * (2.0 * rng.Uniform01() - 1.0);
  const double y = -0.4 + 0.3 * rng.Uniform01();
  const double x = 0.6 + 0.3 * rng.Uniform01();
  const double distance = 0.2 + 0.2 * rng.Uniform01();
  const double direction = std::numbers::pi * (2.0 * rng.Uniform01() - 1.0);
  const double dyaw = (std::numbers::pi / 4.0) * (2.0 * rng.Uniform01() - 1.0);
  return {geometry::Pose2(x, y, yaw),
          geometry::Pose2(x + distance * std::cos(direction), y + distance * std::sin(direction), yaw + dyaw)};
}

ControlledPushResult RunControlledPush(const ControlledPushRequest& q, JsonlLog* log) {
  if (!(std::isfinite(q.plan_saturation_weight) && q.plan_saturation_weight >= 0.0)) {
    throw std::invalid_argument("plan_saturation_weight must be finite and >= 0, got " +
                                internal::Str(q.plan_saturation_weight));
  }
  if (!(std::isfinite(q.plan_excursion_weight) && q.plan_excursion_weight >= 0.0)) {
    throw std::invalid_argument("plan_excursion_weight must be finite and >= 0, got " +
                                internal::Str(q.plan_excursion_weight));
  }
  ControlledPushResult out;
  if (q.task.controller.turn_model == control::TurnModel::kExactLocal && !q.task.controller.turning_table) {
    // one table of the believed object for the push and every run of its planner
    ControlledPushRequest with_table = q;
    const models::BoxModel believed(q.believed);
    with_table.task.controller.turning_table = std::make_shared<const control::ExactTurningTable>(
        believed, control::ConeFriction(believed, q.task.controller));
    return RunControlledPush(with_table, log);
  }
  if (q.check_feasibility) {
    out.feasibility = CheckFeasibility(q);
    if (!out.feasibility.feasible) {
      out.declined = true;
      if (!q.run_declined) {
        out.end_reason = "declined";
        out.final_pose = q.start;
        out.final_error_m = (q.start.translation() - q.goal.translation()).norm();
        out.final_error_rad = std::abs(geometry::WrapAngle(q.start.theta() - q.goal.theta()));
        return out;
      }
    }
  }
  const Feasibility f = out.feasibility;
  const bool declined = out.declined;
  ControlledPushRequest chosen = q;
  if (q.check_feasibility) chosen.task = f.task;
  out = Run(chosen, log);
  out.feasibility = f;
  out.declined = declined;
  return out;
}

ControlledPushResult RunControlledScenario(const Scenario& s, JsonlLog* log) {
  if (!s.controlled || !s.goal) {
    throw std::invalid_argument(s.source + ": not a controlled scenario (needs controlled: true and a goal)");
  }
  ControlledPushRequest q;
  q.truth = s.object;
  q.believed = s.object;
  q.start = s.initial_pose;
  q.goal = *s.goal;
  q.world = s.truth;
  q.seed = s.seed;
  q.task.finger_radius_m = s.finger.radius_m;
  q.task.time_limit_s = std::max(1.0, s.duration_s - 1.0);
  q.force_sensor = s.force_sensor;
  q.finger_sensor = s.finger_sensor;
  q.camera = s.camera;
  q.perturbations = s.perturbations;
  ControlledPushResult out;
  out.feasibility = CheckFeasibility(q);
  out.declined = !out.feasibility.feasible;
  q.task = out.feasibility.task;
  const Feasibility f = out.feasibility;
  const bool declined = out.declined;
  out = RunInScenario(s, q, log);
  out.feasibility = f;
  out.declined = declined;
  return out;
}

double ForceLimit(const models::BoxParams& object) {
  return std::max(2.0, 2.0 * object.mu_table.mu_static * object.weight_N());
}

}  // namespace oms::sim
