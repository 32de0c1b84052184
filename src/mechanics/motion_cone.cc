#include "oms/mechanics/motion_cone.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace oms::mechanics {
namespace {

// planar cross product a × b = ax by − ay bx
double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

}  // namespace

const char* ToString(ContactMode mode) {
  switch (mode) {
    case ContactMode::kSeparating: return "separating";
    case ContactMode::kSticking: return "sticking";
    case ContactMode::kSlidingPositive: return "sliding+";
    case ContactMode::kSlidingNegative: return "sliding-";
  }
  return "unknown";
}

namespace {

// the constructor's input errors, named; out of line (cold) so the checks cost a few compares per cone
[[gnu::cold, gnu::noinline]] void ThrowBadCone(const Eigen::Matrix2d& B_O, const Eigen::Vector2d& n_C_O, double n_norm,
                                               double mu_finger) {
  std::ostringstream msg;
  if (!std::isfinite(n_norm) || n_norm == 0.0) {
    msg << "MotionCone: n_C_O must be finite and nonzero, got (" << n_C_O.x() << ", " << n_C_O.y() << ")";
  } else if (!(mu_finger >= 0.0)) {
    msg << "MotionCone: mu_finger must be >= 0, got " << mu_finger;
  } else {
    msg << "MotionCone: B_O must be finite, symmetric and positive definite, got [" << B_O(0, 0) << ", "
        << B_O(0, 1) << "; " << B_O(1, 0) << ", " << B_O(1, 1) << "]";
  }
  throw std::invalid_argument(msg.str());
}

}  // namespace

MotionCone::MotionCone(const Eigen::Matrix2d& B_O, const Eigen::Vector2d& n_C_O, double mu_finger) {
  // validate the inputs (finite nonzero normal, μ ≥ 0, B symmetric positive definite)
  const double n_norm = n_C_O.norm();
  const double det = B_O(0, 0) * B_O(1, 1) - B_O(0, 1) * B_O(1, 0);
  const double scale = std::max(std::max(std::abs(B_O(0, 0)), std::abs(B_O(1, 1))),
                                std::max(std::abs(B_O(0, 1)), std::abs(B_O(1, 0))));
  if (!std::isfinite(n_norm) || n_norm == 0.0 || !(mu_finger >= 0.0) || !B_O.allFinite() || !(B_O(0, 0) > 0.0) ||
      !(det > 0.0) || std::abs(B_O(0, 1) - B_O(1, 0)) > 1e-12 * scale) {
    ThrowBadCone(B_O, n_C_O, n_norm, mu_finger);
  }

  // contact frame: inward normal n and tangent t = ẑ × n
  n_ = n_C_O / n_norm;
  t_ = Eigen::Vector2d(-n_.y(), n_.x());
  mu_ = mu_finger;

  // unit force edges F± = cosφ n ± sinφ t with tanφ = μ (μ = ∞ gives ±t)
  const bool infinite = std::isinf(mu_finger);
  const double c = infinite ? 0.0 : 1.0 / std::sqrt(1.0 + mu_finger * mu_finger);
  const double s = infinite ? 1.0 : mu_finger * c;
  F_plus_ = c * n_ + s * t_;
  F_minus_ = c * n_ - s * t_;

  // velocity edges through the compliance map, and its inverse for sticking force directions
  v_plus_ = B_O * F_plus_;
  v_minus_ = B_O * F_minus_;
  B_inv_ << B_O(1, 1) / det, -B_O(0, 1) / det, -B_O(1, 0) / det, B_O(0, 0) / det;
}

bool MotionCone::Contains(const Eigen::Vector2d& v_O) const {
  // v₊ is counter-clockwise from v₋ (B preserves orientation), by less than or exactly π
  return Cross(v_minus_, v_O) >= 0.0 && Cross(v_O, v_plus_) >= 0.0;
}

ContactMode MotionCone::Classify(const Eigen::Vector2d& v_F_O) const {
  // a finger that does not move into the face exerts no load
  if (!(v_F_O.dot(n_) > 0.0)) return ContactMode::kSeparating;
  // beyond an edge that itself points into the face: the finger slips past that edge
  if (v_plus_.dot(n_) > 0.0 && Cross(v_plus_, v_F_O) > 0.0) return ContactMode::kSlidingPositive;
  if (v_minus_.dot(n_) > 0.0 && Cross(v_F_O, v_minus_) > 0.0) return ContactMode::kSlidingNegative;
  return ContactMode::kSticking;
}

ConeProjection MotionCone::Project(const Eigen::Vector2d& v_F_O) const {
  ConeProjection out;
  out.mode = Classify(v_F_O);
  switch (out.mode) {
    case ContactMode::kSeparating:
      break;
    case ContactMode::kSticking:
      // the contact point moves with the finger; the load direction is B⁻¹ v_F
      out.v_C_O = v_F_O;
      out.force_dir_C_O = (B_inv_ * v_F_O).normalized();
      break;
    case ContactMode::kSlidingPositive:
    case ContactMode::kSlidingNegative: {
      // saturate on the edge, scaled so the normal components agree (eq. 4.24, 4.28a)
      const bool plus = out.mode == ContactMode::kSlidingPositive;
      const Eigen::Vector2d& v_edge = plus ? v_plus_ : v_minus_;
      out.v_C_O = (v_F_O.dot(n_) / v_edge.dot(n_)) * v_edge;
      out.force_dir_C_O = plus ? F_plus_ : F_minus_;
      break;
    }
  }
  return out;
}

}  // namespace oms::mechanics
