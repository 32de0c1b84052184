#pragma once

#include <cmath>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "oms/geometry/pose2.h"
#include "oms/models/box_model.h"

namespace oms::control {

/// Where to start pushing (seed sec. 5.2.1): the ray from the goal through the centre of pressure, continued to
/// the far face, moved away from the corners. All points are the object's material points in O.
struct PushingPoint {
  int edge = -1;                                       ///< edge of the support outline (vertex i to i+1)
  Eigen::Vector2d p_OC = Eigen::Vector2d::Zero();      ///< contact point on the face [m]
  Eigen::Vector2d n_in_O = Eigen::Vector2d::Zero();    ///< inward unit normal of the face
  double corner_shift_m = 0.0;                         ///< how far the point was moved along the face [m]
};

/// The initial pushing point for an object at X_WO and a goal position p_WG (the goal of O's origin) [m].
/// The ray from p_WG through O exits the outline on the far face (sec. 5.2.1). Two corrections move the exit point
/// along that face, towards its centre:
///  - the push along the line through O must lie inside the finger's friction cone, or no sticking push along it
///    exists and the object turns one way whatever the finger does: the angle between the line and the face
///    normal is limited to `max_push_angle_rad` (docs/control.md);
///  - the point stays at least `corner_margin_m` from either end of the face (faces shorter than twice the margin:
///    their centre).
/// Works on any convex outline (any aspect ratio). If p_WG coincides with O (no direction), the −x face is used.
/// @throws std::invalid_argument for non-finite input or a negative margin or angle.
PushingPoint CalcInitialPushingPoint(const geometry::Polygon& support_O, const geometry::Pose2& X_WO,
                                     const Eigen::Vector2d& p_WG, double corner_margin_m,
                                     double max_push_angle_rad = 1.5707963267948966);

/// The point on outline edge `edge` whose line through O makes the signed angle `push_angle_rad` with the face's
/// inward normal (positive: the line leans towards t = ẑ × n), kept `corner_margin_m` from the face ends.
/// @throws std::invalid_argument for a bad edge index or non-finite input.
PushingPoint CalcPushingPointOnFace(const geometry::Polygon& support_O, int edge, double push_angle_rad,
                                    double corner_margin_m);

/// The auxiliary direction φ_a = atan2(−k y, −x) [rad] for the nonholonomic point at (x, y) in its goal frame
/// (x along the goal heading, x < 0 before the goal): the seed's φ_a = k η for small angles (eq. 5.7e).
double AuxiliaryDirection(double x, double y, double k);
/// dφ_a/ds [rad/m] along a path of heading φ (x' = cos φ, y' = sin φ): k (x sin φ − y cos φ)/(x² + k² y²), with the
/// denominator floored at `floor_sq` [m²] (near the goal).
double AuxiliaryDirectionRate(double x, double y, double phi, double k, double floor_sq = 0.0);

/// Design parameters of the point-stabilizing law (docs/control.md). Every gain that depends on the object is
/// derived from the model (c² = m_max²/f_max², the contact's r, the finger friction), not set per object.
struct PushControllerParams {
  double speed_mps = 0.04;            ///< forward speed far from the goal, v_ref [m/s]
  double min_speed_mps = 0.006;       ///< forward speed at the goal (slow-down floor) [m/s]
  double slow_down_distance_m = 0.05; ///< below this distance to the goal the speed falls linearly [m]
  double homing_gain = 2.5;           ///< k = 2/b of the auxiliary direction φ_a = k·η (2: circular arcs)
  double heading_saturation_rad = 0.15;  ///< ξ at which the heading correction uses the whole motion cone [rad]
  double near_distance_m = 0.04;      ///< below this, blend to tracking the goal's approach line [m]
  double approach_line_m = 0.0;       ///< the far law aims this far before the goal on its approach line [m]
  double cone_margin = 0.2;           ///< fraction of the finger friction cone kept in reserve (0…1)
  double corner_margin_m = 0.012;     ///< keep the contact this far from a face end [m]
  /// the initial push line through O makes at most this share of the friction cone's half-angle with the normal
  double push_angle_share = 0.25;
  double position_tolerance_m = 0.0008;  ///< stop when the position error is below this …
  double yaw_tolerance_rad = 0.003;      ///< … and the yaw error below this [rad]
  /// @throws std::invalid_argument naming the field.
  void Validate() const;
};

/// What the law decided at one step.
enum class PushStatus {
  kPushing,      ///< keep pushing with `v_WF`
  kReached,      ///< position and orientation within tolerance: stop
  kPassed,       ///< the nonholonomic point passed the goal line: stop (pushing on cannot reduce the error)
  kNoContact,    ///< the finger is not on the outline (beyond `contact_tolerance`): no command
};
const char* ToString(PushStatus status);

/// One step of the law.
struct PushCommand {
  PushStatus status = PushStatus::kNoContact;
  Eigen::Vector2d v_WF = Eigen::Vector2d::Zero();  ///< finger velocity command in W [m/s]
  double v_forward_mps = 0.0;  ///< along h (contact → centre of pressure) [m/s]
  double v_lateral_mps = 0.0;  ///< along ẑ × h, after the cone projection [m/s]
  double xi_rad = 0.0;         ///< ξ = φ_a − φ
  double distance_m = 0.0;     ///< d: nonholonomic point to its goal [m]
  double x_m = 0.0, y_m = 0.0;  ///< the nonholonomic point in its goal frame (x along the goal heading) [m]
  double phi_rad = 0.0, phi_a_rad = 0.0;  ///< heading error φ and auxiliary direction φ_a [rad]
  double position_error_m = 0.0, yaw_error_rad = 0.0;  ///< of O against the goal
  bool cone_limited = false;   ///< the lateral command was cut by the motion cone
  int edge = -1;               ///< outline edge the finger is on (−1: no contact)
  Eigen::Vector2d p_OC = Eigen::Vector2d::Zero();  ///< the contact point on that edge, in O [m]
};

/// The one-shot point-stabilizing pushing law (seed sec. 5.2.2, eq. 5.6–5.8, after Pourboghrat 2002), derived from
/// the planar sliding model (docs/control.md):
///
/// With the contact at p = −r h (h the unit vector from the contact to the centre of pressure O, r = |p|) and a
/// sticking finger moving with v = v_f h + v_l h⊥, eq. 4.22 gives (eq. 5.6) v_O = v_f h + l₁ v_l h⊥ and
/// ω = −l₂ v_l, l₁ = c²/(c² + r²), l₂ = r/(c² + r²). The material point P = O + (c²/r) h then moves with v_f h only:
/// the pushed object is a unicycle at P, heading ψ = θ + ∠h, speed v_f, turn rate ω. The law steers P to its goal
/// pose (P and ψ at the goal pose of the object) forward only:
///   φ_a = k η (η the line-of-sight angle to the goal in the goal frame, eq. 5.7), ξ = φ_a − φ,
///   ω_far  = v_f (k sin(η − φ)/d + ξ·κ_max/ξ_sat)      (feed-forward along the arc + sliding-mode-like feedback)
///   ω_near = −v_f (ω_n² y + 2 ω_n sin φ)                (the goal's approach line, critically damped per metre)
///   v_l = −ω/l₂, then projected into the motion cone of the contact with μ (1 − margin).
/// κ_max = (1 − margin) μ r / c² is the largest curvature the cone allows; all gains scale with it.
class PushController {
 public:
  /// @param model the controller's belief about the object (its parameters may be wrong).
  /// @throws std::invalid_argument for invalid params.
  PushController(const models::BoxModel& model, const PushControllerParams& params = {});

  const PushControllerParams& params() const { return params_; }

  /// One control step from the estimated object pose X_WO, the measured fingertip centre p_WF [m] (W, planar) with
  /// radius `finger_radius_m`, and the goal pose X_WG of the object. `face_offset_m` (δ̂, PoseTracker) says how far
  /// the real face lies outside the believed one; the finger touches when its centre is r + δ̂ off the believed
  /// face (±r/2). Allocation-free.
  PushCommand Compute(const geometry::Pose2& X_WO, const Eigen::Vector2d& p_WF, double finger_radius_m,
                      const geometry::Pose2& X_WG, double face_offset_m = 0.0) const;

  /// The largest curvature [rad/m] of P's path the finger cone allows with the contact at p_OC.
  double MaxCurvature(const Eigen::Vector2d& p_OC) const;
  /// The largest angle [rad] between the initial push line and the face normal (push_angle_share of atan μ_eff).
  double MaxPushAngle() const;
  /// Half-angle of the friction cone the law uses, atan μ_eff = atan((1 − margin) μ_k) [rad].
  double ConeHalfAngle() const { return std::atan(mu_eff_); }
  /// The initial pushing point with this controller's margins (CalcInitialPushingPoint).
  PushingPoint InitialPushingPoint(const geometry::Pose2& X_WO, const Eigen::Vector2d& p_WG) const;

 private:
  models::BoxModel model_;
  PushControllerParams params_;
  double c2_;
  double mu_eff_;
};

}  // namespace oms::control
