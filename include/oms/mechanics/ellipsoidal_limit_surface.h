#pragma once

#include "oms/geometry/polygon.h"
#include "oms/mechanics/limit_surface.h"

namespace oms::mechanics {

class PressureDistribution;

/// Ellipsoidal approximation of the limit surface (seed eq. 4.5, after Howe & Cutkosky). A load F_O = (fx, fy, τ)
/// about O makes the part slide when
///   H(F_O) = (fx² + fy²)/f_max² + τ²/m_max² = 1,
/// and its twist is normal to the surface: V_O ∥ ∇H = A F_O, A = diag(2/f_max², 2/f_max², 2/m_max²) (eq. 4.7–4.8).
class EllipsoidalLimitSurface final : public LimitSurface {
 public:
  /// @throws std::invalid_argument unless f_max > 0 and m_max > 0 (both finite).
  EllipsoidalLimitSurface(double f_max, double m_max);

  /// Closed form for a uniformly loaded l1 × l2 rectangle centred at O (eq. 4.6, corrected: the seed prints μρ/l₂
  /// where the integral gives μρ/12, see docs/limit_surface.md): f_max = μ f_n,
  ///   m_max = μρ/12 · (l₂³ asinh(l₁/l₂) + l₁³ asinh(l₂/l₁) + 2 l₁ l₂ √(l₁² + l₂²)),  ρ = f_n/(l₁ l₂).
  /// @throws std::invalid_argument unless l1, l2, mu, normal_force_N > 0.
  static EllipsoidalLimitSurface ForRectangle(double l1_m, double l2_m, double mu, double normal_force_N);
  /// Uniform pressure over any simple polygon, f_max = μ f_n and m_max = μ ρ ∫∫|r − p_O| dA, ρ = f_n/area, about
  /// the point p_O (usually the centroid; any point works, inside or not). The integral is a signed triangle fan
  /// from p_O with each triangle's ∫R(θ)³/3 dθ in closed form, exact to rounding (docs/limit_surface.md).
  /// @throws std::invalid_argument unless mu, normal_force_N > 0 and p_O is finite.
  static EllipsoidalLimitSurface ForPolygon(const geometry::Polygon& support, const Eigen::Vector2d& p_O,
                                            double mu, double normal_force_N);
  /// f_max = μ Σ w_i and m_max = μ Σ w_i |r_i| summed over a discrete pressure distribution (about O, the origin
  /// of its coordinates). @throws std::invalid_argument unless mu > 0, or if all the force acts at O (m_max = 0).
  static EllipsoidalLimitSurface ForPressure(const PressureDistribution& pressure, double mu);

  double f_max() const override { return f_max_; }  ///< max friction force [N]
  double m_max() const override { return m_max_; }  ///< max friction torque [N·m]
  /// c = m_max/f_max [m], the characteristic length of the support.
  double c() const { return m_max_ / f_max_; }

  /// H(F_O) of eq. 4.5: < 1 inside (sticking), 1 on the surface (sliding).
  double Evaluate(const geometry::Wrench2& F_O) const;
  /// Twist direction for a load, the unnormalized gradient ∇H = A F_O (eq. 4.7).
  geometry::Twist2 CalcTwistDirection(const geometry::Wrench2& F_O) const;
  /// The load on the surface whose normal is V_O: F_O = (f² vx, f² vy, m² ω)/√(f²|v|² + m²ω²).
  geometry::Wrench2 CalcWrench(const geometry::Twist2& V_O) const override;

 private:
  double f_max_;
  double m_max_;
};

}  // namespace oms::mechanics
