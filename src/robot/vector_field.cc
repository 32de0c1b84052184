#include "oms/robot/vector_field.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace oms::robot {
namespace {

[[noreturn]] void ThrowBad(const char* what, double value) {
  std::ostringstream msg;
  msg << "VectorField: " << what << ", got " << value;
  throw std::invalid_argument(msg.str());
}

void CheckPositive(const char* what, double value) {
  if (!(value > 0.0) || !std::isfinite(value)) ThrowBad(what, value);
}
void CheckNonNegative(const char* what, double value) {
  if (!(value >= 0.0) || !std::isfinite(value)) ThrowBad(what, value);
}
void CheckFinite(const char* what, const Eigen::Vector3d& v) {
  if (!v.allFinite()) ThrowBad(what, v.sum());
}
void CheckUnit(const char* what, const Eigen::Vector3d& v) {
  CheckFinite(what, v);
  if (std::abs(v.norm() - 1.0) > 1e-6) ThrowBad(what, v.norm());
}

// parameter checks, one per field type
void Validate(const Field& field) {
  std::visit(
      [](const auto& f) {
        using T = std::decay_t<decltype(f)>;
        if constexpr (std::is_same_v<T, PointAttractor>) {
          CheckFinite("point attractor goal must be finite", f.p_WG);
          CheckPositive("point attractor gain must be > 0", f.gain_per_s);
        } else if constexpr (std::is_same_v<T, PoseAttractor>) {
          CheckFinite("pose attractor goal must be finite", f.p_WG);
          if (!f.R_WG.allFinite() || (f.R_WG * f.R_WG.transpose() - Eigen::Matrix3d::Identity()).norm() > 1e-6) {
            ThrowBad("pose attractor R_WG must be a rotation, |R Rᵀ − I| =",
                     (f.R_WG * f.R_WG.transpose() - Eigen::Matrix3d::Identity()).norm());
          }
          CheckPositive("pose attractor gain must be > 0", f.gain_per_s);
          CheckPositive("pose attractor slow-down distance must be > 0", f.slow_down_m);
          CheckPositive("pose attractor max angular speed must be > 0", f.max_angular_speed);
        } else if constexpr (std::is_same_v<T, ConicalAttractor>) {
          CheckFinite("conical attractor tip must be finite", f.p_WC);
          CheckUnit("conical attractor axis must be a unit vector, |axis| =", f.axis_W);
          if (!(f.half_angle_rad > 0.0 && f.half_angle_rad < M_PI / 2)) {
            ThrowBad("conical attractor half angle must be in (0, π/2)", f.half_angle_rad);
          }
          CheckPositive("conical attractor gain must be > 0", f.gain_per_s);
          CheckNonNegative("conical attractor decay must be >= 0", f.decay_m);
        } else if constexpr (std::is_same_v<T, SphereRepeller>) {
          CheckFinite("sphere centre must be finite", f.p_WO);
          CheckFinite("sphere velocity must be finite", f.velocity_W);
          CheckPositive("sphere radius must be > 0", f.radius_m);
          CheckNonNegative("sphere safety margin must be >= 0", f.safety_margin_m);
          CheckNonNegative("sphere gain must be >= 0", f.gain_m_per_s);
          CheckPositive("sphere decay must be > 0", f.decay_m);
          CheckNonNegative("sphere influence must be >= 0", f.influence_m);
        } else if constexpr (std::is_same_v<T, PlaneRepeller>) {
          CheckFinite("plane point must be finite", f.p_WP);
          CheckUnit("plane normal must be a unit vector, |n| =", f.n_W);
          CheckNonNegative("plane safety distance must be >= 0", f.safety_m);
          CheckNonNegative("plane gain must be >= 0", f.gain_m_per_s);
          CheckPositive("plane decay must be > 0", f.decay_m);
        } else {
          CheckFinite("shadow origin must be finite", f.p_WO);
          CheckUnit("shadow direction must be a unit vector, |d| =", f.direction_W);
          CheckPositive("shadow radius must be > 0", f.radius_m);
          CheckNonNegative("shadow gain must be >= 0", f.gain_m_per_s);
          CheckPositive("shadow decay must be > 0", f.decay_m);
        }
      },
      field);
}

// rotation vector (axis·angle) of R, robust near 0 and π
Eigen::Vector3d RotationVector(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.axis() * aa.angle();
}

// one field's contribution to the twist at X_WT
Twist6 Contribution(const Field& field, const Eigen::Isometry3d& X_WT) {
  const Eigen::Vector3d p = X_WT.translation();
  Twist6 V = Twist6::Zero();
  std::visit(
      [&](const auto& f) {
        using T = std::decay_t<decltype(f)>;
        if constexpr (std::is_same_v<T, PointAttractor>) {
          // eq. A.1
          V.head<3>() = f.gain_per_s * (f.p_WG - p);
        } else if constexpr (std::is_same_v<T, PoseAttractor>) {
          // eq. A.2: the error clipped to d_max; the rotation scaled by the same factor
          const Eigen::Vector3d e = f.p_WG - p;
          const double e_norm = e.norm();
          const double scale = e_norm > f.slow_down_m ? f.slow_down_m / e_norm : 1.0;
          V.head<3>() = f.gain_per_s * scale * e;
          if (f.with_orientation) {
            Eigen::Vector3d w = f.gain_per_s * scale * RotationVector(f.R_WG * X_WT.linear().transpose());
            const double w_norm = w.norm();
            if (w_norm > f.max_angular_speed) w *= f.max_angular_speed / w_norm;
            V.tail<3>() = w;
          }
        } else if constexpr (std::is_same_v<T, ConicalAttractor>) {
          // radial pull onto the axis; axial pull once inside the funnel
          const Eigen::Vector3d r = p - f.p_WC;
          const double s = r.dot(f.axis_W);
          const Eigen::Vector3d rho = r - s * f.axis_W;
          double g = 1.0;
          if (s > 0.0) {
            g = std::clamp(1.0 - rho.norm() / (s * std::tan(f.half_angle_rad)), 0.0, 1.0);
          }
          const double decay = f.decay_m > 0.0 ? std::exp(-r.norm() / f.decay_m) : 1.0;
          V.head<3>() = -f.gain_per_s * decay * (rho + g * s * f.axis_W);
        } else if constexpr (std::is_same_v<T, SphereRepeller>) {
          const Eigen::Vector3d r = p - f.p_WO;
          const double r_norm = r.norm();
          const double d = r_norm - f.safety_radius_m();
          if (d < f.influence_m && r_norm > 1e-12) {
            V.head<3>() = f.gain_m_per_s * std::exp(-std::max(d, 0.0) / f.decay_m) * (r / r_norm);
          }
        } else if constexpr (std::is_same_v<T, PlaneRepeller>) {
          const double d = (p - f.p_WP).dot(f.n_W) - f.safety_m;
          V.head<3>() = f.gain_m_per_s * std::exp(-std::max(d, 0.0) / f.decay_m) * f.n_W;
        } else {
          // shadow: radially out of the half-cylinder behind the obstacle
          const Eigen::Vector3d r = p - f.p_WO;
          const double s = r.dot(f.direction_W);
          const Eigen::Vector3d rho = r - s * f.direction_W;
          const double rho_norm = rho.norm();
          if (s > 0.0 && rho_norm < f.radius_m && rho_norm > 1e-9) {
            V.head<3>() = f.gain_m_per_s * std::exp(-s / f.decay_m) * (1.0 - rho_norm / f.radius_m) * (rho / rho_norm);
          }
        }
      },
      field);
  return V;
}

// a unit vector ⟂ n, as close to +z as possible (go over a head-on obstacle), else +x
Eigen::Vector3d PerpendicularUp(const Eigen::Vector3d& n) {
  Eigen::Vector3d t = Eigen::Vector3d::UnitZ() - n.z() * n;
  if (t.norm() < 1e-6) t = Eigen::Vector3d::UnitX() - n.x() * n;
  return t.normalized();
}

}  // namespace

VectorField::VectorField(const VectorFieldOptions& options) : options_(options) {
  CheckPositive("barrier gain must be > 0", options.barrier_gain_per_s);
  CheckPositive("max speed must be > 0", options.max_speed_m_per_s);
  slots_.reserve(16);
}

int VectorField::Add(const Field& field) {
  Validate(field);
  slots_.push_back({field, true});
  return static_cast<int>(slots_.size()) - 1;
}

void VectorField::Replace(int id, const Field& field) {
  if (id < 0 || id >= static_cast<int>(slots_.size()) || !slots_[static_cast<size_t>(id)].live) {
    ThrowBad("no field with id", id);
  }
  Validate(field);
  slots_[static_cast<size_t>(id)].field = field;
}

void VectorField::MoveSphere(int id, const Eigen::Vector3d& p_WO, const Eigen::Vector3d& v_W) {
  const Field& f = field(id);
  if (!std::holds_alternative<SphereRepeller>(f)) ThrowBad("MoveSphere on a field that is not a sphere, id", id);
  SphereRepeller s = std::get<SphereRepeller>(f);
  s.p_WO = p_WO;
  s.velocity_W = v_W;
  Replace(id, s);
}

void VectorField::Remove(int id) {
  field(id);  // checks the id
  slots_[static_cast<size_t>(id)].live = false;
}

const Field& VectorField::field(int id) const {
  if (id < 0 || id >= static_cast<int>(slots_.size()) || !slots_[static_cast<size_t>(id)].live) {
    ThrowBad("no field with id", id);
  }
  return slots_[static_cast<size_t>(id)].field;
}

int VectorField::size() const {
  return static_cast<int>(std::count_if(slots_.begin(), slots_.end(), [](const Slot& s) { return s.live; }));
}

Twist6 VectorField::CalcFieldSum(const Eigen::Isometry3d& X_WT) const {
  Twist6 V = Twist6::Zero();
  for (const Slot& slot : slots_) {
    if (slot.live) V += Contribution(slot.field, X_WT);
  }
  return V;
}

Twist6 VectorField::CalcTwist(const Eigen::Isometry3d& X_WT) const {
  // the sum of the fields (eq. A.1, A.2 and the repellers)
  Twist6 V = CalcFieldSum(X_WT);
  Eigen::Vector3d v = V.head<3>();
  const Eigen::Vector3d p = X_WT.translation();
  const double k_b = options_.barrier_gain_per_s;

  // barrier: the approach speed toward each safety surface is at most k_b d; the removed part turns tangential
  for (const Slot& slot : slots_) {
    if (!slot.live) continue;
    if (const auto* s = std::get_if<SphereRepeller>(&slot.field)) {
      const Eigen::Vector3d r = p - s->p_WO;
      const double r_norm = r.norm();
      if (r_norm < 1e-12) continue;
      const Eigen::Vector3d n = r / r_norm;
      const double d = r_norm - s->safety_radius_m();
      const double v_n = (v - s->velocity_W).dot(n);
      const double bound = -k_b * d;  // inside (d < 0): leave at k_b |d|
      if (v_n < bound) {
        const double excess = bound - v_n;
        v += excess * n;
        const Eigen::Vector3d v_t = v - v.dot(n) * n;
        const Eigen::Vector3d t = v_t.norm() > 1e-6 ? Eigen::Vector3d(v_t.normalized()) : PerpendicularUp(n);
        v += excess * t;
      }
    } else if (const auto* pl = std::get_if<PlaneRepeller>(&slot.field)) {
      const double d = (p - pl->p_WP).dot(pl->n_W) - pl->safety_m;
      const double v_n = v.dot(pl->n_W);
      const double bound = -k_b * d;
      if (v_n < bound) v += (bound - v_n) * pl->n_W;
    }
  }

  // speed cap
  const double speed = v.norm();
  if (speed > options_.max_speed_m_per_s) v *= options_.max_speed_m_per_s / speed;
  V.head<3>() = v;
  return V;
}

double VectorField::CalcSafetyClearance(const Eigen::Vector3d& p_WT) const {
  double clearance = std::numeric_limits<double>::infinity();
  for (const Slot& slot : slots_) {
    if (const auto* s = std::get_if<SphereRepeller>(&slot.field); slot.live && s) {
      clearance = std::min(clearance, (p_WT - s->p_WO).norm() - s->safety_radius_m());
    }
  }
  return clearance;
}

double VectorField::CalcObstacleClearance(const Eigen::Vector3d& p_WT) const {
  double clearance = std::numeric_limits<double>::infinity();
  for (const Slot& slot : slots_) {
    if (const auto* s = std::get_if<SphereRepeller>(&slot.field); slot.live && s) {
      clearance = std::min(clearance, (p_WT - s->p_WO).norm() - s->radius_m);
    }
  }
  return clearance;
}

}  // namespace oms::robot
