#include "oms/mechanics/limit_surface_comparison.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace oms::mechanics {

LimitSurfaceDeviation CompareLimitSurfaces(const ExactLimitSurface& exact, const EllipsoidalLimitSurface& ellipse,
                                           int samples) {
  if (samples < 1) {
    throw std::invalid_argument("CompareLimitSurfaces: samples must be >= 1, got " + std::to_string(samples));
  }
  const double c = ellipse.c();
  const double golden_angle = std::numbers::pi * (3.0 - std::sqrt(5.0));
  std::vector<double> angles_deg(static_cast<std::size_t>(samples));
  for (int k = 0; k < samples; ++k) {
    // Fibonacci lattice: equal-area bands in the scaled third coordinate, golden-angle steps around it
    const double z = 1.0 - 2.0 * (k + 0.5) / samples;
    const double r = std::sqrt(std::max(0.0, 1.0 - z * z));
    const double phi = golden_angle * k;
    const Eigen::Vector3d u(r * std::cos(phi), r * std::sin(phi), z);

    // exact load for the twist, then the ellipse's twist for that load, both back in scaled coordinates
    const geometry::Wrench2 F_O = exact.CalcWrench(geometry::Twist2(u.x(), u.y(), u.z() / c));
    const geometry::Twist2 V_ellipse = ellipse.CalcTwistDirection(F_O);
    const Eigen::Vector3d u_ellipse(V_ellipse.v.x(), V_ellipse.v.y(), c * V_ellipse.w);

    // atan2 of |u × u'| and u · u' stays accurate for small angles
    angles_deg[static_cast<std::size_t>(k)] =
        std::atan2(u.cross(u_ellipse).norm(), u.dot(u_ellipse)) * 180.0 / std::numbers::pi;
  }

  LimitSurfaceDeviation result;
  result.samples = samples;
  double sum = 0.0;
  for (double a : angles_deg) sum += a;
  result.mean_deg = sum / samples;
  std::sort(angles_deg.begin(), angles_deg.end());
  const auto rank = static_cast<std::size_t>(std::ceil(0.95 * samples));
  result.p95_deg = angles_deg[std::max<std::size_t>(rank, 1) - 1];
  result.max_deg = angles_deg.back();
  return result;
}

}  // namespace oms::mechanics
