#include "oms/control/push_controller.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "internal/format.h"
#include "oms/mechanics/exact_limit_surface.h"
#include "oms/mechanics/limit_surface_comparison.h"
#include "oms/mechanics/motion_cone.h"
#include "oms/mechanics/pressure_distribution.h"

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

// the interval from the lateral ratios of the cone's − and + edges
LateralInterval FromEdgeRatios(double s_minus, double s_plus) {
  // the + edge lies counter-clockwise of the − edge (t = ẑ × n), so it bounds s from above when both cross
  LateralInterval out;
  out.plus_is_hi = s_plus >= s_minus;
  out.lo = std::min(s_plus, s_minus);
  out.hi = std::max(s_plus, s_minus);
  return out;
}

// the lateral ratios of a motion cone's − and + edges along h (±1e9: that edge never crosses the forward line)
void CalcEdgeRatios(const mechanics::MotionCone& cone, const Eigen::Vector2d& h, double& s_minus, double& s_plus) {
  const Eigen::Vector2d hp = Perp(h);
  const auto crossing = [&](const Eigen::Vector2d& e, double open) {
    const double eh = e.dot(h);
    return eh > 1e-12 * e.norm() ? e.dot(hp) / eh : open;
  };
  s_plus = crossing(cone.edge_plus(), 1e9);
  s_minus = crossing(cone.edge_minus(), -1e9);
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

double PushLineLean(const Eigen::Vector2d& p_OC, const Eigen::Vector2d& n_in) {
  return std::acos(std::clamp(-p_OC.normalized().dot(n_in), -1.0, 1.0));
}

double AuxiliaryDirection(double x, double y, double k) { return std::atan2(-k * y, -x); }

double AuxiliaryDirectionRate(double x, double y, double phi, double k, double floor_sq) {
  return k * (x * std::sin(phi) - y * std::cos(phi)) / std::max(x * x + k * k * y * y, floor_sq);
}

const char* ToString(TurnModel model) {
  switch (model) {
    case TurnModel::kEllipsoid: return "ellipsoid";
    case TurnModel::kConeEdgeFit: return "cone-edge";
    case TurnModel::kExactLocal: return "exact-local";
  }
  return "?";
}

double ConeFriction(const models::BoxModel& model, const PushControllerParams& params) {
  const auto& mu = model.params().mu_finger;
  return (1.0 - params.cone_margin) *
         (mu.mu_kinetic + params.cone_static_share * std::max(0.0, mu.mu_static - mu.mu_kinetic));
}

namespace {
// the believed support's pressure: uniform, or linear about O when the centre of mass is off the centre
mechanics::PressureDistribution BelievedPressure(const models::BoxModel& model) {
  const models::BoxParams& p = model.params();
  constexpr int kCells = 32;
  return p.com_offset_m.head<2>().isZero()
             ? mechanics::PressureDistribution::Uniform(model.support_O(), p.weight_N(), kCells)
             : mechanics::PressureDistribution::Linear(model.support_O(), Eigen::Vector2d::Zero(), p.weight_N(),
                                                       kCells);
}
}  // namespace

ExactTurningTable::ExactTurningTable(const models::BoxModel& model, double mu) : outline_(model.support_O()) {
  if (!(std::isfinite(mu) && mu > 0.0)) {
    throw std::invalid_argument("ExactTurningTable: μ must be finite and > 0, got " + Str(mu));
  }
  const mechanics::PressureDistribution pressure = BelievedPressure(model);
  const mechanics::ExactLimitSurface exact(pressure, std::max(model.params().mu_table.mu_kinetic, 1e-3));
  J_ = model.CalcPressureSecondMoment();
  rows_.resize(static_cast<std::size_t>(outline_.size() * kOffsets));
  for (int e = 0; e < outline_.size(); ++e) faces_.push_back(CalcFaceAngles(e));
  for (int e = 0; e < outline_.size(); ++e) {
    const Eigen::Vector2d a = outline_.vertex(e), b = outline_.vertex(e + 1);
    const double length = (b - a).norm();
    if (!(length > 0.0)) continue;
    const Eigen::Vector2d t = (b - a) / length;
    const Eigen::Vector2d n(-t.y(), t.x());  // inward (counter-clockwise outline)
    const Eigen::Vector2d t_slip = Perp(n);   // the + slip direction ẑ × n
    for (int j = 0; j < kOffsets; ++j) {
      Row& row = rows_[static_cast<std::size_t>(e * kOffsets + j)];
      const Eigen::Vector2d p_OC = a + OffsetOfRow(e, j) * t;
      const double r = p_OC.norm();
      if (!(r > 1e-6)) continue;
      const Eigen::Vector2d h = -p_OC / r, h_perp = Perp(h);
      std::array<std::pair<double, double>, kForces + 1> samples{};
      int n_samples = 0;
      bool have_minus = false;
      const double c2_translation = h.dot(J_ * h);
      samples[static_cast<std::size_t>(n_samples++)] = {0.0, 1.0};
      for (int k = 0; k < kForces; ++k) {
        const double share = -1.0 + 2.0 * k / (kForces - 1);
        const Eigen::Vector2d F = n + share * mu * t_slip;
        mechanics::ContactTurning turning;
        try {
          turning = mechanics::CompareTurningAtContact(exact, model.limit_surface(), p_OC, n, F);
        } catch (const std::invalid_argument&) {
          continue;  // the ellipse's start does not advance the contact (near a corner): no sample
        }
        if (!turning.converged) continue;
        const Eigen::Vector2d v_C = n + turning.lateral_exact * t_slip;
        const double v_f = v_C.dot(h);
        if (!(v_f > 1e-9)) continue;
        const double ratio = v_C.dot(h_perp) / v_f, kappa = turning.turn_exact_per_m / v_f;
        if (!have_minus) row.s_minus = ratio;  // the cone's edges: the first and the last force solved
        have_minus = true;
        row.s_plus = ratio;
        // near s = 0 the ratio of two small numbers: the pure push's second moment is the sample there
        if (std::abs(ratio) < 0.02 || !(std::abs(kappa) > 1e-9)) continue;
        const double c2 = -r * ratio / kappa - r * r;
        if (c2 > 0.0 && std::isfinite(c2)) {
          samples[static_cast<std::size_t>(n_samples++)] = {ratio, c2 / c2_translation};
        }
      }
      std::sort(samples.begin(), samples.begin() + n_samples);
      row.n = n_samples;
      for (int k = 0; k < n_samples; ++k) {
        row.s[static_cast<std::size_t>(k)] = samples[static_cast<std::size_t>(k)].first;
        row.c2[static_cast<std::size_t>(k)] = samples[static_cast<std::size_t>(k)].second;
      }
    }
  }
}

// The rows of a face are spaced evenly in the angle ψ of the line from O to the contact against the face normal,
// u = u_foot + d tan ψ along the face (d: O's distance from the face's line, u_foot: its foot): the turning changes
// fastest near the foot of O, where h turns quickest along the face
ExactTurningTable::FaceAngles ExactTurningTable::CalcFaceAngles(int edge) const {
  const Eigen::Vector2d a = outline_.vertex(edge), b = outline_.vertex(edge + 1);
  FaceAngles f;
  f.a = a;
  f.length = (b - a).norm();
  if (!(f.length > 0.0)) return f;
  const Eigen::Vector2d t = (b - a) / f.length;
  f.ab = b - a;
  f.u_foot = -a.dot(t);
  f.d = std::abs(a.x() * t.y() - a.y() * t.x());
  if (f.d > 1e-9) {
    f.psi_a = std::atan2(-f.u_foot, f.d);
    f.psi_b = std::atan2(f.length - f.u_foot, f.d);
  }
  return f;
}

double ExactTurningTable::OffsetOfRow(int edge, int j) const {
  const FaceAngles& f = faces_[static_cast<std::size_t>(edge)];
  const double x = static_cast<double>(j) / (kOffsets - 1);
  if (!(f.d > 1e-9)) return f.length * x;  // a face whose line passes through O: evenly along it
  return std::clamp(f.u_foot + f.d * std::tan(f.psi_a + x * (f.psi_b - f.psi_a)), 0.0, f.length);
}

void ExactTurningTable::Bracket(int edge, const Eigen::Vector2d& p_OC, int& j, double& w) const {
  const FaceAngles& f = faces_[static_cast<std::size_t>(edge)];
  const double u = f.length > 0.0 ? std::clamp((p_OC - f.a).dot(f.ab) / f.length, 0.0, f.length) : 0.0;
  double x = f.length > 0.0 ? u / f.length : 0.0;
  if (f.d > 1e-9 && f.psi_b > f.psi_a) x = (std::atan2(u - f.u_foot, f.d) - f.psi_a) / (f.psi_b - f.psi_a);
  x = std::clamp(x, 0.0, 1.0) * (kOffsets - 1);
  j = std::min(static_cast<int>(x), kOffsets - 2);
  w = x - j;
}

double ExactTurningTable::Lookup(const Row& row, double s) {
  if (row.n == 0) return std::numeric_limits<double>::quiet_NaN();
  if (s <= row.s[0]) return row.c2[0];
  for (int k = 1; k < row.n; ++k) {
    const auto i = static_cast<std::size_t>(k);
    if (s <= row.s[i]) {
      const double w = (s - row.s[i - 1]) / (row.s[i] - row.s[i - 1]);
      return row.c2[i - 1] + w * (row.c2[i] - row.c2[i - 1]);
    }
  }
  return row.c2[static_cast<std::size_t>(row.n - 1)];
}

double ExactTurningTable::C2(int edge, const Eigen::Vector2d& p_OC, double s) const {
  if (edge < 0 || edge >= outline_.size()) return std::numeric_limits<double>::quiet_NaN();
  int j = 0;
  double w = 0.0;
  Bracket(edge, p_OC, j, w);
  // the rows hold c²/hᵀJh, which varies slowly along the face; hᵀJh itself is taken at p_OC
  const double r2 = p_OC.squaredNorm();
  if (!(r2 > 1e-18)) return std::numeric_limits<double>::quiet_NaN();
  const double c2_translation = p_OC.dot(J_ * p_OC) / r2;
  // the same place in the cone on both rows: τ = 0 at its − edge, 1 at its + edge (the rows' ranges of s differ
  // widely near the foot of O)
  const Row& r0 = rows_[static_cast<std::size_t>(edge * kOffsets + j)];
  const Row& r1 = rows_[static_cast<std::size_t>(edge * kOffsets + j + 1)];
  const double s_minus = r0.s_minus + w * (r1.s_minus - r0.s_minus), s_plus = r0.s_plus + w * (r1.s_plus - r0.s_plus);
  const double tau = std::abs(s_plus - s_minus) > 1e-9 ? (s - s_minus) / (s_plus - s_minus) : 0.5;
  const double c0 = Lookup(r0, r0.s_minus + tau * (r0.s_plus - r0.s_minus));
  const double c1 = Lookup(r1, r1.s_minus + tau * (r1.s_plus - r1.s_minus));
  if (!std::isfinite(c0)) return c2_translation * c1;
  if (!std::isfinite(c1)) return c2_translation * c0;
  return c2_translation * (c0 + w * (c1 - c0));
}

void ExactTurningTable::ConeRatios(int edge, const Eigen::Vector2d& p_OC, double& s_minus, double& s_plus) const {
  if (edge < 0 || edge >= outline_.size()) {
    s_minus = s_plus = std::numeric_limits<double>::quiet_NaN();
    return;
  }
  int j = 0;
  double w = 0.0;
  Bracket(edge, p_OC, j, w);
  const Row& r0 = rows_[static_cast<std::size_t>(edge * kOffsets + j)];
  const Row& r1 = rows_[static_cast<std::size_t>(edge * kOffsets + j + 1)];
  s_minus = r0.s_minus + w * (r1.s_minus - r0.s_minus);
  s_plus = r0.s_plus + w * (r1.s_plus - r0.s_plus);
}

std::vector<double> CalcTurnModelFaceC2(const models::BoxModel& model, const PushControllerParams& params) {
  if (params.turn_model != TurnModel::kConeEdgeFit) return {};
  const models::BoxParams& p = model.params();
  const mechanics::PressureDistribution pressure = BelievedPressure(model);
  // the twist's direction does not depend on a uniform table friction: any μ > 0 integrates the same surface shape
  const mechanics::ExactLimitSurface exact(pressure, std::max(p.mu_table.mu_kinetic, 1e-3));
  const double mu = ConeFriction(model, params);
  if (!(mu > 0.0)) return {};
  return mechanics::CalcConeEdgeFittedC2(exact, model.limit_surface(), model.support_O(), mu);
}

const char* ToString(Guidance guidance) {
  switch (guidance) {
    case Guidance::kPlannedPath: return "path";
    case Guidance::kAuxiliaryDirection: return "auxiliary";
  }
  return "?";
}

void PushControllerParams::Validate() const {
  Require(std::isfinite(plan_curvature_share) && plan_curvature_share > 0 && plan_curvature_share <= 1,
          "plan_curvature_share", plan_curvature_share, "in (0, 1]");
  Require(std::isfinite(lead_in_m) && lead_in_m >= 0, "lead_in_m", lead_in_m, ">= 0");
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
  Require(std::isfinite(cone_static_share) && cone_static_share >= 0 && cone_static_share <= 1, "cone_static_share",
          cone_static_share, "in [0, 1]");
  Require(std::isfinite(corner_margin_m) && corner_margin_m >= 0, "corner_margin_m", corner_margin_m, ">= 0");
  Require(std::isfinite(push_angle_share) && push_angle_share >= 0 && push_angle_share <= 1, "push_angle_share",
          push_angle_share, "in [0, 1]");
  Require(std::isfinite(max_contact_lean_share) && max_contact_lean_share >= 0 && max_contact_lean_share <= 1,
          "max_contact_lean_share", max_contact_lean_share, "in [0, 1]");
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
      mu_eff_(ConeFriction(model, params)) {
  params_.Validate();
  if (params_.turn_model == TurnModel::kExactLocal) {
    table_ = params_.turning_table ? params_.turning_table : std::make_shared<const ExactTurningTable>(model, mu_eff_);
  } else {
    c2_face_ = CalcTurnModelFaceC2(model, params_);
  }
}

mechanics::MotionCone PushController::ConeAt(const Eigen::Vector2d& p_OC, const Eigen::Vector2d& n_in,
                                             int edge) const {
  if (c2_face_.empty()) return model_.sliding().CalcMotionCone(p_OC, n_in, mu_eff_);
  // the cone of that face's ellipsoid: B = 2(c² I + r⊥ r⊥ᵀ) depends on f_max and m_max through c only
  const mechanics::PlanarSlidingModel face(1.0, std::sqrt(C2At(edge, p_OC)));
  return face.CalcMotionCone(p_OC, n_in, mu_eff_);
}

void PushController::ConeEdgeRatios(const Eigen::Vector2d& p_OC, const Eigen::Vector2d& n_in, int edge,
                                    double& s_minus, double& s_plus) const {
  if (table_ && edge >= 0) {
    table_->ConeRatios(edge, p_OC, s_minus, s_plus);  // the exact surface's cone, solved at its two edges
    return;
  }
  CalcEdgeRatios(ConeAt(p_OC, n_in, edge), -p_OC / std::max(p_OC.norm(), 1e-12), s_minus, s_plus);
}

double PushController::SideCurvature(int edge, const Eigen::Vector2d& p_OC, double s) const {
  return turn_gain_ * ModelL2(C2At(edge, p_OC, s), p_OC.norm()) * std::abs(s);
}

double PushController::SymmetricCurvature(int edge, const Eigen::Vector2d& p_OC, double s_lo, double s_hi) const {
  if (!(s_lo < 0.0 && s_hi > 0.0)) return 0.0;
  return std::min(SideCurvature(edge, p_OC, s_lo), SideCurvature(edge, p_OC, s_hi));
}

double PushController::MaxCurvature(const Eigen::Vector2d& p_OC) const {
  const double r = p_OC.norm();
  if (!(r > 1e-9)) return 0.0;
  // per unit forward speed, the lateral interval the cone allows; the smaller side bounds the symmetric capacity
  const geometry::BoundaryPoint bp = model_.support_O().NearestBoundaryPoint(p_OC);
  double s_minus = 0.0, s_plus = 0.0;
  ConeEdgeRatios(p_OC, -bp.normal, bp.edge, s_minus, s_plus);
  const LateralInterval s = FromEdgeRatios(s_minus, s_plus);
  return SymmetricCurvature(bp.edge, p_OC, s.lo, s.hi);
}

double PushController::CurvatureCapacity(const Eigen::Vector2d& p_OC, int turn) const {
  const double r = p_OC.norm();
  if (!(r > 1e-9)) return 0.0;
  const geometry::BoundaryPoint bp = model_.support_O().NearestBoundaryPoint(p_OC);
  double s_minus = 0.0, s_plus = 0.0;
  ConeEdgeRatios(p_OC, -bp.normal, bp.edge, s_minus, s_plus);
  const LateralInterval s = FromEdgeRatios(s_minus, s_plus);
  // ω = −l₂ v_l: a left turn (κ > 0) needs s < 0, a right one s > 0
  if (turn > 0) return s.lo < 0.0 ? SideCurvature(bp.edge, p_OC, s.lo) : 0.0;
  return s.hi > 0.0 ? SideCurvature(bp.edge, p_OC, s.hi) : 0.0;
}

double PushController::ModelTurnRate(const Eigen::Vector2d& p_OC, const Eigen::Vector2d& v_O, int edge) const {
  const geometry::BoundaryPoint bp = model_.support_O().ContactPoint(p_OC, edge);
  const double r = bp.point.norm();
  if (!(r > 1e-9)) return 0.0;
  const Eigen::Vector2d h = -bp.point / r;
  const double v_f = v_O.dot(h), v_l = v_O.dot(Perp(h));
  return -ModelL2(C2At(bp.edge, bp.point, v_f > 1e-9 ? v_l / v_f : 0.0), r) * v_l;
}

double PushController::ModelPointDistance(const Eigen::Vector2d& p_OC, double* h_angle_rad, int edge) const {
  const geometry::BoundaryPoint bp = model_.support_O().ContactPoint(p_OC, edge);
  const double r = bp.point.norm();
  if (h_angle_rad != nullptr) *h_angle_rad = std::atan2(-bp.point.y(), -bp.point.x());
  return r > 1e-9 ? C2At(bp.edge, bp.point) / r : 0.0;
}

void PushController::set_point_gain(double gain) {
  if (!(std::isfinite(gain) && gain > 0.0)) {
    throw std::invalid_argument("the point gain must be finite and > 0, got " + internal::Str(gain));
  }
  point_gain_ = gain;
}

void PushController::set_turn_gain(double gain) {
  if (!(std::isfinite(gain) && gain > 0.0)) {
    throw std::invalid_argument("the turn gain must be finite and > 0, got " + internal::Str(gain));
  }
  turn_gain_ = gain;
}

double PushController::MaxPushAngle() const { return params_.push_angle_share * std::atan(mu_eff_); }

PushingPoint PushController::InitialPushingPoint(const geometry::Pose2& X_WO, const Eigen::Vector2d& p_WG) const {
  return CalcInitialPushingPoint(model_.support_O(), X_WO, p_WG, params_.corner_margin_m, MaxPushAngle());
}

PushPlan PushController::PlanPath(const geometry::Pose2& X_WO, const Eigen::Vector2d& p_OC,
                                  const geometry::Pose2& X_WG, double finger_radius_m, double curvature_share,
                                  double lead_in_m) const {
  PushPlan plan;
  plan.lead_in_m = lead_in_m >= 0.0 ? lead_in_m : params_.lead_in_m;
  plan.curvature_share = curvature_share > 0.0 ? std::min(curvature_share, 1.0) : params_.plan_curvature_share;
  if (!(p_OC.norm() > 1e-6) || !X_WO.vector().allFinite() || !X_WG.vector().allFinite() || !p_OC.allFinite()) {
    return plan;
  }
  // the face the contact is on, and the room towards either end along t = ẑ × n (n inward)
  const geometry::Polygon& outline = model_.support_O();
  const geometry::BoundaryPoint bp = outline.NearestBoundaryPoint(p_OC);
  const Eigen::Vector2d t = Perp(-bp.normal);
  const Eigen::Vector2d a = outline.vertex(bp.edge), b = outline.vertex(bp.edge + 1);
  const double room_plus = std::max((a - p_OC).dot(t), (b - p_OC).dot(t)) - params_.corner_margin_m;
  const double room_minus = std::max((p_OC - a).dot(t), (p_OC - b).dot(t)) - params_.corner_margin_m;
  // A sticking finger of radius ρ rolls on the face by ρ Δθ along t for a turn Δθ of the object (CCW +); the
  // object turns Δθ_path / (1 − ρ/r) for a turn Δθ_path of the path (rolling turns h against the rotation)
  const double gain = 1.0 / std::max(0.2, 1.0 - finger_radius_m / p_OC.norm());
  const auto rolled = [&](double rotation_rad) {
    return p_OC + std::clamp(finger_radius_m * rotation_rad, -std::max(room_minus, 0.0), std::max(room_plus, 0.0)) * t;
  };
  // where the contact will be at the goal: Δθ from here to the goal is known whatever the path. The path is planned
  // for that contact's nonholonomic point, so that at the end the point the law steers is the one the object
  // really turns about (docs/control.md)
  const Eigen::Vector2d p_OC_end = rolled(geometry::WrapAngle(X_WG.theta() - X_WO.theta()));
  const double r = p_OC_end.norm();
  const Eigen::Vector2d h_O = -p_OC_end / r;
  plan.h_angle_rad = std::atan2(h_O.y(), h_O.x());
  // the contact rolls along its face: the same face
  plan.p_OP0 = SteeredPointDistance(C2At(bp.edge, p_OC_end), r) * h_O;
  plan.curvature_max = MaxCurvature(p_OC);
  if (!(std::max(CurvatureCapacity(p_OC, 1), CurvatureCapacity(p_OC, -1)) > 1e-6)) return plan;
  // from the nonholonomic point of the contact now (the point the law steers) to the goal of the point of the
  // contact at the end: the law steers the current point, which becomes the end point as the contact rolls
  const double r_now = p_OC.norm();
  const Eigen::Vector2d h_now = -p_OC / r_now;
  PathPose start, goal;
  start.p = X_WO * (SteeredPointDistance(C2At(bp.edge, p_OC), r_now) * h_now);
  start.psi = X_WO.theta() + std::atan2(h_now.y(), h_now.x());
  goal.p = X_WG * plan.p_OP0;
  goal.psi = X_WG.theta() + plan.h_angle_rad;
  // the scale of the turning radius: the larger of the two one-sided capacities here (an off-centre contact turns
  // readily one way; whether each arc of the path is within the capacity is checked below)
  const double kappa = plan.curvature_share * std::max(CurvatureCapacity(p_OC, 1), CurvatureCapacity(p_OC, -1));
  plan.path = DubinsPath::Shortest(start, goal, 1.0 / kappa, plan.lead_in_m);
  // each arc against the cone where the contact has rolled to by its end (the capacity in the arc's direction only
  // shrinks while it turns that way): the largest share of the capacity the plan asks for
  double cum = 0.0;
  plan.capacity_share = 0.0;
  for (int i = 0; i < plan.path.size(); ++i) {
    const PathSegment& seg = plan.path.segment(i);
    const double dtheta = seg.turn * seg.length_m / plan.path.radius_m();
    if (seg.turn != 0) {
      // the capacity in the arc's direction changes monotonically along it: its ends bound it
      const double capacity = std::min(CurvatureCapacity(rolled(gain * cum), seg.turn),
                                       CurvatureCapacity(rolled(gain * (cum + dtheta)), seg.turn));
      plan.capacity_share = std::max(plan.capacity_share, capacity > 1e-9 ? kappa / capacity : 1e9);
    }
    cum += dtheta;
    plan.turning_rad += std::abs(dtheta);
    plan.rotation_min_rad = std::min(plan.rotation_min_rad, cum);
    plan.rotation_max_rad = std::max(plan.rotation_max_rad, cum);
  }
  if (finger_radius_m > 0.0) {
    plan.fits_face = gain * finger_radius_m * plan.rotation_max_rad <= room_plus &&
                     -gain * finger_radius_m * plan.rotation_min_rad <= room_minus;
  }
  // what the choice minimizes: length, turning, and a plan that leaves the feedback less than half the cone
  plan.cost_m = plan.path.length_m() + 0.02 * plan.turning_rad + (plan.fits_face ? 0.0 : 10.0) +
                (plan.capacity_share > 0.9 ? 10.0 : std::max(0.0, plan.capacity_share - 0.5));
  plan.valid = true;
  return plan;
}

PushPlan PushController::PlanBestPath(const geometry::Pose2& X_WO, const Eigen::Vector2d& p_OC,
                                      const geometry::Pose2& X_WG, double finger_radius_m) const {
  PushPlan best;
  double best_cost = std::numeric_limits<double>::infinity();
  for (double kappa_share : {0.9, 0.7, 0.5, 0.35, 0.25}) {
    for (double lead : {params_.lead_in_m, 0.5 * params_.lead_in_m}) {
      PushPlan plan = PlanPath(X_WO, p_OC, X_WG, finger_radius_m, kappa_share, lead);
      if (!plan.valid) continue;
      plan.cost_m += 0.5 * (params_.lead_in_m - lead);
      if (plan.cost_m < best_cost) {
        best_cost = plan.cost_m;
        best = plan;
      }
    }
  }
  return best;
}

PushingPoint PushController::ChoosePushingPoint(const geometry::Pose2& X_WO, const geometry::Pose2& X_WG,
                                                double finger_radius_m, PushPlan* plan_out, int only_edge) const {
  const geometry::Polygon& outline = model_.support_O();
  PushingPoint best;
  PushPlan best_plan;
  double best_cost = std::numeric_limits<double>::infinity();
  for (int e = 0; e < outline.size(); ++e) {
    if (only_edge >= 0 && e != only_edge) continue;
    const Eigen::Vector2d a = outline.vertex(e), b = outline.vertex(e + 1);
    const double length = (b - a).norm();
    const Eigen::Vector2d t_edge = (b - a) / length;
    const Eigen::Vector2d n_in = Perp(t_edge);  // counter-clockwise outline: the interior is on the left
    // the foot of O on the face, and contacts off it: an off-centre contact turns readily towards one side,
    // which the path's first arc may need
    const double u_foot = (-a).dot(t_edge);
    const double lo = std::min(params_.corner_margin_m, 0.5 * length);
    const double hi = std::max(length - params_.corner_margin_m, 0.5 * length);
    for (double offset : {0.0, -0.005, 0.005, -0.01, 0.01, -0.015, 0.015}) {
      const double u = std::clamp(u_foot + offset, lo, hi);
      if (offset != 0.0 && std::abs(u - (u_foot + offset)) > 1e-9) continue;  // off the usable face
      PushingPoint pp;
      pp.edge = e;
      pp.n_in_O = n_in;
      pp.p_OC = a + u * t_edge;
      // a line through O leaning near the cone's edge: the task would re-place the finger at the touch
      if (offset != 0.0 && PushLineLean(pp.p_OC, n_in) > params_.max_contact_lean_share * ConeHalfAngle()) continue;
      pp.corner_shift_m = 0.0;
      const PushPlan plan = PlanBestPath(X_WO, pp.p_OC, X_WG, finger_radius_m);
      if (!plan.valid) continue;
      const double cost = plan.cost_m + 0.1 * std::abs(offset);  // ties: the centred contact
      if (cost < best_cost) {
        best_cost = cost;
        best = pp;
        best_plan = plan;
      }
    }
  }
  if (best.edge < 0) best = InitialPushingPoint(X_WO, X_WG.translation());
  if (plan_out != nullptr) *plan_out = best_plan;
  return best;
}

PushCommand PushController::Compute(const geometry::Pose2& X_WO, const Eigen::Vector2d& p_WF, double finger_radius_m,
                                    const geometry::Pose2& X_WG, double face_offset_m, const PushPlan* plan,
                                    double* path_s, int contact_edge) const {
  PushCommand out;
  const geometry::Polygon& outline = model_.support_O();
  // the contact: the point of the pushed face (or of the outline) nearest the finger centre
  const Eigen::Vector2d p_OF = X_WO.TransformToChild(p_WF);
  const geometry::BoundaryPoint bp = outline.ContactPoint(p_OF, contact_edge);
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
  const double c2 = C2At(bp.edge, p_OC);
  const double l2 = turn_gain_ * ModelL2(c2, r);  // the learnt turn gain scales the model's l₂

  // the nonholonomic point P = O + (c²/r) h and its goal; the unicycle frame of the goal: x along ψ_g
  const Eigen::Vector2d p_OP = SteeredPointDistance(c2, r) * h_O;  // the learnt point gain moves it along h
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
  const bool on_path = plan != nullptr && plan->valid && params_.guidance == Guidance::kPlannedPath;
  // on a plan: where the planned point P₀ is along it (a window around the last projection, so that a path that
  // passes near itself is not jumped along), and the length still to go
  double s_path = 0.0, remaining = d;
  if (on_path) {
    const double s_prev = path_s != nullptr ? *path_s : 0.0;
    s_path = plan->path.Project(P_W, s_prev - 0.02, s_prev + 0.05);
    if (path_s != nullptr) *path_s = s_path;
    remaining = std::max(d, plan->path.length_m() - s_path);
  }
  // the goal line is passed only on the final approach (a planned loop may cross it earlier)
  const double L = params_.near_distance_m;
  if (x >= 0.0 && (!on_path || remaining <= plan->lead_in_m + L)) {
    out.status = PushStatus::kPassed;
    return out;
  }
  out.status = PushStatus::kPushing;

  // forward speed with the slow-down near the goal (eq. 5.8a, α = d / slow-down distance, floored)
  const double alpha =
      std::clamp(remaining / params_.slow_down_distance_m, params_.min_speed_mps / params_.speed_mps, 1.0);
  const double v_f = params_.speed_mps * alpha;

  // the cone at this contact: lateral speeds per unit forward speed it allows, shrunk near a face end on the side
  // the finger would slip towards
  double s_minus = 0.0, s_plus = 0.0;
  ConeEdgeRatios(p_OC, n_in, bp.edge, s_minus, s_plus);
  LateralInterval s = FromEdgeRatios(s_minus, s_plus);
  const double kappa_max = std::max(1e-3 * l2, SymmetricCurvature(bp.edge, p_OC, s.lo, s.hi));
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
  const double g_phi =
      beta * 2.0 * w_n + (1.0 - beta) * std::max(2.0 * w_n, kappa_max / params_.heading_saturation_rad);
  const double curvature_near = -(beta * w_n * w_n * y + g_phi * std::sin(phi));
  const double w_far = std::clamp((d_A - 0.5 * L) / ((1.0 - 0.5) * L), 0.0, 1.0);
  double curvature = w_far * curvature_far + (1.0 - w_far) * curvature_near;
  if (on_path) {
    // track the plan with the nonholonomic point of the current contact (it moves along h): its offset to the left
    // of the path and its heading θ + ∠h against the path's at its projection; feed-forward the path's curvature,
    // feed back both errors critically damped per metre with what the cone leaves beyond the feed-forward
    const PathPose ref = plan->path.At(s_path);
    const double kappa_ref = plan->path.CurvatureAt(s_path);
    const Eigen::Vector2d dP_ref = P_W - ref.p;
    const double e_y = -std::sin(ref.psi) * dP_ref.x() + std::cos(ref.psi) * dP_ref.y();
    const double e_psi = geometry::WrapAngle(X_WO.theta() + h_angle - ref.psi);
    const double kappa_fb = std::max(kappa_max - std::abs(kappa_ref), 0.3 * kappa_max);
    const double w_p = std::min(3.0 / L, std::sqrt(kappa_fb / params_.path_error_scale_m));
    const double curvature_path = kappa_ref - w_p * w_p * e_y - 2.0 * w_p * std::sin(e_psi);
    // on the last of the lead-in the near law takes over: the approach line of the current contact (the direction
    // the object translates in without turning), so that position and yaw end at the goal together
    const double lead = std::max(plan->lead_in_m, L);
    const double w_path = std::clamp((remaining - 0.5 * lead) / (0.5 * lead), 0.0, 1.0);
    curvature = w_path * curvature_path + (1.0 - w_path) * curvature_near;
    out.on_path = true;
    out.path_s_m = s_path;
    out.path_lateral_m = e_y;
    out.path_heading_rad = e_psi;
  }

  // lateral speed from ω = −l₂ v_l (eq. 5.6), then into the cone
  double s_cmd = -curvature / l2;
  if (table_) {
    // the exact surface's c² grows with the lateral ratio: s = −κ/l₂(c²(s)), by fixed-point steps from c²(0)
    for (int i = 0; i < 3; ++i) s_cmd = -curvature / (turn_gain_ * ModelL2(C2At(bp.edge, p_OC, s_cmd), r));
  }
  const double s_kept = std::clamp(s_cmd, s.lo, s.hi);
  out.cone_limited = s_kept != s_cmd;
  out.v_forward_mps = v_f;
  out.v_lateral_mps = v_f * s_kept;
  const Eigen::Vector2d v_O = v_f * (h_O + s_kept * Perp(h_O));
  out.v_WF = X_WO.RotateToParent(v_O);
  return out;
}

}  // namespace oms::control
