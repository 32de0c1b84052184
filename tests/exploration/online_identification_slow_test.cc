#include "oms/exploration/online_identification.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include <gtest/gtest.h>

#include "oms/exploration/estimate.h"
#include "oms/mechanics/ellipsoidal_limit_surface.h"
#include "oms/mechanics/pressure_distribution.h"
#include "oms/models/object_catalog.h"
#include "oms/sim/jsonl_log.h"
#include "oms/sim/log_reader.h"
#include "oms/sim/scenario.h"
#include "oms/sim/world.h"
#include "exploration/identification_pushes.h"
#include "test_util.h"

namespace oms::exploration {
namespace {

using namespace identification_pushes;  // PushScenario, RunAndRead, IceTea, Outline, Print



// the stds are consistent with the errors over independent noise draws: normalized errors z = (value − truth)/std
// of c, μ and the offsets over 8 seeded repetitions of the six-push set stay within 3.5 and their rms is near 1
TEST(OnlineIdentificationSlowTest, StdsAreConsistentOverSeeds) {
  models::BoxParams object = IceTea();
  object.mu_finger = {0.35, 0.35};
  const double c_true = models::BoxModel(object).sliding().c();
  double sum_z2 = 0.0;
  int n = 0;
  double worst_c = 0.0;
  for (std::uint64_t rep = 0; rep < 8; ++rep) {
    const IdentificationResult r =
        Identify(Pushes(sim::TruthKind::kEllipsoid, object, Eigen::Vector2d::Zero(), {}, 100 + 10 * rep));
    Print("rep", r);
    ASSERT_TRUE(r.converged) << r.message;
    const double z[] = {(r.c.value - c_true) / r.c.std, (r.mu_finger.value - 0.35) / r.mu_finger.std,
                        r.offset_x.value / r.offset_x.std, r.offset_y.value / r.offset_y.std};
    for (double zi : z) {
      EXPECT_LT(std::abs(zi), 3.5);
      sum_z2 += zi * zi;
      ++n;
    }
    worst_c = std::max(worst_c, std::abs(r.c.value - c_true) / c_true);
  }
  const double rms_z = std::sqrt(sum_z2 / n);
  std::printf("rms normalized error %.2f over %d estimates, worst c error %.1f %%\n", rms_z, n, 100 * worst_c);
  EXPECT_GT(rms_z, 0.5);
  EXPECT_LT(rms_z, 2.0);
  EXPECT_LT(worst_c, 0.08);
}

}  // namespace
}  // namespace oms::exploration
