#include "oms/mechanics/planar_sliding.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "oms/mechanics/ellipsoidal_limit_surface.h"

namespace oms::mechanics {
namespace {

// r⊥ = ẑ × r = (−ry, rx)
Eigen::Vector2d Perp(const Eigen::Vector2d& r) { return {-r.y(), r.x()}; }

[[gnu::cold, gnu::noinline]] void ThrowNotFinite(const Eigen::Vector2d& v, const char* what) {
  std::ostringstream msg;
  msg << "PlanarSlidingModel: " << what << " must be finite, got (" << v.x() << ", " << v.y() << ")";
  throw std::invalid_argument(msg.str());
}

inline void CheckFinite(const Eigen::Vector2d& v, const char* what) {
  if (!v.allFinite()) ThrowNotFinite(v, what);
}

Eigen::Vector2d UnitNormal(const Eigen::Vector2d& n_C_O) {
  const double norm = n_C_O.norm();
  if (!std::isfinite(norm) || norm == 0.0) {
    std::ostringstream msg;
    msg << "PlanarSlidingModel: n_C_O must be finite and nonzero, got (" << n_C_O.x() << ", " << n_C_O.y() << ")";
    throw std::invalid_argument(msg.str());
  }
  return n_C_O / norm;
}

}  // namespace

PlanarSlidingModel::PlanarSlidingModel(double f_max_N, double m_max_Nm) : f_max_(f_max_N), m_max_(m_max_Nm) {
  if (!(f_max_N > 0.0) || !std::isfinite(f_max_N)) {
    std::ostringstream msg;
    msg << "PlanarSlidingModel: f_max must be finite and > 0, got " << f_max_N;
    throw std::invalid_argument(msg.str());
  }
  if (!(m_max_Nm > 0.0) || !std::isfinite(m_max_Nm)) {
    std::ostringstream msg;
    msg << "PlanarSlidingModel: m_max must be finite and > 0, got " << m_max_Nm;
    throw std::invalid_argument(msg.str());
  }
  c2_ = (m_max_ / f_max_) * (m_max_ / f_max_);
}

PlanarSlidingModel::PlanarSlidingModel(const EllipsoidalLimitSurface& limit_surface)
    : PlanarSlidingModel(limit_surface.f_max(), limit_surface.m_max()) {}

Eigen::Matrix<double, 3, 2> PlanarSlidingModel::CalcC(const Eigen::Vector2d& p_OC) {
  Eigen::Matrix<double, 3, 2> C;
  C << 1.0, 0.0, 0.0, 1.0, -p_OC.y(), p_OC.x();
  return C;
}

Eigen::Matrix<double, 2, 3> PlanarSlidingModel::CalcD(const Eigen::Vector2d& p_OC) {
  Eigen::Matrix<double, 2, 3> D;
  D << 1.0, 0.0, -p_OC.y(), 0.0, 1.0, p_OC.x();
  return D;
}

Eigen::Matrix3d PlanarSlidingModel::CalcA() const {
  const double a_f = 2.0 / (f_max_ * f_max_), a_m = 2.0 / (m_max_ * m_max_);
  return Eigen::Vector3d(a_f, a_f, a_m).asDiagonal();
}

Eigen::Matrix2d PlanarSlidingModel::CalcB(const Eigen::Vector2d& p_OC) const {
  // B = 2(c² I + r⊥ r⊥ᵀ), eq. 4.16
  const double rx = p_OC.x(), ry = p_OC.y();
  Eigen::Matrix2d B;
  B << 2.0 * (c2_ + ry * ry), -2.0 * rx * ry, -2.0 * rx * ry, 2.0 * (c2_ + rx * rx);
  return B;
}

Eigen::Matrix<double, 3, 2> PlanarSlidingModel::CalcM(const Eigen::Vector2d& p_OC) const {
  // M = m² A C B⁻¹ in closed form (Sherman–Morrison on B): [I − r⊥r⊥ᵀ/k; r⊥ᵀ/k], k = c² + |r|²
  const Eigen::Vector2d q = Perp(p_OC);
  const double inv_k = 1.0 / (c2_ + p_OC.squaredNorm());
  Eigen::Matrix<double, 3, 2> M;
  M.topRows<2>() = Eigen::Matrix2d::Identity() - inv_k * q * q.transpose();
  M.row(2) = inv_k * q.transpose();
  return M;
}

double PlanarSlidingModel::CalcContactLimitFunction(const Eigen::Vector2d& p_OC,
                                                    const Eigen::Vector2d& F_C_O) const {
  // eq. 4.14 divided by m²: (c²|F|² + (r × F)²)/m²
  const double torque = p_OC.x() * F_C_O.y() - p_OC.y() * F_C_O.x();
  return (c2_ * F_C_O.squaredNorm() + torque * torque) / (m_max_ * m_max_);
}

MotionCone PlanarSlidingModel::CalcMotionCone(const Eigen::Vector2d& p_OC, const Eigen::Vector2d& n_C_O,
                                              double mu_finger) const {
  CheckFinite(p_OC, "p_OC");
  return MotionCone(CalcB(p_OC), n_C_O, mu_finger);
}

PushResult PlanarSlidingModel::CalcPush(const Eigen::Vector2d& p_OC, const Eigen::Vector2d& n_C_O,
                                        const Eigen::Vector2d& v_F_O, double mu_finger) const {
  CheckFinite(v_F_O, "v_F_O");
  // split the finger velocity at the motion cone, then move the object with the contact point
  const MotionCone cone = CalcMotionCone(p_OC, n_C_O, mu_finger);
  const ConeProjection projection = cone.Project(v_F_O);
  PushResult out;
  out.mode = projection.mode;
  if (out.mode == ContactMode::kSeparating) return out;
  out.v_C_O = projection.v_C_O;
  out.force_dir_C_O = projection.force_dir_C_O;
  out.v_slip_O = v_F_O - out.v_C_O;
  out.V_WO_O = geometry::Twist2(Eigen::Vector3d(CalcM(p_OC) * out.v_C_O));
  return out;
}

PushResult PlanarSlidingModel::CalcPushFromForce(const Eigen::Vector2d& p_OC, const Eigen::Vector2d& n_C_O,
                                                 const Eigen::Vector2d& F_C_O, const Eigen::Vector2d& v_F_O) const {
  CheckFinite(p_OC, "p_OC");
  CheckFinite(F_C_O, "F_C_O");
  CheckFinite(v_F_O, "v_F_O");
  const Eigen::Vector2d n = UnitNormal(n_C_O);
  PushResult out;
  // no compressive force, no pressing finger, or a velocity direction that leaves the finger: no push
  const double v_n = v_F_O.dot(n);
  if (!(F_C_O.dot(n) > 0.0) || !(v_n > 0.0)) return out;
  const Eigen::Vector2d n_C = CalcB(p_OC) * F_C_O;
  const double n_C_n = n_C.dot(n);
  if (!(n_C_n > 0.0)) return out;
  // scale the velocity direction so its normal component matches the finger's (eq. 4.28a–b)
  out.v_C_O = (v_n / n_C_n) * n_C;
  out.v_slip_O = v_F_O - out.v_C_O;
  out.force_dir_C_O = F_C_O.normalized();
  out.V_WO_O = geometry::Twist2(Eigen::Vector3d(CalcM(p_OC) * out.v_C_O));
  // the slip is along t = ẑ × n; its sign names the mode
  const double slip_t = out.v_slip_O.dot(Eigen::Vector2d(-n.y(), n.x()));
  const double tol = 1e-9 * v_F_O.norm();
  out.mode = slip_t > tol    ? ContactMode::kSlidingPositive
             : slip_t < -tol ? ContactMode::kSlidingNegative
                             : ContactMode::kSticking;
  return out;
}

}  // namespace oms::mechanics
