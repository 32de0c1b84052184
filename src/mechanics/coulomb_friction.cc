#include "oms/mechanics/coulomb_friction.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace oms::mechanics {
namespace {

void ValidateNormalForce(double normal_force_N) {
  if (!std::isfinite(normal_force_N) || normal_force_N < 0.0)
    throw std::invalid_argument("normal force must be finite and >= 0 N, got " + std::to_string(normal_force_N));
}

}  // namespace

void ValidateFriction(const FrictionCoefficients& mu, std::string_view what) {
  auto fail = [&](const std::string& why) {
    std::ostringstream os;
    os << what << ": " << why << ", got mu_static=" << mu.mu_static << ", mu_kinetic=" << mu.mu_kinetic;
    throw std::invalid_argument(os.str());
  };
  if (!std::isfinite(mu.mu_static) || !std::isfinite(mu.mu_kinetic)) fail("friction coefficients must be finite");
  if (mu.mu_kinetic < 0.0) fail("mu_kinetic must be >= 0");
  if (mu.mu_static < mu.mu_kinetic) fail("mu_kinetic must be <= mu_static");
}

CoulombFriction::CoulombFriction(FrictionCoefficients mu) : mu_(mu) { ValidateFriction(mu_, "friction"); }

double CoulombFriction::MaxForce(double normal_force_N, bool sliding) const {
  ValidateNormalForce(normal_force_N);
  return (sliding ? mu_.mu_kinetic : mu_.mu_static) * normal_force_N;
}

FrictionForce CoulombFriction::CalcRestingFriction(const Eigen::Vector2d& f_t, double normal_force_N) const {
  ValidateNormalForce(normal_force_N);
  if (!f_t.allFinite()) throw std::invalid_argument("tangential force must be finite");
  // inside the static disc the support cancels the load exactly
  const double f = f_t.norm();
  if (f <= mu_.mu_static * normal_force_N) return {-f_t, false};
  // outside it the contact breaks loose and friction drops to the kinetic circle
  return {-(mu_.mu_kinetic * normal_force_N / f) * f_t, true};
}

FrictionForce CoulombFriction::CalcSlidingFriction(const Eigen::Vector2d& v_slip, double normal_force_N) const {
  ValidateNormalForce(normal_force_N);
  const double v = v_slip.norm();
  if (!v_slip.allFinite() || !(v > 0.0))
    throw std::invalid_argument("sliding velocity must be finite and non-zero, got (" + std::to_string(v_slip.x()) +
                                ", " + std::to_string(v_slip.y()) + ")");
  return {-(mu_.mu_kinetic * normal_force_N / v) * v_slip, true};
}

}  // namespace oms::mechanics
