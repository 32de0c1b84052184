#pragma once

#include <Eigen/Core>

namespace oms::mechanics {

/// How a point fingertip interacts with a face it touches (seed sec. 4.2.2, eq. 4.24–4.25).
/// The sliding sign is the direction the fingertip slips relative to the object along the face tangent
/// t = ẑ × n (n the inward normal, so t is n turned +90°): kSlidingPositive means v_slip·t > 0, and then the
/// friction the finger applies to the object lies on the force-cone edge F₊ = n + μ t.
enum class ContactMode {
  kSeparating,        ///< the finger does not press (v_F·n ≤ 0): no load, the object stays still
  kSticking,          ///< the finger velocity lies inside the motion cone: the contact point moves with it
  kSlidingPositive,   ///< the finger slips along +t; the load is on the force-cone edge F₊
  kSlidingNegative,   ///< the finger slips along −t; the load is on the force-cone edge F₋
};

/// Short name of a mode ("separating", "sticking", "sliding+", "sliding-").
const char* ToString(ContactMode mode);

/// A contact-point velocity split into the part the object follows and the finger's slip.
struct ConeProjection {
  ContactMode mode = ContactMode::kSeparating;
  Eigen::Vector2d v_C_O = Eigen::Vector2d::Zero();          ///< velocity of the object's material point at C [m/s]
  Eigen::Vector2d force_dir_C_O = Eigen::Vector2d::Zero();  ///< unit direction of the finger's force on the object
                                                            ///< (zero when separating)
};

/// Motion cone of a frictional point contact on a face (Mason; seed sec. 4.2.2 after eq. 4.23). The finger can push
/// with any force in the friction cone F = a F₋ + b F₊ (a, b ≥ 0), F± = n ± μ t; a linear, symmetric positive
/// definite map v_C = B F (eq. 4.16, up to a positive scale) turns it into the cone of contact-point velocities
/// spanned by v± = B F±. Everything is expressed in the object frame O.
///
/// Classification of a finger velocity v_F (see docs/planar_sliding.md, "Motion cone and slip rule"):
/// - v_F·n ≤ 0: separating.
/// - v_F beyond the edge v₊ (v₊·n > 0 and v₊ × v_F > 0): the finger slips along +t, v_C = λ v₊ with
///   λ = (v_F·n)/(v₊·n) so that v_C·n = v_F·n (eq. 4.28a); the slip v_F − v_C is along t (eq. 4.24).
/// - likewise beyond v₋ (v₋·n > 0 and v_F × v₋ > 0): slips along −t.
/// - otherwise it sticks: v_C = v_F.
/// An edge with v±·n ≤ 0 (possible for large μ at contacts far from the centre) cannot be slid along: that side of
/// the cone covers the whole half-plane there. Even for μ = ∞ the cone is the half-plane n·B⁻¹v ≥ 0, bounded by
/// B t rather than t: a pressing v_F beyond it would need a pulling force and still slips.
/// Fixed-size, allocation-free, immutable.
class MotionCone {
 public:
  /// @param B_O the symmetric positive definite map from contact force to contact-point velocity direction [2×2];
  ///        only its direction matters, so any positive multiple of eq. 4.16's B gives the same cone.
  /// @param n_C_O inward normal of the face at C (normalized here; need not be unit).
  /// @param mu_finger finger–object Coulomb friction coefficient, ≥ 0; +∞ is allowed (the cone is a half-plane).
  /// @throws std::invalid_argument if n_C_O is zero or not finite, mu_finger is negative or NaN, or B_O is not
  ///         finite, symmetric and positive definite.
  MotionCone(const Eigen::Matrix2d& B_O, const Eigen::Vector2d& n_C_O, double mu_finger);

  const Eigen::Vector2d& normal() const { return n_; }   ///< unit inward normal n
  const Eigen::Vector2d& tangent() const { return t_; }  ///< unit tangent t = ẑ × n
  double mu() const { return mu_; }                     ///< finger–object friction coefficient
  /// Unit force-cone edges F± ∝ n ± μ t (for μ = ∞: ±t).
  const Eigen::Vector2d& force_edge_plus() const { return F_plus_; }
  const Eigen::Vector2d& force_edge_minus() const { return F_minus_; }
  /// Velocity-cone edges v± = B F± (unnormalized).
  const Eigen::Vector2d& edge_plus() const { return v_plus_; }
  const Eigen::Vector2d& edge_minus() const { return v_minus_; }

  /// Whether v lies in the closed cone {a v₋ + b v₊ : a, b ≥ 0} (purely geometric; ignores v·n).
  bool Contains(const Eigen::Vector2d& v_O) const;
  /// Contact mode for a finger velocity, by the rule in the class comment.
  ContactMode Classify(const Eigen::Vector2d& v_F_O) const;
  /// The contact-point velocity the object follows and the finger's force direction (v_C = 0 when separating).
  ConeProjection Project(const Eigen::Vector2d& v_F_O) const;

 private:
  Eigen::Matrix2d B_inv_;  // maps a sticking contact velocity to its force direction
  Eigen::Vector2d n_, t_;
  double mu_;
  Eigen::Vector2d F_plus_, F_minus_;
  Eigen::Vector2d v_plus_, v_minus_;
};

}  // namespace oms::mechanics
