#pragma once

#include <cmath>

#include <Eigen/Core>

#include "oms/geometry/twist2.h"

namespace oms::geometry {

/// Wraps an angle [rad] to (−π, π].
double WrapAngle(double angle);

/// Planar rigid transform X_AB = (x, y, θ): the pose of frame B in frame A. Position [m] of B's origin in A and the
/// rotation angle [rad] of B's axes relative to A's, counter-clockwise about z.
/// Composition follows the monogram rule: X_AC = X_AB * X_BC; p_AQ = X_AB * p_BQ.
class Pose2 {
 public:
  Pose2() = default;
  Pose2(double x, double y, double theta);
  Pose2(const Eigen::Vector2d& p, double theta);

  double x() const { return p_.x(); }
  double y() const { return p_.y(); }
  double theta() const { return theta_; }
  const Eigen::Vector2d& translation() const { return p_; }
  /// Rotation matrix R_AB [2×2].
  Eigen::Matrix2d rotation() const;
  /// The triple (x, y, θ).
  Eigen::Vector3d vector() const { return {p_.x(), p_.y(), theta_}; }

  /// X_AC = X_AB * X_BC.
  Pose2 operator*(const Pose2& X_BC) const;
  /// p_AQ = X_AB * p_BQ.
  Eigen::Vector2d operator*(const Eigen::Vector2d& p_BQ) const;
  /// X_BA.
  Pose2 Inverse() const;
  /// The same orientation at a translated origin: X_AB' with p_AB' = p_AB + d_A.
  Pose2 Translated(const Eigen::Vector2d& d_A) const {
    Pose2 X = *this;
    X.p_ += d_A;
    return X;
  }
  /// p_BQ = X_AB⁻¹ * p_AQ, without forming the inverse.
  Eigen::Vector2d TransformToChild(const Eigen::Vector2d& p_AQ) const { return RotateToChild(p_AQ - p_); }
  /// Rotates a free vector from B to A (no translation): v_A = R_AB v_B.
  Eigen::Vector2d RotateToParent(const Eigen::Vector2d& v_B) const;
  /// Rotates a free vector from A to B: v_B = R_ABᵀ v_A.
  Eigen::Vector2d RotateToChild(const Eigen::Vector2d& v_A) const;
  /// Re-expresses a twist of B given in B as the same twist expressed in A (eq. 4.23): V_AB_A = R(θ) V_AB_B.
  Twist2 TwistToParent(const Twist2& V_AB_B) const;

  /// Moves the pose along a body twist held constant for dt seconds (exact SE(2) exponential):
  /// X_AB(t+dt) = X_AB(t) * exp(V_AB_B · dt). Exact for constant twists, unlike Euler's method.
  Pose2 Integrate(const Twist2& V_AB_B, double dt) const;

 private:
  Eigen::Vector2d p_ = Eigen::Vector2d::Zero();
  double theta_ = 0.0;
  // cos θ and sin θ, computed once: every frame change reuses them (the simulator changes frames each step)
  double cos_ = 1.0;
  double sin_ = 0.0;
};

}  // namespace oms::geometry
