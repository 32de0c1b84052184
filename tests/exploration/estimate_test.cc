#include "oms/exploration/estimate.h"

#include <cmath>
#include <stdexcept>

#include <gtest/gtest.h>

#include "oms/models/object_catalog.h"

namespace oms::exploration {
namespace {

TEST(Estimate, SummarizeGivesMeanAndSampleStd) {
  const Estimate e = Summarize("mass_kg", "tilt", {1.0, 2.0, 3.0, 4.0});
  EXPECT_TRUE(e.ok());
  EXPECT_DOUBLE_EQ(e.value, 2.5);
  EXPECT_DOUBLE_EQ(e.std, std::sqrt(5.0 / 3.0));  // Σ(x − 2.5)² = 5, n − 1 = 3
  EXPECT_EQ(e.samples.size(), 4u);
  EXPECT_DOUBLE_EQ(Summarize("m", "t", {0.7}).std, 0.0);
}

TEST(Estimate, NoSamplesOrUnmeasurableHaveNoNumber) {
  const Estimate none = Summarize("mass_kg", "tilt", {});
  EXPECT_FALSE(none.ok());
  EXPECT_TRUE(std::isnan(none.value));
  const Estimate u = Unmeasurable("mass_kg", "tilt", "slides before it tilts");
  EXPECT_EQ(u.status, "slides before it tilts");
  EXPECT_TRUE(std::isnan(u.value) && std::isnan(u.std));
  EXPECT_THROW(Summarize("m", "t", {1.0, NAN}), std::invalid_argument);
}

TEST(Estimate, ExplorationTruthIsSeededAndWithinItsSpread) {
  const models::BoxParams& cat = models::BuiltinCatalog().front();
  int mass_up = 0;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    const models::BoxParams t = DrawExplorationTruth(cat, seed);
    const models::BoxParams again = DrawExplorationTruth(cat, seed);
    EXPECT_EQ(t.mass_kg, again.mass_kg);
    EXPECT_EQ(t.com_offset_m, again.com_offset_m);
    EXPECT_GE(t.mass_kg, 0.7 * cat.mass_kg);
    EXPECT_LE(t.mass_kg, 1.3 * cat.mass_kg);
    EXPECT_LE(t.mu_table.mu_kinetic, t.mu_table.mu_static);
    EXPECT_LE(t.mu_finger.mu_kinetic, t.mu_finger.mu_static);
    EXPECT_LE(std::abs(t.com_offset_m.x()), 0.2 * 0.5 * cat.dimensions_m.x());
    EXPECT_LE(std::abs(t.com_offset_m.y()), 0.2 * 0.5 * cat.dimensions_m.y());
    EXPECT_EQ(t.com_offset_m.z(), cat.com_offset_m.z());
    EXPECT_EQ(t.dimensions_m, cat.dimensions_m);
    mass_up += t.mass_kg > cat.mass_kg;
  }
  EXPECT_GT(mass_up, 70);  // both directions are drawn (binomial(200, ½): 70..130 with overwhelming probability)
  EXPECT_LT(mass_up, 130);
  EXPECT_NE(DrawExplorationTruth(cat, 1).mass_kg, DrawExplorationTruth(cat, 2).mass_kg);
  const models::BoxParams same = DrawExplorationTruth(cat, 3, 0.0, 0.0);
  EXPECT_EQ(same.mass_kg, cat.mass_kg);
  EXPECT_THROW(DrawExplorationTruth(cat, 1, 1.0), std::invalid_argument);
  EXPECT_THROW(DrawExplorationTruth(cat, 1, 0.3, 0.5), std::invalid_argument);
}

}  // namespace
}  // namespace oms::exploration
