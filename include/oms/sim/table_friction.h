#pragma once

#include <utility>
#include <vector>

#include <Eigen/Core>

#include "oms/geometry/polygon.h"
#include "oms/mechanics/coulomb_friction.h"

namespace oms::sim {

/// A region of the table with its own object–table friction: a polygon in the table frame W [m] and its
/// coefficients (dimensionless).
struct FrictionPatch {
  geometry::Polygon region_W;
  mechanics::FrictionCoefficients mu;
};

/// Object–table friction that varies over the table (an option of the `exact` truth the model does not know): a
/// default pair of coefficients plus patches, each a polygon in W with its own pair. Where patches overlap the
/// later one in the list wins; points on a patch's boundary belong to it (geometry::Polygon::Contains).
/// Immutable; At() allocates nothing (one crossing-number test per patch, last patch first).
class TableFriction {
 public:
  /// Uniform friction over the whole table.
  /// @throws std::invalid_argument unless 0 < mu_kinetic <= mu_static, both finite (the message names the field).
  explicit TableFriction(mechanics::FrictionCoefficients default_mu);
  /// Default coefficients plus patches (later patches win where they overlap).
  /// @throws std::invalid_argument as above, for the default and for every patch ("patches[2]: ...").
  TableFriction(mechanics::FrictionCoefficients default_mu, std::vector<FrictionPatch> patches);

  /// Coefficients at the table point p_W [m] (in W): the last patch containing it, else the default.
  /// @throws std::invalid_argument for a non-finite p_W.
  mechanics::FrictionCoefficients At(const Eigen::Vector2d& p_W) const;

  const mechanics::FrictionCoefficients& default_mu() const { return default_mu_; }
  const std::vector<FrictionPatch>& patches() const { return patches_; }
  /// True without patches: the friction is the same everywhere.
  bool is_uniform() const { return patches_.empty(); }

 private:
  mechanics::FrictionCoefficients default_mu_;
  std::vector<FrictionPatch> patches_;
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> bounds_;  // (min, max) corners of each patch [m]
};

}  // namespace oms::sim
