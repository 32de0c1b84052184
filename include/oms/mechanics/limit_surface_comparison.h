#pragma once

#include <vector>

#include "oms/geometry/polygon.h"
#include "oms/mechanics/ellipsoidal_limit_surface.h"
#include "oms/mechanics/exact_limit_surface.h"

namespace oms::mechanics {

/// How far the ellipsoidal approximation's twist direction is from the exact one, over sampled twist directions.
/// Angles in degrees, measured in the dimensionless twist coordinates (vx, vy, c·ω), c = m_max/f_max.
struct LimitSurfaceDeviation {
  int samples = 0;        ///< number of twist directions compared
  double mean_deg = 0.0;  ///< mean angle [deg]
  double p95_deg = 0.0;   ///< 95th percentile (nearest rank) [deg]
  double max_deg = 0.0;   ///< largest angle [deg]
};

/// Compares the ellipsoid to the exact limit surface (the accuracy requirement; docs/limit_surface.md).
/// For `samples` twist directions u_k spread over the unit sphere by a Fibonacci lattice in the scaled coordinates
/// u = (vx, vy, c·ω), c = ellipse.c(), it takes the exact load F_k = exact.CalcWrench(V_k), the ellipse's twist for
/// that load V'_k = ellipse.CalcTwistDirection(F_k) (eq. 4.7), and the angle between u_k and the scaled V'_k.
/// Zero means the ellipse predicts the motion the exact surface produces for that load.
/// @throws std::invalid_argument unless samples ≥ 1.
LimitSurfaceDeviation CompareLimitSurfaces(const ExactLimitSurface& exact, const EllipsoidalLimitSurface& ellipse,
                                           int samples);

/// How far the two surfaces turn an object pushed by a point finger at one contact (docs/limit_surface.md, "Turning
/// at a contact"): the finger at p_OC on a face with inward normal n pushes with a force along F (in O); the turn is
/// ω per metre the object's material point at the contact advances along n, ω / (v_C·n) [rad/m], CCW +.
/// For a sticking finger the force is inside the friction cone; at its edge F = n ± μ t (t = ẑ × n) this is the
/// largest turn that side of the cone allows at that contact.
struct ContactTurning {
  double turn_exact_per_m = 0.0;      ///< on the exact surface [rad/m]
  double turn_ellipsoid_per_m = 0.0;  ///< on the ellipse (closed form, eq. 4.7) [rad/m]
  /// the contact point's lateral speed per unit normal speed, (v_C·t)/(v_C·n), on the exact surface and on the ellipse
  double lateral_exact = 0.0, lateral_ellipsoid = 0.0;
  bool converged = false;  ///< the exact twist was found (Newton on the contact velocity from the ellipse's twist)
  int iterations = 0;
};

/// The exact twist is the one whose load (exact.CalcWrench) is a positive multiple of the pure force F at p_OC: two
/// equations (no torque about C, the force along F) in the contact velocity v_C = n + a t and ω, solved by damped
/// Newton with a central-difference Jacobian from the ellipse's answer. Allocation-free.
/// @throws std::invalid_argument for non-finite input, a zero normal, or a force that does not press (F·n ≤ 0).
ContactTurning CompareTurningAtContact(const ExactLimitSurface& exact, const EllipsoidalLimitSurface& ellipse,
                                       const Eigen::Vector2d& p_OC, const Eigen::Vector2d& n_in_O,
                                       const Eigen::Vector2d& F_dir_O);

/// The turn at both edges of the cone (F = n ± μ t) at one face's foot of O (the point of the face's line nearest O).
struct FaceTurning {
  int edge = -1;                                        ///< outline edge, vertex i to i + 1
  Eigen::Vector2d p_OC = Eigen::Vector2d::Zero();       ///< the foot of O [m]
  Eigen::Vector2d n_in_O = Eigen::Vector2d::Zero();     ///< inward unit normal
  ContactTurning plus, minus;                           ///< force on n + μ t, on n − μ t
};
/// CompareTurningAtContact at every face of the counter-clockwise outline; a face whose line passes through O gets
/// no solve (both turnings left unconverged).
/// @throws std::invalid_argument unless μ is finite and > 0.
std::vector<FaceTurning> CompareTurningAtFaces(const ExactLimitSurface& exact, const EllipsoidalLimitSurface& ellipse,
                                               const geometry::Polygon& outline_O, double mu);

/// Per edge of the counter-clockwise outline (edge i from vertex i to i + 1), the c² [m²] of the ellipsoid that turns
/// the object as fast as the exact surface does when a finger at the face's foot of O pushes on an edge of a friction
/// cone of coefficient μ: on the ellipsoid that turn is r μ / c² (CompareTurningAtContact), so c² = r μ / |turn|,
/// the mean over the cone's two edges (docs/limit_surface.md, "Turning at a contact"). A face whose foot is at O, whose
/// solve does not converge, or whose exact turn is zero keeps the ellipse's c².
/// @throws std::invalid_argument unless μ is finite and > 0.
std::vector<double> CalcConeEdgeFittedC2(const ExactLimitSurface& exact, const EllipsoidalLimitSurface& ellipse,
                                         const geometry::Polygon& outline_O, double mu);

}  // namespace oms::mechanics
