#pragma once

#include "oms/mechanics/limit_surface.h"
#include "oms/mechanics/pressure_distribution.h"

namespace oms::mechanics {

/// The limit surface of a part sliding on a table under Coulomb friction, integrated over a discrete pressure
/// distribution (seed eq. 4.2, after Goyal, Ruina & Papadopoulos). For a sliding twist V_O = (vx, vy, ω) of the
/// part, expressed in and about O, support point r_i = (x_i, y_i) with normal force w_i moves with
///   v_i = (vx − ω y_i, vy + ω x_i)                                              (eq. 4.18)
/// and the table's friction on it is −μ w_i v̂_i. CalcWrench returns the load that must be APPLIED to the part to
/// keep it sliding quasi-statically, i.e. minus the friction load of eq. 4.2:
///   F_O = (Σ μ w_i v̂_ix,  Σ μ w_i v̂_iy,  Σ (x_i f_iy − y_i f_ix)),  f_i = μ w_i v̂_i.
/// Points with v_i = 0 (the centre of rotation itself) contribute nothing. Units: N, N·m, m/s, rad/s.
/// Immutable; CalcWrench allocates nothing.
class ExactLimitSurface final : public LimitSurface {
 public:
  /// @param pressure  normal force distribution of the support, in O
  /// @param mu        object–table (kinetic) friction coefficient
  /// @throws std::invalid_argument unless mu > 0 and finite.
  ExactLimitSurface(PressureDistribution pressure, double mu);

  /// Applied load F_O on the surface for the sliding twist V_O (eq. 4.2, sign as in the class comment).
  /// Depends only on the direction of V_O. One square root per support point.
  /// @throws std::invalid_argument for a zero or non-finite twist.
  geometry::Wrench2 CalcWrench(const geometry::Twist2& V_O) const override;

  /// f_max = μ Σ w_i, the load magnitude in pure translation [N].
  double f_max() const override { return f_max_; }
  /// m_max = μ Σ w_i |r_i|, the torque in pure rotation about O [N·m].
  double m_max() const override { return m_max_; }

  double mu() const { return mu_; }
  const PressureDistribution& pressure() const { return pressure_; }

 private:
  PressureDistribution pressure_;
  double mu_;
  double f_max_ = 0.0;
  double m_max_ = 0.0;
};

}  // namespace oms::mechanics
