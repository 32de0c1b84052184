#pragma once

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "oms/models/box_params.h"

namespace oms::exploration {

/// One parameter measured by an exploration procedure (seed sec. 4.4), summarized over its repetitions like the
/// thesis' tables 4.1 and 4.2: the mean of the samples and their sample standard deviation, in SI units. A
/// procedure that cannot work on an object (a flat box slides before it tilts) says why in `status` and gives no
/// number: value and std stay NaN and samples stays empty.
struct Estimate {
  std::string parameter;        ///< "mass_kg", "mu_table_static", "cop_offset_x_m", …
  std::string method;           ///< how it was measured ("tilt", "slide", "poke", …)
  std::vector<double> samples;  ///< one per successful repetition [SI]
  double value = std::numeric_limits<double>::quiet_NaN();  ///< mean of samples
  double std = std::numeric_limits<double>::quiet_NaN();    ///< sample std (n − 1); 0 for one sample
  std::string status;           ///< empty: measured; otherwise why there is no value

  bool ok() const { return status.empty(); }
};

/// The estimate of `samples`: mean and sample std. No samples → status "no successful repetition".
/// @throws std::invalid_argument if a sample is not finite.
Estimate Summarize(std::string parameter, std::string method, std::vector<double> samples);

/// An estimate that could not be made, with the reason.
Estimate Unmeasurable(std::string parameter, std::string method, std::string why);

/// The truth an exploration runs against in simulation, so nothing is read back from the catalog: the catalog
/// object with its mass and its four friction coefficients each scaled by an independent factor drawn uniformly
/// from [1 − spread, 1 + spread] (kept valid: μ_k ≤ μ_s), and a centre-of-mass offset in x and y drawn uniformly
/// within ±offset_share of the half-size of the base along that axis. Dimensions are kept (a robot sees them).
/// Seeded and deterministic. @throws std::invalid_argument unless 0 ≤ spread < 1 and 0 ≤ offset_share < 0.5.
models::BoxParams DrawExplorationTruth(const models::BoxParams& catalog, std::uint64_t seed, double spread = 0.3,
                                       double offset_share = 0.2);

}  // namespace oms::exploration
