#pragma once

#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "oms/sim/random.h"
#include "oms/sim/world.h"

namespace oms::sim {

/// A fault injected into a controlled push (docs/faults.md): between the world's sensors and the controller (sensor
/// faults), or between the controller's command and the finger (actuation faults). Times are from the start of the
/// push: the first step the controller's task is in its pushing phase.
struct Fault {
  enum class Kind {
    kCameraDropout,  ///< `frames` consecutive camera frames from t_s are lost
    kCameraOutlier,  ///< the first camera frame from t_s is off by offset_m in a seeded direction and by 10° in yaw
    kCameraNan,      ///< the first camera frame from t_s carries NaN in its pose
    kCameraFrozen,   ///< from t_s for duration_s the camera repeats its last frame: the same stamp, the same pose
    kForceFrozen,    ///< from t_s for duration_s the force sensor repeats its last reading, value and sequence
    kForceStuck,     ///< from t_s for duration_s the force readings keep coming (stamps advance) with one frozen value
    kForceOffset,    ///< from t_s on, every force reading carries offset_N along +x of W (a drifting tare)
    kForceNan,       ///< the first force reading from t_s carries NaN
    kFingerStall,    ///< from t_s for duration_s the finger does not move whatever it is commanded
    kCameraClockJump,  ///< from t_s on, the camera's stamps run jump_s ahead of the robot's clock
    kFingerFrozen,   ///< from t_s for duration_s the finger sensor repeats its last reading, value and sequence
    kFingerPushed,   ///< from t_s for pushed_s the finger is driven away at pushed_speed_mps, against its command
    kObjectStuck,    ///< from t_s for duration_s the table's friction under the object is friction_factor times
    kObjectTaken,    ///< at t_s the object is taken off the table: it is gone, and no camera frame shows it
  };
  Kind kind = Kind::kCameraDropout;
  double t_s = 2.0;          ///< from the start of the push [s]
  int frames = 10;           ///< kCameraDropout
  double duration_s = 1.0;   ///< kCameraFrozen, kForceFrozen, kForceStuck, kFingerStall [s]
  double offset_m = 0.05;    ///< kCameraOutlier [m]
  double offset_N = 0.5;     ///< kForceOffset [N]
  double jump_s = 5.0;       ///< kCameraClockJump [s] (negative: the camera's clock jumps back)
  double pushed_s = 0.2;     ///< kFingerPushed [s]
  double pushed_speed_mps = 0.15;  ///< kFingerPushed: 3 cm in 0.2 s [m/s]
  double friction_factor = 3.0;    ///< kObjectStuck
};

/// "camera_dropout", "camera_outlier", "camera_nan", "camera_frozen", "force_frozen", "force_stuck",
/// "force_offset", "force_nan", "finger_stall", "camera_clock_jump", "finger_frozen", "finger_pushed",
/// "object_stuck", "object_taken".
const char* FaultKindName(Fault::Kind kind);
/// Every kind, in the order above.
const std::vector<Fault::Kind>& AllFaultKinds();
/// Parses FaultKindName's names; nullopt otherwise.
std::optional<Fault::Kind> ParseFaultKind(std::string_view name);

/// Applies a list of faults to the readings and the commands of one run, in order of time. Deterministic: the
/// outlier directions come from `seed`.
class FaultInjector {
 public:
  /// @throws std::invalid_argument naming the fault when a time, duration, count or size is not finite or negative.
  FaultInjector(std::vector<Fault> faults, std::uint64_t seed);

  /// Marks the start of the push (the time all fault times count from); only the first call counts.
  void StartPush(double t_s);
  bool push_started() const { return push_start_s_.has_value(); }

  /// The readings the controller sees at time t_s [s] (the world's, faults applied).
  void ApplyToReadings(double t_s, Readings& readings);
  /// The velocity the finger is given for the controller's command at time t_s.
  Eigen::Vector3d ApplyToCommand(double t_s, const Eigen::Vector3d& v_cmd_W);
  /// What the faults do to the world before its step at time t_s (the object stuck or taken away).
  /// @throws std::logic_error if the world's truth cannot change its friction (MuJoCo) and an object_stuck is due.
  void ApplyToWorld(double t_s, World& world);

  /// Faults that have acted on at least one reading or command so far.
  int faults_applied() const;

 private:
  bool Active(const Fault& f, double t_s) const;
  bool Started(const Fault& f, double t_s) const;

  std::vector<Fault> faults_;
  std::vector<int> uses_;  // per fault: readings or commands it changed
  std::optional<double> push_start_s_;
  Rng rng_;
  std::optional<CameraReading> last_camera_;
  std::optional<ForceReading> last_force_;
  std::optional<FingerReading> last_finger_;
  std::optional<Eigen::Vector3d> stuck_force_;
  std::optional<Eigen::Vector3d> pushed_dir_W_;  // kFingerPushed: against the command when it began
  Eigen::Vector3d last_command_W_ = Eigen::Vector3d::Zero();
  bool friction_scaled_ = false;
  bool object_taken_ = false;
};

}  // namespace oms::sim
