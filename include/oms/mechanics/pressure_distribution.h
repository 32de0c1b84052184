#pragma once

#include <vector>

#include <Eigen/Core>

#include "oms/geometry/polygon.h"

namespace oms::mechanics {

/// The normal force of the object–table contact as a set of weighted points r_i = (x_i, y_i) with forces w_i ≥ 0
/// [N], expressed in the object frame O [m]. Stored as a structure of arrays (xs, ys, forces: three contiguous
/// vectors of equal length) so that the per-point loop of the exact limit surface (eq. 4.2) vectorizes.
/// A continuous pressure p(r) [Pa] over a support region is represented by a midpoint grid, w_i = p(r_i)·ΔA.
/// Immutable once built; the factories validate their input.
class PressureDistribution {
 public:
  /// Uniform pressure over a support polygon (seed sec. 4.2.2, assumption 3): a midpoint grid of
  /// cells_per_axis × cells_per_axis cells over the polygon's bounding box, keeping the cells whose centre lies
  /// inside the polygon; each kept cell carries normal_force_N / (number kept). For a rectangle every cell is kept.
  /// @throws std::invalid_argument unless normal_force_N > 0 (finite) and cells_per_axis ≥ 1, or if no cell centre
  /// falls inside the polygon.
  static PressureDistribution Uniform(const geometry::Polygon& support_O, double normal_force_N,
                                      int cells_per_axis);

  /// Linear pressure p(x, y) = a + b x + c y on the same grid as Uniform, with (a, b, c) solved from the three
  /// discrete moment equations Σ p_i = f_n, Σ p_i x_i = f_n·x_cop, Σ p_i y_i = f_n·y_cop, so the discrete resultant
  /// is normal_force_N acting exactly at p_O_cop. Models a centre of mass that is not above the centroid (the
  /// seed assumes uniform pressure). Pressure cannot pull, so p_O_cop must lie in the kern (core) of the support:
  /// for an l1 × l2 rectangle |x_cop − x_c|/l1 + |y_cop − y_c|/l2 ≤ 1/6 in the continuum (docs/limit_surface.md).
  /// @throws std::invalid_argument for the cases of Uniform, a non-finite p_O_cop, or if the pressure would be
  /// negative at some grid point (centre of pressure outside the kern); the message names the point.
  static PressureDistribution Linear(const geometry::Polygon& support_O, const Eigen::Vector2d& p_O_cop,
                                     double normal_force_N, int cells_per_axis);

  /// A few discrete support points (legs, feet) p_O[i] [m] with normal forces forces_N[i] [N].
  /// @throws std::invalid_argument if the sizes differ or are zero, a coordinate or force is not finite, a force
  /// is negative, or the forces sum to zero.
  static PressureDistribution Points(const std::vector<Eigen::Vector2d>& points_O,
                                     const std::vector<double>& forces_N);

  /// Number of points.
  int size() const { return static_cast<int>(forces_.size()); }
  /// x coordinates of the points in O [m], contiguous.
  const std::vector<double>& xs() const { return xs_; }
  /// y coordinates of the points in O [m], contiguous.
  const std::vector<double>& ys() const { return ys_; }
  /// Normal forces of the points [N], contiguous, each ≥ 0.
  const std::vector<double>& forces() const { return forces_; }
  /// Point i as a vector [m]. @pre 0 ≤ i < size().
  Eigen::Vector2d point(int i) const { return {xs_[i], ys_[i]}; }

  /// Total normal force Σ w_i [N], > 0.
  double total_force() const { return total_force_; }
  /// Centre of pressure Σ w_i r_i / Σ w_i, in O [m].
  Eigen::Vector2d CenterOfPressure() const;

 private:
  PressureDistribution(std::vector<double> xs, std::vector<double> ys, std::vector<double> forces);

  std::vector<double> xs_;
  std::vector<double> ys_;
  std::vector<double> forces_;
  double total_force_ = 0.0;
};

}  // namespace oms::mechanics
