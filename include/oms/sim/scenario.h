#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "oms/geometry/pose2.h"
#include "oms/models/box_params.h"
#include "oms/sim/finger.h"
#include "oms/sim/mujoco_truth.h"
#include "oms/sim/quasi_static_truth.h"
#include "oms/sim/sensors.h"
#include "oms/sim/table_friction.h"

namespace oms::sim {

/// Which physics moves the object.
enum class TruthKind { kEllipsoid, kExact, kMujoco };
TruthKind ParseTruthKind(std::string_view name);  ///< "ellipsoid", "exact", "mujoco"; @throws naming the value
std::string_view TruthKindName(TruthKind kind);

/// A scripted fingertip path: straight segments to each waypoint at its speed.
struct Waypoint {
  Eigen::Vector2d to_W = Eigen::Vector2d::Zero();  ///< target of the fingertip centre in W [m]
  double speed_mps = 0.02;
};

/// An external event at a given time.
struct Perturbation {
  enum class Kind { kDisplace, kForce };
  Kind kind = Kind::kDisplace;
  double t_s = 0.0;
  /// kDisplace only, when set (in (0, 1)): instead of at t_s, the jump comes at the first step at which the object
  /// has covered this share of its way to the scenario's goal, |p − p_goal| ≤ (1 − share) |p₀ − p_goal| (p₀ its
  /// initial position): "mid-push" whatever the push's timing. Needs a goal; at most once.
  std::optional<double> at_progress;
  /// kDisplace: the object jumps by (dx, dy) [m] in W and turns by dyaw [rad].
  Eigen::Vector2d d_W = Eigen::Vector2d::Zero();
  double dyaw_rad = 0.0;
  /// kForce: a horizontal force [N] in W at the centre of mass for duration_s.
  Eigen::Vector2d f_W = Eigen::Vector2d::Zero();
  double duration_s = 0.0;
};

/// What the `exact` truth knows that the model does not.
struct ExactTruthParams {
  int cells_per_axis = 32;                                 ///< support integration grid
  Eigen::Vector2d com_offset_m = Eigen::Vector2d::Zero();  ///< true centre of mass offset from the nominal one [m]
  bool has_mu_finger = false;                              ///< override of the finger–object friction
  mechanics::FrictionCoefficients mu_finger;
  std::vector<FrictionPatch> patches;                      ///< table regions with other friction
};

/// A simulation scenario (YAML, see docs/simulator.md and examples/scenarios/).
struct Scenario {
  std::string source = "<string>";  ///< where it was read from (for messages)
  models::BoxParams object;
  geometry::Pose2 initial_pose;     ///< X_WO at t = 0
  TruthKind truth = TruthKind::kEllipsoid;
  std::uint64_t seed = 1;
  double duration_s = 10.0;
  double dt_s = 1e-3;
  FingerParams finger;
  double finger_height_m = 0.03;    ///< fingertip centre above the table [m]
  Eigen::Vector2d finger_start_W = Eigen::Vector2d::Zero();
  std::vector<Waypoint> waypoints;
  bool controlled = false;          ///< the controller drives the finger (no waypoints) …
  std::optional<geometry::Pose2> goal;  ///< … to this goal pose of O in W (required when controlled)
  ForceSensorParams force_sensor;
  FingerSensorParams finger_sensor;
  CameraParams camera;
  std::vector<Perturbation> perturbations;
  QuasiStaticOptions quasi_static;
  /// The `ellipsoid` truth with one c² per outline edge [m²] (the controller's own model under
  /// control::TurnModel::kConeEdgeFit, set by the planner); empty: the model's one c. Not read from YAML.
  std::vector<double> ellipsoid_face_c2_m2;
  /// The `ellipsoid` truth with c² from this table where the finger is and for its lateral ratio (the controller's
  /// own model under control::TurnModel::kExactLocal, set by the planner); null: unused. Not read from YAML.
  std::shared_ptr<const control::ExactTurningTable> ellipsoid_turning_table;
  ExactTruthParams exact;
  MujocoOptions mujoco;

  /// @throws std::invalid_argument naming the field: bad values, a finger starting inside the object, …
  void Validate() const;
};

/// Parses a scenario. Relative object paths are resolved against `base_dir`.
/// @throws std::invalid_argument with one line "<source>: <field>: <problem>".
Scenario ParseScenarioYaml(std::string_view text, std::string_view source = "<string>",
                           const std::string& base_dir = ".");
Scenario LoadScenario(const std::string& path);

}  // namespace oms::sim
