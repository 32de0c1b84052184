#pragma once

#include <Eigen/Core>

#include "oms/geometry/twist2.h"
#include "oms/mechanics/motion_cone.h"

namespace oms::mechanics {

class EllipsoidalLimitSurface;

/// Outcome of one quasi-static push of a point finger on a face of the object; all vectors in the object frame O.
struct PushResult {
  ContactMode mode = ContactMode::kSeparating;
  geometry::Twist2 V_WO_O;                                  ///< object twist about O, expressed in O [m/s, rad/s]
  Eigen::Vector2d v_C_O = Eigen::Vector2d::Zero();          ///< velocity of the object's material point at C [m/s]
  Eigen::Vector2d v_slip_O = Eigen::Vector2d::Zero();       ///< finger slip v_F − v_C, along the face (eq. 4.24)
                                                            ///< [m/s]; zero when separating
  Eigen::Vector2d force_dir_C_O = Eigen::Vector2d::Zero();  ///< unit direction of the finger's force on the
                                                            ///< object (zero when separating)
};

/// Kinematic planar sliding model of a part pushed by a point finger (seed sec. 4.2.2, eq. 4.9–4.25, 4.28), built
/// on the ellipsoidal limit surface H(F_O) = (fx² + fy²)/f_max² + τ²/m_max² = 1 (eq. 4.5) about the centre of
/// pressure O. The finger touches the part at p_OC = r = (rx, ry) on a face with inward unit normal n (pointing
/// into the part); it applies a pure force F_C_O (no torque, eq. 4.10). Derivations: docs/planar_sliding.md.
///
/// With c² = m_max²/f_max² and r⊥ = ẑ × r = (−ry, rx), the matrices of the seed have the closed forms
///   C = [I₂; r⊥ᵀ] (eq. 4.11),  D = Cᵀ = [I₂ r⊥] (eq. 4.19),  A = diag(2/f², 2/f², 2/m²) (eq. 4.8),
///   B = 2(c² I₂ + r⊥ r⊥ᵀ) = m² Cᵀ A C (eq. 4.16),
///   M = m² A C B⁻¹ = [I₂ − r⊥ r⊥ᵀ/(c² + |r|²); r⊥ᵀ/(c² + |r|²)] (eq. 4.22), and D M = I₂ exactly.
/// Immutable; every method is allocation-free and returns fixed-size values. Units: N, N·m, m, m/s, rad/s.
class PlanarSlidingModel {
 public:
  /// @param f_max_N largest friction force (pure translation) [N].
  /// @param m_max_Nm largest friction torque about O (pure rotation about O) [N·m].
  /// @throws std::invalid_argument unless both are finite and > 0.
  PlanarSlidingModel(double f_max_N, double m_max_Nm);
  /// The model of an ellipsoidal limit surface (uses only its f_max() and m_max()).
  explicit PlanarSlidingModel(const EllipsoidalLimitSurface& limit_surface);

  double f_max() const { return f_max_; }  ///< [N]
  double m_max() const { return m_max_; }  ///< [N·m]
  /// c = m_max/f_max [m], the characteristic length of the support.
  double c() const { return m_max_ / f_max_; }

  /// C(r) [3×2]: a force F_C at r gives the wrench F_O = C F_C about O (eq. 4.11).
  static Eigen::Matrix<double, 3, 2> CalcC(const Eigen::Vector2d& p_OC);
  /// D(r) = Cᵀ [2×3]: velocity of the material point at r, v_C = D V_O (eq. 4.18–4.19).
  static Eigen::Matrix<double, 2, 3> CalcD(const Eigen::Vector2d& p_OC);
  /// A = diag(2/f_max², 2/f_max², 2/m_max²) [3×3]: gradient ∇H = A F_O of the ellipsoid (eq. 4.7–4.8).
  Eigen::Matrix3d CalcA() const;
  /// B(r) = 2[[c² + ry², −rx ry], [−rx ry, c² + rx²]] [2×2, m²]: contact velocity direction n_C = B F_C
  /// (eq. 4.15–4.16); B = m² Cᵀ A C, symmetric positive definite.
  Eigen::Matrix2d CalcB(const Eigen::Vector2d& p_OC) const;
  /// M(r) [3×2]: object twist from the contact-point velocity, V_WO_O = M v_C_O (eq. 4.22, closed form above).
  Eigen::Matrix<double, 3, 2> CalcM(const Eigen::Vector2d& p_OC) const;

  /// The limit surface seen from the contact (eq. 4.14) normalized by m_max²:
  ///   G(F_C)/m² = [(c² + ry²) fx² + (c² + rx²) fy² − 2 rx ry fx fy]/m² = H(C F_C),
  /// < 1: the part does not move; = 1: it slides. This is the "is pushing" force threshold of sec. 4.5.2.
  double CalcContactLimitFunction(const Eigen::Vector2d& p_OC, const Eigen::Vector2d& F_C_O) const;

  /// Motion cone of the contact (edges v± = B F±, F± = n ± μ t; see MotionCone).
  /// @throws std::invalid_argument as MotionCone (zero or non-finite n, μ < 0 or NaN).
  MotionCone CalcMotionCone(const Eigen::Vector2d& p_OC, const Eigen::Vector2d& n_C_O, double mu_finger) const;

  /// Kinematic push: the finger moves with v_F_O (expressed in O). Sticking (v_F inside the motion cone):
  /// v_C = v_F, V = M v_F (eq. 4.22). Sliding: v_C on the nearer cone edge with v_C·n = v_F·n, slip v_F − v_C
  /// along the face (eq. 4.24), V = M v_C (eq. 4.25). v_F·n ≤ 0: kSeparating with zero twist.
  /// @throws std::invalid_argument for non-finite p_OC or v_F_O, or as CalcMotionCone.
  PushResult CalcPush(const Eigen::Vector2d& p_OC, const Eigen::Vector2d& n_C_O, const Eigen::Vector2d& v_F_O,
                      double mu_finger) const;

  /// Prediction from a measured finger force (eq. 4.28): n_C = B F_C, v_C = α n_C with α chosen so that
  /// v_C·n = v_F·n (eq. 4.28a–b), V = M v_C, v_slip = v_F − v_C. The mode is read from the slip:
  /// |v_slip·t| ≤ 1e-9 |v_F| is kSticking, otherwise its sign gives kSlidingPositive/Negative. kSeparating (zero
  /// twist) when F_C·n ≤ 0, v_F·n ≤ 0, or (B F_C)·n ≤ 0 (no positive α exists). The magnitude of F_C is not used;
  /// gate on CalcContactLimitFunction first to decide whether the finger is pushing at all.
  /// @throws std::invalid_argument for non-finite inputs or a zero normal.
  PushResult CalcPushFromForce(const Eigen::Vector2d& p_OC, const Eigen::Vector2d& n_C_O,
                               const Eigen::Vector2d& F_C_O, const Eigen::Vector2d& v_F_O) const;

 private:
  double f_max_;
  double m_max_;
  double c2_;  // c² = m_max²/f_max² [m²]
};

}  // namespace oms::mechanics
