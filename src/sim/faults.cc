#include "oms/sim/faults.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace oms::sim {
namespace {

constexpr std::uint64_t kFaultStream = 0x6661756c74ULL;  // "fault"

}  // namespace

const char* FaultKindName(Fault::Kind kind) {
  switch (kind) {
    case Fault::Kind::kCameraDropout: return "camera_dropout";
    case Fault::Kind::kCameraOutlier: return "camera_outlier";
    case Fault::Kind::kCameraNan: return "camera_nan";
    case Fault::Kind::kCameraFrozen: return "camera_frozen";
    case Fault::Kind::kForceFrozen: return "force_frozen";
    case Fault::Kind::kForceStuck: return "force_stuck";
    case Fault::Kind::kForceOffset: return "force_offset";
    case Fault::Kind::kForceNan: return "force_nan";
    case Fault::Kind::kFingerStall: return "finger_stall";
    case Fault::Kind::kCameraClockJump: return "camera_clock_jump";
    case Fault::Kind::kFingerFrozen: return "finger_frozen";
    case Fault::Kind::kFingerPushed: return "finger_pushed";
    case Fault::Kind::kObjectStuck: return "object_stuck";
    case Fault::Kind::kObjectTaken: return "object_taken";
  }
  return "?";
}

const std::vector<Fault::Kind>& AllFaultKinds() {
  static const std::vector<Fault::Kind> kinds = {
      Fault::Kind::kCameraDropout, Fault::Kind::kCameraOutlier, Fault::Kind::kCameraNan,
      Fault::Kind::kCameraFrozen,  Fault::Kind::kForceFrozen,   Fault::Kind::kForceStuck,
      Fault::Kind::kForceOffset,   Fault::Kind::kForceNan,      Fault::Kind::kFingerStall,
      Fault::Kind::kCameraClockJump, Fault::Kind::kFingerFrozen, Fault::Kind::kFingerPushed,
      Fault::Kind::kObjectStuck,   Fault::Kind::kObjectTaken};
  return kinds;
}

std::optional<Fault::Kind> ParseFaultKind(std::string_view name) {
  for (const Fault::Kind k : AllFaultKinds()) {
    if (name == FaultKindName(k)) return k;
  }
  return std::nullopt;
}

FaultInjector::FaultInjector(std::vector<Fault> faults, std::uint64_t seed)
    : faults_(std::move(faults)), uses_(faults_.size(), 0), rng_(seed, kFaultStream) {
  for (const Fault& f : faults_) {
    const std::string what = std::string("fault ") + FaultKindName(f.kind) + ": ";
    const auto require = [&](bool ok, const char* field, double v) {
      if (!ok) throw std::invalid_argument(what + field + " must be finite and >= 0, got " + std::to_string(v));
    };
    require(std::isfinite(f.t_s) && f.t_s >= 0.0, "t_s", f.t_s);
    require(std::isfinite(f.duration_s) && f.duration_s >= 0.0, "duration_s", f.duration_s);
    require(std::isfinite(f.offset_m) && f.offset_m >= 0.0, "offset_m", f.offset_m);
    require(std::isfinite(f.offset_N), "offset_N", f.offset_N);
    require(f.frames >= 0, "frames", f.frames);
    require(std::isfinite(f.jump_s), "jump_s", f.jump_s);
    require(std::isfinite(f.pushed_s) && f.pushed_s >= 0.0, "pushed_s", f.pushed_s);
    require(std::isfinite(f.pushed_speed_mps) && f.pushed_speed_mps >= 0.0, "pushed_speed_mps", f.pushed_speed_mps);
    require(std::isfinite(f.friction_factor) && f.friction_factor > 0.0, "friction_factor", f.friction_factor);
  }
}

void FaultInjector::StartPush(double t_s) {
  if (!push_start_s_) push_start_s_ = t_s;
}

bool FaultInjector::Started(const Fault& f, double t_s) const {
  return push_start_s_ && t_s >= *push_start_s_ + f.t_s;
}

bool FaultInjector::Active(const Fault& f, double t_s) const {
  return Started(f, t_s) && t_s < *push_start_s_ + f.t_s + f.duration_s;
}

int FaultInjector::faults_applied() const {
  int n = 0;
  for (const int u : uses_) n += u > 0 ? 1 : 0;
  return n;
}

void FaultInjector::ApplyToReadings(double t_s, Readings& r) {
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    const Fault& f = faults_[i];
    int& uses = uses_[i];
    switch (f.kind) {
      case Fault::Kind::kCameraDropout:
        if (r.camera && Started(f, t_s) && uses < f.frames) {
          r.camera.reset();
          ++uses;
        }
        break;
      case Fault::Kind::kCameraOutlier:
        if (r.camera && Started(f, t_s) && uses == 0) {
          const double a = 2.0 * std::numbers::pi * rng_.Uniform01();
          const double yaw = (rng_.Uniform01() < 0.5 ? -10.0 : 10.0) * std::numbers::pi / 180.0;
          const geometry::Pose2& X = r.camera->X_WO;
          r.camera->X_WO = geometry::Pose2(X.x() + f.offset_m * std::cos(a), X.y() + f.offset_m * std::sin(a),
                                           X.theta() + yaw);
          ++uses;
        }
        break;
      case Fault::Kind::kCameraNan:
        if (r.camera && Started(f, t_s) && uses == 0) {
          const double nan = std::numeric_limits<double>::quiet_NaN();
          r.camera->X_WO = geometry::Pose2(nan, r.camera->X_WO.y(), nan);
          ++uses;
        }
        break;
      case Fault::Kind::kCameraFrozen:
        // the frozen camera keeps delivering, at its rate, the frame it last delivered before the fault
        if (r.camera && Active(f, t_s) && last_camera_) {
          const double arrival = r.camera->arrival_s;
          *r.camera = *last_camera_;
          r.camera->arrival_s = arrival;
          ++uses;
        }
        break;
      case Fault::Kind::kForceFrozen:
        if (r.force && Active(f, t_s) && last_force_) {
          *r.force = *last_force_;
          ++uses;
        }
        break;
      case Fault::Kind::kForceStuck:
        if (r.force && Active(f, t_s)) {
          if (!stuck_force_) stuck_force_ = last_force_ ? last_force_->f_W : r.force->f_W;
          r.force->f_W = *stuck_force_;
          ++uses;
        }
        break;
      case Fault::Kind::kForceOffset:
        if (r.force && Started(f, t_s)) {
          r.force->f_W.x() += f.offset_N;
          ++uses;
        }
        break;
      case Fault::Kind::kForceNan:
        if (r.force && Started(f, t_s) && uses == 0) {
          r.force->f_W.setConstant(std::numeric_limits<double>::quiet_NaN());
          ++uses;
        }
        break;
      case Fault::Kind::kCameraClockJump:
        if (r.camera && Started(f, t_s)) {
          r.camera->stamp_s += f.jump_s;
          ++uses;
        }
        break;
      case Fault::Kind::kFingerFrozen:
        if (r.finger && Active(f, t_s) && last_finger_) {
          *r.finger = *last_finger_;
          ++uses;
        }
        break;
      case Fault::Kind::kObjectTaken:
        // gone from the table: the camera has nothing to show
        if (r.camera && object_taken_) {
          r.camera.reset();
          ++uses;
        }
        break;
      case Fault::Kind::kFingerStall:
      case Fault::Kind::kFingerPushed:
      case Fault::Kind::kObjectStuck:
        break;
    }
  }
  // what a frozen sensor repeats: the last reading delivered before the fault began
  bool camera_frozen = false, force_frozen = false, finger_frozen = false;
  for (const Fault& f : faults_) {
    camera_frozen = camera_frozen || (f.kind == Fault::Kind::kCameraFrozen && Active(f, t_s));
    force_frozen = force_frozen || (f.kind == Fault::Kind::kForceFrozen && Active(f, t_s));
    finger_frozen = finger_frozen || (f.kind == Fault::Kind::kFingerFrozen && Active(f, t_s));
  }
  if (r.camera && !camera_frozen) last_camera_ = r.camera;
  if (r.force && !force_frozen) last_force_ = r.force;
  if (r.finger && !finger_frozen) last_finger_ = r.finger;
}

Eigen::Vector3d FaultInjector::ApplyToCommand(double t_s, const Eigen::Vector3d& v_cmd_W) {
  Eigen::Vector3d v = v_cmd_W;
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    const Fault& f = faults_[i];
    if (f.kind == Fault::Kind::kFingerStall && Active(f, t_s)) {
      ++uses_[i];
      v.setZero();
    } else if (f.kind == Fault::Kind::kFingerPushed && Started(f, t_s) && t_s < *push_start_s_ + f.t_s + f.pushed_s) {
      // shoved back against the way it was going (the last non-zero command), in the table's plane
      if (!pushed_dir_W_) {
        Eigen::Vector3d d(-last_command_W_.x(), -last_command_W_.y(), 0.0);
        pushed_dir_W_ = d.norm() > 0.0 ? Eigen::Vector3d(d.normalized()) : Eigen::Vector3d(-1.0, 0.0, 0.0);
      }
      ++uses_[i];
      v = f.pushed_speed_mps * *pushed_dir_W_;
    }
  }
  if (v_cmd_W.head<2>().norm() > 0.0) last_command_W_ = v_cmd_W;
  return v;
}

void FaultInjector::ApplyToWorld(double t_s, World& world) {
  for (std::size_t i = 0; i < faults_.size(); ++i) {
    const Fault& f = faults_[i];
    if (f.kind == Fault::Kind::kObjectStuck) {
      const bool active = Active(f, t_s);
      if (active != friction_scaled_) {
        world.ScaleTableFriction(active ? f.friction_factor : 1.0);
        friction_scaled_ = active;
      }
      if (active) ++uses_[i];
    } else if (f.kind == Fault::Kind::kObjectTaken && Started(f, t_s) && !object_taken_) {
      // lifted off and carried away: 5 m off, out of reach and out of the camera's view
      const geometry::Pose2& X = world.truth().X_WO;
      world.DisplaceObject(geometry::Pose2(X.x(), X.y() + 5.0, X.theta()));
      object_taken_ = true;
      ++uses_[i];
    }
  }
}

}  // namespace oms::sim
