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

// six pushes on the −x and −y faces, off centre and oblique, so that every parameter is seen (seeded)
struct PushSpec {
  double share, direction_deg, yaw_deg;
};
constexpr PushSpec kPushes[] = {{0.5, 0.0, 0.0},   {-0.3, 25.0, 0.0}, {0.4, 0.0, 90.0},
                                {-0.5, 0.0, 90.0}, {0.2, -20.0, 0.0}, {-0.4, 15.0, 90.0}};

std::vector<PushObservations> Pushes(sim::TruthKind truth, const models::BoxParams& object,
                                     const Eigen::Vector2d& p_GO, const mechanics::FrictionCoefficients& mu,
                                     std::uint64_t seed) {
  std::vector<PushObservations> out;
  for (const PushSpec& p : kPushes) {
    sim::Scenario s = PushScenario(truth, object, p.share, 0.06, p.direction_deg, seed++, p.yaw_deg);
    s.exact.com_offset_m = p_GO;
    s.exact.has_mu_finger = true;
    s.exact.mu_finger = mu;
    out.push_back(ObservationsFromSimLog(RunAndRead(s), Outline(object)));
  }
  return out;
}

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
