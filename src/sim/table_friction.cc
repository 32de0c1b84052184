#include "oms/sim/table_friction.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace oms::sim {
namespace {

// Coulomb's pair must be valid and the kinetic coefficient positive: a frictionless table has no quasi-static
// sliding (the exact truth's load would vanish)
void ValidateTableMu(const mechanics::FrictionCoefficients& mu, const std::string& what) {
  mechanics::ValidateFriction(mu, what);
  if (!(mu.mu_kinetic > 0.0)) {
    std::ostringstream os;
    os << what << ": mu_kinetic must be > 0 on the table, got mu_static=" << mu.mu_static
       << ", mu_kinetic=" << mu.mu_kinetic;
    throw std::invalid_argument(os.str());
  }
}

}  // namespace

TableFriction::TableFriction(mechanics::FrictionCoefficients default_mu) : TableFriction(default_mu, {}) {}

TableFriction::TableFriction(mechanics::FrictionCoefficients default_mu, std::vector<FrictionPatch> patches)
    : default_mu_(default_mu), patches_(std::move(patches)) {
  ValidateTableMu(default_mu_, "TableFriction: default_mu");
  for (std::size_t i = 0; i < patches_.size(); ++i) {
    ValidateTableMu(patches_[i].mu, "TableFriction: patches[" + std::to_string(i) + "]");
    // bounds widened by a hair so that Contains' boundary tolerance still decides points on the edge
    auto [lo, hi] = patches_[i].region_W.Bounds();
    const double pad = 1e-9 * std::max(1.0, (hi - lo).norm());
    bounds_.emplace_back(lo.array() - pad, hi.array() + pad);
  }
}

mechanics::FrictionCoefficients TableFriction::At(const Eigen::Vector2d& p_W) const {
  if (!p_W.allFinite()) {
    std::ostringstream os;
    os << "TableFriction::At: p_W must be finite, got (" << p_W.x() << ", " << p_W.y() << ")";
    throw std::invalid_argument(os.str());
  }
  // the last patch that holds the point wins; its bounding box rejects most points cheaply
  for (std::size_t k = patches_.size(); k-- > 0;) {
    const Eigen::Vector2d& lo = bounds_[k].first;
    const Eigen::Vector2d& hi = bounds_[k].second;
    if (p_W.x() < lo.x() || p_W.y() < lo.y() || p_W.x() > hi.x() || p_W.y() > hi.y()) continue;
    if (patches_[k].region_W.Contains(p_W)) return patches_[k].mu;
  }
  return default_mu_;
}

}  // namespace oms::sim
