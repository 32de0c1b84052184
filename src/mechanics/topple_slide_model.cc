#include "oms/mechanics/topple_slide_model.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

namespace oms::mechanics {
namespace {

constexpr double kPi = std::numbers::pi;

std::string Str(const Eigen::Vector3d& v) {
  std::ostringstream os;
  os << "(" << v.x() << ", " << v.y() << ", " << v.z() << ")";
  return os.str();
}

// counter-clockwise angle from a to b in [0, 2π)
double CcwAngle(double a, double b) {
  double d = std::fmod(b - a, 2.0 * kPi);
  if (d < 0.0) d += 2.0 * kPi;
  return d;
}

double Cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// checks the scalar parameters before any member is built
double CheckedMass(double mass_kg, double mu_static, double gravity, const Eigen::Vector3d& p_OCm) {
  if (!std::isfinite(mass_kg) || !(mass_kg > 0.0))
    throw std::invalid_argument("ToppleSlideModel: mass must be finite and > 0 kg, got " + std::to_string(mass_kg));
  if (!std::isfinite(mu_static) || mu_static < 0.0)
    throw std::invalid_argument("ToppleSlideModel: mu_static must be finite and >= 0, got " +
                                std::to_string(mu_static));
  if (!std::isfinite(gravity) || !(gravity > 0.0))
    throw std::invalid_argument("ToppleSlideModel: gravity must be finite and > 0 m/s^2, got " +
                                std::to_string(gravity));
  if (!p_OCm.allFinite() || p_OCm.z() < 0.0)
    throw std::invalid_argument("ToppleSlideModel: centre of mass must be finite with z >= 0, got " + Str(p_OCm));
  return mass_kg;
}

// Algorithm 4.1 for hull vertex i: the largest counter-clockwise angle below π between the torque directions
// (u − v) × ẑ of unit upward forces at the other vertices u; it spans the cone of all their non-negative sums
TorqueRange CalcTorqueRange(const geometry::Polygon& hull, int i) {
  const Eigen::Vector2d& v = hull.vertex(i);
  std::vector<double> angles;
  for (int j = 0; j < hull.size(); ++j) {
    if (j == i) continue;
    const Eigen::Vector2d d = hull.vertex(j) - v;
    angles.push_back(std::atan2(-d.x(), d.y()));  // (dx, dy, 0) × ẑ = (dy, −dx, 0)
  }
  TorqueRange best{angles[0], 0.0};
  for (double a : angles) {
    for (double b : angles) {
      const double w = CcwAngle(a, b);
      if (w < kPi && w > best.width) best = {a, w};
    }
  }
  return best;
}

}  // namespace

ToppleSlideModel::ToppleSlideModel(geometry::Polygon support_O, const Eigen::Vector3d& p_OCm, double mass_kg,
                                   double mu_static, double gravity)
    : support_O_(std::move(support_O)),
      hull_O_(geometry::Polygon::ConvexHull(support_O_.vertices())),
      p_OCm_(p_OCm),
      mass_kg_(CheckedMass(mass_kg, mu_static, gravity, p_OCm)),
      mu_static_(mu_static),
      gravity_(gravity) {
  const auto [lo, hi] = hull_O_.Bounds();
  hull_scale_ = (hi - lo).norm();
  if (!hull_O_.Contains(p_OCm_.head<2>()))
    throw std::invalid_argument("ToppleSlideModel: centre of mass " + Str(p_OCm_) +
                                " projects outside the support hull; the object cannot rest on it");
  // Algorithm 4.1, once per hull vertex
  for (int i = 0; i < hull_O_.size(); ++i) torque_ranges_.push_back(CalcTorqueRange(hull_O_, i));
}

Eigen::Vector3d ToppleSlideModel::CalcTorqueAboutVertex(int i, const Eigen::Vector3d& p_OP,
                                                        const Eigen::Vector3d& f_O) const {
  const Eigen::Vector3d p_OV(hull_O_.vertex(i).x(), hull_O_.vertex(i).y(), 0.0);
  // applied force plus the weight at the centre of mass, about v
  Eigen::Vector3d t = (p_OP - p_OV).cross(f_O) + (p_OCm_ - p_OV).cross(Eigen::Vector3d(0, 0, -weight_N()));
  t.z() = 0.0;
  return t;
}

bool ToppleSlideModel::InLiftingSector(int i, const Eigen::Vector3d& torque_O) const {
  const TorqueRange& r = torque_ranges_[((i % hull_O_.size()) + hull_O_.size()) % hull_O_.size()];
  if (!(torque_O.head<2>().norm() > 0.0)) return false;
  // the polar cone of the range (a, a + w): directions within π/2 of both edges, (a + w − π/2, a + π/2)
  const double lift_start = r.start_angle + r.width - 0.5 * kPi;
  const double lift_width = kPi - r.width;
  const double rel = CcwAngle(lift_start, std::atan2(torque_O.y(), torque_O.x()));
  return rel > 0.0 && rel < lift_width;
}

StaticPrediction ToppleSlideModel::Predict(const Eigen::Vector3d& p_OP, const Eigen::Vector3d& f_O) const {
  if (!p_OP.allFinite() || !f_O.allFinite())
    throw std::invalid_argument("Predict: point and force must be finite, got p_OP=" + Str(p_OP) +
                                ", f_O=" + Str(f_O));
  StaticPrediction out;
  const double mg = weight_N();
  const Eigen::Vector2d f_xy = f_O.head<2>();

  // force balance (eq. 4.4, vertical): the table pushes up with N = m g − f_z
  out.normal_force_N = mg - f_O.z();
  out.friction_required_N = f_xy.norm();
  out.friction_available_N = mu_static_ * std::max(out.normal_force_N, 0.0);
  if (out.normal_force_N <= kRelativeTolerance * mg) {
    out.outcome = StaticOutcome::kLiftOff;
    out.p_OZ = p_OCm_.head<2>();
    return out;
  }

  // torque balance (eq. 4.4, horizontal part) about O: applied + weight + N at the ZMP = 0; friction acts in the
  // table plane and has no horizontal torque about points of it
  const double N = out.normal_force_N;
  const double tau_x = p_OP.y() * f_O.z() - p_OP.z() * f_O.y() - mg * p_OCm_.y();
  const double tau_y = p_OP.z() * f_O.x() - p_OP.x() * f_O.z() + mg * p_OCm_.x();
  const Eigen::Vector2d z(tau_y / N, -tau_x / N);
  out.p_OZ = z;

  // Coulomb (eq. 4.3): slides when the needed friction exceeds μ_s N
  const bool slides = out.friction_required_N > out.friction_available_N * (1.0 + kRelativeTolerance);

  // nearest hull feature of the ZMP; the hull is convex and counter-clockwise
  double best_d = std::numeric_limits<double>::infinity();
  double best_s = 0.0;
  int best_edge = 0;
  double max_outside = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < hull_O_.size(); ++i) {
    const Eigen::Vector2d& a = hull_O_.vertex(i);
    const Eigen::Vector2d e = hull_O_.vertex(i + 1) - a;
    const double s = (z - a).dot(e) / e.squaredNorm();
    const double sc = std::clamp(s, 0.0, 1.0);
    const double d = (z - a - sc * e).norm();
    if (d < best_d) {
      best_d = d;
      best_s = s;
      best_edge = i;
    }
    max_outside = std::max(max_outside, -Cross2(e, z - a) / e.norm());  // > 0: right of (outside) this edge
  }
  const bool outside = max_outside > 0.0;
  out.zmp_margin_m = outside ? -best_d : best_d;
  const bool tips = outside && best_d > kRelativeTolerance * hull_scale_;

  if (tips) {
    RotationAxis axis;
    const Eigen::Vector2d& a = hull_O_.vertex(best_edge);
    const Eigen::Vector2d e = hull_O_.vertex(best_edge + 1) - a;
    if (best_s > 0.0 && best_s < 1.0) {
      // edge pivot: the axis runs along the edge; counter-clockwise order makes a positive rotation lift the
      // interior (which lies to the edge's left)
      const Eigen::Vector2d q = a + best_s * e;
      const Eigen::Vector2d u = e.normalized();
      axis.point_O = Eigen::Vector3d(q.x(), q.y(), 0.0);
      axis.direction_O = Eigen::Vector3d(u.x(), u.y(), 0.0);
      axis.pivot_vertices = {best_edge, (best_edge + 1) % hull_O_.size()};
    } else {
      // vertex pivot: the axis passes through the vertex along the total applied torque about it (sec. 4.5.1)
      const int v = best_s <= 0.0 ? best_edge : (best_edge + 1) % hull_O_.size();
      const Eigen::Vector2d& p = hull_O_.vertex(v);
      axis.point_O = Eigen::Vector3d(p.x(), p.y(), 0.0);
      axis.direction_O = CalcTorqueAboutVertex(v, p_OP, f_O).normalized();
      axis.pivot_vertices = {v};
    }
    out.axis = std::move(axis);
  }

  out.outcome = slides ? (tips ? StaticOutcome::kSlideAndTopple : StaticOutcome::kSlide)
                       : (tips ? StaticOutcome::kTopple : StaticOutcome::kNone);
  return out;
}

double ToppleSlideModel::CalcToppleForce(const Eigen::Vector3d& p_OP, const Eigen::Vector3d& dir_O) const {
  if (!p_OP.allFinite() || !dir_O.allFinite() || !(dir_O.norm() > 0.0))
    throw std::invalid_argument("CalcToppleForce: needs a finite point and a finite non-zero direction, got p_OP=" +
                                Str(p_OP) + ", dir_O=" + Str(dir_O));
  const Eigen::Vector3d d = dir_O.normalized();
  const double mg = weight_N();
  const Eigen::Vector2d c = p_OCm_.head<2>();
  // for F along d the ZMP is c + s·D with s = F / (m g − F d_z) and D = p_z d_xy − (p_xy − c) d_z
  const Eigen::Vector2d D = p_OP.z() * d.head<2>() - (p_OP.head<2>() - c) * d.z();
  if (!(D.norm() > 1e-15 * (1.0 + p_OP.norm()))) return std::numeric_limits<double>::infinity();
  // the ZMP leaves the hull where the ray from c along D exits it
  const auto hit = hull_O_.IntersectRay(c, D);
  if (!hit) return std::numeric_limits<double>::infinity();
  const double s = hit->t / D.norm();
  // invert s(F): F = s m g / (1 + s d_z); no solution when a downward push saturates s first
  const double den = 1.0 + s * d.z();
  if (!(den > 0.0)) return std::numeric_limits<double>::infinity();
  return s * mg / den;
}

double ToppleSlideModel::CalcSlideForce(const Eigen::Vector3d& dir_O) const {
  if (!dir_O.allFinite() || !(dir_O.norm() > 0.0))
    throw std::invalid_argument("CalcSlideForce: needs a finite non-zero direction, got " + Str(dir_O));
  const Eigen::Vector3d d = dir_O.normalized();
  // F ‖d_xy‖ = μ_s (m g − F d_z)
  const double h = d.head<2>().norm();
  const double den = h + mu_static_ * d.z();
  if (!(h > 1e-15) || !(den > 0.0)) return std::numeric_limits<double>::infinity();
  return mu_static_ * weight_N() / den;
}

}  // namespace oms::mechanics
