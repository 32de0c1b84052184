#include "oms/geometry/pose2.h"

#include <numbers>

namespace oms::geometry {

double WrapAngle(double angle) {
  // most angles are already in range: skip the division
  if (angle > -std::numbers::pi && angle <= std::numbers::pi) return angle;
  double a = std::remainder(angle, 2.0 * std::numbers::pi);
  // remainder gives [−π, π]; map −π to π so the range is half-open
  if (a <= -std::numbers::pi) a += 2.0 * std::numbers::pi;
  return a;
}

Pose2::Pose2(double x, double y, double theta)
    : p_(x, y), theta_(WrapAngle(theta)), cos_(std::cos(theta_)), sin_(std::sin(theta_)) {}
Pose2::Pose2(const Eigen::Vector2d& p, double theta)
    : p_(p), theta_(WrapAngle(theta)), cos_(std::cos(theta_)), sin_(std::sin(theta_)) {}

Eigen::Matrix2d Pose2::rotation() const {
  const double c = cos_, s = sin_;
  Eigen::Matrix2d R;
  R << c, -s, s, c;
  return R;
}

Pose2 Pose2::operator*(const Pose2& X_BC) const { return {(*this) * X_BC.p_, theta_ + X_BC.theta_}; }

Eigen::Vector2d Pose2::operator*(const Eigen::Vector2d& p_BQ) const { return p_ + RotateToParent(p_BQ); }

Pose2 Pose2::Inverse() const { return {-RotateToChild(p_), -theta_}; }

Eigen::Vector2d Pose2::RotateToParent(const Eigen::Vector2d& v_B) const {
  const double c = cos_, s = sin_;
  return {c * v_B.x() - s * v_B.y(), s * v_B.x() + c * v_B.y()};
}

Eigen::Vector2d Pose2::RotateToChild(const Eigen::Vector2d& v_A) const {
  const double c = cos_, s = sin_;
  return {c * v_A.x() + s * v_A.y(), -s * v_A.x() + c * v_A.y()};
}

Twist2 Pose2::TwistToParent(const Twist2& V_AB_B) const { return {RotateToParent(V_AB_B.v), V_AB_B.w}; }

Pose2 Pose2::Integrate(const Twist2& V_AB_B, double dt) const {
  // exp of the se(2) element (v dt, ω dt): the displacement in B is V(φ) v dt with φ = ω dt,
  // V(φ) = [sinφ/φ, −(1−cosφ)/φ; (1−cosφ)/φ, sinφ/φ]. Below |φ| = 1e-3 (every simulator step: ω dt ~ 1e-4) the
  // series to φ⁵ is exact to double precision (next terms φ⁶/5040 < 2e-22) and costs no sin/cos; above, one
  // sincos of φ/2 gives sinφ = 2 sin(φ/2) cos(φ/2) and 1 − cosφ = 2 sin²(φ/2) without cancellation
  const double phi = V_AB_B.w * dt;
  double a, b, sin_phi, one_minus_cos;  // sinφ/φ, (1−cosφ)/φ, sinφ, 1−cosφ
  if (std::abs(phi) < 1e-3) {
    const double phi2 = phi * phi;
    a = 1.0 - phi2 / 6.0 * (1.0 - phi2 / 20.0);
    b = phi / 2.0 * (1.0 - phi2 / 12.0 * (1.0 - phi2 / 30.0));
    sin_phi = a * phi;
    one_minus_cos = b * phi;
  } else {
    const double s = std::sin(0.5 * phi), c = std::cos(0.5 * phi);
    sin_phi = 2.0 * s * c;
    one_minus_cos = 2.0 * s * s;
    a = sin_phi / phi;
    b = one_minus_cos / phi;
  }
  const Eigen::Vector2d d = V_AB_B.v * dt;
  const Eigen::Vector2d p_BBnext(a * d.x() - b * d.y(), b * d.x() + a * d.y());
  // the new rotation by angle addition (no further sin/cos), renormalized so |(cos, sin)| stays 1 to rounding
  Pose2 X;
  X.p_ = (*this) * p_BBnext;
  X.theta_ = WrapAngle(theta_ + phi);
  const double cos_phi = 1.0 - one_minus_cos;
  double c = cos_ * cos_phi - sin_ * sin_phi, sn = sin_ * cos_phi + cos_ * sin_phi;
  const double k = 0.5 * (3.0 - (c * c + sn * sn));
  X.cos_ = c * k;
  X.sin_ = sn * k;
  return X;
}

}  // namespace oms::geometry
