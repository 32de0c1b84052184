#include "oms/mechanics/exact_limit_surface.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include <Eigen/Core>

#include "internal/format.h"

namespace oms::mechanics {
namespace {

using internal::Str;

}  // namespace

ExactLimitSurface::ExactLimitSurface(PressureDistribution pressure, double mu)
    : pressure_(std::move(pressure)), mu_(mu) {
  if (!std::isfinite(mu) || mu <= 0.0) {
    throw std::invalid_argument("ExactLimitSurface: friction coefficient mu must be finite and > 0, got " + Str(mu));
  }
  // pure translation loads every point with μ w_i along v; pure rotation about O with μ w_i |r_i| of torque
  const auto& xs = pressure_.xs();
  const auto& ys = pressure_.ys();
  const auto& ws = pressure_.forces();
  double sum_wr = 0.0;
  for (std::size_t i = 0; i < ws.size(); ++i) sum_wr += ws[i] * std::hypot(xs[i], ys[i]);
  f_max_ = mu_ * pressure_.total_force();
  m_max_ = mu_ * sum_wr;
}

geometry::Wrench2 ExactLimitSurface::CalcWrench(const geometry::Twist2& V_O) const {
  const double vx = V_O.v.x();
  const double vy = V_O.v.y();
  const double w = V_O.w;
  if (!std::isfinite(vx) || !std::isfinite(vy) || !std::isfinite(w)) {
    throw std::invalid_argument("ExactLimitSurface::CalcWrench: twist must be finite, got (" + Str(vx) + ", " +
                                Str(vy) + ", " + Str(w) + ")");
  }
  if (vx == 0.0 && vy == 0.0 && w == 0.0) {
    throw std::invalid_argument("ExactLimitSurface::CalcWrench: twist must be non-zero, got (0, 0, 0)");
  }

  // normalize the twist so the per-point speeds are O(1) whatever the caller's scale (the load does not depend on
  // it); then each point's weight w_i/|v_i| never overflows
  const double scale = 1.0 / std::max({std::abs(vx), std::abs(vy), std::abs(w)});
  const double ux = vx * scale;
  const double uy = vy * scale;
  const double uw = w * scale;

  const double* xs = pressure_.xs().data();
  const double* ys = pressure_.ys().data();
  const double* ws = pressure_.forces().data();
  const std::size_t n = pressure_.forces().size();

  // sum the per-point unit-velocity loads in blocks of kLanes points held in fixed-size Eigen arrays: each lane is
  // its own accumulator (a SIMD register, no reassociation of one long sum needed) and Eigen's packet sqrt avoids
  // the errno-setting libm call that keeps GCC from vectorizing std::sqrt. A point at the centre of rotation has
  // v_i = 0; clamping |v_i|² to the smallest normal double gives it a finite weight times a zero velocity, i.e.
  // nothing, without a branch in the loop.
  constexpr int kLanes = 4;
  using Lanes = Eigen::Array<double, kLanes, 1>;
  constexpr double kTiny = std::numeric_limits<double>::min();
  Lanes acc_fx = Lanes::Zero();
  Lanes acc_fy = Lanes::Zero();
  Lanes acc_tau = Lanes::Zero();
  const std::size_t n_blocked = n - n % kLanes;
  for (std::size_t i = 0; i < n_blocked; i += kLanes) {
    const Lanes x = Eigen::Map<const Lanes>(xs + i);
    const Lanes y = Eigen::Map<const Lanes>(ys + i);
    const Lanes px = ux - uw * y;
    const Lanes py = uy + uw * x;
    const Lanes s = Eigen::Map<const Lanes>(ws + i) / (px.square() + py.square()).max(kTiny).sqrt();
    const Lanes fx = s * px;
    const Lanes fy = s * py;
    acc_fx += fx;
    acc_fy += fy;
    acc_tau += x * fy - y * fx;
  }
  double fx = acc_fx.sum();
  double fy = acc_fy.sum();
  double tau = acc_tau.sum();
  // the remainder, one point at a time
  for (std::size_t i = n_blocked; i < n; ++i) {
    const double px = ux - uw * ys[i];
    const double py = uy + uw * xs[i];
    const double s = ws[i] / std::sqrt(std::max(px * px + py * py, kTiny));
    fx += s * px;
    fy += s * py;
    tau += xs[i] * (s * py) - ys[i] * (s * px);
  }

  // the applied load is μ times the sum (minus the friction load of eq. 4.2)
  return {mu_ * fx, mu_ * fy, mu_ * tau};
}

}  // namespace oms::mechanics
