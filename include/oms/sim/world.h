#pragma once

#include <cstdint>
#include <memory>
#include <optional>

#include <Eigen/Core>

#include "oms/sim/finger.h"
#include "oms/sim/jsonl_log.h"
#include "oms/sim/scenario.h"
#include "oms/sim/sensors.h"
#include "oms/sim/truth_backend.h"

namespace oms::sim {

/// The readings that became available during one world step: what a real robot would hand the Object Model System.
struct Readings {
  std::optional<ForceReading> force;
  std::optional<FingerReading> finger;
  std::optional<CameraReading> camera;
};

/// Builds the truth a scenario names. @throws std::invalid_argument / std::runtime_error from the backend.
std::unique_ptr<TruthBackend> MakeTruth(const Scenario& scenario);

/// The simulated world: a fixed-step, single-process co-simulation of the fingertip, the object's truth and the
/// sensors, with the scenario's perturbations. Its boundary is a robot's: velocity commands in, readings out.
/// Nothing outside reads truth() but metrics and logs. Deterministic: the same scenario and seed give the same
/// readings and the same log, byte for byte.
class World {
 public:
  explicit World(const Scenario& scenario);

  /// Advances one step of scenario().dt_s with the fingertip velocity command v_cmd_W [m/s] (W frame).
  /// @throws std::invalid_argument for a non-finite command.
  const Readings& Step(const Eigen::Vector3d& v_cmd_W);

  double time() const { return static_cast<double>(step_) * scenario_.dt_s; }
  std::int64_t steps() const { return step_; }
  bool done() const { return time() >= scenario_.duration_s - 0.5 * scenario_.dt_s; }
  const Scenario& scenario() const { return scenario_; }
  const TruthState& truth() const { return truth_->state(); }
  const FingerState& finger() const { return finger_.state(); }
  std::string_view truth_name() const { return truth_->name(); }

  /// Faults (sim/faults.h): an outside agent moves the object at once to X_WO (it rests there), or changes the
  /// table's friction under it by `factor` (TruthBackend::ScaleTableFriction, which may throw).
  void DisplaceObject(const geometry::Pose2& X_WO) { truth_->Displace(X_WO); }
  void ScaleTableFriction(double factor) { truth_->ScaleTableFriction(factor); }

  /// Writes the header and then one record per step and per reading to `log` (nullptr: no log).
  void SetLog(JsonlLog* log);

  std::int64_t force_samples() const { return static_cast<std::int64_t>(force_sensor_.samples_taken()); }
  std::int64_t finger_samples() const { return static_cast<std::int64_t>(finger_sensor_.samples_taken()); }
  std::int64_t camera_samples() const { return static_cast<std::int64_t>(camera_.frames_delivered()); }

 private:
  void ApplyPerturbations(double t_start, double t_end);
  void LogStep(const Eigen::Vector3d& v_cmd_W);

  Scenario scenario_;
  std::unique_ptr<TruthBackend> truth_;
  Finger finger_;
  ForceSensor force_sensor_;
  FingerSensor finger_sensor_;
  CameraSensor camera_;
  Readings readings_;
  std::int64_t step_ = 0;
  JsonlLog* log_ = nullptr;
  std::vector<bool> force_active_;  // per perturbation: force currently applied
  std::vector<bool> fired_;         // per perturbation at_progress: applied already
};

/// Outcome of a scripted run (metrics read from the truth).
struct RunSummary {
  geometry::Pose2 final_pose;
  double distance_pushed_m = 0.0;  ///< |object displacement| from the initial pose
  double yaw_change_rad = 0.0;
  double contact_time_s = 0.0;
  double max_tilt_rad = 0.0;
  double finger_travel_m = 0.0;
  std::int64_t steps = 0;
  std::int64_t truth_samples = 0, force_samples = 0, finger_samples = 0, camera_samples = 0, log_records = 0;
};

/// Runs a scenario whose finger follows its scripted path (`path`): straight segments at the given speeds, the
/// robot's own position loop closing on the true fingertip position (proprioception), then the finger stops.
/// @throws std::invalid_argument if the scenario is `controlled` (a controller must drive it).
RunSummary RunScripted(const Scenario& scenario, JsonlLog* log = nullptr);

}  // namespace oms::sim
