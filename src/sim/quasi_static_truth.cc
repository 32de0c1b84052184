#include "oms/sim/quasi_static_truth.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <string>

#include "oms/control/push_controller.h"

namespace oms::sim {
namespace {

Eigen::Vector3d Lift(const Eigen::Vector2d& v, double z = 0.0) { return {v.x(), v.y(), z}; }

// a penetration below this is rounding, not an artefact [m]
constexpr double kPenetrationTolerance = 1e-12;

}  // namespace

void QuasiStaticOptions::Validate() const {
  auto fail = [](const char* field, double v, const char* rule) {
    std::ostringstream s;
    s << "quasi_static." << field << " must be " << rule << ", got " << v;
    throw std::invalid_argument(s.str());
  };
  if (!std::isfinite(breakaway_length_m) || breakaway_length_m < 0) fail("breakaway_length_m", breakaway_length_m, ">= 0");
  if (!std::isfinite(external_force_damping_Nspm) || external_force_damping_Nspm <= 0) {
    fail("external_force_damping_Nspm", external_force_damping_Nspm, "> 0");
  }
  if (!std::isfinite(touch_tolerance_m) || touch_tolerance_m < 0) fail("touch_tolerance_m", touch_tolerance_m, ">= 0");
}

EllipsoidSlidingPhysics::EllipsoidSlidingPhysics(const models::BoxModel& model, const std::vector<double>& face_c2_m2,
                                                 std::shared_ptr<const control::ExactTurningTable> turning_table)
    : limit_surface_(model.limit_surface()),
      sliding_(model.limit_surface()),
      mu_finger_kinetic_(model.params().mu_finger.mu_kinetic),
      mu_finger_static_(std::max(model.params().mu_finger.mu_static, model.params().mu_finger.mu_kinetic)),
      static_to_kinetic_(model.params().mu_table.mu_kinetic > 0
                             ? model.params().mu_table.mu_static / model.params().mu_table.mu_kinetic
                             : 1.0),
      outline_O_(model.support_O()),
      table_(std::move(turning_table)) {
  if (face_c2_m2.empty()) return;
  if (static_cast<int>(face_c2_m2.size()) != outline_O_.size()) {
    throw std::invalid_argument("EllipsoidSlidingPhysics: " + std::to_string(face_c2_m2.size()) +
                                " face c² for an outline of " + std::to_string(outline_O_.size()) + " edges");
  }
  const double f_max = limit_surface_.f_max();
  for (double c2 : face_c2_m2) {
    if (!(std::isfinite(c2) && c2 > 0.0)) {
      throw std::invalid_argument("EllipsoidSlidingPhysics: a face c² must be finite and > 0, got " + std::to_string(c2));
    }
    face_limit_surface_.emplace_back(f_max, std::sqrt(c2) * f_max);
    face_sliding_.emplace_back(f_max, std::sqrt(c2) * f_max);
  }
}

ContactSolution EllipsoidSlidingPhysics::Solve(const geometry::Pose2& /*X_WO*/, const Eigen::Vector2d& p_OC,
                                               const Eigen::Vector2d& n_C_O, const Eigen::Vector2d& v_F_O) {
  // stuck: the static cone holds it; once it slips it slides on the kinetic edge until the kinetic cone holds it
  const int face = face_sliding_.empty() ? -1 : outline_O_.NearestBoundaryPoint(p_OC).edge;
  const mechanics::PlanarSlidingModel& sliding = face >= 0 ? face_sliding_[static_cast<std::size_t>(face)] : sliding_;
  const mechanics::EllipsoidalLimitSurface& limit_surface =
      face >= 0 ? face_limit_surface_[static_cast<std::size_t>(face)] : limit_surface_;
  // under a turning table: the ellipsoid of the table's c² there, for the finger's lateral ratio along the line
  // from the contact through O (a sticking finger moves as the contact does)
  const double r2 = p_OC.squaredNorm();
  double c2_local = 0.0;
  if (table_ && r2 > 1e-18) {
    const Eigen::Vector2d h = -p_OC / std::sqrt(r2);
    const double v_f = v_F_O.dot(h), v_l = v_F_O.dot(Eigen::Vector2d(-h.y(), h.x()));
    c2_local = table_->C2(outline_O_.NearestBoundaryPoint(p_OC).edge, p_OC, v_f > 1e-9 ? v_l / v_f : 0.0);
  }
  std::optional<mechanics::PlanarSlidingModel> local_sliding;
  std::optional<mechanics::EllipsoidalLimitSurface> local_limit_surface;
  if (std::isfinite(c2_local) && c2_local > 0.0) {
    const double f_max = limit_surface_.f_max(), m_max = std::sqrt(c2_local) * f_max;
    local_sliding.emplace(f_max, m_max);
    local_limit_surface.emplace(f_max, m_max);
  }
  const mechanics::PlanarSlidingModel& model = local_sliding ? *local_sliding : sliding;
  mechanics::PushResult push =
      model.CalcPush(p_OC, n_C_O, v_F_O, finger_slipping_ ? mu_finger_kinetic_ : mu_finger_static_);
  if (!finger_slipping_ && push.mode != mechanics::ContactMode::kSticking &&
      push.mode != mechanics::ContactMode::kSeparating && mu_finger_static_ > mu_finger_kinetic_) {
    push = model.CalcPush(p_OC, n_C_O, v_F_O, mu_finger_kinetic_);
  }
  finger_slipping_ = push.mode != mechanics::ContactMode::kSticking && push.mode != mechanics::ContactMode::kSeparating;
  ContactSolution s;
  s.mode = push.mode;
  if (push.mode == mechanics::ContactMode::kSeparating) return s;
  s.V_WO_O = push.V_WO_O;
  s.v_slip_O = push.v_slip_O;
  // the load on the surface for this twist; its force part is the finger's force (F_O = C F_C)
  if (push.V_WO_O.vector().squaredNorm() > 0.0) {
    s.F_C_O = (local_limit_surface ? *local_limit_surface : limit_surface).CalcWrench(push.V_WO_O).f;
  }
  s.F_static_C_O = static_to_kinetic_ * s.F_C_O;
  return s;
}

QuasiStaticTruth::QuasiStaticTruth(std::string name, const models::BoxModel& model,
                                   std::unique_ptr<SlidingPhysics> physics, const QuasiStaticOptions& options)
    : name_(std::move(name)),
      outline_O_(model.support_O()),
      convex_(outline_O_.IsConvex()),
      height_m_(model.params().dimensions_m.z()),
      physics_(std::move(physics)),
      options_(options) {
  options_.Validate();
  if (!physics_) throw std::invalid_argument("QuasiStaticTruth needs a SlidingPhysics");
}

void QuasiStaticTruth::Reset(const geometry::Pose2& X_WO) {
  state_ = TruthState{};
  last_contact_edge_ = -1;
  state_.X_WO = X_WO;
  f_ext_W_.setZero();
  slid_since_rest_m_ = 0.0;
}

void QuasiStaticTruth::ScaleTableFriction(double factor) {
  if (!std::isfinite(factor) || factor <= 0.0) {
    throw std::invalid_argument("table friction factor must be finite and > 0, got " + std::to_string(factor));
  }
  friction_scale_ = factor;
}

void QuasiStaticTruth::Displace(const geometry::Pose2& X_WO) {
  state_.X_WO = X_WO;
  state_.object_moving = false;
  slid_since_rest_m_ = 0.0;
  if (!(state_.in_contact && convex_ && last_contact_edge_ >= 0)) return;
  // A knock cannot carry the box through the finger that touches it: where the jump would put the finger inside
  // the box, the box ends against the finger on the face the finger touched (pushed out along that face's normal).
  // Left to the next step, the penetration would be removed along whatever face is nearest the finger's centre
  // inside the box — near a corner the neighbouring face, which the finger then touches as if it had gone round.
  const Eigen::Vector2d a = outline_O_.vertex(last_contact_edge_);
  const Eigen::Vector2d e = outline_O_.vertex(last_contact_edge_ + 1) - a;
  const Eigen::Vector2d n_O = Eigen::Vector2d(e.y(), -e.x()).normalized();  // outward: the outline is CCW
  const double depth = last_finger_radius_m_ - (state_.X_WO.TransformToChild(last_p_WF_) - a).dot(n_O);
  if (depth > 0.0) state_.X_WO = state_.X_WO.Translated(state_.X_WO.RotateToParent(-n_O) * depth);
}

geometry::BoundaryPoint QuasiStaticTruth::Nearest(const Eigen::Vector2d& p_WF) const {
  return outline_O_.NearestBoundaryPoint(state_.X_WO.TransformToChild(p_WF));
}

void QuasiStaticTruth::RemovePenetration(const Eigen::Vector2d& p_WF, double radius) {
  const geometry::BoundaryPoint bp = Nearest(p_WF);
  const double signed_distance = bp.inside ? -bp.distance : bp.distance;
  const double depth = radius - signed_distance;
  if (depth <= 0.0) return;
  // move the object away from the finger along the inward normal (−outward) by the depth
  const Eigen::Vector2d d_W = state_.X_WO.RotateToParent(-bp.normal) * depth;
  state_.X_WO = state_.X_WO.Translated(d_W);
}

void QuasiStaticTruth::Step(const FingerState& finger, double dt) {
  if (!(dt > 0.0) || !std::isfinite(dt)) throw std::invalid_argument("step dt must be > 0");
  const Eigen::Vector3d p_end_W = finger.p_WF + finger.v_WF * dt;
  const bool at_side_height = p_end_W.z() >= 0.0 && p_end_W.z() <= height_m_;
  bool pushed = false;
  // the contact feature found at the step's start pose (a point of the outline and its outward normal)
  bool have_feature = false, feature_on_edge = false;
  int feature_edge = -1;
  Eigen::Vector2d feature_point_O = Eigen::Vector2d::Zero(), feature_normal_O = Eigen::Vector2d::Zero();
  double start_depth = -1.0;
  state_.in_contact = false;
  state_.f_W.setZero();
  state_.mode = mechanics::ContactMode::kSeparating;
  state_.slip_speed_mps = 0.0;

  if (at_side_height) {
    // contact: the finger sphere against the outline, evaluated where the finger ends the step
    const geometry::BoundaryPoint bp = Nearest(p_end_W.head<2>());
    const double signed_distance = bp.inside ? -bp.distance : bp.distance;
    const double depth = finger.radius_m - signed_distance;
    have_feature = true;
    feature_point_O = bp.point;
    feature_normal_O = bp.normal;
    feature_edge = bp.edge;
    feature_on_edge = bp.edge_param > 0.0 && bp.edge_param < 1.0;
    start_depth = depth;
    if (depth > -options_.touch_tolerance_m) {
      state_.in_contact = true;
      const Eigen::Vector2d n_in_O = -bp.normal;
      const Eigen::Vector2d v_F_O = state_.X_WO.RotateToChild(finger.v_WF.head<2>());
      const double v_n = v_F_O.dot(n_in_O);
      state_.p_WC = Lift(state_.X_WO * bp.point, p_end_W.z());
      if (depth > 0.0 && v_n > 0.0) {
        const ContactSolution sol = physics_->Solve(state_.X_WO, bp.point, n_in_O, v_F_O);
        if (sol.mode != mechanics::ContactMode::kSeparating) {
          // the part of the step the finger spends pressing, then the object follows the contact point
          const double t_contact = std::min(dt, depth / v_n);
          const geometry::Pose2 X_WO_before = state_.X_WO;
          state_.X_WO = state_.X_WO.Integrate(sol.V_WO_O, t_contact);
          // the finger force: the break-away peak decays to the kinetic load as the contact slides
          const double w = options_.breakaway_length_m > 0.0
                               ? std::exp(-slid_since_rest_m_ / options_.breakaway_length_m)
                               : 0.0;
          const Eigen::Vector2d F_C_O = friction_scale_ * (sol.F_C_O + w * (sol.F_static_C_O - sol.F_C_O));
          state_.f_W = Lift(X_WO_before.RotateToParent(F_C_O));
          state_.mode = sol.mode;
          state_.slip_speed_mps = sol.v_slip_O.norm();
          slid_since_rest_m_ += sol.V_WO_O.VelocityAt(bp.point).norm() * t_contact;
          pushed = true;
        }
      }
    }
  }

  // an external force beyond the friction limit drags the object (quasi-static: velocity ∝ excess force)
  const double f_ext = f_ext_W_.norm();
  if (f_ext > 0.0) {
    const double limit = friction_scale_ * physics_->f_max_kinetic() *
                         (state_.object_moving || pushed ? 1.0 : physics_->static_to_kinetic());
    const double excess = f_ext - limit;
    if (excess > 0.0) {
      const Eigen::Vector2d v_W = f_ext_W_ / f_ext * (excess / options_.external_force_damping_Nspm);
      state_.X_WO = state_.X_WO.Translated(v_W * dt);
      pushed = true;
    }
  }

  // the finger never ends a step inside the object. A convex outline lies inside the half-plane of the feature
  // found above, so when the finger clears that half-plane it clears the whole outline and no new query is needed
  if (at_side_height) {
    bool clear = false;
    if (have_feature && convex_) {
      if (!pushed) {
        clear = start_depth <= kPenetrationTolerance;
      } else {
        const Eigen::Vector2d p_OF = state_.X_WO.TransformToChild(p_end_W.head<2>());
        const double depth = finger.radius_m - (p_OF - feature_point_O).dot(feature_normal_O);
        clear = depth <= kPenetrationTolerance;
        if (!clear && feature_on_edge) {
          // still facing the interior of the same edge: its line is the nearest boundary, so the residual depth is
          // exactly this and the object moves back along the edge normal (what RemovePenetration would do)
          const Eigen::Vector2d a = outline_O_.vertex(feature_edge), e = outline_O_.vertex(feature_edge + 1) - a;
          const double u = (p_OF - a).dot(e) / e.squaredNorm();
          if (u > 0.0 && u < 1.0 && depth < finger.radius_m) {
            state_.X_WO = state_.X_WO.Translated(state_.X_WO.RotateToParent(-feature_normal_O) * depth);
            clear = true;
          }
        }
      }
    }
    if (!clear) RemovePenetration(p_end_W.head<2>(), finger.radius_m);
  }

  state_.object_moving = pushed;
  if (!pushed) slid_since_rest_m_ = 0.0;
  // the face the finger touches at the end of the step, for a knock before the next one (Displace)
  last_contact_edge_ = -1;
  if (state_.in_contact) {
    last_contact_edge_ = Nearest(p_end_W.head<2>()).edge;
    last_p_WF_ = p_end_W.head<2>();
    last_finger_radius_m_ = finger.radius_m;
  }
}

}  // namespace oms::sim
