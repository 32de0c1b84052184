#include "oms/mechanics/pressure_distribution.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include <Eigen/Dense>

#include "internal/format.h"

namespace oms::mechanics {
namespace {

using internal::Str;

std::string Str(const Eigen::Vector2d& p) { return "(" + Str(p.x()) + ", " + Str(p.y()) + ")"; }

void CheckGridArgs(double normal_force_N, int cells_per_axis) {
  if (!std::isfinite(normal_force_N) || normal_force_N <= 0.0) {
    throw std::invalid_argument("PressureDistribution: normal force must be finite and > 0, got " +
                                Str(normal_force_N));
  }
  if (cells_per_axis < 1) {
    throw std::invalid_argument("PressureDistribution: cells_per_axis must be >= 1, got " +
                                std::to_string(cells_per_axis));
  }
}

// midpoint grid over the bounding box; keeps the cell centres inside the polygon
std::pair<std::vector<double>, std::vector<double>> GridInside(const geometry::Polygon& support,
                                                                int cells_per_axis) {
  const auto [lo, hi] = support.Bounds();
  const double dx = (hi.x() - lo.x()) / cells_per_axis;
  const double dy = (hi.y() - lo.y()) / cells_per_axis;
  std::vector<double> xs;
  std::vector<double> ys;
  const auto n = static_cast<std::size_t>(cells_per_axis);
  xs.reserve(n * n);
  ys.reserve(n * n);
  for (int j = 0; j < cells_per_axis; ++j) {
    const double y = lo.y() + (j + 0.5) * dy;
    for (int i = 0; i < cells_per_axis; ++i) {
      const double x = lo.x() + (i + 0.5) * dx;
      if (support.Contains(Eigen::Vector2d(x, y))) {
        xs.push_back(x);
        ys.push_back(y);
      }
    }
  }
  if (xs.empty()) {
    throw std::invalid_argument("PressureDistribution: no cell centre of the " + std::to_string(cells_per_axis) +
                                "x" + std::to_string(cells_per_axis) +
                                " grid lies inside the support polygon; use more cells");
  }
  xs.shrink_to_fit();
  ys.shrink_to_fit();
  return {std::move(xs), std::move(ys)};
}

}  // namespace

PressureDistribution::PressureDistribution(std::vector<double> xs, std::vector<double> ys,
                                           std::vector<double> forces)
    : xs_(std::move(xs)), ys_(std::move(ys)), forces_(std::move(forces)) {
  // the factories guarantee equal sizes, finite values and non-negative forces; only the total is left, summed
  // with Neumaier's compensation so that a uniform grid of thousands of cells reports f_n to the last bit or two
  double compensation = 0.0;
  for (double w : forces_) {
    const double t = total_force_ + w;
    compensation += std::abs(total_force_) >= std::abs(w) ? (total_force_ - t) + w : (w - t) + total_force_;
    total_force_ = t;
  }
  total_force_ += compensation;
  if (!(total_force_ > 0.0)) {
    throw std::invalid_argument("PressureDistribution: forces must sum to > 0, got " + Str(total_force_));
  }
}

PressureDistribution PressureDistribution::Uniform(const geometry::Polygon& support_O, double normal_force_N,
                                                   int cells_per_axis) {
  CheckGridArgs(normal_force_N, cells_per_axis);
  auto [xs, ys] = GridInside(support_O, cells_per_axis);
  std::vector<double> forces(xs.size(), normal_force_N / static_cast<double>(xs.size()));
  return {std::move(xs), std::move(ys), std::move(forces)};
}

PressureDistribution PressureDistribution::Linear(const geometry::Polygon& support_O, const Eigen::Vector2d& p_O_cop,
                                                  double normal_force_N, int cells_per_axis) {
  CheckGridArgs(normal_force_N, cells_per_axis);
  if (!p_O_cop.allFinite()) {
    throw std::invalid_argument("PressureDistribution::Linear: centre of pressure must be finite, got " +
                                Str(p_O_cop));
  }
  auto [xs, ys] = GridInside(support_O, cells_per_axis);
  const std::size_t n = xs.size();

  // moments of the grid about its own mean point, for a well-conditioned 3×3 system
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < n; ++i) mean += Eigen::Vector2d(xs[i], ys[i]);
  mean /= static_cast<double>(n);
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Vector3d phi(1.0, xs[i] - mean.x(), ys[i] - mean.y());
    M += phi * phi.transpose();
  }

  // p_i = a + b x_i + c y_i: Σ p_i φ_i = f_n (1, x_cop, y_cop) in the shifted coordinates
  const Eigen::Vector3d rhs = normal_force_N * Eigen::Vector3d(1.0, p_O_cop.x() - mean.x(), p_O_cop.y() - mean.y());
  Eigen::FullPivLU<Eigen::Matrix3d> lu(M);
  if (lu.rank() < 3) {
    throw std::invalid_argument("PressureDistribution::Linear: the " + std::to_string(n) +
                                " grid points are collinear, a linear pressure is not determined; use more cells");
  }
  const Eigen::Vector3d abc = lu.solve(rhs);

  // pressure cannot pull: reject a centre of pressure outside the kern, clip rounding noise at the kern boundary
  const double mean_force = normal_force_N / static_cast<double>(n);
  std::vector<double> forces(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double p = abc[0] + abc[1] * (xs[i] - mean.x()) + abc[2] * (ys[i] - mean.y());
    if (p < -1e-9 * mean_force) {
      throw std::invalid_argument("PressureDistribution::Linear: centre of pressure " + Str(p_O_cop) +
                                  " lies outside the kern of the support: the linear pressure would be negative (" +
                                  Str(p) + " N per cell) at " + Str(Eigen::Vector2d(xs[i], ys[i])));
    }
    forces[i] = p > 0.0 ? p : 0.0;
  }
  return {std::move(xs), std::move(ys), std::move(forces)};
}

PressureDistribution PressureDistribution::Points(const std::vector<Eigen::Vector2d>& points_O,
                                                  const std::vector<double>& forces_N) {
  if (points_O.empty() || points_O.size() != forces_N.size()) {
    throw std::invalid_argument("PressureDistribution::Points: need as many forces as points (>= 1), got " +
                                std::to_string(points_O.size()) + " points and " + std::to_string(forces_N.size()) +
                                " forces");
  }
  std::vector<double> xs(points_O.size());
  std::vector<double> ys(points_O.size());
  for (std::size_t i = 0; i < points_O.size(); ++i) {
    if (!points_O[i].allFinite()) {
      throw std::invalid_argument("PressureDistribution::Points: point " + std::to_string(i) +
                                  " must be finite, got " + Str(points_O[i]));
    }
    if (!std::isfinite(forces_N[i]) || forces_N[i] < 0.0) {
      throw std::invalid_argument("PressureDistribution::Points: force " + std::to_string(i) +
                                  " must be finite and >= 0, got " + Str(forces_N[i]));
    }
    xs[i] = points_O[i].x();
    ys[i] = points_O[i].y();
  }
  return {std::move(xs), std::move(ys), forces_N};
}

Eigen::Vector2d PressureDistribution::CenterOfPressure() const {
  Eigen::Vector2d moment = Eigen::Vector2d::Zero();
  for (std::size_t i = 0; i < forces_.size(); ++i) moment += forces_[i] * Eigen::Vector2d(xs_[i], ys_[i]);
  return moment / total_force_;
}

}  // namespace oms::mechanics
