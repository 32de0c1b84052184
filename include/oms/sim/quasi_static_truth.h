#pragma once

#include <memory>
#include <string>
#include <vector>

#include "oms/geometry/polygon.h"
#include "oms/mechanics/ellipsoidal_limit_surface.h"
#include "oms/mechanics/planar_sliding.h"
#include "oms/models/box_model.h"
#include "oms/sim/sliding_physics.h"
#include "oms/sim/truth_backend.h"

namespace oms::control {
class ExactTurningTable;  // oms/control/push_controller.h
}  // namespace oms::control

namespace oms::sim {

/// Options of the quasi-static truths. Every field has a default.
struct QuasiStaticOptions {
  /// Break-away: when the object starts from rest the finger force peaks at the static-friction load and decays to
  /// the kinetic one over this sliding distance of the contact point [m] (fig. 4.3, green). 0 disables the peak.
  double breakaway_length_m = 0.001;
  /// An external force beyond the friction limit moves the object at (|f| − f_lim)/damping [m/s] (quasi-static
  /// objects have no inertia, so a force perturbation needs a velocity scale) [N·s/m].
  double external_force_damping_Nspm = 20.0;
  /// Distance under which the finger counts as touching [m].
  double touch_tolerance_m = 1e-6;

  /// @throws std::invalid_argument naming the field and value.
  void Validate() const;
};

/// The ellipsoidal limit surface with Coulomb friction at the finger: the controller's own model (seed eq. 4.22–4.25).
/// The finger's friction has the rule of the exact truth (ExactSlidingPhysics): a stuck finger stays stuck while
/// the force is inside the μ_s cone, slips on the μ_k edge, re-sticks inside the μ_k cone; separating clears it.
/// The sliding load is on the kinetic ellipsoid; the break-away load is that load scaled by μs/μk of the table.
/// With `face_c2_m2` (one c² per outline edge, m²) the face the finger is on sets c (f_max stays the model's): the
/// controller's own model under control::TurnModel::kConeEdgeFit. Empty: the model's one c.
class EllipsoidSlidingPhysics final : public SlidingPhysics {
 public:
  /// @throws std::invalid_argument unless face_c2_m2 is empty or holds one finite c² > 0 per outline edge.
  /// With a `turning_table`: c² from it at the contact for the finger's lateral ratio
  /// (control::TurnModel::kExactLocal).
  explicit EllipsoidSlidingPhysics(const models::BoxModel& model, const std::vector<double>& face_c2_m2 = {},
                                   std::shared_ptr<const control::ExactTurningTable> turning_table = nullptr);
  ContactSolution Solve(const geometry::Pose2& X_WO, const Eigen::Vector2d& p_OC, const Eigen::Vector2d& n_C_O,
                        const Eigen::Vector2d& v_F_O) override;
  double f_max_kinetic() const override { return limit_surface_.f_max(); }
  double static_to_kinetic() const override { return static_to_kinetic_; }

 private:
  mechanics::EllipsoidalLimitSurface limit_surface_;
  mechanics::PlanarSlidingModel sliding_;
  double mu_finger_kinetic_;
  double mu_finger_static_;
  double static_to_kinetic_;
  bool finger_slipping_ = false;
  // per outline edge (face_c2_m2), and the outline to find the edge
  std::vector<mechanics::EllipsoidalLimitSurface> face_limit_surface_;
  std::vector<mechanics::PlanarSlidingModel> face_sliding_;
  geometry::Polygon outline_O_;
  std::shared_ptr<const control::ExactTurningTable> table_;
};

/// A quasi-static world for a box: the finger sphere touches the box's sides (contact found with the finger radius
/// against the outline), and while it presses, the object moves with the twist its SlidingPhysics gives; any
/// penetration left by the finite step is removed by translating the object along the contact normal, so the
/// finger never ends a step inside the box. No inertia: the object stops when the finger stops pressing.
class QuasiStaticTruth final : public TruthBackend {
 public:
  QuasiStaticTruth(std::string name, const models::BoxModel& model, std::unique_ptr<SlidingPhysics> physics,
                   const QuasiStaticOptions& options = {});

  std::string_view name() const override { return name_; }
  void Reset(const geometry::Pose2& X_WO) override;
  void Step(const FingerState& finger, double dt) override;
  const TruthState& state() const override { return state_; }
  /// The object jumps to X_WO. If the finger touched a face at the end of the last step and X_WO would put the
  /// finger inside the (convex) box, the box ends against the finger on that face instead, moved out along the
  /// face's normal: a knock cannot carry the box through the finger.
  void Displace(const geometry::Pose2& X_WO) override;
  void SetExternalForce(const Eigen::Vector2d& f_W) override { f_ext_W_ = f_W; }
  /// Quasi-static: a uniform factor on the table's friction scales the limit surface, so the object moves as
  /// before and every friction force (the finger's force, the limit external forces overcome) scales by `factor`.
  void ScaleTableFriction(double factor) override;

 private:
  // signed distance of the finger centre to the outline (negative inside) and the nearest boundary point
  geometry::BoundaryPoint Nearest(const Eigen::Vector2d& p_WF) const;
  void RemovePenetration(const Eigen::Vector2d& p_WF, double radius);

  std::string name_;
  geometry::Polygon outline_O_;
  bool convex_;
  double height_m_;
  std::unique_ptr<SlidingPhysics> physics_;
  QuasiStaticOptions options_;
  TruthState state_;
  Eigen::Vector2d f_ext_W_ = Eigen::Vector2d::Zero();
  double friction_scale_ = 1.0;
  double slid_since_rest_m_ = 0.0;
  // the finger's contact at the end of the last step (edge −1: none), for Displace
  int last_contact_edge_ = -1;
  Eigen::Vector2d last_p_WF_ = Eigen::Vector2d::Zero();
  double last_finger_radius_m_ = 0.0;
};

}  // namespace oms::sim
