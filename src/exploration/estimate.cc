#include "oms/exploration/estimate.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <utility>

#include "internal/format.h"
#include "oms/sim/random.h"

namespace oms::exploration {
namespace {
constexpr std::uint64_t kExplorationTruthStream = 0x6578706c6f7265ULL;  // "explore"
}  // namespace

Estimate Summarize(std::string parameter, std::string method, std::vector<double> samples) {
  Estimate e;
  e.parameter = std::move(parameter);
  e.method = std::move(method);
  for (double s : samples) {
    if (!std::isfinite(s)) throw std::invalid_argument(e.parameter + ": sample " + internal::Str(s) + " is not finite");
  }
  if (samples.empty()) {
    e.status = "no successful repetition";
    return e;
  }
  double mean = 0.0;
  for (double s : samples) mean += s;
  mean /= static_cast<double>(samples.size());
  double ss = 0.0;
  for (double s : samples) ss += (s - mean) * (s - mean);
  e.value = mean;
  e.std = samples.size() > 1 ? std::sqrt(ss / static_cast<double>(samples.size() - 1)) : 0.0;
  e.samples = std::move(samples);
  return e;
}

Estimate Unmeasurable(std::string parameter, std::string method, std::string why) {
  Estimate e;
  e.parameter = std::move(parameter);
  e.method = std::move(method);
  e.status = why.empty() ? std::string("not measurable") : std::move(why);
  return e;
}

models::BoxParams DrawExplorationTruth(const models::BoxParams& catalog, std::uint64_t seed, double spread,
                                       double offset_share) {
  if (!(spread >= 0.0 && spread < 1.0)) {
    throw std::invalid_argument("spread must be in [0, 1), got " + internal::Str(spread));
  }
  if (!(offset_share >= 0.0 && offset_share < 0.5)) {
    throw std::invalid_argument("offset_share must be in [0, 0.5), got " + internal::Str(offset_share));
  }
  models::BoxParams p = catalog;
  sim::Rng rng(seed, kExplorationTruthStream);
  const auto factor = [&] { return 1.0 + spread * (2.0 * rng.Uniform01() - 1.0); };
  p.mass_kg *= factor();
  p.mu_table.mu_static *= factor();
  p.mu_table.mu_kinetic *= factor();
  p.mu_finger.mu_static *= factor();
  p.mu_finger.mu_kinetic *= factor();
  p.mu_table.mu_kinetic = std::min(p.mu_table.mu_kinetic, p.mu_table.mu_static);
  p.mu_finger.mu_kinetic = std::min(p.mu_finger.mu_kinetic, p.mu_finger.mu_static);
  for (int i = 0; i < 2; ++i) {
    p.com_offset_m[i] = offset_share * 0.5 * p.dimensions_m[i] * (2.0 * rng.Uniform01() - 1.0);
  }
  p.Validate();
  return p;
}

}  // namespace oms::exploration
