#pragma once

#include <string_view>

#include <Eigen/Core>

namespace oms::mechanics {

/// Static and kinetic Coulomb friction coefficients of one contact pair (seed sec. 4.1, fig. 4.4). Dimensionless.
struct FrictionCoefficients {
  double mu_static = 0.0;   ///< μ_s: bounds the friction force while the contact sticks
  double mu_kinetic = 0.0;  ///< μ_k: magnitude of the friction force while the contact slides
};

/// Checks a pair of coefficients.
/// @throws std::invalid_argument unless both are finite and 0 <= mu_kinetic <= mu_static; the message starts with
/// `what` (e.g. "mu_table") and carries the offending values.
void ValidateFriction(const FrictionCoefficients& mu, std::string_view what);

/// Planar friction force on a body at a contact, with the contact's state.
struct FrictionForce {
  Eigen::Vector2d force = Eigen::Vector2d::Zero();  ///< friction force on the body [N], in the contact plane
  bool sliding = false;                             ///< whether the contact slides (kinetic branch)
};

/// Coulomb's law with a static and a kinetic coefficient (seed eq. 4.1 / 4.3, fig. 4.3–4.4): the friction force lies
/// in the disc ‖F_f‖ ≤ μ_s N while the contact sticks (the larger circle of fig. 4.4) and on the circle
/// ‖F_f‖ = μ_k N, opposite to the sliding velocity, while it slides (the smaller circle). Vectors are expressed in
/// the contact plane's frame; forces in N, velocities in m/s.
class CoulombFriction {
 public:
  /// @throws std::invalid_argument as ValidateFriction(mu, "friction").
  explicit CoulombFriction(FrictionCoefficients mu);

  const FrictionCoefficients& coefficients() const { return mu_; }
  double mu_static() const { return mu_.mu_static; }
  double mu_kinetic() const { return mu_.mu_kinetic; }

  /// Largest friction force magnitude [N] for a normal force N [N]: μ_s N while sticking, μ_k N while sliding.
  /// @throws std::invalid_argument unless N is finite and >= 0.
  double MaxForce(double normal_force_N, bool sliding) const;

  /// Friction on a body at rest under an applied tangential force f_t [N]: F_f = −f_t (sticks) if ‖f_t‖ ≤ μ_s N;
  /// otherwise the contact breaks loose and F_f = −μ_k N f̂_t (slides). Exactly at ‖f_t‖ = μ_s N it sticks (the
  /// boundary of the static disc, the transition of fig. 4.3).
  /// @throws std::invalid_argument for a non-finite f_t or N, or N < 0.
  FrictionForce CalcRestingFriction(const Eigen::Vector2d& f_t, double normal_force_N) const;

  /// Friction on a sliding body: F_f = −μ_k N v̂ for a sliding velocity v [m/s] of the body relative to the support.
  /// @throws std::invalid_argument for v = 0, a non-finite v or N, or N < 0.
  FrictionForce CalcSlidingFriction(const Eigen::Vector2d& v_slip, double normal_force_N) const;

 private:
  FrictionCoefficients mu_;
};

}  // namespace oms::mechanics
