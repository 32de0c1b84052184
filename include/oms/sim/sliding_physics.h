#pragma once

#include <Eigen/Core>

#include "oms/geometry/pose2.h"
#include "oms/geometry/twist2.h"
#include "oms/mechanics/motion_cone.h"

namespace oms::sim {

/// One quasi-static contact solution: how the object slides when a point finger at p_OC presses along the inward
/// normal n_C_O with velocity v_F_O (all in the object frame O).
struct ContactSolution {
  mechanics::ContactMode mode = mechanics::ContactMode::kSeparating;
  geometry::Twist2 V_WO_O;                              ///< object twist, expressed in O [m/s, rad/s]
  Eigen::Vector2d F_C_O = Eigen::Vector2d::Zero();      ///< force of the finger on the object while sliding
                                                        ///< (kinetic table friction) [N], in O
  Eigen::Vector2d F_static_C_O = Eigen::Vector2d::Zero();  ///< the same load at the static table friction: the
                                                           ///< break-away force from rest [N], in O
  Eigen::Vector2d v_slip_O = Eigen::Vector2d::Zero();   ///< finger slip along the face [m/s], in O
  int iterations = 0;                                   ///< solver iterations (0 for closed forms)
  bool converged = true;
};

/// The physics a quasi-static truth uses to turn a pushing finger into object motion. Implementations: the ellipsoidal
/// limit surface (the controller's own model) and the exact limit surface integrated over the support, with
/// friction that may vary over the table.
class SlidingPhysics {
 public:
  virtual ~SlidingPhysics() = default;
  /// The solution for the object at pose X_WO (the pose matters when table friction varies).
  /// Must not allocate (called every step).
  virtual ContactSolution Solve(const geometry::Pose2& X_WO, const Eigen::Vector2d& p_OC,
                                const Eigen::Vector2d& n_C_O, const Eigen::Vector2d& v_F_O) = 0;
  /// Largest friction force of the support at the kinetic table coefficient [N] (for external-force perturbations).
  virtual double f_max_kinetic() const = 0;
  /// Ratio static/kinetic of the support's friction force for pure translation (≥ 1).
  virtual double static_to_kinetic() const = 0;
};

}  // namespace oms::sim
