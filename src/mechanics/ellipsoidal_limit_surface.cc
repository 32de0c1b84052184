#include "oms/mechanics/ellipsoidal_limit_surface.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <sstream>
#include <stdexcept>
#include <string>

#include "oms/mechanics/pressure_distribution.h"

#include "internal/format.h"

namespace oms::mechanics {
namespace {

using internal::Str;

void CheckPositive(const char* where, const char* name, double value) {
  if (!std::isfinite(value) || value <= 0.0) {
    throw std::invalid_argument(std::string(where) + ": " + name + " must be finite and > 0, got " + Str(value));
  }
}

// ∫∫|r| dA over the triangle (0, a, b), signed by its orientation (> 0 counter-clockwise). In polar coordinates
// about 0 the integral is ∫ R(θ)³/3 dθ, R(θ) the distance to the line through a and b. With h the distance of that
// line from 0 and s the signed position of the foot of R along a→b, R = h secψ, s = h tanψ, and
//   ∫ h³ sec³ψ / 3 dψ = h³/6 (secψ tanψ + asinh(tanψ)) = (h R s + h³ asinh(s/h)) / 6,
// evaluated between s_a and s_b (docs/limit_surface.md).
double SignedTriangleRadialMoment(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const double cross = a.x() * b.y() - a.y() * b.x();
  const Eigen::Vector2d ab = b - a;
  const double length = ab.norm();
  const double h = std::abs(cross) / length;
  if (h == 0.0) return 0.0;  // 0 lies on the edge's line: a degenerate triangle
  const Eigen::Vector2d e = ab / length;
  const double s_a = a.dot(e);
  const double s_b = b.dot(e);
  const double magnitude =
      (h * (b.norm() * s_b - a.norm() * s_a) + h * h * h * (std::asinh(s_b / h) - std::asinh(s_a / h))) / 6.0;
  return cross > 0.0 ? magnitude : -magnitude;
}

}  // namespace

EllipsoidalLimitSurface::EllipsoidalLimitSurface(double f_max, double m_max) : f_max_(f_max), m_max_(m_max) {
  CheckPositive("EllipsoidalLimitSurface", "f_max", f_max);
  CheckPositive("EllipsoidalLimitSurface", "m_max", m_max);
}

EllipsoidalLimitSurface EllipsoidalLimitSurface::ForRectangle(double l1_m, double l2_m, double mu,
                                                              double normal_force_N) {
  constexpr const char* kWhere = "EllipsoidalLimitSurface::ForRectangle";
  CheckPositive(kWhere, "l1", l1_m);
  CheckPositive(kWhere, "l2", l2_m);
  CheckPositive(kWhere, "mu", mu);
  CheckPositive(kWhere, "normal force", normal_force_N);
  // eq. 4.6 with the corrected prefactor μρ/12: ∫∫|r| dA over the rectangle centred at O
  const double l1 = l1_m;
  const double l2 = l2_m;
  const double rho = normal_force_N / (l1 * l2);
  const double integral =
      (l2 * l2 * l2 * std::asinh(l1 / l2) + l1 * l1 * l1 * std::asinh(l2 / l1) + 2.0 * l1 * l2 * std::hypot(l1, l2)) /
      12.0;
  return {mu * normal_force_N, mu * rho * integral};
}

EllipsoidalLimitSurface EllipsoidalLimitSurface::ForPolygon(const geometry::Polygon& support,
                                                            const Eigen::Vector2d& p_O, double mu,
                                                            double normal_force_N) {
  constexpr const char* kWhere = "EllipsoidalLimitSurface::ForPolygon";
  CheckPositive(kWhere, "mu", mu);
  CheckPositive(kWhere, "normal force", normal_force_N);
  if (!p_O.allFinite()) {
    throw std::invalid_argument(std::string(kWhere) + ": reference point must be finite, got (" + Str(p_O.x()) +
                                ", " + Str(p_O.y()) + ")");
  }
  // signed triangle fan from p_O over every edge: the signed triangles add up to the polygon's indicator for any
  // simple polygon (convex or not) and any p_O (inside, on the boundary or outside)
  const auto& vertices = support.vertices();
  const std::size_t n = vertices.size();
  double area = 0.0;
  double radial_moment = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector2d a = vertices[i] - p_O;
    const Eigen::Vector2d b = vertices[(i + 1) % n] - p_O;
    area += 0.5 * (a.x() * b.y() - a.y() * b.x());
    radial_moment += SignedTriangleRadialMoment(a, b);
  }
  area = std::abs(area);
  radial_moment = std::abs(radial_moment);
  if (!(area > 0.0)) {
    throw std::invalid_argument(std::string(kWhere) + ": support polygon must have a positive area, got " +
                                Str(area));
  }
  const double rho = normal_force_N / area;
  return {mu * normal_force_N, mu * rho * radial_moment};
}

EllipsoidalLimitSurface EllipsoidalLimitSurface::ForPressure(const PressureDistribution& pressure, double mu) {
  CheckPositive("EllipsoidalLimitSurface::ForPressure", "mu", mu);
  // pure translation: μ Σ w_i; pure rotation about O: μ Σ w_i |r_i|
  const auto& xs = pressure.xs();
  const auto& ys = pressure.ys();
  const auto& ws = pressure.forces();
  double sum_wr = 0.0;
  for (std::size_t i = 0; i < ws.size(); ++i) sum_wr += ws[i] * std::hypot(xs[i], ys[i]);
  if (!(sum_wr > 0.0)) {
    throw std::invalid_argument(
        "EllipsoidalLimitSurface::ForPressure: all the normal force acts at O, so m_max = 0; the ellipsoid needs "
        "m_max > 0");
  }
  return {mu * pressure.total_force(), mu * sum_wr};
}

double EllipsoidalLimitSurface::Evaluate(const geometry::Wrench2& F_O) const {
  const double f = F_O.f.norm() / f_max_;
  const double m = F_O.tau / m_max_;
  return f * f + m * m;
}

geometry::Twist2 EllipsoidalLimitSurface::CalcTwistDirection(const geometry::Wrench2& F_O) const {
  // ∇H = A F_O, A = diag(2/f_max², 2/f_max², 2/m_max²) (eq. 4.7–4.8)
  const double a_f = 2.0 / (f_max_ * f_max_);
  const double a_m = 2.0 / (m_max_ * m_max_);
  return {a_f * F_O.f.x(), a_f * F_O.f.y(), a_m * F_O.tau};
}

geometry::Wrench2 EllipsoidalLimitSurface::CalcWrench(const geometry::Twist2& V_O) const {
  if (!V_O.v.allFinite() || !std::isfinite(V_O.w)) {
    throw std::invalid_argument("EllipsoidalLimitSurface::CalcWrench: twist must be finite, got (" + Str(V_O.v.x()) +
                                ", " + Str(V_O.v.y()) + ", " + Str(V_O.w) + ")");
  }
  if (V_O.v.x() == 0.0 && V_O.v.y() == 0.0 && V_O.w == 0.0) {
    throw std::invalid_argument("EllipsoidalLimitSurface::CalcWrench: twist must be non-zero, got (0, 0, 0)");
  }
  // invert eq. 4.7 on the surface: F_O ∝ A⁻¹ V_O, scaled so H(F_O) = 1; in the scaled twist u = (f vx, f vy, m ω)
  // this reads F_O = (f u_x, f u_y, m u_ω)/|u|; u is first divided by its largest component so that |u|² neither
  // overflows nor underflows whatever the twist's magnitude
  Eigen::Vector3d u(f_max_ * V_O.v.x(), f_max_ * V_O.v.y(), m_max_ * V_O.w);
  u /= u.cwiseAbs().maxCoeff();
  u /= std::sqrt(u.squaredNorm());
  return {f_max_ * u.x(), f_max_ * u.y(), m_max_ * u.z()};
}

}  // namespace oms::mechanics
