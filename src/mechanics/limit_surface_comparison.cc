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

namespace {

// the twist of O whose contact point at p moves with n + a t and which turns at ω = b
geometry::Twist2 TwistOfContactVelocity(const Eigen::Vector2d& p, const Eigen::Vector2d& n, const Eigen::Vector2d& t,
                                        double a, double b) {
  // v_C = v_O + ω ẑ × p, ẑ × p = (−p_y, p_x)
  const Eigen::Vector2d v_C = n + a * t;
  return geometry::Twist2(v_C - b * Eigen::Vector2d(-p.y(), p.x()), b);
}

}  // namespace

ContactTurning CompareTurningAtContact(const ExactLimitSurface& exact, const EllipsoidalLimitSurface& ellipse,
                                       const Eigen::Vector2d& p_OC, const Eigen::Vector2d& n_in_O,
                                       const Eigen::Vector2d& F_dir_O) {
  if (!p_OC.allFinite() || !n_in_O.allFinite() || !F_dir_O.allFinite() || !(n_in_O.norm() > 0.0)) {
    throw std::invalid_argument("CompareTurningAtContact: the contact, the normal and the force must be finite, the "
                                "normal non-zero");
  }
  const Eigen::Vector2d n = n_in_O.normalized();
  const Eigen::Vector2d t(-n.y(), n.x());
  if (!(F_dir_O.dot(n) > 0.0)) {
    throw std::invalid_argument("CompareTurningAtContact: the force must press on the face (F·n > 0)");
  }
  const Eigen::Vector2d F = F_dir_O.normalized();
  const geometry::Wrench2 W_target = geometry::Wrench2::FromForceAt(p_OC, F);
  ContactTurning out;
  // the ellipse: its twist for the load, as the contact velocity scaled to unit normal speed
  const geometry::Twist2 V_e = ellipse.CalcTwistDirection(W_target);
  const Eigen::Vector2d v_C_e = V_e.v + V_e.w * Eigen::Vector2d(-p_OC.y(), p_OC.x());
  if (!(v_C_e.dot(n) > 0.0)) {
    throw std::invalid_argument("CompareTurningAtContact: on the ellipse the contact does not advance along n");
  }
  out.lateral_ellipsoid = v_C_e.dot(t) / v_C_e.dot(n);
  out.turn_ellipsoid_per_m = V_e.w / v_C_e.dot(n);

  // the exact surface: residuals of (a, b), both dimensionless: the torque about C over m_max and the sine of the
  // angle from F to the load's force
  const double m_scale = exact.m_max();
  const auto residual = [&](double a, double b) {
    const geometry::Wrench2 W = exact.CalcWrench(TwistOfContactVelocity(p_OC, n, t, a, b));
    const double torque_C = W.tau - (p_OC.x() * W.fy() - p_OC.y() * W.fx());
    const double f = std::max(W.f.norm(), 1e-300);
    const double sine = (W.fx() * F.y() - W.fy() * F.x()) / f;
    // a load pointing against F is as wrong as can be
    return Eigen::Vector2d(torque_C / m_scale, W.f.dot(F) > 0.0 ? sine : 2.0);
  };
  double a = out.lateral_ellipsoid, b = out.turn_ellipsoid_per_m;
  const double length = std::max(p_OC.norm(), ellipse.c());  // the scale of 1/b
  Eigen::Vector2d e = residual(a, b);
  for (int it = 0; it < 60 && e.norm() > 1e-11; ++it) {
    out.iterations = it + 1;
    const double da = 1e-6 * (1.0 + std::abs(a)), db = 1e-6 * (1.0 / length + std::abs(b));
    Eigen::Matrix2d J;
    J.col(0) = (residual(a + da, b) - residual(a - da, b)) / (2.0 * da);
    J.col(1) = (residual(a, b + db) - residual(a, b - db)) / (2.0 * db);
    const double det = J.determinant();
    if (!(std::abs(det) > 1e-300)) break;
    const Eigen::Vector2d step = -J.inverse() * e;
    // halve the step until the residual falls
    double lambda = 1.0;
    bool improved = false;
    for (int k = 0; k < 30 && !improved; ++k, lambda *= 0.5) {
      const Eigen::Vector2d e_new = residual(a + lambda * step.x(), b + lambda * step.y());
      if (e_new.norm() < e.norm()) {
        a += lambda * step.x();
        b += lambda * step.y();
        e = e_new;
        improved = true;
      }
    }
    if (!improved) break;
  }
  out.converged = e.norm() <= 1e-9;
  out.lateral_exact = a;
  out.turn_exact_per_m = b;
  return out;
}

std::vector<FaceTurning> CompareTurningAtFaces(const ExactLimitSurface& exact, const EllipsoidalLimitSurface& ellipse,
                                               const geometry::Polygon& outline_O, double mu) {
  if (!(std::isfinite(mu) && mu > 0.0)) {
    throw std::invalid_argument("CompareTurningAtFaces: mu must be finite and > 0, got " + std::to_string(mu));
  }
  std::vector<FaceTurning> out(static_cast<std::size_t>(outline_O.size()));
  for (int e = 0; e < outline_O.size(); ++e) {
    FaceTurning& f = out[static_cast<std::size_t>(e)];
    const Eigen::Vector2d a = outline_O.vertex(e), b = outline_O.vertex(e + 1);
    const Eigen::Vector2d t_edge = (b - a).normalized();
    f.edge = e;
    f.n_in_O = Eigen::Vector2d(-t_edge.y(), t_edge.x());  // inward: the interior is on the left
    f.p_OC = a + t_edge * (-a).dot(t_edge);               // the foot of O on the face's line
    if (!(f.p_OC.norm() > 1e-9)) continue;
    const Eigen::Vector2d t(-f.n_in_O.y(), f.n_in_O.x());
    f.plus = CompareTurningAtContact(exact, ellipse, f.p_OC, f.n_in_O, f.n_in_O + mu * t);
    f.minus = CompareTurningAtContact(exact, ellipse, f.p_OC, f.n_in_O, f.n_in_O - mu * t);
  }
  return out;
}

std::vector<double> CalcConeEdgeFittedC2(const ExactLimitSurface& exact, const EllipsoidalLimitSurface& ellipse,
                                         const geometry::Polygon& outline_O, double mu) {
  std::vector<double> out;  // CompareTurningAtFaces checks μ
  out.reserve(static_cast<std::size_t>(outline_O.size()));
  const double c2_ellipse = ellipse.c() * ellipse.c();
  for (const FaceTurning& f : CompareTurningAtFaces(exact, ellipse, outline_O, mu)) {
    double sum = 0.0;
    int count = 0;
    for (const ContactTurning& turn : {f.plus, f.minus}) {
      if (turn.converged && std::abs(turn.turn_exact_per_m) > 1e-12) {
        sum += f.p_OC.norm() * mu / std::abs(turn.turn_exact_per_m);
        ++count;
      }
    }
    out.push_back(count > 0 ? sum / count : c2_ellipse);
  }
  return out;
}

}  // namespace oms::mechanics
