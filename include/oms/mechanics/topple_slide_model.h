#pragma once

#include <array>
#include <cstddef>
#include <initializer_list>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "oms/geometry/polygon.h"

namespace oms::mechanics {

/// What a rigid object resting on a horizontal table does at the instant a load is applied (seed sec. 4.5.1).
enum class StaticOutcome {
  kNone,            ///< static equilibrium holds: neither slides nor tips
  kSlide,           ///< the horizontal load exceeds static friction; the ZMP stays inside the support
  kTopple,          ///< the ZMP leaves the support hull; friction holds
  kSlideAndTopple,  ///< both at once
  kLiftOff,         ///< the load pulls up with at least the weight: no contact force remains
};

/// Algorithm 4.1's torque range of one support vertex v: the sector of horizontal torque directions about v that
/// the table can supply through upward normal forces at the other vertices (a unit upward force at u gives the torque
/// (u − v) × ẑ). Angles [rad] in the table plane of O, measured from +x counter-clockwise.
struct TorqueRange {
  double start_angle = 0.0;  ///< direction of the sector's first edge, in (−π, π]
  double width = 0.0;        ///< counter-clockwise opening, in (0, π): the interior angle of the hull at v
};

/// The instantaneous tipping axis.
/// One or two hull vertex indices, held without allocation (Predict stays allocation-free).
struct PivotVertices {
  std::array<int, 2> index{-1, -1};
  std::size_t count = 0;

  PivotVertices() = default;
  PivotVertices(std::initializer_list<int> ids) {
    for (int i : ids) {
      if (count < index.size()) index[count++] = i;
    }
  }
  std::size_t size() const { return count; }
  int operator[](std::size_t i) const { return index[i]; }
  const int* begin() const { return index.data(); }
  const int* end() const { return index.data() + count; }
};

struct RotationAxis {
  Eigen::Vector3d point_O = Eigen::Vector3d::Zero();      ///< a point on the axis, on the table plane [m]
  Eigen::Vector3d direction_O = Eigen::Vector3d::Zero();  ///< unit; a positive rotation (right-hand rule) tips
  PivotVertices pivot_vertices;  ///< indices into hull_O(): two for an edge (CCW order), one for a vertex
};

/// Result of ToppleSlideModel::Predict.
struct StaticPrediction {
  StaticOutcome outcome = StaticOutcome::kNone;
  double normal_force_N = 0.0;  ///< table normal reaction N = m g − f_z [N] (<= 0 for kLiftOff)
  /// Centre of pressure of the table reaction (zero-moment point) on the table plane z = 0, (x, y) [m]. For kLiftOff
  /// it is undefined and reported as the projection of the centre of mass.
  Eigen::Vector2d p_OZ = Eigen::Vector2d::Zero();
  double friction_required_N = 0.0;   ///< ‖f_xy‖: friction needed for force balance [N]
  double friction_available_N = 0.0;  ///< μ_s max(N, 0) [N]
  /// Signed distance of the ZMP from the support hull's boundary [m]: > 0 inside, < 0 outside.
  double zmp_margin_m = 0.0;
  std::optional<RotationAxis> axis;  ///< set when it topples
};

/// Toppling / sliding model of a rigid object on a horizontal table (seed sec. 4.2.1, 4.5.1, Algorithm 4.1): 3D
/// static equilibrium (eq. 4.4) under gravity, one applied force and the table reaction, with Coulomb's law (eq. 4.3)
/// at the table. Derivation: docs/topple_slide.md.
///
/// Frame O: origin at the centre of pressure on the table plane, z up (the table is z = 0). A force f_O applied at
/// p_OP and the weight give the table's normal reaction N = m g − f_z and, from the horizontal torque balance, its
/// centre of pressure (the zero-moment point, ZMP)
///   p_OZ,x = (m g c_x + p_z f_x − p_x f_z) / N,   p_OZ,y = (m g c_y + p_z f_y − p_y f_z) / N,   c = p_OCm.
/// The object slides when ‖f_xy‖ > μ_s N and tips when the ZMP leaves the convex hull of the support; the pivot is
/// the hull feature nearest the ZMP. Both tests use the relative tolerance kRelativeTolerance, so a load exactly at a
/// threshold is predicted as kNone (the threshold is the last load still in equilibrium).
class ToppleSlideModel {
 public:
  /// Relative tolerance of the threshold tests: slides when ‖f_xy‖ > μ_s N (1 + tol); tips when the ZMP is more than
  /// tol · (diagonal of the hull's bounding box) outside the hull.
  static constexpr double kRelativeTolerance = 1e-9;

  /// @param support_O   the object–table contact region in O [m]; any simple polygon (tipping uses its convex hull)
  /// @param p_OCm       centre of mass in O [m]; z = height above the table
  /// @param mass_kg     mass [kg]
  /// @param mu_static   static object–table friction coefficient
  /// @param gravity     gravitational acceleration [m/s²]
  /// @throws std::invalid_argument for non-finite values, mass <= 0, mu_static < 0, gravity <= 0, p_OCm.z < 0, or a
  /// centre of mass whose projection is outside the support hull (the object would tip under its own weight).
  ToppleSlideModel(geometry::Polygon support_O, const Eigen::Vector3d& p_OCm, double mass_kg, double mu_static,
                   double gravity = 9.81);

  const geometry::Polygon& support_O() const { return support_O_; }
  /// Convex hull of the support [m]; the vertices that torque_ranges() and RotationAxis::pivot_vertices index.
  const geometry::Polygon& hull_O() const { return hull_O_; }
  const Eigen::Vector3d& p_OCm() const { return p_OCm_; }
  double mass_kg() const { return mass_kg_; }
  double mu_static() const { return mu_static_; }
  double gravity() const { return gravity_; }
  double weight_N() const { return mass_kg_ * gravity_; }

  /// Algorithm 4.1: one torque range per hull vertex, precomputed in the constructor.
  const std::vector<TorqueRange>& torque_ranges() const { return torque_ranges_; }

  /// Horizontal torque [N·m] about hull vertex i of the applied force f_O [N] at p_OP [m] plus the weight (the
  /// "total applied torque" of sec. 4.5.1; the table reaction is not included). z component set to 0.
  Eigen::Vector3d CalcTorqueAboutVertex(int i, const Eigen::Vector3d& p_OP, const Eigen::Vector3d& f_O) const;

  /// Whether a horizontal torque T about hull vertex i lies strictly inside that vertex's lifting sector: the
  /// directions ω with ω · τ_u > 0 for every torque τ_u of the range, i.e. a rotation about an axis through v along
  /// ω lifts every other vertex. The lifting sector of a range (a, a + w) is (a + w − π/2, a + π/2); for a right
  /// angle (a box corner) it coincides with the range itself. Vertex i is the sole pivot exactly when the applied
  /// torque about it is in this sector (proof in docs/topple_slide.md).
  bool InLiftingSector(int i, const Eigen::Vector3d& torque_O) const;

  /// Instantaneous outcome for a force f_O [N] applied at p_OP [m] (any point of the object, in O).
  /// @throws std::invalid_argument for non-finite inputs.
  StaticPrediction Predict(const Eigen::Vector3d& p_OP, const Eigen::Vector3d& f_O) const;

  /// Magnitude [N] of a force along dir_O applied at p_OP at which tipping starts (the ZMP reaches the hull's
  /// boundary), ignoring sliding; +inf if no magnitude tips the object. For a horizontal force the ZMP moves along
  /// p_Cm,xy + (p_z / (m g)) f_xy and the threshold is m g d / p_z with d the distance from the COM projection to the
  /// boundary along dir (seed eq. 5.3 with d = l/2). @throws std::invalid_argument for a zero or non-finite dir.
  double CalcToppleForce(const Eigen::Vector3d& p_OP, const Eigen::Vector3d& dir_O) const;

  /// Magnitude [N] of a force along dir_O at which sliding starts: ‖f_xy‖ = μ_s N, i.e.
  /// F = μ_s m g / (‖dir_xy‖ + μ_s dir_z) for unit dir; +inf if that never happens (no horizontal component, or a
  /// push down inside the friction cone). @throws std::invalid_argument for a zero or non-finite dir.
  double CalcSlideForce(const Eigen::Vector3d& dir_O) const;

 private:
  geometry::Polygon support_O_;
  geometry::Polygon hull_O_;
  Eigen::Vector3d p_OCm_;
  double mass_kg_;
  double mu_static_;
  double gravity_;
  double hull_scale_;  // diagonal of the hull's bounding box [m]
  std::vector<TorqueRange> torque_ranges_;
};

}  // namespace oms::mechanics
