#pragma once

#include <string_view>

#include <Eigen/Core>

#include "oms/geometry/pose2.h"
#include "oms/mechanics/motion_cone.h"

namespace oms::sim {

/// The fingertip as the world moves it: a sphere of radius_m whose centre F is at p_WF, moving at v_WF [m/s] (held
/// constant over one step). The finger is kinematic: the object never stops it (a position-controlled robot).
struct FingerState {
  Eigen::Vector3d p_WF = Eigen::Vector3d::Zero();  ///< fingertip centre in W [m]
  Eigen::Vector3d v_WF = Eigen::Vector3d::Zero();  ///< its velocity in W [m/s]
  double radius_m = 0.01;
};

/// What a truth reports after each step: the world's ground truth, read by the sensor models and the metrics only.
struct TruthState {
  geometry::Pose2 X_WO;               ///< planar pose of the object frame O (centre of pressure) in W
  double tilt_rad = 0.0;              ///< angle between the object's z axis and W's z (0 for quasi-static truths)
  double lift_m = 0.0;                ///< height of O above the table (0 unless it tips or lifts)
  bool in_contact = false;            ///< the finger touches the object
  Eigen::Vector3d f_W = Eigen::Vector3d::Zero();   ///< force of the finger ON the object, in W [N]
  Eigen::Vector3d p_WC = Eigen::Vector3d::Zero();  ///< contact point in W [m] (meaningful in contact)
  mechanics::ContactMode mode = mechanics::ContactMode::kSeparating;  ///< finger sticking / slipping / not pushing
  double slip_speed_mps = 0.0;        ///< finger slip speed along the face [m/s]
  bool object_moving = false;         ///< the object slides (false while static friction holds it)
};

/// A truth for the object: owns the object's state and moves it in response to the finger, by physics that may differ
/// from the model under test. Implementations: the ellipsoidal model, the exact (integrated) limit surface, MuJoCo.
/// Deterministic: the same calls give the same states.
class TruthBackend {
 public:
  virtual ~TruthBackend() = default;

  virtual std::string_view name() const = 0;
  /// Puts the object at rest at pose X_WO on the table, with no contact.
  virtual void Reset(const geometry::Pose2& X_WO) = 0;
  /// Advances the world by dt [s]: the finger moves from `finger.p_WF` at `finger.v_WF` over the step.
  virtual void Step(const FingerState& finger, double dt) = 0;
  virtual const TruthState& state() const = 0;

  /// Perturbation: the object is moved instantly by an external agent to X_WO (at rest afterwards).
  virtual void Displace(const geometry::Pose2& X_WO) = 0;
  /// Perturbation: an external horizontal force f_W [N] acts at the object's centre of mass during the next step(s)
  /// until set back to zero.
  virtual void SetExternalForce(const Eigen::Vector2d& f_W) = 0;
  /// Fault (sim/faults.h, object_stuck): the table's friction under the object becomes `factor` times its own,
  /// from the next step on (1: as it was). @throws std::logic_error if this truth cannot change its friction
  /// (the default), std::invalid_argument unless factor is finite and > 0.
  virtual void ScaleTableFriction(double factor);
};

}  // namespace oms::sim
