#include "oms/sim/scenario.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "internal/yaml_reader.h"
#include "oms/models/object_catalog.h"
#include "oms/models/object_yaml.h"

namespace oms::sim {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kHuge = 1e6;

using internal::YamlReader;

class ScenarioReader {
 public:
  ScenarioReader(std::string_view source, std::string base_dir) : r_(source), base_dir_(std::move(base_dir)) {}

  Scenario Read(std::string_view text, std::string_view source) {
    const YAML::Node root = r_.LoadMapping(text, "scenario fields (object, truth, finger, path, ...)");
    r_.RejectUnknown(root,
                     {"object", "initial_pose", "truth", "seed", "duration_s", "dt_s", "finger", "path", "controlled", "goal",
                      "sensors", "perturbations", "quasi_static", "exact", "mujoco"},
                     "");
    Scenario s;
    s.source = std::string(source);
    s.object = Object(r_.Require(root, "object"));
    if (root["initial_pose"]) s.initial_pose = Pose(root["initial_pose"], "initial_pose");
    if (root["truth"]) s.truth = Truth(root["truth"]);
    if (root["seed"]) s.seed = static_cast<std::uint64_t>(r_.Integer(root["seed"], "seed", 0, INT64_MAX));
    if (root["duration_s"]) s.duration_s = r_.Bounded(root["duration_s"], "duration_s", 0.0, 3600.0);
    if (root["dt_s"]) s.dt_s = r_.Bounded(root["dt_s"], "dt_s", 1e-6, 0.1);
    Finger(r_.Require(root, "finger"), s);
    if (root["controlled"]) s.controlled = r_.Bool(root["controlled"], "controlled");
    if (root["path"]) Path(root["path"], s);
    if (!s.controlled && s.waypoints.empty()) r_.Fail("field 'path' is required (a list of waypoints) unless controlled: true");
    if (s.controlled && !s.waypoints.empty()) r_.Fail("field 'path' and 'controlled: true' exclude each other");
    if (root["goal"]) s.goal = Pose(root["goal"], "goal");
    if (s.controlled && !s.goal) r_.Fail("field 'goal' is required when controlled: true");
    if (!s.controlled && s.goal) r_.Fail("field 'goal' needs controlled: true (a scripted path has no goal)");
    if (root["sensors"]) Sensors(root["sensors"], s);
    if (root["perturbations"]) Perturbations(root["perturbations"], s);
    if (root["quasi_static"]) QuasiStatic(root["quasi_static"], s.quasi_static);
    if (root["exact"]) Exact(root["exact"], s.exact);
    if (root["mujoco"]) Mujoco(root["mujoco"], s.mujoco);
    try {
      s.Validate();
    } catch (const std::invalid_argument& e) {
      r_.Fail(e.what());
    }
    return s;
  }

 private:
  models::BoxParams Object(const YAML::Node& n) {
    // a catalog name or a YAML path relative to the scenario, or the object inline
    try {
      if (n.IsMap()) {
        YAML::Emitter e;
        e << n;
        return models::ParseObjectYaml(e.c_str(), "object");
      }
      const std::string name = r_.String(n, "object");
      if (auto p = models::FindCatalogObject(name)) return *p;
      const std::filesystem::path path(name);
      const std::string resolved = path.is_absolute() ? name : (std::filesystem::path(base_dir_) / path).string();
      std::error_code ec;
      if (!std::filesystem::is_regular_file(resolved, ec)) models::ResolveObject(name);  // throws naming `name`
      return models::LoadObjectYaml(resolved);
    } catch (const std::invalid_argument& e) {
      r_.Fail(std::string("object: ") + e.what());
    }
  }

  geometry::Pose2 Pose(const YAML::Node& n, const std::string& field) {
    r_.RequireMap(n, field);
    r_.RejectUnknown(n, {"x_m", "y_m", "yaw_deg"}, field + ".");
    const double x = n["x_m"] ? r_.Bounded(n["x_m"], field + ".x_m", -kHuge, kHuge) : 0.0;
    const double y = n["y_m"] ? r_.Bounded(n["y_m"], field + ".y_m", -kHuge, kHuge) : 0.0;
    const double yaw = n["yaw_deg"] ? r_.Bounded(n["yaw_deg"], field + ".yaw_deg", -3600, 3600) : 0.0;
    return {x, y, yaw * kDeg};
  }

  TruthKind Truth(const YAML::Node& n) {
    try {
      return ParseTruthKind(r_.String(n, "truth"));
    } catch (const std::invalid_argument& e) {
      r_.Fail(e.what());
    }
  }

  void Finger(const YAML::Node& n, Scenario& s) {
    r_.RequireMap(n, "finger");
    r_.RejectUnknown(n, {"radius_m", "time_constant_s", "max_speed_mps", "height_m", "start_m"}, "finger.");
    if (n["radius_m"]) s.finger.radius_m = r_.Bounded(n["radius_m"], "finger.radius_m", 1e-6, 0.1);
    if (n["time_constant_s"]) s.finger.time_constant_s = r_.Bounded(n["time_constant_s"], "finger.time_constant_s", 0, 10);
    if (n["max_speed_mps"]) s.finger.max_speed_mps = r_.Bounded(n["max_speed_mps"], "finger.max_speed_mps", 1e-6, 10);
    s.finger_height_m = r_.Bounded(r_.Require(n, "height_m", "finger."), "finger.height_m", 0.0, 10.0);
    s.finger_start_W = r_.Vector<2>(r_.Require(n, "start_m", "finger."), "finger.start_m");
  }

  void Path(const YAML::Node& n, Scenario& s) {
    if (!n.IsSequence() || n.size() == 0) r_.Fail("field 'path' must be a non-empty list of {to_m: [x, y], speed_mps: v}");
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string f = "path[" + std::to_string(i) + "]";
      r_.RequireMap(n[i], f);
      r_.RejectUnknown(n[i], {"to_m", "speed_mps"}, f + ".");
      Waypoint w;
      w.to_W = r_.Vector<2>(r_.Require(n[i], "to_m", f + "."), f + ".to_m");
      if (!w.to_W.allFinite()) r_.Fail("field '" + f + ".to_m' must be finite");
      w.speed_mps = r_.Bounded(r_.Require(n[i], "speed_mps", f + "."), f + ".speed_mps", 1e-6, 10.0);
      s.waypoints.push_back(w);
    }
  }

  void Sensors(const YAML::Node& n, Scenario& s) {
    r_.RequireMap(n, "sensors");
    r_.RejectUnknown(n, {"force", "finger", "camera"}, "sensors.");
    if (const YAML::Node f = n["force"]) {
      r_.RequireMap(f, "sensors.force");
      r_.RejectUnknown(f, {"rate_hz", "noise_std_N", "bias_N", "scale_error", "saturation_N"}, "sensors.force.");
      auto& p = s.force_sensor;
      if (f["rate_hz"]) p.rate_hz = r_.Number(f["rate_hz"], "sensors.force.rate_hz");
      if (f["noise_std_N"]) p.noise_std_N = r_.Number(f["noise_std_N"], "sensors.force.noise_std_N");
      if (f["bias_N"]) p.bias_N = r_.Vector<3>(f["bias_N"], "sensors.force.bias_N");
      if (f["scale_error"]) p.scale_error = r_.Number(f["scale_error"], "sensors.force.scale_error");
      if (f["saturation_N"]) {
        if (f["saturation_N"].IsNull()) {
          p.saturation_N.reset();
        } else {
          p.saturation_N = r_.Number(f["saturation_N"], "sensors.force.saturation_N");
        }
      }
    }
    if (const YAML::Node f = n["finger"]) {
      r_.RequireMap(f, "sensors.finger");
      r_.RejectUnknown(f, {"rate_hz", "position_std_m", "velocity_std_mps"}, "sensors.finger.");
      auto& p = s.finger_sensor;
      if (f["rate_hz"]) p.rate_hz = r_.Number(f["rate_hz"], "sensors.finger.rate_hz");
      if (f["position_std_m"]) p.position_std_m = r_.Number(f["position_std_m"], "sensors.finger.position_std_m");
      if (f["velocity_std_mps"]) p.velocity_std_mps = r_.Number(f["velocity_std_mps"], "sensors.finger.velocity_std_mps");
    }
    if (const YAML::Node c = n["camera"]) {
      const std::string f = "sensors.camera.";
      r_.RequireMap(c, "sensors.camera");
      r_.RejectUnknown(c, {"fps", "xy_std_m", "yaw_std_deg", "latency_s", "calibration_offset", "drop_probability",
                           "outlier_probability", "outlier_xy_m", "outlier_yaw_deg"}, f);
      auto& p = s.camera;
      if (c["fps"]) p.fps = r_.Number(c["fps"], f + "fps");
      if (c["xy_std_m"]) p.xy_std_m = r_.Number(c["xy_std_m"], f + "xy_std_m");
      if (c["yaw_std_deg"]) p.yaw_std_rad = r_.Number(c["yaw_std_deg"], f + "yaw_std_deg") * kDeg;
      if (c["latency_s"]) p.latency_s = r_.Number(c["latency_s"], f + "latency_s");
      if (c["calibration_offset"]) p.calibration_offset = Pose(c["calibration_offset"], f + "calibration_offset");
      if (c["drop_probability"]) p.drop_probability = r_.Number(c["drop_probability"], f + "drop_probability");
      if (c["outlier_probability"]) p.outlier_probability = r_.Number(c["outlier_probability"], f + "outlier_probability");
      if (c["outlier_xy_m"]) p.outlier_xy_m = r_.Number(c["outlier_xy_m"], f + "outlier_xy_m");
      if (c["outlier_yaw_deg"]) p.outlier_yaw_rad = r_.Number(c["outlier_yaw_deg"], f + "outlier_yaw_deg") * kDeg;
    }
  }

  void Perturbations(const YAML::Node& n, Scenario& s) {
    if (!n.IsSequence()) r_.Fail("field 'perturbations' must be a list");
    for (std::size_t i = 0; i < n.size(); ++i) {
      const std::string f = "perturbations[" + std::to_string(i) + "]";
      r_.RequireMap(n[i], f);
      r_.RejectUnknown(n[i], {"t_s", "at_progress", "kind", "dx_m", "dy_m", "dyaw_deg", "f_N", "duration_s"}, f + ".");
      Perturbation p;
      // a displacement comes at a time or at a share of the way to the goal
      if (n[i]["at_progress"]) {
        if (n[i]["t_s"]) r_.Fail("field '" + f + "' takes t_s or at_progress, not both");
        p.at_progress = r_.Bounded(n[i]["at_progress"], f + ".at_progress", 0.0, 1.0);
      } else {
        p.t_s = r_.Bounded(r_.Require(n[i], "t_s", f + "."), f + ".t_s", 0.0, 3600.0);
      }
      const std::string kind = r_.String(r_.Require(n[i], "kind", f + "."), f + ".kind");
      if (kind == "displace") {
        p.kind = Perturbation::Kind::kDisplace;
        if (n[i]["dx_m"]) p.d_W.x() = r_.Bounded(n[i]["dx_m"], f + ".dx_m", -10, 10);
        if (n[i]["dy_m"]) p.d_W.y() = r_.Bounded(n[i]["dy_m"], f + ".dy_m", -10, 10);
        if (n[i]["dyaw_deg"]) p.dyaw_rad = r_.Bounded(n[i]["dyaw_deg"], f + ".dyaw_deg", -360, 360) * kDeg;
      } else if (kind == "force") {
        p.kind = Perturbation::Kind::kForce;
        p.f_W = r_.Vector<2>(r_.Require(n[i], "f_N", f + "."), f + ".f_N");
        if (!p.f_W.allFinite() || p.f_W.norm() > 1e4) r_.Fail("field '" + f + ".f_N' must be finite and below 1e4 N");
        p.duration_s = r_.Bounded(r_.Require(n[i], "duration_s", f + "."), f + ".duration_s", 0.0, 3600.0);
      } else {
        r_.Fail("field '" + f + ".kind' must be displace or force, got '" + kind + "'");
      }
      s.perturbations.push_back(p);
    }
  }

  void QuasiStatic(const YAML::Node& n, QuasiStaticOptions& q) {
    r_.RequireMap(n, "quasi_static");
    r_.RejectUnknown(n, {"breakaway_length_m", "external_force_damping_Nspm"}, "quasi_static.");
    if (n["breakaway_length_m"]) q.breakaway_length_m = r_.Number(n["breakaway_length_m"], "quasi_static.breakaway_length_m");
    if (n["external_force_damping_Nspm"]) {
      q.external_force_damping_Nspm = r_.Number(n["external_force_damping_Nspm"], "quasi_static.external_force_damping_Nspm");
    }
  }

  void Exact(const YAML::Node& n, ExactTruthParams& e) {
    r_.RequireMap(n, "exact");
    r_.RejectUnknown(n, {"cells_per_axis", "com_offset_m", "mu_finger", "patches"}, "exact.");
    if (n["cells_per_axis"]) e.cells_per_axis = static_cast<int>(r_.Integer(n["cells_per_axis"], "exact.cells_per_axis", 2, 512));
    if (n["com_offset_m"]) e.com_offset_m = r_.Vector<2>(n["com_offset_m"], "exact.com_offset_m");
    if (n["mu_finger"]) {
      e.mu_finger = r_.Friction(n["mu_finger"], "exact.mu_finger");
      e.has_mu_finger = true;
    }
    if (const YAML::Node p = n["patches"]) {
      if (!p.IsSequence()) r_.Fail("field 'exact.patches' must be a list");
      for (std::size_t i = 0; i < p.size(); ++i) {
        const std::string f = "exact.patches[" + std::to_string(i) + "]";
        r_.RequireMap(p[i], f);
        r_.RejectUnknown(p[i], {"polygon_m", "mu_table"}, f + ".");
        const YAML::Node poly = r_.Require(p[i], "polygon_m", f + ".");
        if (!poly.IsSequence()) r_.Fail("field '" + f + ".polygon_m' must be a list of [x, y] points");
        std::vector<Eigen::Vector2d> pts;
        for (std::size_t k = 0; k < poly.size(); ++k) {
          pts.push_back(r_.Vector<2>(poly[k], f + ".polygon_m[" + std::to_string(k) + "]"));
        }
        const auto mu = r_.Friction(r_.Require(p[i], "mu_table", f + "."), f + ".mu_table");
        try {
          mechanics::ValidateFriction(mu, f + ".mu_table");
          e.patches.push_back({geometry::Polygon(pts), mu});
        } catch (const std::invalid_argument& ex) {
          r_.Fail(f + ": " + ex.what());
        }
      }
    }
  }

  void Mujoco(const YAML::Node& n, MujocoOptions& m) {
    r_.RequireMap(n, "mujoco");
    r_.RejectUnknown(n, {"timestep_s", "support_points_per_axis", "friction", "solver_iterations"}, "mujoco.");
    if (n["timestep_s"]) m.timestep_s = r_.Number(n["timestep_s"], "mujoco.timestep_s");
    if (n["support_points_per_axis"]) {
      m.support_points_per_axis = static_cast<int>(r_.Integer(n["support_points_per_axis"], "mujoco.support_points_per_axis", 2, 30));
    }
    if (n["friction"]) {
      const std::string f = r_.String(n["friction"], "mujoco.friction");
      if (f == "kinetic") {
        m.friction = MujocoFriction::kKinetic;
      } else if (f == "static") {
        m.friction = MujocoFriction::kStatic;
      } else {
        r_.Fail("field 'mujoco.friction' must be kinetic or static, got '" + f + "'");
      }
    }
    if (n["solver_iterations"]) {
      m.solver_iterations = static_cast<int>(r_.Integer(n["solver_iterations"], "mujoco.solver_iterations", 1, 1000));
    }
  }

  YamlReader r_;
  std::string base_dir_;
};

}  // namespace

TruthKind ParseTruthKind(std::string_view name) {
  if (name == "ellipsoid") return TruthKind::kEllipsoid;
  if (name == "exact") return TruthKind::kExact;
  if (name == "mujoco") return TruthKind::kMujoco;
  throw std::invalid_argument("unknown truth '" + std::string(name) + "' (expected ellipsoid, exact or mujoco)");
}

std::string_view TruthKindName(TruthKind kind) {
  switch (kind) {
    case TruthKind::kEllipsoid: return "ellipsoid";
    case TruthKind::kExact: return "exact";
    case TruthKind::kMujoco: return "mujoco";
  }
  return "?";
}

void Scenario::Validate() const {
  object.Validate();
  finger.Validate();
  force_sensor.Validate();
  finger_sensor.Validate();
  camera.Validate();
  quasi_static.Validate();
  mujoco.Validate();
  if (!(dt_s > 0.0) || !(duration_s >= 0.0)) throw std::invalid_argument("dt_s must be > 0 and duration_s >= 0");
  if (finger_height_m > object.dimensions_m.z() + finger.radius_m) {
    // allowed (a finger above the box never touches it), but almost surely a mistake in units
    if (finger_height_m > 10.0 * object.dimensions_m.z()) {
      throw std::invalid_argument("finger.height_m " + internal::YamlReader::Str(finger_height_m) +
                                  " m is far above the object (" + internal::YamlReader::Str(object.dimensions_m.z()) +
                                  " m tall): wrong units?");
    }
  }
  // the finger must not start inside or touching the object
  const geometry::Polygon outline = geometry::Polygon::Rectangle(object.dimensions_m.x(), object.dimensions_m.y(),
                                                                 -object.com_offset_m.head<2>());
  const auto bp = outline.NearestBoundaryPoint(initial_pose.Inverse() * finger_start_W);
  const double clearance = (bp.inside ? -bp.distance : bp.distance) - finger.radius_m;
  if (finger_height_m <= object.dimensions_m.z() && clearance < 0.0) {
    throw std::invalid_argument("finger.start_m: the fingertip starts inside the object (clearance " +
                                internal::YamlReader::Str(clearance) + " m)");
  }
  if (std::abs(exact.com_offset_m.x()) >= 0.5 * object.dimensions_m.x() ||
      std::abs(exact.com_offset_m.y()) >= 0.5 * object.dimensions_m.y()) {
    throw std::invalid_argument("exact.com_offset_m must lie inside the base");
  }
  if (exact.has_mu_finger) mechanics::ValidateFriction(exact.mu_finger, "exact.mu_finger");
  for (const auto& p : perturbations) {
    if (p.at_progress) {
      if (!(*p.at_progress > 0.0 && *p.at_progress < 1.0)) {
        throw std::invalid_argument("a perturbation's at_progress must lie in (0, 1), got " +
                                    internal::YamlReader::Str(*p.at_progress));
      }
      if (p.kind != Perturbation::Kind::kDisplace || !goal) {
        throw std::invalid_argument("a perturbation at_progress must be a displacement in a scenario with a goal");
      }
    }
    if (p.t_s > duration_s) throw std::invalid_argument("a perturbation at t = " + internal::YamlReader::Str(p.t_s) +
                                                        " s is after the end of the run (duration_s)");
  }
}

Scenario ParseScenarioYaml(std::string_view text, std::string_view source, const std::string& base_dir) {
  ScenarioReader reader(source, base_dir);
  return reader.Read(text, source);
}

Scenario LoadScenario(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument(path + ": cannot open scenario file");
  std::ostringstream s;
  s << in.rdbuf();
  const std::filesystem::path p(path);
  return ParseScenarioYaml(s.str(), path, p.has_parent_path() ? p.parent_path().string() : ".");
}

}  // namespace oms::sim
