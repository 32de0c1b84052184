// The issue-6 targets, measured: 10 repetitions per catalog object, truth drawn ±30 % (DrawExplorationTruth), the
// simulator's default sensors. Prints the figures quoted in docs/exploration_finger.md.
#include <cmath>
#include <cstdint>
#include <cstdio>

#include <gtest/gtest.h>

#include "oms/exploration/finger_procedures.h"
#include "oms/models/object_catalog.h"

namespace oms::exploration {
namespace {

TEST(FingerProceduresSlow, FrictionWithinFivePercentOnEveryCatalogObject) {
  for (const std::uint64_t truth_seed : {7u, 8u})
  for (const models::BoxParams& catalog : models::BuiltinCatalog()) {
    const models::BoxParams truth = DrawExplorationTruth(catalog, truth_seed);
    FingerProcedureOptions o;
    o.repetitions = 10;
    o.seed = 11;
    const FingerFrictionEstimates e = MeasureFingerFriction(catalog, truth, o);
    ASSERT_TRUE(e.mu_static.ok()) << e.mu_static.status;
    ASSERT_TRUE(e.mu_kinetic.ok()) << e.mu_kinetic.status;
    const double es = e.mu_static.value / truth.mu_finger.mu_static - 1.0;
    const double ek = e.mu_kinetic.value / truth.mu_finger.mu_kinetic - 1.0;
    std::printf("[figure] truth %d %-8s mu_s true %.4f est %.4f ± %.4f (n=%zu) err %+.2f %% | mu_k true %.4f est %.4f ± %.4f "
                "err %+.2f %%\n",
                static_cast<int>(truth_seed), catalog.name.c_str(), truth.mu_finger.mu_static, e.mu_static.value, e.mu_static.std,
                e.mu_static.samples.size(), 100 * es, truth.mu_finger.mu_kinetic, e.mu_kinetic.value,
                e.mu_kinetic.std, 100 * ek);
    EXPECT_EQ(e.mu_static.samples.size(), 10u);
    EXPECT_LT(std::abs(es), 0.05) << catalog.name;
    EXPECT_LT(std::abs(ek), 0.05) << catalog.name;
  }
}

TEST(FingerProceduresSlow, CopOffsetWithinTwoMillimetresOnEveryCatalogObject) {
  for (const std::uint64_t truth_seed : {7u, 8u})
  for (const models::BoxParams& catalog : models::BuiltinCatalog()) {
    const models::BoxParams truth = DrawExplorationTruth(catalog, truth_seed);
    FingerProcedureOptions o;
    o.repetitions = 10;
    o.seed = 13;
    const CopOffsetEstimates e = MeasureCopOffset(catalog, truth, o);
    ASSERT_TRUE(e.x.ok()) << e.x.status;
    ASSERT_TRUE(e.y.ok()) << e.y.status;
    const double ex = e.x.value - truth.com_offset_m.x(), ey = e.y.value - truth.com_offset_m.y();
    std::printf("[figure] truth %d %-8s cop x true %+.2f mm est %+.2f ± %.2f mm (n=%zu) err %+.2f mm | y true %+.2f mm est "
                "%+.2f ± %.2f mm err %+.2f mm\n",
                static_cast<int>(truth_seed), catalog.name.c_str(), 1e3 * truth.com_offset_m.x(), 1e3 * e.x.value, 1e3 * e.x.std,
                e.x.samples.size(), 1e3 * ex, 1e3 * truth.com_offset_m.y(), 1e3 * e.y.value, 1e3 * e.y.std, 1e3 * ey);
    EXPECT_EQ(e.x.samples.size(), 10u);
    EXPECT_LT(std::abs(ex), 0.002) << catalog.name;
    EXPECT_LT(std::abs(ey), 0.002) << catalog.name;
  }
}

}  // namespace
}  // namespace oms::exploration
