#include "oms/sim/topple_slide_run.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include "internal/format.h"
#include "oms/sim/world.h"

namespace oms::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRadToDeg = 180.0 / kPi;
// the settle phase ends early at this tilt: the box's sides do not collide with the MuJoCo table
constexpr double kStopTiltRad = 80.0 / kRadToDeg;
// the first touch of the moving finger accelerates the resting box: its peak force is reported apart
// (impact_force_N); max_force_N is the largest 0.1 s moving average of the force
constexpr double kImpactWindow_s = 0.1;
constexpr double kForceWindow_s = 0.1;

using internal::Str;

void Check(bool ok, const std::string& message) {
  if (!ok) throw std::invalid_argument(message);
}

void ValidateRequest(const ToppleSlideRequest& q) {
  q.object.Validate();
  q.finger.Validate();
  const bool slide = q.mode == mechanics::PushMode::kSlide;
  if (slide) {
    Check(std::isfinite(q.distance_m) && q.distance_m > 0.0 && q.distance_m <= kMaxSlideDistanceM,
          "slide distance_m must be in (0, " + Str(kMaxSlideDistanceM) + "] m (the workspace), got " +
              Str(q.distance_m));
  } else {
    Check(q.world == TruthKind::kMujoco,
          "topple needs the 'mujoco' world: the '" + std::string(TruthKindName(q.world)) +
              "' truth is planar and quasi-static and cannot tip a box");
  }
  Check(std::isfinite(q.topple_max_push_m) && q.topple_max_push_m >= 0.0,
        "topple_max_push_m must be a finite number >= 0 [m] (0: the object's height), got " + Str(q.topple_max_push_m));
  Check(std::isfinite(q.speed_mps) && q.speed_mps > 0.0 && q.speed_mps <= q.finger.max_speed_mps,
        "speed_mps must be a finite number > 0 and <= the finger's max speed " + Str(q.finger.max_speed_mps) +
            " m/s, got " + Str(q.speed_mps));
  Check(std::isfinite(q.gap_m) && q.gap_m >= 0.0, "gap_m must be a finite number >= 0 [m], got " + Str(q.gap_m));
  Check(std::isfinite(q.settle_s) && q.settle_s >= 0.0,
        "settle_s must be a finite number >= 0 [s], got " + Str(q.settle_s));
}

// how far the finger pushes past the face's initial position
double PushLength(const ToppleSlideRequest& q) {
  if (q.mode == mechanics::PushMode::kSlide) return q.distance_m;
  return q.topple_max_push_m > 0.0 ? q.topple_max_push_m : q.object.dimensions_m.z();
}

mechanics::PushHeightPlan Plan(const ToppleSlideRequest& q, const models::BoxModel& model) {
  mechanics::PushHeightOptions options;
  options.finger_diameter_m = 2.0 * q.finger.radius_m;
  const Eigen::Vector2d dir_O = model.PointOnFace(q.face, 0.0, 0.5 * q.object.dimensions_m.z()).n_in_O;
  return mechanics::PlanPushHeight(model.topple_slide(), q.object.dimensions_m.z(), dir_O, q.mode, options);
}

}  // namespace

std::string_view PushModeName(mechanics::PushMode mode) {
  return mode == mechanics::PushMode::kSlide ? "slide" : "topple";
}

Scenario MakeToppleSlideScenario(const ToppleSlideRequest& q, const mechanics::PushHeightPlan& plan) {
  ValidateRequest(q);
  Check(plan.feasible, "the push-height plan is infeasible: " + plan.message);
  const models::BoxModel model(q.object);
  const models::FacePoint fp = model.PointOnFace(q.face, 0.0, plan.height_m);
  const Eigen::Vector2d n_W = q.initial_pose.RotateToParent(fp.n_in_O);
  const Eigen::Vector2d face_W = q.initial_pose * Eigen::Vector2d(fp.p_OP.head<2>());
  const double push = PushLength(q);
  Scenario s;
  s.source = std::string(PushModeName(q.mode)) + ":" + q.object.name;
  s.object = q.object;
  s.initial_pose = q.initial_pose;
  s.truth = q.world;
  s.seed = q.seed;
  s.finger = q.finger;
  s.finger_height_m = plan.height_m;
  s.finger_start_W = face_W - (q.finger.radius_m + q.gap_m) * n_W;
  s.waypoints = {{face_W + (push - q.finger.radius_m) * n_W, q.speed_mps}};
  // the run stops by itself (RunToppleSlide); this is a generous bound
  s.duration_s = (q.gap_m + push) / q.speed_mps + q.settle_s + 2.0;
  s.mujoco = q.mujoco;
  s.Validate();
  return s;
}

ToppleSlideResult RunToppleSlide(const ToppleSlideRequest& q, JsonlLog* log) {
  ValidateRequest(q);
  const models::BoxModel model(q.object);
  ToppleSlideResult r;
  r.mode = q.mode;
  r.world = q.world;
  r.plan = Plan(q, model);
  r.feasible = r.plan.feasible;
  r.force_low_N = r.plan.force_low_N;
  r.force_high_N = r.plan.force_high_N;
  if (!r.feasible) {
    r.note = r.plan.message;
    return r;
  }
  r.height_m = r.plan.height_m;
  r.force_N = r.plan.force_N;
  const double weight = q.object.weight_N();
  const double com_z = model.p_OCm().z();
  const double lever_m = r.force_N * r.height_m / weight;  // d of eq. 5.3: F_t = m g d / h
  const double tip_rad = std::atan2(lever_m, com_z);
  r.tip_angle_deg = tip_rad * kRadToDeg;

  const Scenario s = MakeToppleSlideScenario(q, r.plan);
  r.finger_height_m = s.finger_height_m;
  const Eigen::Vector2d target_W = s.waypoints.front().to_W;
  const Eigen::Vector2d n_W = (target_W - s.finger_start_W).normalized();
  World world(s);
  world.SetLog(log);
  const Eigen::Vector2d start_finger_W = world.finger().p_WF.head<2>();

  // push: head for the target at the speed (the robot's position loop closes on the true fingertip), until the
  // target is reached or the box passes its tipping angle
  // horizontal displacement of the base's leading edge (d ahead of O along the push): O's displacement plus the edge's
  // offset turned by the tilt (a rotation about an axis perpendicular to the push)
  const auto edge_displacement = [&](const TruthState& t) {
    const Eigen::Vector2d d_O = t.X_WO.translation() - q.initial_pose.translation();
    return (d_O + (lever_m * (std::cos(t.tilt_rad) - 1.0) - com_z * std::sin(t.tilt_rad)) * n_W).norm();
  };
  double force_sum = 0.0;
  std::int64_t force_count = 0;
  double first_contact_s = -1.0;
  std::vector<double> window(static_cast<std::size_t>(std::max(1L, std::lround(kForceWindow_s / s.dt_s))), 0.0);
  std::size_t window_next = 0, window_filled = 0;
  double window_sum = 0.0;
  bool pushing = true;
  double settle_start_s = 0.0;
  while (!world.done()) {
    Eigen::Vector3d v_cmd = Eigen::Vector3d::Zero();
    if (pushing) {
      const Eigen::Vector2d to_go = target_W - world.finger().p_WF.head<2>();
      const double d = to_go.dot(n_W);
      if (d <= 1e-9) {
        pushing = false;
        settle_start_s = world.time();
      } else {
        v_cmd.head<2>() = n_W * std::min(q.speed_mps, d / s.dt_s);
      }
    }
    if (!pushing && world.time() - settle_start_s >= q.settle_s - 0.5 * s.dt_s) break;
    world.Step(v_cmd);
    const TruthState& t = world.truth();
    const double f = t.f_W.head<2>().norm();
    if (t.in_contact && first_contact_s < 0.0) first_contact_s = world.time();
    if (first_contact_s >= 0.0) {
      if (world.time() - first_contact_s < kImpactWindow_s) r.impact_force_N = std::max(r.impact_force_N, f);
      // 0.1 s moving average from the first touch on: smooths the contact's ringing (period ≈ 60 ms)
      window_sum += f - window[window_next];
      window[window_next] = f;
      window_next = (window_next + 1) % window.size();
      window_filled = std::min(window_filled + 1, window.size());
      if (window_filled == window.size()) {
        r.max_force_N = std::max(r.max_force_N, window_sum / static_cast<double>(window.size()));
      }
    }
    if (pushing && t.in_contact) {
      force_sum += f;
      ++force_count;
    }
    r.tilt_max_deg = std::max(r.tilt_max_deg, t.tilt_rad * kRadToDeg);
    if (t.tilt_rad > tip_rad && !r.toppled) {
      r.toppled = true;
      r.base_slid_m = edge_displacement(t);
      if (pushing) {
        pushing = false;  // it falls by itself now
        settle_start_s = world.time();
      }
    }
    if (t.tilt_rad >= kStopTiltRad) break;
  }
  const TruthState& t = world.truth();
  r.tilt_final_deg = t.tilt_rad * kRadToDeg;
  const Eigen::Vector2d d_O = t.X_WO.translation() - q.initial_pose.translation();
  r.slid_m = d_O.norm();
  if (!r.toppled) r.base_slid_m = edge_displacement(t);
  r.yaw_change_deg = geometry::WrapAngle(t.X_WO.theta() - q.initial_pose.theta()) * kRadToDeg;
  r.mean_force_N = force_count > 0 ? force_sum / static_cast<double>(force_count) : 0.0;
  r.push_m = (world.finger().p_WF.head<2>() - start_finger_W).dot(n_W) - q.gap_m;
  r.duration_s = world.time();

  const std::string obj = q.object.name.empty() ? std::string("the object") : q.object.name;
  const std::string quasi =
      q.world == TruthKind::kMujoco
          ? std::string()
          : "; the '" + std::string(TruthKindName(q.world)) + "' truth is planar and quasi-static: it cannot tip (tilt 0)";
  if (q.mode == mechanics::PushMode::kSlide) {
    r.note = r.toppled ? obj + " tipped over (tilt " + Str(r.tilt_max_deg) + " deg > " + Str(r.tip_angle_deg) +
                             " deg) instead of sliding"
                       : obj + " slid " + Str(r.slid_m) + " m, max tilt " + Str(r.tilt_max_deg) + " deg";
  } else {
    r.note = r.toppled ? obj + " toppled: tilt " + Str(r.tilt_max_deg) + " deg passed the tipping angle " +
                             Str(r.tip_angle_deg) + " deg after a push of " + Str(r.push_m) + " m"
                       : obj + " did not topple within a push of " + Str(r.push_m) + " m (max tilt " +
                             Str(r.tilt_max_deg) + " deg, tipping angle " + Str(r.tip_angle_deg) + " deg)";
  }
  r.note += quasi;

  if (log) {
    log->Begin(world.time(), "topple_slide")
        .Field("mode", PushModeName(q.mode))
        .Field("feasible", r.feasible)
        .Field("height_m", r.height_m)
        .Field("force_N", r.force_N)
        .Field("tip_angle_deg", r.tip_angle_deg)
        .Field("toppled", r.toppled)
        .Field("slid_m", r.slid_m)
        .Field("base_slid_m", r.base_slid_m)
        .Field("yaw_change_deg", r.yaw_change_deg)
        .Field("tilt_max_deg", r.tilt_max_deg)
        .Field("tilt_final_deg", r.tilt_final_deg)
        .Field("max_force_N", r.max_force_N)
        .Field("impact_force_N", r.impact_force_N)
        .Field("mean_force_N", r.mean_force_N)
        .Field("push_m", r.push_m)
        .Field("duration_s", r.duration_s)
        .End();
  }
  return r;
}

}  // namespace oms::sim
