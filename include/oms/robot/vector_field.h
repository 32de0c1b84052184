#pragma once

#include <variant>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace oms::robot {

/// Tool twist commanded by the fields: (v; ω), the tool point's velocity and the tool's angular velocity, in W
/// [m/s, rad/s].
using Twist6 = Eigen::Matrix<double, 6, 1>;

/// Point attractor, eq. A.1: ẋ = P (x_ref − x). Translation only; grows without bound with the distance.
struct PointAttractor {
  Eigen::Vector3d p_WG = Eigen::Vector3d::Zero();  ///< goal [m]
  double gain_per_s = 1.0;                         ///< P [1/s]
};

/// Saturated pose attractor, eq. A.2: ẋ = P sat(x_ref − x, d_max), the error vector clipped to length d_max, so the
/// speed is P d_max far away and slows down linearly inside the slow-down distance d_max. The rotation error
/// r (axis·angle of R_WG R_WTᵀ) gets the same factor, ω = P r min(1, d_max/|e|): rotation and translation shrink
/// in proportion and finish together. |ω| is capped at max_angular_speed.
struct PoseAttractor {
  Eigen::Vector3d p_WG = Eigen::Vector3d::Zero();     ///< goal position of the tool point [m]
  Eigen::Matrix3d R_WG = Eigen::Matrix3d::Identity();  ///< goal orientation of the tool frame
  double gain_per_s = 5.0;                             ///< P [1/s]
  double slow_down_m = 0.08;                           ///< d_max [m]
  double max_angular_speed = 1.5;                      ///< [rad/s]
  bool with_orientation = true;                        ///< false: translation only (ω = 0)
};

/// Conical (funnel) attractor: tip at the goal p_WC, opening along axis_W. It pulls the tool onto the axis
/// (radial error ρ) and, once inside the cone |ρ| ≤ s tan α (s the distance along the axis), along the axis to
/// the tip: v = −P (ρ + g s â), g = clamp(1 − |ρ|/(s tan α), 0, 1); the whole field decays as e^(−|p − p_WC|/λ)
/// (λ = decay_m; 0 = no decay). Used to approach along −axis_W.
struct ConicalAttractor {
  Eigen::Vector3d p_WC = Eigen::Vector3d::Zero();
  Eigen::Vector3d axis_W = Eigen::Vector3d::UnitZ();  ///< unit opening direction
  double half_angle_rad = 0.3;
  double gain_per_s = 2.0;
  double decay_m = 0.0;
};

/// Spherical repeller (an obstacle): centre p_WO, radius R and a safety margin; the safety radius is
/// R_s = R + margin. With d = |p − p_WO| − R_s and n̂ the outward normal, v = k e^(−d/λ) n̂ while d < influence_m.
/// VectorField also enforces a barrier on every sphere (see VectorField). velocity_W: the obstacle's own velocity,
/// for a moving obstacle.
struct SphereRepeller {
  Eigen::Vector3d p_WO = Eigen::Vector3d::Zero();
  double radius_m = 0.05;
  double safety_margin_m = 0.03;
  double gain_m_per_s = 0.05;  ///< k [m/s] at d = 0
  double decay_m = 0.015;      ///< λ [m]
  double influence_m = 0.06;   ///< no push beyond this distance from the safety sphere (goals beyond it are exact)
  Eigen::Vector3d velocity_W = Eigen::Vector3d::Zero();
  double safety_radius_m() const { return radius_m + safety_margin_m; }
};

/// Plane (table) repeller: points above the plane through p_WP with unit normal n_W are pushed along n_W with
/// v = k e^(−d/λ) n̂, d = (p − p_WP)·n_W − safety_m; the barrier keeps d ≥ 0.
struct PlaneRepeller {
  Eigen::Vector3d p_WP = Eigen::Vector3d::Zero();
  Eigen::Vector3d n_W = Eigen::Vector3d::UnitZ();
  double safety_m = 0.01;
  double gain_m_per_s = 0.05;
  double decay_m = 0.02;
};

/// Shadow repeller: the region behind an obstacle, seen along direction_W (e.g. from the goal past the
/// obstacle), a half-cylinder of radius R starting at p_WO. A point in it (s = (p − p_WO)·â > 0, radial distance
/// ρ < R) is pushed radially out of it: v = k e^(−s/λ) (1 − ρ/R) ρ̂, so a tool starting behind the obstacle leaves
/// the shadow sideways instead of running into the obstacle.
struct ShadowRepeller {
  Eigen::Vector3d p_WO = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction_W = Eigen::Vector3d::UnitX();  ///< unit
  double radius_m = 0.1;
  double gain_m_per_s = 0.15;
  double decay_m = 0.3;
};

/// One field of a VectorField.
using Field = std::variant<PointAttractor, PoseAttractor, ConicalAttractor, SphereRepeller, PlaneRepeller,
                           ShadowRepeller>;

/// Options of VectorField.
struct VectorFieldOptions {
  /// Barrier on every sphere and plane: the tool's velocity toward it (relative to the obstacle) is limited to
  /// k_b d, so the distance to the safety surface decays at most like e^(−k_b t) and never reaches 0 (for
  /// k_b·dt < 1). The removed speed is turned tangentially (around the sphere, preferring over it when head-on):
  /// the tool slides around instead of stopping in the field's local minimum.
  double barrier_gain_per_s = 4.0;
  double max_speed_m_per_s = 0.5;  ///< the summed linear velocity is capped to this
};

/// Sum of vector fields evaluated every control cycle at the current tool pose (VFclik, sec. A.2.2): attractors
/// and repellers add, then the barrier of VectorFieldOptions applies. Fields are added, replaced (moved) and
/// removed at run time by their id; evaluation allocates nothing.
class VectorField {
 public:
  explicit VectorField(const VectorFieldOptions& options = VectorFieldOptions());

  /// Adds a field, returns its id. @throws std::invalid_argument for non-finite or non-positive parameters.
  int Add(const Field& field);
  /// Replaces field `id` (e.g. a moved obstacle). @throws std::invalid_argument for an unknown id or bad field.
  void Replace(int id, const Field& field);
  /// Moves sphere `id` to p_WO with velocity v_W. @throws std::invalid_argument unless `id` is a sphere.
  void MoveSphere(int id, const Eigen::Vector3d& p_WO, const Eigen::Vector3d& v_W);
  void Remove(int id);
  const Field& field(int id) const;
  int size() const;  ///< number of live fields

  /// The commanded tool twist at tool pose X_WT (position = tool point).
  Twist6 CalcTwist(const Eigen::Isometry3d& X_WT) const;
  /// The raw sum of the fields (no barrier, no speed cap).
  Twist6 CalcFieldSum(const Eigen::Isometry3d& X_WT) const;
  /// min over spheres of |p − p_WO| − R_s [m] (+inf without spheres): < 0 means inside a safety radius.
  double CalcSafetyClearance(const Eigen::Vector3d& p_WT) const;
  /// min over spheres of |p − p_WO| − R [m]: distance from the tool point to the obstacle surfaces.
  double CalcObstacleClearance(const Eigen::Vector3d& p_WT) const;

 private:
  struct Slot {
    Field field;
    bool live = false;
  };
  VectorFieldOptions options_;
  std::vector<Slot> slots_;
};

}  // namespace oms::robot
