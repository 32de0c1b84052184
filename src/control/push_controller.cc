#include "oms/control/push_controller.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "internal/format.h"
#include "oms/mechanics/motion_cone.h"

namespace oms::control {
namespace {

using internal::Str;

Eigen::Vector2d Perp(const Eigen::Vector2d& v) { return {-v.y(), v.x()}; }

void Require(bool ok, const char* field, double v, const char* rule) {
  if (!ok) throw std::invalid_argument(std::string("PushControllerParams.") + field + " must be " + rule + ", got " + Str(v));
}

// the interval [lo, hi] of lateral speeds s for which h + s h⊥ lies in the cone (per unit forward speed), and which
// end belongs to the + edge; an edge that never crosses the line leaves that side open (±big)
struct LateralInterval {
  double lo = -1e9, hi = 1e9;
  bool plus_is_hi = true;
};

LateralInterval CalcLateralInterval(const mechanics::MotionCone& cone, const Eigen::Vector2d& h) {
  const Eigen::Vector2d hp = Perp(h);
  const auto crossing = [&](const Eigen::Vector2d& e, double open) {
    const double eh = e.dot(h);
    return eh > 1e-12 * e.norm() ? e.dot(hp) / eh : open;
  };
  // the + edge lies counter-clockwise of the − edge (t = ẑ × n), so it bounds s from above when both cross
  LateralInterval out;
  const double s_plus = crossing(cone.edge_plus(), 1e9);
  const double s_minus = crossing(cone.edge_minus(), -1e9);
  out.plus_is_hi = s_plus >= s_minus;
  out.lo = std::min(s_plus, s_minus);
  out.hi = std::max(s_plus, s_minus);
  return out;
}

}  // namespace

PushingPoint CalcInitialPushingPoint(const geometry::Polygon& support_O, const geometry::Pose2& X_WO,
                                     const Eigen::Vector2d& p_WG, double corner_margin_m, double max_push_angle_rad) {
  if (!p_WG.allFinite() || !X_WO.vector().allFinite()) {
    throw std::invalid_argument("initial pushing point: the pose and the goal must be finite, got X_WO (" +
                                Str(X_WO.x()) + ", " + Str(X_WO.y()) + ", " + Str(X_WO.theta()) + "), goal (" +
                                Str(p_WG.x()) + ", " + Str(p_WG.y()) + ")");
  }
  if (!(corner_margin_m >= 0.0) || !(max_push_angle_rad >= 0.0)) {
    throw std::invalid_argument("initial pushing point: the corner margin and the push angle must be >= 0");
  }
  // the ray from the goal through O, continued: from O in the direction away from the goal (in O)
  Eigen::Vector2d away_O = X_WO.RotateToChild(X_WO.translation() - p_WG);
  if (!(away_O.norm() > 1e-9)) away_O = Eigen::Vector2d(-1.0, 0.0);
  const std::optional<geometry::RayHit> hit = support_O.IntersectRay(Eigen::Vector2d::Zero(), away_O);
  if (!hit) throw std::invalid_argument("initial pushing point: O lies outside the support outline");
  PushingPoint out;
  out.edge = hit->edge;
  out.n_in_O = -hit->normal;
  // keep the point on its face, at least the margin from either end
  const Eigen::Vector2d a = support_O.vertex(hit->edge), b = support_O.vertex(hit->edge + 1);
  const double length = (b - a).norm();
  const double u = (hit->point - a).dot(b - a) / length;
  // the foot of the perpendicular from O on the face line, and O's distance to it: the line through O and the
  // point at u makes atan(|u − u_foot| / depth) with the normal
  const Eigen::Vector2d t = (b - a) / length;
  const double u_foot = (-a).dot(t);
  const double depth = std::abs((-a).dot(Perp(t)));
  const double half_width = depth * std::tan(std::min(max_push_angle_rad, 1.55));
  double u_kept = std::clamp(u, u_foot - half_width, u_foot + half_width);
  const double lo = std::min(corner_margin_m, 0.5 * length), hi = std::max(length - corner_margin_m, 0.5 * length);
  u_kept = std::clamp(u_kept, lo, hi);
  out.p_OC = a + (b - a) * (u_kept / length);
  out.corner_shift_m = std::abs(u_kept - u);
  return out;
}

PushingPoint CalcPushingPointOnFace(const geometry::Polygon& support_O, int edge, double push_angle_rad,
                                    double corner_margin_m) {
  if (edge < 0 || edge >= support_O.size()) {
    throw std::invalid_argument("pushing point: no edge " + std::to_string(edge) + " on an outline of " +
                                std::to_string(support_O.size()));
  }
  if (!std::isfinite(push_angle_rad) || std::abs(push_angle_rad) >= 1.5 || !(corner_margin_m >= 0.0)) {
    throw std::invalid_argument("pushing point: the push angle must be finite and below 1.5 rad, the margin >= 0");
  }
  const Eigen::Vector2d a = support_O.vertex(edge), b = support_O.vertex(edge + 1);
  const double length = (b - a).norm();
  const Eigen::Vector2d t_edge = (b - a) / length;
  const Eigen::Vector2d n_out = Eigen::Vector2d(t_edge.y(), -t_edge.x());  // counter-clockwise outline
  const Eigen::Vector2d n_in = -n_out;
  const Eigen::Vector2d t = Perp(n_in);
  const double depth = (a).dot(n_out);  // O's distance to the face line
  const Eigen::Vector2d foot = depth * n_out;
  // the line through O leaning by β towards t hits the face at foot − depth tanβ t (it points from the contact
  // into the object along n cosβ + t sinβ)
  const Eigen::Vector2d p = foot - depth * std::tan(push_angle_rad) * t;
  const double u = (p - a).dot(t_edge);
  const double lo = std::min(corner_margin_m, 0.5 * length), hi = std::max(length - corner_margin_m, 0.5 * length);
  const double u_kept = std::clamp(u, lo, hi);
  PushingPoint out;
  out.edge = edge;
  out.n_in_O = n_in;
  out.p_OC = a + t_edge * u_kept;
  out.corner_shift_m = std::abs(u_kept - u);
  return out;
}

double AuxiliaryDirection(double x, double y, double k) { return std::atan2(-k * y, -x); }

double AuxiliaryDirectionRate(double x, double y, double phi, double k, double floor_sq) {
  return k * (x * std::sin(phi) - y * std::cos(phi)) / std::max(x * x + k * k * y * y, floor_sq);
}

void PushControllerParams::Validate() const {
  Require(std::isfinite(speed_mps) && speed_mps > 0, "speed_mps", speed_mps, "> 0");
  Require(std::isfinite(min_speed_mps) && min_speed_mps > 0 && min_speed_mps <= speed_mps, "min_speed_mps",
          min_speed_mps, "in (0, speed_mps]");
  Require(std::isfinite(slow_down_distance_m) && slow_down_distance_m > 0, "slow_down_distance_m",
          slow_down_distance_m, "> 0");
  Require(std::isfinite(homing_gain) && homing_gain >= 1.0 && homing_gain <= 4.0, "homing_gain", homing_gain,
          "in [1, 4]");
  Require(std::isfinite(heading_saturation_rad) && heading_saturation_rad > 0, "heading_saturation_rad",
          heading_saturation_rad, "> 0");
  Require(std::isfinite(near_distance_m) && near_distance_m > 0, "near_distance_m", near_distance_m, "> 0");
  Require(std::isfinite(approach_line_m) && approach_line_m >= 0, "approach_line_m", approach_line_m, ">= 0");
  Require(std::isfinite(cone_margin) && cone_margin >= 0 && cone_margin < 1, "cone_margin", cone_margin, "in [0, 1)");
  Require(std::isfinite(corner_margin_m) && corner_margin_m >= 0, "corner_margin_m", corner_margin_m, ">= 0");
  Require(std::isfinite(push_angle_share) && push_angle_share >= 0 && push_angle_share <= 1, "push_angle_share",
          push_angle_share, "in [0, 1]");
  Require(std::isfinite(position_tolerance_m) && position_tolerance_m > 0, "position_tolerance_m",
          position_tolerance_m, "> 0");
  Require(std::isfinite(yaw_tolerance_rad) && yaw_tolerance_rad > 0, "yaw_tolerance_rad", yaw_tolerance_rad, "> 0");
}

const char* ToString(PushStatus status) {
  switch (status) {
    case PushStatus::kPushing: return "pushing";
    case PushStatus::kReached: return "reached";
    case PushStatus::kPassed: return "passed";
    case PushStatus::kNoContact: return "no_contact";
  }
  return "?";
}

PushController::PushController(const models::BoxModel& model, const PushControllerParams& params)
    : model_(model),
      params_(params),
      c2_(model.sliding().c() * model.sliding().c()),
      mu_eff_((1.0 - params.cone_margin) * model.params().mu_finger.mu_kinetic) {
  params_.Validate();
}

double PushController::MaxCurvature(const Eigen::Vector2d& p_OC) const {
  const double r = p_OC.norm();
  if (!(r > 1e-9)) return 0.0;
  const double k = c2_ + r * r;
  // per unit forward speed, the lateral interval the cone allows; the smaller side bounds the symmetric capacity
  const Eigen::Vector2d h = -p_OC / r;
  const geometry::BoundaryPoint bp = model_.support_O().NearestBoundaryPoint(p_OC);
  const mechanics::MotionCone cone = model_.sliding().CalcMotionCone(p_OC, -bp.normal, mu_eff_);
  const LateralInterval s = CalcLateralInterval(cone, h);
  const double s_sym = std::max(0.0, std::min(-s.lo, s.hi));
  return r / k * s_sym;
}

double PushController::MaxPushAngle() const { return params_.push_angle_share * std::atan(mu_eff_); }

PushingPoint PushController::InitialPushingPoint(const geometry::Pose2& X_WO, const Eigen::Vector2d& p_WG) const {
  return CalcInitialPushingPoint(model_.support_O(), X_WO, p_WG, params_.corner_margin_m, MaxPushAngle());
}

PushCommand PushController::Compute(const geometry::Pose2& X_WO, const Eigen::Vector2d& p_WF, double finger_radius_m,
                                    const geometry::Pose2& X_WG, double face_offset_m) const {
  PushCommand out;
  const geometry::Polygon& outline = model_.support_O();
  // the contact: the outline point nearest the finger centre
  const Eigen::Vector2d p_OF = X_WO.TransformToChild(p_WF);
  const geometry::BoundaryPoint bp = outline.NearestBoundaryPoint(p_OF);
  const double gap = (bp.inside ? -bp.distance : bp.distance) - finger_radius_m - face_offset_m;
  const Eigen::Vector2d e_W = X_WO.translation() - X_WG.translation();
  out.position_error_m = e_W.norm();
  out.yaw_error_rad = geometry::WrapAngle(X_WO.theta() - X_WG.theta());
  if (std::abs(gap) > 0.5 * finger_radius_m) return out;  // kNoContact

  out.edge = bp.edge;
  out.p_OC = bp.point;
  const Eigen::Vector2d p_OC = bp.point;
  const Eigen::Vector2d n_in = -bp.normal;
  const double r = std::max(p_OC.norm(), 1e-6);
  const Eigen::Vector2d h_O = -p_OC / r;
  const double k_r = c2_ + r * r;
  const double l2 = r / k_r;

  // the nonholonomic point P = O + (c²/r) h and its goal; the unicycle frame of the goal: x along ψ_g
  const Eigen::Vector2d p_OP = (c2_ / r) * h_O;
  const Eigen::Vector2d P_W = X_WO * p_OP;
  const Eigen::Vector2d P_goal_W = X_WG * p_OP;
  const double h_angle = std::atan2(h_O.y(), h_O.x());
  const double psi_g = X_WG.theta() + h_angle;
  const double cg = std::cos(psi_g), sg = std::sin(psi_g);
  const Eigen::Vector2d dP = P_W - P_goal_W;
  const double x = cg * dP.x() + sg * dP.y(), y = -sg * dP.x() + cg * dP.y();
  const double phi = out.yaw_error_rad;
  const double d = std::hypot(x, y);
  out.distance_m = d;
  out.x_m = x;
  out.y_m = y;
  out.phi_rad = phi;

  if (out.position_error_m <= params_.position_tolerance_m && std::abs(phi) <= params_.yaw_tolerance_rad) {
    out.status = PushStatus::kReached;
    return out;
  }
  if (x >= 0.0) {
    out.status = PushStatus::kPassed;
    return out;
  }
  out.status = PushStatus::kPushing;

  // forward speed with the slow-down near the goal (eq. 5.8a, α = d / slow-down distance, floored)
  const double alpha = std::clamp(d / params_.slow_down_distance_m, params_.min_speed_mps / params_.speed_mps, 1.0);
  const double v_f = params_.speed_mps * alpha;

  // the cone at this contact: lateral speeds per unit forward speed it allows, shrunk near a face end on the side
  // the finger would slip towards
  const mechanics::MotionCone cone = model_.sliding().CalcMotionCone(p_OC, n_in, mu_eff_);
  LateralInterval s = CalcLateralInterval(cone, h_O);
  const double kappa_max = l2 * std::max(1e-3, std::min(-s.lo, s.hi));
  if (params_.corner_margin_m > 0.0) {
    const Eigen::Vector2d a = outline.vertex(bp.edge), b = outline.vertex(bp.edge + 1);
    const Eigen::Vector2d t = Perp(n_in);  // the + slip direction
    const double u_plus = std::max((a - p_OC).dot(t), (b - p_OC).dot(t));    // room towards +t [m]
    const double u_minus = std::max((p_OC - a).dot(t), (p_OC - b).dot(t));   // room towards −t [m]
    const double scale_plus = std::clamp(u_plus / params_.corner_margin_m, 0.0, 1.0);
    const double scale_minus = std::clamp(u_minus / params_.corner_margin_m, 0.0, 1.0);
    double& plus_end = s.plus_is_hi ? s.hi : s.lo;
    double& minus_end = s.plus_is_hi ? s.lo : s.hi;
    const double mid = std::clamp(0.0, s.lo, s.hi);  // shrink towards straight pushing (or the nearest allowed)
    plus_end = mid + (plus_end - mid) * scale_plus;
    minus_end = mid + (minus_end - mid) * scale_minus;
  }

  // heading rate of P: far law (auxiliary direction) blended into the approach-line law near the goal
  // The far law steers P to the point A = the goal moved back by approach_line_m along the goal heading (A = the
  // goal when it is 0), in coordinates x_A = x + approach_line_m, y.
  // φ_a = atan2(−k y, −x_A): P heads for the point of the goal line |x_A|/k before A. For small angles this is the
  // seed's φ_a = k η (tan η = y/x); for large ones it saturates below 90° instead of growing past it, so the object
  // turns away from the goal no more than it must
  const double L = params_.near_distance_m;
  const double x_A = std::min(x + params_.approach_line_m, 0.0);
  const double d_A = std::hypot(x_A, y);
  const double k = params_.homing_gain;
  const double phi_a = AuxiliaryDirection(x_A, y, k);
  const double xi = geometry::WrapAngle(phi_a - phi);
  out.xi_rad = xi;
  out.phi_a_rad = phi_a;
  // dφ_a/ds along the path (x' = cos φ, y' = sin φ), its denominator floored near A where the near law takes over
  const double floor_sq = 0.25 * L * L;
  const double dphi_a_ds = AuxiliaryDirectionRate(x_A, y, phi, k, floor_sq);
  const double curvature_far = dphi_a_ds + kappa_max * std::clamp(xi / params_.heading_saturation_rad, -1.0, 1.0);
  // near the goal: the approach line y = 0, y'' + 2ω_n y' + ω_n² y = 0 per metre (critically damped), converging
  // within L but asking no more curvature for 2 mm of offset than the cone gives
  const double w_n = std::min(3.0 / L, std::sqrt(kappa_max / 0.002));
  // in the last L/2 the lateral term fades out and the heading term stiffens (the seed's c_φ: near the goal, align
  // with the goal orientation): a turn there costs little position (1 cm × 3° = 0.5 mm) and the yaw is what is left
  const double beta = std::clamp(d / (0.5 * L), 0.0, 1.0);
  const double g_phi = beta * 2.0 * w_n + (1.0 - beta) * std::max(2.0 * w_n, kappa_max / params_.heading_saturation_rad);
  const double curvature_near = -(beta * w_n * w_n * y + g_phi * std::sin(phi));
  const double w_far = std::clamp((d_A - 0.5 * L) / ((1.0 - 0.5) * L), 0.0, 1.0);
  const double curvature = w_far * curvature_far + (1.0 - w_far) * curvature_near;

  // lateral speed from ω = −l₂ v_l (eq. 5.6), then into the cone
  const double s_cmd = -curvature / l2;
  const double s_kept = std::clamp(s_cmd, s.lo, s.hi);
  out.cone_limited = s_kept != s_cmd;
  out.v_forward_mps = v_f;
  out.v_lateral_mps = v_f * s_kept;
  const Eigen::Vector2d v_O = v_f * (h_O + s_kept * Perp(h_O));
  out.v_WF = X_WO.RotateToParent(v_O);
  return out;
}

}  // namespace oms::control
