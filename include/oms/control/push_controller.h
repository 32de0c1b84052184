#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "oms/control/dubins_path.h"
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

/// How far the push line from contact p_OC through O leans from the face's inward normal n_in (unsigned) [rad].
double PushLineLean(const Eigen::Vector2d& p_OC, const Eigen::Vector2d& n_in);

/// The auxiliary direction φ_a = atan2(−k y, −x) [rad] for the nonholonomic point at (x, y) in its goal frame
/// (x along the goal heading, x < 0 before the goal): the seed's φ_a = k η for small angles (eq. 5.7e).
double AuxiliaryDirection(double x, double y, double k);
/// dφ_a/ds [rad/m] along a path of heading φ (x' = cos φ, y' = sin φ): k (x sin φ − y cos φ)/(x² + k² y²), with the
/// denominator floored at `floor_sq` [m²] (near the goal).
double AuxiliaryDirectionRate(double x, double y, double phi, double k, double floor_sq = 0.0);

/// How the law steers the nonholonomic point towards its goal far from it.
enum class Guidance {
  /// along a planned shortest path of bounded curvature (Dubins) that ends on the goal's approach line; the law
  /// tracks it (docs/control.md, "The planned path"). Falls back to kAuxiliaryDirection without a plan.
  kPlannedPath,
  /// the seed's auxiliary direction φ_a = k η (eq. 5.7e), no plan
  kAuxiliaryDirection,
};
const char* ToString(Guidance guidance);

/// Which surface the law turns the object by (docs/control.md, "Session 14").
enum class TurnModel {
  /// the model's ellipsoid: one c for every contact (eq. 5.6)
  kEllipsoid,
  /// per face, the ellipsoid whose c makes the turn at the edge of the law's friction cone equal to the exact
  /// (integrated Coulomb) surface's of the believed object, at the face's foot of O (mechanics::CalcConeEdgeFittedC2):
  /// on the cereal box's long faces c = 40 mm instead of 51 mm (the exact surface turns it 1.66 times faster there)
  kConeEdgeFit,
  /// c² from the exact surface of the believed support where the finger is and for how hard it turns: per face, at
  /// 13 contacts and 9 force directions across the law's friction cone, the c² of the ellipsoid that turns
  /// the object as the exact surface does for that contact velocity (ExactTurningTable), and hᵀ J h at a pure push.
  /// The law's lateral command, its cone and its capacities use it (docs/control.md, "Session 18")
  kExactLocal,
};
const char* ToString(TurnModel model);

/// How the exact (integrated Coulomb) surface of a believed support turns the object where a finger pushes, as the
/// c² of the ellipsoid that matches it locally (docs/control.md, "Session 18"). For a sticking contact at p_OC moving
/// with v_C = v_f h + v_l h⊥ (h = −p_OC/|p_OC| through O, h⊥ = ẑ × h), the lateral ratio s = v_l/v_f and the turn
/// per forward metre κ = ω/v_f; the ellipsoid has κ = −l₂ s, l₂ = r/(c² + r²), so the exact surface's local
///   c²(s) = −r s/κ − r².
/// At s → 0 (a translation along h) it is hᵀ J h, the pressure's second moment along h
/// (BoxModel::CalcPressureSecondMoment);
/// on the bar's long faces at the foot of O it grows from 0.30e-3 to 2.0e-3 m² at the cone's edge, on its short
/// faces and off the foot it stays within 0.9–1.25 hᵀ J h. Tabulated per outline edge as c²/hᵀJh against s at 13
/// contacts (spaced evenly in the angle of the line from O, end to end) × 9 forces n + a t, a ∈ [−μ, μ]
/// (mechanics::CompareTurningAtContact); a lookup takes the two rows around the contact at the same place in the
/// cone, interpolates linearly and multiplies by hᵀJh there. Immutable; lookups allocate nothing.
class ExactTurningTable {
 public:
  static constexpr int kOffsets = 13, kForces = 9;
  /// @param mu the friction coefficient of the cone the table spans (the law's ConeFriction).
  /// @throws std::invalid_argument unless μ is finite and > 0.
  ExactTurningTable(const models::BoxModel& model, double mu);
  /// c² [m²] at the contact p_OC on outline edge `edge` for the lateral ratio s (clamped to the cone's range);
  /// NaN for an edge that is not the outline's or a contact at O.
  double C2(int edge, const Eigen::Vector2d& p_OC, double s) const;
  /// The lateral ratios at the cone's two edges (force n − μ t, n + μ t) at p_OC on `edge` (NaN for a bad edge).
  void ConeRatios(int edge, const Eigen::Vector2d& p_OC, double& s_minus, double& s_plus) const;
  int rows() const { return static_cast<int>(rows_.size()); }

 private:
  struct Row {
    int n = 0;  // samples, sorted by s (the pure push s = 0 included)
    std::array<double, kForces + 1> s{}, c2{};
    double s_minus = 0.0, s_plus = 0.0;
  };
  // the two rows around p_OC on `edge` and the weight of the second
  void Bracket(int edge, const Eigen::Vector2d& p_OC, int& j, double& w) const;
  struct FaceAngles {
    Eigen::Vector2d a = Eigen::Vector2d::Zero(), ab = Eigen::Vector2d::Zero();  // first vertex, to the second
    double length = 0.0, u_foot = 0.0, d = 0.0, psi_a = 0.0, psi_b = 0.0;
  };
  FaceAngles CalcFaceAngles(int edge) const;
  double OffsetOfRow(int edge, int j) const;  // along the face from its first vertex [m]
  static double Lookup(const Row& row, double s);
  geometry::Polygon outline_;
  Eigen::Matrix2d J_ = Eigen::Matrix2d::Zero();  // the pressure's second moment about O [m²]
  std::vector<FaceAngles> faces_;                 // per outline edge
  std::vector<Row> rows_;  // edge-major, kOffsets per edge; c² / hᵀJh against s
};

/// Design parameters of the point-stabilizing law (docs/control.md). Every gain that depends on the object is
/// derived from the model (c² = m_max²/f_max², the contact's r, the finger friction), not set per object.
struct PushControllerParams {
  Guidance guidance = Guidance::kAuxiliaryDirection;
  TurnModel turn_model = TurnModel::kEllipsoid;
  /// under kExactLocal: the table of the believed object at ConeFriction (it must be that object's), shared between
  /// the controllers of one push and its planner (sim::RunControlledPush builds one; the controller builds its own
  /// when empty: 18 ms for a box, BM_ControllerConstruction/2)
  std::shared_ptr<const ExactTurningTable> turning_table;
  /// the default share of the contact's largest curvature the planned path turns with (the rest is for feedback);
  /// PlanBestPath also tries others
  double plan_curvature_share = 0.5;
  double lead_in_m = 0.06;            ///< the planned path ends with this much straight approach line [m]
  /// a lateral offset from the path this large asks for the whole feedback curvature (ω_n² e = κ_fb) [m]
  double path_error_scale_m = 0.002;
  double speed_mps = 0.04;            ///< forward speed far from the goal, v_ref [m/s]
  double min_speed_mps = 0.006;       ///< forward speed at the goal (slow-down floor) [m/s]
  double slow_down_distance_m = 0.05; ///< below this distance to the goal the speed falls linearly [m]
  double homing_gain = 2.5;           ///< k = 2/b of the auxiliary direction φ_a = k·η (2: circular arcs)
  double heading_saturation_rad = 0.15;  ///< ξ at which the heading correction uses the whole motion cone [rad]
  /// below this, blend to tracking the goal's approach line [m] (0.04 until session 15: 0.06 reaches 2 and 7 more
  /// points of the elongated boxes' goals; docs/control.md, "Session 15")
  double near_distance_m = 0.06;
  double approach_line_m = 0.0;       ///< the far law aims this far before the goal on its approach line [m]
  double cone_margin = 0.1;           ///< fraction of the finger friction cone kept in reserve (0…1)
  /// The cone's friction coefficient: μ_k + share (μ_s − μ_k) of the believed finger friction (0: kinetic, 1:
  /// static). A stuck finger stays stuck up to μ_s; once it slips it needs μ_k to re-stick (docs/control.md).
  double cone_static_share = 0.5;
  double corner_margin_m = 0.012;     ///< keep the contact this far from a face end [m]
  /// the initial push line through O makes at most this share of the friction cone's half-angle with the normal
  double push_angle_share = 0.25;
  /// ChoosePushingPoint offers no contact whose line through O leans more than this share of the friction cone's
  /// half-angle from the face normal: the task re-places the finger off such a contact at the touch
  /// (PushTaskParams::replace_push_angle_share, 0.85), and the margin keeps the camera's noise from deciding that
  double max_contact_lean_share = 0.75;
  double position_tolerance_m = 0.0008;  ///< stop when the position error is below this …
  double yaw_tolerance_rad = 0.003;      ///< … and the yaw error below this [rad]
  /// @throws std::invalid_argument naming the field.
  void Validate() const;
};

/// The friction coefficient of the law's cone, μ_eff = (1 − cone_margin)(μ_k + cone_static_share (μ_s − μ_k)) of the
/// model's finger.
double ConeFriction(const models::BoxModel& model, const PushControllerParams& params);
/// The c² [m²] per outline edge the law turns the object by under params.turn_model (empty for kEllipsoid: the
/// model's one c). kConeEdgeFit integrates the believed support on a 32 × 32 grid (uniform pressure, linear about
/// O when the centre of mass is off the centre) and fits each face at μ = ConeFriction: 0.36 ms for the cereal box (bench BM_ControllerConstruction).
std::vector<double> CalcTurnModelFaceC2(const models::BoxModel& model, const PushControllerParams& params);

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
  bool on_path = false;        ///< the planned path steered (Guidance::kPlannedPath with a plan)
  double path_s_m = 0.0;       ///< arc length of the nonholonomic point's projection on the path [m]
  double path_lateral_m = 0.0;  ///< the nonholonomic point's offset left of the path [m]
  double path_heading_rad = 0.0;  ///< its heading θ + ∠h minus the path's at that arc length [rad]
};

/// The path planned for one push: a shortest forward path of bounded curvature (Dubins) from the pose of the
/// nonholonomic point of the contact now (position O + (c²/r) h, heading θ + ∠h) to the goal pose of the point P₀
/// of the contact at the goal — the finger rolls on the face by ρ Δθ, and Δθ to the goal is known.
struct PushPlan {
  bool valid = false;
  DubinsPath path;                                  ///< the path in W
  Eigen::Vector2d p_OP0 = Eigen::Vector2d::Zero();  ///< P₀ = O + (c²/r) h of the contact at the goal, in O [m]
  double h_angle_rad = 0.0;                         ///< ∠h of the contact at the goal, in O [rad]
  double curvature_max = 0.0;                       ///< κ_max of the contact now [rad/m]
  /// the largest share of the cone's capacity (in the arc's turn direction, where the contact has rolled to by the
  /// arc's end) an arc of the path asks for
  double capacity_share = 0.0;
  /// the object's rotation along the path: total |Δθ| and the range of the running sum (CCW +) [rad]
  double turning_rad = 0.0, rotation_min_rad = 0.0, rotation_max_rad = 0.0;
  /// the finger rolls on the face by ρ Δθ along t = ẑ × n: does the contact stay `corner_margin_m` off the face
  /// ends all along (checked when PlanPath has the finger radius)
  bool fits_face = true;
  double curvature_share = 0.0;  ///< 1/R as a share of the larger one-sided capacity of the contact now
  double lead_in_m = 0.0;        ///< the straight approach the path ends with [m]
  /// what the choice minimizes: length + 0.02 m/rad × turning + the capacity share beyond ½ (+10 m if the
  /// contact rolls off the face or an arc needs more than 0.9 of the capacity)
  double cost_m = 0.0;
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
/// With Guidance::kPlannedPath and a PushPlan, ω_far tracks the plan instead (feed-forward of its curvature plus
/// lateral and heading feedback, critically damped per metre); the near law is the same.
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
  /// With a valid `plan` (and Guidance::kPlannedPath) the law tracks the plan: `path_s` carries the arc length
  /// of the last projection from step to step (start it at 0). `contact_edge` >= 0: the face the finger pushes; the
  /// contact is on it (Polygon::NearestPointOnEdge) even where another edge of the believed outline lies nearer the
  /// finger (−1: the nearest edge).
  PushCommand Compute(const geometry::Pose2& X_WO, const Eigen::Vector2d& p_WF, double finger_radius_m,
                      const geometry::Pose2& X_WG, double face_offset_m = 0.0, const PushPlan* plan = nullptr,
                      double* path_s = nullptr, int contact_edge = -1) const;

  /// The plan for a push from X_WO with the contact at p_OC (on the believed outline, O) to the goal X_WG, with the
  /// finger radius ρ the contact rolls with: turning radius 1/(share × the larger one-sided capacity at p_OC),
  /// each arc checked against the capacity where the contact has rolled to (PushPlan::capacity_share), and whether
  /// the contact stays on the face (PushPlan::fits_face). `curvature_share` ∈ (0, 1] overrides
  /// plan_curvature_share when > 0, `lead_in_m` ≥ 0 overrides lead_in_m. Invalid for a contact at O.
  PushPlan PlanPath(const geometry::Pose2& X_WO, const Eigen::Vector2d& p_OC, const geometry::Pose2& X_WG,
                    double finger_radius_m = 0.0, double curvature_share = 0.0, double lead_in_m = -1.0) const;
  /// The least costly of the plans from this contact with curvature shares 0.9, 0.7, 0.5, 0.35 and 0.25 and the
  /// whole and half lead-in (a lead-in given up costs 0.5 m per metre).
  PushPlan PlanBestPath(const geometry::Pose2& X_WO, const Eigen::Vector2d& p_OC, const geometry::Pose2& X_WG,
                        double finger_radius_m) const;
  /// The pushing point whose plan costs least (PushPlan::cost_m): on every face (or only `only_edge`), at the foot
  /// of O and 5, 10, 15 mm to either side (within the corner margin); its plan in `plan` if given.
  PushingPoint ChoosePushingPoint(const geometry::Pose2& X_WO, const geometry::Pose2& X_WG, double finger_radius_m,
                                  PushPlan* plan = nullptr, int only_edge = -1) const;

  /// The largest curvature [rad/m] of P's path the finger cone allows with the contact at p_OC.
  double MaxCurvature(const Eigen::Vector2d& p_OC) const;
  /// The largest curvature [rad/m] the cone allows turning left (turn > 0) or right (turn < 0) at p_OC.
  double CurvatureCapacity(const Eigen::Vector2d& p_OC, int turn) const;
  /// The largest angle [rad] between the initial push line and the face normal (push_angle_share of atan μ_eff).
  double MaxPushAngle() const;
  /// Half-angle of the friction cone the law uses, atan μ_eff = atan((1 − margin) μ_k) [rad].
  double ConeHalfAngle() const { return std::atan(mu_eff_); }
  /// c² per outline edge the law uses (CalcTurnModelFaceC2; empty: the model's c everywhere) [m²].
  const std::vector<double>& face_c2() const { return c2_face_; }
  /// The initial pushing point with this controller's margins (CalcInitialPushingPoint).
  PushingPoint InitialPushingPoint(const geometry::Pose2& X_WO, const Eigen::Vector2d& p_WG) const;

  /// The object's turn rate ω [rad/s] the law's model (turn gain 1) predicts for the finger on the outline point
  /// nearest p_OC moving with v_O (the finger's velocity, axes of O) [m/s]: ω = −l₂ v·(ẑ × h) (eq. 5.6).
  /// `edge` >= 0: the contact on that face (as Compute's contact_edge).
  double ModelTurnRate(const Eigen::Vector2d& p_OC, const Eigen::Vector2d& v_O, int edge = -1) const;
  /// The turn gain g: the law believes the object turns g times as fast as its model says (ω = −g l₂ v_l), in its
  /// lateral command, the curvature capacities and the plans. 1 by default; PushTask sets what TurnGainEstimator
  /// learns during the push. @throws std::invalid_argument unless finite and > 0.
  void set_turn_gain(double gain);
  double turn_gain() const { return turn_gain_; }
  /// The model's nonholonomic point for the finger on the outline point nearest p_OC: its distance c²/r ahead of O
  /// along h [m] (turn and point gain 1), and ∠h in O [rad] in `h_angle_rad` if given; 0 for a contact at O.
  double ModelPointDistance(const Eigen::Vector2d& p_OC, double* h_angle_rad = nullptr, int edge = -1) const;
  /// The point gain q: the law believes the point that moves along h only lies q c²/r ahead of O (the point it
  /// steers, in its command and its plans). 1 by default; PushTask sets what TurnGainEstimator learns during the
  /// push. @throws std::invalid_argument unless finite and > 0.
  void set_point_gain(double gain);
  double point_gain() const { return point_gain_; }

 private:
  // c² the law turns the object by with the contact at p_OC on face `edge` (params_.turn_model), for the lateral
  // ratio s (kExactLocal; the others do not depend on it)
  double C2At(int edge, const Eigen::Vector2d& p_OC, double s = 0.0) const {
    if (table_ && edge >= 0) {
      const double c2 = table_->C2(edge, p_OC, s);
      return std::isfinite(c2) && c2 > 0.0 ? c2 : c2_;
    }
    return c2_face_.empty() || edge < 0 ? c2_ : c2_face_[static_cast<std::size_t>(edge)];
  }
  // the model's l₂ = r/(c² + r²) at distance r [m] from O (eq. 5.6), without the turn gain [1/m]
  static double ModelL2(double c2, double r) { return r / (c2 + r * r); }
  // the distance [m] of the steered point ahead of O along h at distance r: the model's c²/r times the learnt point
  // gain
  double SteeredPointDistance(double c2, double r) const { return point_gain_ * c2 / r; }
  mechanics::MotionCone ConeAt(const Eigen::Vector2d& p_OC, const Eigen::Vector2d& n_in, int edge) const;
  // the lateral ratios of the motion cone's − and + edges at p_OC (±1e9: that edge never crosses the forward line)
  void ConeEdgeRatios(const Eigen::Vector2d& p_OC, const Eigen::Vector2d& n_in, int edge, double& s_minus,
                      double& s_plus) const;
  // |κ| per forward metre at the lateral ratio s, with the learnt turn gain [rad/m]
  double SideCurvature(int edge, const Eigen::Vector2d& p_OC, double s) const;
  // the smaller of the two sides' for the cone's lateral interval [s_lo, s_hi] (0 unless it holds straight pushing)
  double SymmetricCurvature(int edge, const Eigen::Vector2d& p_OC, double s_lo, double s_hi) const;

  models::BoxModel model_;
  PushControllerParams params_;
  double c2_;
  double mu_eff_;
  std::vector<double> c2_face_;  // per outline edge under kConeEdgeFit, else empty
  std::shared_ptr<const ExactTurningTable> table_;  // under kExactLocal
  double turn_gain_ = 1.0;
  double point_gain_ = 1.0;
};

}  // namespace oms::control
