#include "oms/sim/world.h"

#include <cmath>
#include <stdexcept>

#include "oms/mechanics/pressure_distribution.h"
#include "oms/models/box_model.h"
#include "oms/sim/exact_sliding_physics.h"
#include "oms/sim/mujoco_truth.h"
#include "oms/sim/quasi_static_truth.h"
#include "oms/version.h"

namespace oms::sim {

std::unique_ptr<TruthBackend> MakeTruth(const Scenario& s) {
  const models::BoxModel model(s.object);
  switch (s.truth) {
    case TruthKind::kEllipsoid:
      return std::make_unique<QuasiStaticTruth>(
          "ellipsoid", model,
          std::make_unique<EllipsoidSlidingPhysics>(model, s.ellipsoid_face_c2_m2, s.ellipsoid_turning_table),
          s.quasi_static);
    case TruthKind::kExact: {
      // the true centre of pressure sits at exact.com_offset_m from the nominal one (origin of O): linear pressure.
      // An object whose centre of mass is off its geometric centre has O there (BoxModel), so its pressure is
      // linear about O too — uniform pressure would put the centre of pressure back at the geometric centre
      const auto pressure =
          s.exact.com_offset_m.isZero() && s.object.com_offset_m.head<2>().isZero()
              ? mechanics::PressureDistribution::Uniform(model.support_O(), s.object.weight_N(), s.exact.cells_per_axis)
              : mechanics::PressureDistribution::Linear(model.support_O(), s.exact.com_offset_m, s.object.weight_N(),
                                                        s.exact.cells_per_axis);
      TableFriction table(s.object.mu_table, s.exact.patches);
      const auto mu_finger = s.exact.has_mu_finger ? s.exact.mu_finger : s.object.mu_finger;
      return std::make_unique<QuasiStaticTruth>(
          "exact", model, std::make_unique<ExactSlidingPhysics>(pressure, std::move(table), mu_finger), s.quasi_static);
    }
    case TruthKind::kMujoco:
      return std::make_unique<MujocoTruth>(s.object, s.finger.radius_m, s.mujoco);
  }
  throw std::invalid_argument("unknown truth");
}

World::World(const Scenario& scenario)
    : scenario_(scenario),
      truth_(MakeTruth(scenario_)),
      finger_(scenario_.finger, Eigen::Vector3d(scenario_.finger_start_W.x(), scenario_.finger_start_W.y(),
                                                scenario_.finger_height_m)),
      force_sensor_(scenario_.force_sensor, scenario_.seed),
      finger_sensor_(scenario_.finger_sensor, scenario_.seed),
      camera_(scenario_.camera, scenario_.seed),
      force_active_(scenario_.perturbations.size(), false),
      fired_(scenario_.perturbations.size(), false) {
  truth_->Reset(scenario_.initial_pose);
}

void World::SetLog(JsonlLog* log) {
  log_ = log;
  if (log_ == nullptr) return;
  const Scenario& s = scenario_;
  const mechanics::FrictionCoefficients finger_mu =
      s.truth == TruthKind::kExact && s.exact.has_mu_finger ? s.exact.mu_finger : s.object.mu_finger;
  log_->BeginHeader()
      .Field("oms_version", kVersion)
      .Field("scenario", s.source)
      .Field("seed", static_cast<std::int64_t>(s.seed))
      .Field("truth", TruthKindName(s.truth))
      .Field("object", s.object.name)
      .Field("dt_s", s.dt_s)
      .Field("duration_s", s.duration_s)
      .Field("x0_m", s.initial_pose.x())
      .Field("y0_m", s.initial_pose.y())
      .Field("yaw0_rad", s.initial_pose.theta())
      .Field("finger_radius_m", s.finger.radius_m)
      .Field("finger_height_m", s.finger_height_m)
      // the object as the scenario describes it (the truth's parameters: a replay draws it, metrics use it)
      .Field("object_lx_m", s.object.dimensions_m.x())
      .Field("object_ly_m", s.object.dimensions_m.y())
      .Field("object_lz_m", s.object.dimensions_m.z())
      .Field("object_mass_kg", s.object.mass_kg)
      // the finger friction the truth uses (the exact truth's override, if set): a replay of the log uses it
      .Field("object_mu_finger_static", finger_mu.mu_static)
      .Field("object_mu_finger_kinetic", finger_mu.mu_kinetic);
  if (s.goal) {
    log_->Field("goal_x_m", s.goal->x()).Field("goal_y_m", s.goal->y()).Field("goal_yaw_rad", s.goal->theta());
  }
  log_->End();
}

void World::ApplyPerturbations(double t_start, double t_end) {
  for (std::size_t i = 0; i < scenario_.perturbations.size(); ++i) {
    const Perturbation& p = scenario_.perturbations[i];
    bool starts = p.t_s >= t_start && p.t_s < t_end;
    if (p.at_progress) {
      starts = false;
      if (!fired_[i] && scenario_.goal) {
        const Eigen::Vector2d& goal = scenario_.goal->translation();
        const double d0 = (scenario_.initial_pose.translation() - goal).norm();
        starts = (truth_->state().X_WO.translation() - goal).norm() <= (1.0 - *p.at_progress) * d0;
        fired_[i] = starts;
      }
    }
    if (p.kind == Perturbation::Kind::kDisplace && starts) {
      const geometry::Pose2& X = truth_->state().X_WO;
      truth_->Displace(geometry::Pose2(X.translation() + p.d_W, X.theta() + p.dyaw_rad));
      if (log_) {
        log_->Begin(t_start, "event").Field("kind", "displace").Field("dx_m", p.d_W.x()).Field("dy_m", p.d_W.y())
            .Field("dyaw_rad", p.dyaw_rad).End();
      }
    } else if (p.kind == Perturbation::Kind::kForce) {
      const bool active = t_start >= p.t_s - 1e-12 && t_start < p.t_s + p.duration_s - 1e-12;
      if (active != force_active_[i]) {
        force_active_[i] = active;
        // the sum of all active force perturbations acts on the object
        Eigen::Vector2d f = Eigen::Vector2d::Zero();
        for (std::size_t j = 0; j < force_active_.size(); ++j) {
          if (force_active_[j]) f += scenario_.perturbations[j].f_W;
        }
        truth_->SetExternalForce(f);
        if (log_) {
          log_->Begin(t_start, "event").Field("kind", active ? "force_on" : "force_off").Field("fx_N", p.f_W.x())
              .Field("fy_N", p.f_W.y()).End();
        }
      }
    }
  }
}

const Readings& World::Step(const Eigen::Vector3d& v_cmd_W) {
  const double dt = scenario_.dt_s;
  const double t0 = time();
  // the step's end as the next step's start is computed (k·dt), not t0 + dt: the two can differ in the last bit, and
  // an event on the grid would then fall in two steps (a 10 mm poke applied twice)
  ApplyPerturbations(t0, static_cast<double>(step_ + 1) * dt);
  // the finger moves, the truth responds, then the clock advances and the sensors sample the new state
  const FingerState moving = finger_.Step(v_cmd_W, dt);
  truth_->Step(moving, dt);
  ++step_;
  const double t = time();
  const TruthState& truth = truth_->state();
  readings_.force = force_sensor_.Sample(t, truth.f_W);
  readings_.finger = finger_sensor_.Sample(t, finger_.state().p_WF, finger_.state().v_WF);
  readings_.camera = camera_.Sample(t, truth.X_WO);
  if (log_) LogStep(v_cmd_W);
  return readings_;
}

void World::LogStep(const Eigen::Vector3d& v_cmd_W) {
  const double t = time();
  const TruthState& s = truth_->state();
  const FingerState& f = finger_.state();
  log_->Begin(t, "truth")
      .Field("x_m", s.X_WO.x())
      .Field("y_m", s.X_WO.y())
      .Field("yaw_rad", s.X_WO.theta())
      .Field("tilt_rad", s.tilt_rad)
      .Field("lift_m", s.lift_m)
      .Field("contact", s.in_contact)
      .Field("mode", mechanics::ToString(s.mode))
      .Field("fx_N", s.f_W.x())
      .Field("fy_N", s.f_W.y())
      .Field("fz_N", s.f_W.z())
      .Field("finger_x_m", f.p_WF.x())
      .Field("finger_y_m", f.p_WF.y())
      .Field("finger_z_m", f.p_WF.z())
      .Field("cmd_vx_mps", v_cmd_W.x())
      .Field("cmd_vy_mps", v_cmd_W.y())
      .End();
  if (readings_.force) {
    const auto& r = *readings_.force;
    log_->Begin(t, "force").Field("stamp_s", r.stamp_s).Field("fx_N", r.f_W.x()).Field("fy_N", r.f_W.y())
        .Field("fz_N", r.f_W.z()).End();
  }
  if (readings_.finger) {
    const auto& r = *readings_.finger;
    log_->Begin(t, "finger").Field("stamp_s", r.stamp_s).Field("x_m", r.p_WF.x()).Field("y_m", r.p_WF.y())
        .Field("z_m", r.p_WF.z()).Field("vx_mps", r.v_WF.x()).Field("vy_mps", r.v_WF.y()).Field("vz_mps", r.v_WF.z())
        .End();
  }
  if (readings_.camera) {
    const auto& r = *readings_.camera;
    log_->Begin(t, "camera").Field("stamp_s", r.stamp_s).Field("arrival_s", r.arrival_s)
        .Field("sequence", static_cast<std::int64_t>(r.sequence)).Field("x_m", r.X_WO.x()).Field("y_m", r.X_WO.y())
        .Field("yaw_rad", r.X_WO.theta()).End();
  }
}

RunSummary RunScripted(const Scenario& scenario, JsonlLog* log) {
  if (scenario.controlled) {
    throw std::invalid_argument(scenario.source + ": the scenario is 'controlled': it needs a controller to drive the "
                                "finger (RunControlledScenario), not a scripted run");
  }
  World world(scenario);
  world.SetLog(log);
  RunSummary out;
  std::size_t next = 0;
  Eigen::Vector3d last_p = world.finger().p_WF;
  while (!world.done()) {
    // follow the path: head for the current waypoint at its speed, stop after the last one
    Eigen::Vector3d v_cmd = Eigen::Vector3d::Zero();
    while (next < scenario.waypoints.size()) {
      const Waypoint& w = scenario.waypoints[next];
      const Eigen::Vector2d to_go = w.to_W - world.finger().p_WF.head<2>();
      const double d = to_go.norm();
      if (d <= 1e-9) {
        ++next;
        continue;
      }
      const double speed = std::min(w.speed_mps, d / scenario.dt_s);
      v_cmd.head<2>() = to_go / d * speed;
      break;
    }
    world.Step(v_cmd);
    if (world.truth().in_contact) out.contact_time_s += scenario.dt_s;
    out.max_tilt_rad = std::max(out.max_tilt_rad, world.truth().tilt_rad);
    out.finger_travel_m += (world.finger().p_WF - last_p).norm();
    last_p = world.finger().p_WF;
  }
  const geometry::Pose2& X = world.truth().X_WO;
  out.final_pose = X;
  out.distance_pushed_m = (X.translation() - scenario.initial_pose.translation()).norm();
  out.yaw_change_rad = geometry::WrapAngle(X.theta() - scenario.initial_pose.theta());
  out.steps = world.steps();
  out.truth_samples = world.steps();
  out.force_samples = world.force_samples();
  out.finger_samples = world.finger_samples();
  out.camera_samples = world.camera_samples();
  out.log_records = log ? log->records() : 0;
  return out;
}

}  // namespace oms::sim
