#include "oms/mechanics/contact_kinematics_solver.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace oms::mechanics {
namespace {

// the bracket's twist family: D V(s) = cos s · û, pure rotation about C at s = ±π/2
geometry::Twist2 TwistAt(double s, const Eigen::Vector2d& u_hat, const Eigen::Vector2d& r_perp, double k) {
  const double cs = std::cos(s), sn = std::sin(s);
  return {cs * u_hat - (sn * k) * r_perp, sn * k};
}

// torque about C of a load about O: τ_C = τ_O − r × f
double TorqueAboutC(const geometry::Wrench2& F_O, const Eigen::Vector2d& r) {
  return F_O.tau - (r.x() * F_O.fy() - r.y() * F_O.fx());
}

}  // namespace

StickingTwistResult SolveStickingTwist(const LimitSurface& limit_surface, const Eigen::Vector2d& p_OC,
                                       const Eigen::Vector2d& v_C_O, const ContactSolverOptions& options) {
  // validate the inputs
  if (!p_OC.allFinite() || !v_C_O.allFinite()) {
    std::ostringstream msg;
    msg << "SolveStickingTwist: p_OC and v_C_O must be finite, got p_OC = (" << p_OC.x() << ", " << p_OC.y()
        << "), v_C_O = (" << v_C_O.x() << ", " << v_C_O.y() << ")";
    throw std::invalid_argument(msg.str());
  }
  if (!(options.torque_tolerance >= 0.0) || !(options.angle_tolerance >= 0.0) || options.max_iterations < 1) {
    std::ostringstream msg;
    msg << "SolveStickingTwist: tolerances must be >= 0 and max_iterations >= 1, got torque_tolerance = "
        << options.torque_tolerance << ", angle_tolerance = " << options.angle_tolerance
        << ", max_iterations = " << options.max_iterations;
    throw std::invalid_argument(msg.str());
  }

  StickingTwistResult out;
  const double speed = v_C_O.norm();
  if (speed == 0.0) {
    out.status = ContactSolveStatus::kStationary;
    out.message = "contact velocity is zero: the object does not move";
    return out;
  }

  const Eigen::Vector2d u_hat = v_C_O / speed;
  const Eigen::Vector2d r_perp(-p_OC.y(), p_OC.x());
  const double k = limit_surface.f_max() / limit_surface.m_max();
  const double f_tol = options.torque_tolerance * limit_surface.m_max();
  auto residual = [&](double s) {
    return TorqueAboutC(limit_surface.CalcWrench(TwistAt(s, u_hat, r_perp, k)), p_OC);
  };

  // bracket: rotation about C each way, where the torque about C takes the sign of s
  double a = -0.5 * std::numbers::pi, b = 0.5 * std::numbers::pi;
  double fa = residual(a), fb = residual(b);
  int evaluations = 2;
  if ((fa > 0.0) == (fb > 0.0) || fa == 0.0 || fb == 0.0) {
    out.status = ContactSolveStatus::kNoBracket;
    out.message = "torque about the contact does not change sign between the two rotations about it";
    out.iterations = evaluations;
    return out;
  }

  // Brent's method (inverse quadratic interpolation, secant, bisection fallback) on [a, b]
  double c = a, fc = fa, d = b - a, e = d;
  bool converged = false;
  while (true) {
    if ((fb > 0.0) == (fc > 0.0)) {
      c = a;
      fc = fa;
      d = e = b - a;
    }
    if (std::abs(fc) < std::abs(fb)) {
      a = b;
      b = c;
      c = a;
      fa = fb;
      fb = fc;
      fc = fa;
    }
    const double tol = 2.0 * std::numeric_limits<double>::epsilon() * std::abs(b) + 0.5 * options.angle_tolerance;
    const double m = 0.5 * (c - b);
    if (std::abs(fb) <= f_tol || std::abs(m) <= tol || fb == 0.0) {
      converged = true;
      break;
    }
    if (evaluations - 2 >= options.max_iterations) break;
    if (std::abs(e) >= tol && std::abs(fa) > std::abs(fb)) {
      // interpolation step
      double p, q;
      const double s_ratio = fb / fa;
      if (a == c) {
        p = 2.0 * m * s_ratio;
        q = 1.0 - s_ratio;
      } else {
        const double q_ratio = fa / fc, r_ratio = fb / fc;
        p = s_ratio * (2.0 * m * q_ratio * (q_ratio - r_ratio) - (b - a) * (r_ratio - 1.0));
        q = (q_ratio - 1.0) * (r_ratio - 1.0) * (s_ratio - 1.0);
      }
      if (p > 0.0) q = -q;
      p = std::abs(p);
      if (2.0 * p < std::min(3.0 * m * q - std::abs(tol * q), std::abs(e * q))) {
        e = d;
        d = p / q;
      } else {
        d = m;
        e = m;
      }
    } else {
      // bisection step
      d = m;
      e = m;
    }
    a = b;
    fa = fb;
    b += std::abs(d) > tol ? d : (m > 0.0 ? tol : -tol);
    fb = residual(b);
    ++evaluations;
  }

  // scale the unit-bracket twist so the contact point moves at the finger's speed
  const double s_root = b;
  const double cs = std::cos(s_root);
  out.s = s_root;
  out.iterations = evaluations;
  const geometry::Twist2 V_unit = TwistAt(s_root, u_hat, r_perp, k);
  out.F_O = limit_surface.CalcWrench(V_unit);
  out.F_C_O = out.F_O.f;
  out.torque_about_C_Nm = TorqueAboutC(out.F_O, p_OC);
  out.V_WO_O = geometry::Twist2(V_unit.v * (speed / cs), V_unit.w * (speed / cs));
  if (converged && cs > 0.0) {
    out.status = ContactSolveStatus::kConverged;
    out.message = "converged";
  } else {
    out.status = ContactSolveStatus::kMaxIterations;
    out.message = cs > 0.0 ? "max_iterations reached before the torque tolerance"
                           : "root at pure rotation about the contact: contact velocity cannot be matched";
  }
  return out;
}

}  // namespace oms::mechanics
