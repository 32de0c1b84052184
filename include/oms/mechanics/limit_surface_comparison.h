#pragma once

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

}  // namespace oms::mechanics
