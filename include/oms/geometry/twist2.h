#pragma once

#include <Eigen/Core>

namespace oms::geometry {

/// Planar twist (vx, vy, ω): linear velocity [m/s] of a body's origin and its angular velocity [rad/s] about z.
/// The frame it is expressed in is part of the variable's name, e.g. V_WO_O (object O in world W, expressed
/// in O) or V_WO_W (the same twist expressed in W). Linear first, as every planar triple in oms.
struct Twist2 {
  Eigen::Vector2d v = Eigen::Vector2d::Zero();  ///< linear velocity [m/s]
  double w = 0.0;                                ///< angular velocity about z [rad/s]

  Twist2() = default;
  Twist2(double vx, double vy, double wz) : v(vx, vy), w(wz) {}
  Twist2(const Eigen::Vector2d& v_in, double wz) : v(v_in), w(wz) {}
  explicit Twist2(const Eigen::Vector3d& vw) : v(vw.x(), vw.y()), w(vw.z()) {}

  double vx() const { return v.x(); }
  double vy() const { return v.y(); }
  /// The triple (vx, vy, ω) as one vector.
  Eigen::Vector3d vector() const { return {v.x(), v.y(), w}; }
  /// Velocity [m/s] of the body point p (same frame as the twist, relative to the twist's origin):
  /// v_p = v + ω ẑ × p (eq. 4.18).
  Eigen::Vector2d VelocityAt(const Eigen::Vector2d& p) const { return {v.x() - w * p.y(), v.y() + w * p.x()}; }
};

}  // namespace oms::geometry
