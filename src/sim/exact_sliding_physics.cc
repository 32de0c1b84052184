#include "oms/sim/exact_sliding_physics.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include <Eigen/LU>

namespace oms::sim {
namespace {

using geometry::Twist2;
using mechanics::ContactMode;

constexpr double kHalfPi = 0.5 * std::numbers::pi;
constexpr double kPi = std::numbers::pi;

// |v_i|² is clamped here (twists are normalized to a largest component of 1 first): a point exactly at the centre of
// rotation then carries a finite weight times a zero velocity, i.e. nothing, in the load and in the Jacobian
constexpr double kTinySpeedSq = 1e-24;

std::string Vec(const Eigen::Vector2d& v) {
  std::ostringstream os;
  os.precision(12);
  os << "(" << v.x() << ", " << v.y() << ")";
  return os.str();
}

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// the bracket's twist family of the sticking solve (as mechanics::SolveStickingTwist): D Ṽ(s) = cos s · û, and
// s = ±π/2 is the pure rotation about C, where the torque about C has the sign of s
Eigen::Vector3d TwistAt(double s, const Eigen::Vector2d& u_hat, const Eigen::Vector2d& r_perp, double k) {
  const double cs = std::cos(s), sn = std::sin(s);
  const Eigen::Vector2d v = cs * u_hat - (sn * k) * r_perp;
  return {v.x(), v.y(), sn * k};
}

// the result of the sticking solve for one contact-velocity direction
struct StickOut {
  double s = 0.0;
  Eigen::Vector3d V_unit = Eigen::Vector3d::Zero();  // Ṽ(s), D Ṽ = cos s · û
  ExactLoad load;
  int evaluations = 0;
  bool converged = false;
};

// safeguarded Newton in s on the torque about C, τ_C(s) = c_Cᵀ W(Ṽ(s)), c_C = (r_y, −r_x, 1): τ_C is monotone in s
// (dτ_C/ds = k c_Cᵀ J c_C / cos s ≥ 0, J positive semi-definite), so every evaluation shrinks the bracket
// [−π/2, π/2] and a Newton step that leaves it is replaced by bisection
template <class LoadFn>
StickOut SolveStick(const LoadFn& load, const Eigen::Vector2d& r, const Eigen::Vector2d& u_hat, double k, double s0,
                    double torque_tol, int max_iterations) {
  const Eigen::Vector3d c_C(r.y(), -r.x(), 1.0);
  const Eigen::Vector2d r_perp(-r.y(), r.x());
  double lo = -kHalfPi, hi = kHalfPi;
  double s = std::clamp(s0, lo + 1e-9, hi - 1e-9);
  StickOut out;
  for (int it = 0; it < max_iterations; ++it) {
    out.s = s;
    out.V_unit = TwistAt(s, u_hat, r_perp, k);
    out.load = load(out.V_unit);
    ++out.evaluations;
    const double tau = c_C.dot(out.load.W_kinetic_O.vector());
    if (std::abs(tau) <= torque_tol) {
      out.converged = true;
      break;
    }
    (tau < 0.0 ? lo : hi) = s;
    if (hi - lo <= 4.0 * std::numeric_limits<double>::epsilon()) {
      out.converged = true;
      break;
    }
    // Newton step with the analytic derivative, bisection when it leaves the bracket
    const double cs = std::cos(s), sn = std::sin(s);
    const Eigen::Vector2d dv = -sn * u_hat - (cs * k) * r_perp;
    const Eigen::Vector3d dV(dv.x(), dv.y(), cs * k);
    const double dtau = c_C.dot(out.load.dW_dV * dV);
    double s_next = dtau > 0.0 ? s - tau / dtau : 0.5 * (lo + hi);
    if (!(s_next > lo && s_next < hi)) s_next = 0.5 * (lo + hi);
    s = s_next;
  }
  return out;
}

}  // namespace

ExactSlidingPhysics::ExactSlidingPhysics(mechanics::PressureDistribution pressure, TableFriction table,
                                         mechanics::FrictionCoefficients mu_finger, ExactSlidingPhysicsOptions options)
    : pressure_(std::move(pressure)), table_(std::move(table)), mu_finger_(mu_finger), options_(options) {
  mechanics::ValidateFriction(mu_finger_, "ExactSlidingPhysics: mu_finger");
  const auto bad_tol = [](double t) { return !std::isfinite(t) || t < 0.0; };
  if (bad_tol(options_.torque_tolerance) || bad_tol(options_.force_tolerance) ||
      options_.max_sticking_iterations < 1 || options_.max_sliding_iterations < 0 ||
      options_.max_fallback_iterations < 0) {
    std::ostringstream os;
    os << "ExactSlidingPhysics: options need finite tolerances >= 0, max_sticking_iterations >= 1 and the other "
          "limits >= 0, got torque_tolerance="
       << options_.torque_tolerance << ", force_tolerance=" << options_.force_tolerance
       << ", max_sticking_iterations=" << options_.max_sticking_iterations
       << ", max_sliding_iterations=" << options_.max_sliding_iterations
       << ", max_fallback_iterations=" << options_.max_fallback_iterations;
    throw std::invalid_argument(os.str());
  }
  // the bracket's length scale: f/m of the support's geometry, k = Σ w_i / Σ w_i |r_i|
  double sum_wr = 0.0;
  for (int i = 0; i < pressure_.size(); ++i) sum_wr += pressure_.forces()[i] * pressure_.point(i).norm();
  if (!(sum_wr > 0.0)) {
    throw std::invalid_argument("ExactSlidingPhysics: the support must not have all its force at O (sum w_i |r_i| = " +
                                std::to_string(sum_wr) + ")");
  }
  k_ = pressure_.total_force() / sum_wr;
  const auto n = static_cast<std::size_t>(pressure_.size());
  mu_k_.assign(n, 0.0);
  mu_s_.assign(n, 0.0);
  mkw_.assign(n, 0.0);
  msw_.assign(n, 0.0);
  RefreshFriction(geometry::Pose2());
}

void ExactSlidingPhysics::SetPose(const geometry::Pose2& X_WO) {
  if (!X_WO.vector().allFinite()) {
    throw std::invalid_argument("ExactSlidingPhysics::SetPose: pose must be finite, got (" + std::to_string(X_WO.x()) +
                                ", " + std::to_string(X_WO.y()) + ", " + std::to_string(X_WO.theta()) + ")");
  }
  RefreshFriction(X_WO);
}

void ExactSlidingPhysics::ResetWarmStart() {
  has_stick_guess_ = false;
  has_slide_guess_ = false;
  slide_mode_ = ContactMode::kSeparating;
  finger_slipping_ = false;
}

void ExactSlidingPhysics::RefreshFriction(const geometry::Pose2& X_WO) {
  // uniform tables are sampled once; patches are resampled whenever the pose changes
  if (friction_valid_ && (table_.is_uniform() || X_WO.vector() == last_pose_.vector())) return;
  const auto& xs = pressure_.xs();
  const auto& ys = pressure_.ys();
  const auto& ws = pressure_.forces();
  double f_k = 0.0, f_s = 0.0, m_k = 0.0;
  for (std::size_t i = 0; i < ws.size(); ++i) {
    const Eigen::Vector2d p_O(xs[i], ys[i]);
    const mechanics::FrictionCoefficients mu = table_.is_uniform() ? table_.default_mu() : table_.At(X_WO * p_O);
    mu_k_[i] = mu.mu_kinetic;
    mu_s_[i] = mu.mu_static;
    mkw_[i] = mu.mu_kinetic * ws[i];
    msw_[i] = mu.mu_static * ws[i];
    f_k += mkw_[i];
    f_s += msw_[i];
    m_k += mkw_[i] * p_O.norm();
  }
  f_kinetic_ = f_k;
  f_static_ = f_s;
  m_ref_ = m_k;
  last_pose_ = X_WO;
  friction_valid_ = true;
}

ExactLoad ExactSlidingPhysics::CalcLoad(const geometry::Twist2& V_O) const {
  const Eigen::Vector3d V = V_O.vector();
  if (!V.allFinite() || V.isZero(0.0)) {
    std::ostringstream os;
    os << "ExactSlidingPhysics::CalcLoad: twist must be finite and non-zero, got (" << V.x() << ", " << V.y() << ", "
       << V.z() << ")";
    throw std::invalid_argument(os.str());
  }
  // the load depends on the direction only; the Jacobian scales as 1/|V|
  const double scale = 1.0 / V.cwiseAbs().maxCoeff();
  ExactLoad out = Load(V.x() * scale, V.y() * scale, V.z() * scale);
  out.dW_dV *= scale;
  if (!table_.is_uniform()) out.W_static_O = StaticLoad(V.x() * scale, V.y() * scale, V.z() * scale);
  return out;
}

ExactLoad ExactSlidingPhysics::Load(double ux, double uy, double uw) const {
  const double* xs = pressure_.xs().data();
  const double* ys = pressure_.ys().data();
  const double* mk = mkw_.data();
  const std::size_t n = mkw_.size();

  // per point: v_i = (ux − ω y_i, uy + ω x_i), the kinetic and static loads μ w v̂_i, and the Jacobian term
  // μ w g gᵀ/|v|³ with g = (v_y, −v_x, −r·v) (the rank-one form of D_iᵀ(I − v̂v̂ᵀ)/|v| D_i); summed in blocks of
  // kLanes points, each lane its own accumulator, as in mechanics::ExactLimitSurface
  constexpr int kLanes = 4;
  using Lanes = Eigen::Array<double, kLanes, 1>;
  Lanes fx = Lanes::Zero(), fy = Lanes::Zero(), tz = Lanes::Zero();
  Lanes j00 = Lanes::Zero(), j01 = Lanes::Zero(), j02 = Lanes::Zero();
  Lanes j11 = Lanes::Zero(), j12 = Lanes::Zero(), j22 = Lanes::Zero();
  const std::size_t n_blocked = n - n % kLanes;
  for (std::size_t i = 0; i < n_blocked; i += kLanes) {
    const Lanes x = Eigen::Map<const Lanes>(xs + i);
    const Lanes y = Eigen::Map<const Lanes>(ys + i);
    const Lanes px = ux - uw * y;
    const Lanes py = uy + uw * x;
    const Lanes inv = (px.square() + py.square()).max(kTinySpeedSq).sqrt().inverse();
    const Lanes sk = Eigen::Map<const Lanes>(mk + i) * inv;
    const Lanes kx = sk * px, ky = sk * py;
    fx += kx;
    fy += ky;
    tz += x * ky - y * kx;
    const Lanes q = sk * inv.square();
    const Lanes g2 = -(x * px + y * py);
    const Lanes qg0 = q * py, qg1 = -(q * px);
    j00 += qg0 * py;
    j01 -= qg0 * px;
    j02 += qg0 * g2;
    j11 -= qg1 * px;
    j12 += qg1 * g2;
    j22 += q * g2.square();
  }
  // a = kinetic (fx, fy, τ), Jacobian (00, 01, 02, 11, 12, 22)
  double a[9] = {fx.sum(), fy.sum(), tz.sum(), j00.sum(), j01.sum(), j02.sum(), j11.sum(), j12.sum(), j22.sum()};
  // the remainder, one point at a time
  for (std::size_t i = n_blocked; i < n; ++i) {
    const double x = xs[i], y = ys[i];
    const double px = ux - uw * y, py = uy + uw * x;
    const double inv = 1.0 / std::sqrt(std::max(px * px + py * py, kTinySpeedSq));
    const double sk = mk[i] * inv;
    a[0] += sk * px;
    a[1] += sk * py;
    a[2] += x * (sk * py) - y * (sk * px);
    const double q = sk * inv * inv;
    const double g2 = -(x * px + y * py);
    a[3] += q * py * py;
    a[4] -= q * py * px;
    a[5] += q * py * g2;
    a[6] += q * px * px;
    a[7] -= q * px * g2;
    a[8] += q * g2 * g2;
  }
  ExactLoad out;
  out.W_kinetic_O = geometry::Wrench2(a[0], a[1], a[2]);
  out.dW_dV << a[3], a[4], a[5], a[4], a[6], a[7], a[5], a[7], a[8];
  // the static load: with uniform friction it is the kinetic one times μ_s/μ_k; otherwise the callers that need it
  // make one more pass (StaticLoad) at the final twist
  if (table_.is_uniform()) out.W_static_O = geometry::Wrench2((f_static_ / f_kinetic_) * out.W_kinetic_O.vector());
  return out;
}

geometry::Wrench2 ExactSlidingPhysics::StaticLoad(double ux, double uy, double uw) const {
  const double* xs = pressure_.xs().data();
  const double* ys = pressure_.ys().data();
  const double* ms = msw_.data();
  const std::size_t n = msw_.size();
  double fx = 0.0, fy = 0.0, tz = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double px = ux - uw * ys[i], py = uy + uw * xs[i];
    const double ss = ms[i] / std::sqrt(std::max(px * px + py * py, kTinySpeedSq));
    fx += ss * px;
    fy += ss * py;
    tz += xs[i] * (ss * py) - ys[i] * (ss * px);
  }
  return {fx, fy, tz};
}

ContactSolution ExactSlidingPhysics::Solve(const geometry::Pose2& X_WO, const Eigen::Vector2d& p_OC,
                                           const Eigen::Vector2d& n_C_O, const Eigen::Vector2d& v_F_O) {
  // validate the inputs
  if (!X_WO.vector().allFinite() || !p_OC.allFinite() || !n_C_O.allFinite() || !v_F_O.allFinite() ||
      n_C_O.isZero(0.0)) {
    std::ostringstream os;
    os << "ExactSlidingPhysics::Solve: inputs must be finite and n_C_O non-zero, got X_WO = (" << X_WO.x() << ", "
       << X_WO.y() << ", " << X_WO.theta() << "), p_OC = " << Vec(p_OC) << ", n_C_O = " << Vec(n_C_O)
       << ", v_F_O = " << Vec(v_F_O);
    throw std::invalid_argument(os.str());
  }
  RefreshFriction(X_WO);

  ContactSolution out;
  const Eigen::Vector2d n = n_C_O.normalized();
  const Eigen::Vector2d t(-n.y(), n.x());  // t = ẑ × n
  const double vn = v_F_O.dot(n);
  if (!(vn > 0.0)) {
    // the finger does not press: no load, the object stays still, the finger is free again
    finger_slipping_ = false;
    return out;
  }

  const auto load = [this](const Eigen::Vector3d& V) {
    const double scale = 1.0 / V.cwiseAbs().maxCoeff();
    ExactLoad L = Load(V.x() * scale, V.y() * scale, V.z() * scale);
    L.dW_dV *= scale;
    return L;
  };
  const Eigen::Matrix<double, 2, 3> D = (Eigen::Matrix<double, 2, 3>() << 1.0, 0.0, -p_OC.y(), 0.0, 1.0, p_OC.x())
                                            .finished();
  const double torque_tol = options_.torque_tolerance * m_ref_;
  const auto finish = [&](ContactMode mode, const Eigen::Vector3d& V, const ExactLoad& L) {
    out.mode = mode;
    out.V_WO_O = Twist2(V);
    out.F_C_O = L.W_kinetic_O.f;
    if (table_.is_uniform()) {
      out.F_static_C_O = L.W_static_O.f;
    } else {
      const double scale = 1.0 / V.cwiseAbs().maxCoeff();
      out.F_static_C_O = StaticLoad(V.x() * scale, V.y() * scale, V.z() * scale).f;
    }
    out.v_slip_O = v_F_O - D * V;
  };

  // sticking: the contact point moves with the finger and the load is a pure force at C
  const double speed = v_F_O.norm();
  const Eigen::Vector2d u_hat = v_F_O / speed;
  const StickOut stick = SolveStick(load, p_OC, u_hat, k_, has_stick_guess_ ? stick_s_ : 0.0, torque_tol,
                                    options_.max_sticking_iterations);
  out.iterations = stick.evaluations;
  stick_s_ = stick.s;
  has_stick_guess_ = true;
  const Eigen::Vector3d V_stick = stick.V_unit * (speed / std::cos(stick.s));

  // the finger stays stuck while the force is inside its cone: μ_s from rest, μ_k once it slips
  const Eigen::Vector2d F = stick.load.W_kinetic_O.f;
  const double mu_stick = finger_slipping_ ? mu_finger_.mu_kinetic : mu_finger_.mu_static;
  const double Ft = F.dot(t), Fn = F.dot(n);
  ContactMode mode = ContactMode::kSticking;
  if (Ft > mu_stick * Fn) mode = ContactMode::kSlidingPositive;
  else if (-Ft > mu_stick * Fn) mode = ContactMode::kSlidingNegative;
  if (mode == ContactMode::kSticking) {
    finish(mode, V_stick, stick.load);
    out.converged = stick.converged;
    finger_slipping_ = false;
    return out;
  }

  // sliding on the violated edge u = n ± μ_k t: W(V) = λ C u, n·D V = n·v_F
  const double sign = mode == ContactMode::kSlidingPositive ? 1.0 : -1.0;
  const Eigen::Vector2d u = n + (sign * mu_finger_.mu_kinetic) * t;
  const Eigen::Vector3d q(u.x(), u.y(), Cross(p_OC, u));  // C(p_OC) u
  const Eigen::RowVector3d nD = n.transpose() * D;
  const double sigma = f_kinetic_ / speed;  // puts the kinematic row in newtons
  const double force_tol = options_.force_tolerance * f_kinetic_;
  const auto slip_consistent = [&](const Eigen::Vector3d& V) {
    return sign * (v_F_O - D * V).dot(t) >= -1e-9 * speed;
  };

  // damped Newton on x = (V, λ), warm-started from the last sliding twist on this edge or from the sticking twist
  Eigen::Vector3d V = V_stick;
  if (has_slide_guess_ && slide_mode_ == mode) {
    const double nd = nD.dot(slide_V_);
    if (nd > 0.0) V = slide_V_ * (vn / nd);
  }
  ExactLoad L = load(V);
  ++out.iterations;
  double lambda = q.dot(L.W_kinetic_O.vector()) / q.squaredNorm();
  const auto residual = [&](const Eigen::Vector3d& Vx, double lam, const ExactLoad& Lx) {
    Eigen::Vector4d R;
    R.head<3>() = Lx.W_kinetic_O.vector() - lam * q;
    R(3) = sigma * (nD.dot(Vx) - vn);
    return R;
  };
  Eigen::Vector4d R = residual(V, lambda, L);
  bool newton_ok = false;
  for (int it = 0; it < options_.max_sliding_iterations; ++it) {
    if (R.norm() <= force_tol) {
      newton_ok = true;
      break;
    }
    Eigen::Matrix4d Jac = Eigen::Matrix4d::Zero();
    Jac.topLeftCorner<3, 3>() = L.dW_dV;
    Jac.block<3, 1>(0, 3) = -q;
    Jac.block<1, 3>(3, 0) = sigma * nD;
    const Eigen::Vector4d step = Jac.partialPivLu().solve(-R);
    if (!step.allFinite()) break;
    // backtracking line search on |R|
    bool accepted = false;
    double alpha = 1.0;
    for (int ls = 0; ls < 12; ++ls, alpha *= 0.5) {
      const Eigen::Vector3d V_try = V + alpha * step.head<3>();
      if (V_try.isZero(0.0)) continue;
      const ExactLoad L_try = load(V_try);
      ++out.iterations;
      const double lam_try = lambda + alpha * step(3);
      const Eigen::Vector4d R_try = residual(V_try, lam_try, L_try);
      if (R_try.norm() <= (1.0 - 1e-4 * alpha) * R.norm()) {
        V = V_try;
        L = L_try;
        lambda = lam_try;
        R = R_try;
        accepted = true;
        break;
      }
    }
    if (!accepted) break;
  }
  if (!newton_ok && R.norm() <= force_tol) newton_ok = true;
  if (newton_ok && lambda > 0.0 && slip_consistent(V)) {
    finish(mode, V, L);
    slide_mode_ = mode;
    slide_V_ = V;
    has_slide_guess_ = true;
    finger_slipping_ = true;
    return out;
  }

  // fallback: bracket the contact-velocity direction û(φ) = R(φ) û_F, solving the sticking torque for each; the
  // force F(φ) turns monotonically with φ, so g(φ) = u × F(φ) changes sign once on [−π, 0] (edge +) or [0, π] (−)
  const auto rotate = [&](double phi) {
    const double c = std::cos(phi), s = std::sin(phi);
    return Eigen::Vector2d(c * u_hat.x() - s * u_hat.y(), s * u_hat.x() + c * u_hat.y());
  };
  double s_guess = stick.s;
  const auto g_of = [&](double phi, StickOut* so) {
    *so = SolveStick(load, p_OC, rotate(phi), k_, s_guess, torque_tol, options_.max_sticking_iterations);
    out.iterations += so->evaluations;
    s_guess = so->s;
    return Cross(u, so->load.W_kinetic_O.f);
  };
  double lo = 0.0, hi = -sign * kPi;  // g(lo) from the sticking solution, g(hi) = −g(lo) by W(−V) = −W(V)
  double g_lo = Cross(u, F), g_hi = -g_lo;
  StickOut best = stick;
  double phi_best = 0.0;
  bool fallback_ok = false;
  int side = 0;
  for (int it = 0; it < options_.max_fallback_iterations; ++it) {
    // Illinois (modified regula falsi) keeps the bracket and converges superlinearly
    const double phi = (lo * g_hi - hi * g_lo) / (g_hi - g_lo);
    StickOut so;
    const double g = g_of(phi, &so);
    best = so;
    phi_best = phi;
    if (std::abs(g) <= force_tol || std::abs(hi - lo) <= 1e-14) {
      fallback_ok = so.converged;
      break;
    }
    if ((g > 0.0) == (g_lo > 0.0)) {
      lo = phi;
      g_lo = g;
      if (side == -1) g_hi *= 0.5;
      side = -1;
    } else {
      hi = phi;
      g_hi = g;
      if (side == 1) g_lo *= 0.5;
      side = 1;
    }
  }
  const Eigen::Vector2d u_best = rotate(phi_best);
  const double press = std::cos(best.s) * n.dot(u_best);
  if (fallback_ok && press > 0.0) {
    const Eigen::Vector3d V_fb = best.V_unit * (vn / press);
    const double lam_fb = q.dot(best.load.W_kinetic_O.vector()) / q.squaredNorm();
    if (lam_fb > 0.0 && slip_consistent(V_fb)) {
      finish(mode, V_fb, best.load);
      slide_mode_ = mode;
      slide_V_ = V_fb;
      has_slide_guess_ = true;
      finger_slipping_ = true;
      return out;
    }
  }

  // no sliding twist presses the face with the force on the cone edge: report no push, honestly unconverged
  out.mode = ContactMode::kSeparating;
  out.converged = false;
  finger_slipping_ = false;
  return out;
}

}  // namespace oms::sim
