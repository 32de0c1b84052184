#pragma once

#include <Eigen/Core>

namespace oms::geometry {

/// Planar wrench (fx, fy, τ): force [N] in the plane and torque [N·m] about z, taken about the origin of the
/// frame it is expressed in (named in the variable, e.g. F_O for a wrench about the object origin O).
struct Wrench2 {
  Eigen::Vector2d f = Eigen::Vector2d::Zero();  ///< force [N]
  double tau = 0.0;                              ///< torque about z [N·m]

  Wrench2() = default;
  Wrench2(double fx, double fy, double tz) : f(fx, fy), tau(tz) {}
  Wrench2(const Eigen::Vector2d& f_in, double tz) : f(f_in), tau(tz) {}
  explicit Wrench2(const Eigen::Vector3d& ft) : f(ft.x(), ft.y()), tau(ft.z()) {}

  double fx() const { return f.x(); }
  double fy() const { return f.y(); }
  Eigen::Vector3d vector() const { return {f.x(), f.y(), tau}; }

  /// Wrench of a pure force f applied at point p (eq. 4.9–4.12): (f, p × f), p × f = px fy − py fx.
  static Wrench2 FromForceAt(const Eigen::Vector2d& p, const Eigen::Vector2d& force) {
    return {force, p.x() * force.y() - p.y() * force.x()};
  }
};

}  // namespace oms::geometry
