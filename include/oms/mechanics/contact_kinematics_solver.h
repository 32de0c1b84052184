#pragma once

#include <string_view>

#include <Eigen/Core>

#include "oms/geometry/twist2.h"
#include "oms/geometry/wrench2.h"
#include "oms/mechanics/limit_surface.h"

namespace oms::mechanics {

/// Options of SolveStickingTwist.
struct ContactSolverOptions {
  /// Stop when the torque about C is below torque_tolerance · m_max, or the bracket in s is narrower than
  /// angle_tolerance [rad].
  double torque_tolerance = 1e-14;
  double angle_tolerance = 1e-15;
  int max_iterations = 200;  ///< limit-surface evaluations after the two bracket ends
};

/// Status of SolveStickingTwist.
enum class ContactSolveStatus {
  kConverged,      ///< root found to tolerance
  kStationary,     ///< v_C_O = 0: the object does not move (zero twist, zero load)
  kMaxIterations,  ///< tolerance not reached; the result is the best point found
  kNoBracket,      ///< the torque about C has the same sign for both rotations about C (e.g. all support at C);
                   ///< no twist is returned
};

/// Result of SolveStickingTwist. Frames: everything in the object frame O.
struct StickingTwistResult {
  ContactSolveStatus status = ContactSolveStatus::kStationary;
  std::string_view message;                 ///< one line describing the status (static storage)
  geometry::Twist2 V_WO_O;                  ///< object twist with D V = v_C [m/s, rad/s]
  geometry::Wrench2 F_O;                    ///< load on the limit surface for that twist [N, N·m]
  Eigen::Vector2d F_C_O = Eigen::Vector2d::Zero();  ///< its force part, the finger force at C [N]
  double torque_about_C_Nm = 0.0;           ///< residual τ_O − r × f (zero for a pure finger force) [N·m]
  double s = 0.0;                           ///< solved bracket variable (see SolveStickingTwist) [rad]
  int iterations = 0;                       ///< limit-surface evaluations
};

/// Numerical sticking-contact kinematics for ANY limit surface (the independent check of eq. 4.22, and the
/// exact-truth kinematics with an integrated limit surface). Finds the object twist V_WO_O whose contact point
/// moves with the finger, D(r) V = v_C (eq. 4.19), and whose limit-surface load F_O = ls.CalcWrench(V) is a pure
/// force at C: τ_O − (rx fy − ry fx) = 0 (eq. 4.10).
///
/// Parametrization: with û = v_C/|v_C|, r⊥ = ẑ × r and k = f_max/m_max,
///   V(s) = (cos s · û − sin s · k r⊥,  sin s · k),   s ∈ [−π/2, π/2],
/// so D V(s) = cos s · û for every s; s = ±π/2 is pure rotation about C, where the torque about C has the sign of
/// s (friction resists rotation about any point of a support with area). The residual is bracketed on the closed
/// interval and solved by Brent's method; the twist is finally scaled by |v_C|/cos s.
/// @throws std::invalid_argument for non-finite p_OC or v_C_O, or invalid options (tolerances < 0,
///         max_iterations < 1).
StickingTwistResult SolveStickingTwist(const LimitSurface& limit_surface, const Eigen::Vector2d& p_OC,
                                       const Eigen::Vector2d& v_C_O,
                                       const ContactSolverOptions& options = ContactSolverOptions());

}  // namespace oms::mechanics
