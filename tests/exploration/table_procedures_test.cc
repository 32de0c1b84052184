#include "oms/exploration/table_procedures.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "oms/exploration/estimate.h"
#include "oms/models/object_catalog.h"

namespace oms::exploration {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

models::BoxParams Catalog(const char* name) { return *models::FindCatalogObject(name); }

TableProcedureOptions Options(sim::TruthKind world, int repetitions) {
  TableProcedureOptions o;
  o.world = world;
  o.repetitions = repetitions;
  return o;
}

TEST(TableProcedures, OptionsValidateNamesTheField) {
  TableProcedureOptions o;
  EXPECT_NO_THROW(o.Validate());
  o.repetitions = 0;
  try {
    o.Validate();
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("repetitions"), std::string::npos) << e.what();
  }
  o = TableProcedureOptions{};
  o.tilt_speed_mps = -1.0;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
  o = TableProcedureOptions{};
  o.max_tilt_share_of_topple = 1.5;
  EXPECT_THROW(o.Validate(), std::invalid_argument);
}

TEST(TableProcedures, BadMassThrows) {
  const auto box = Catalog("ice-tea");
  try {
    MeasureTableFriction(box, box, -0.3, Options(sim::TruthKind::kExact, 1));
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("-0.3"), std::string::npos) << e.what();
  }
}

// a flat wide box slides long before it could tip: the planner refuses and nothing is made up
TEST(TableProcedures, FlatBoxIsUnmeasurableByTilting) {
  models::BoxParams flat = Catalog("coffee");
  flat.dimensions_m = {0.2, 0.2, 0.05};
  const Estimate e = MeasureMassByTilting(flat, flat, Options(sim::TruthKind::kMujoco, 2));
  EXPECT_FALSE(e.ok());
  EXPECT_TRUE(std::isnan(e.value));
  EXPECT_TRUE(e.samples.empty());
  EXPECT_NE(e.status.find("slide before it tilts"), std::string::npos) << e.status;
}

// the quasi-static truths cannot tilt: the box slides under the high push, the camera sees it and says so
TEST(TableProcedures, QuasiStaticWorldSlidesAndIsUnmeasurable) {
  const auto catalog = Catalog("ice-tea");
  const auto truth = DrawExplorationTruth(catalog, 3);
  const Estimate e = MeasureMassByTilting(catalog, truth, Options(sim::TruthKind::kExact, 2));
  EXPECT_FALSE(e.ok());
  EXPECT_TRUE(std::isnan(e.value));
  EXPECT_NE(e.status.find("slid instead of tilting"), std::string::npos) << e.status;
}

// MuJoCo tilts. Its box stands on a 7×7 grid of spheres at the cell centres and tips about the outer row, 1/14 of
// its length inside the edge: told so, the mass is within the sensor's +2 % gain error ± 2 %; assuming a real box's
// edge, the lever is too long and the mass comes out ~14 % low (docs/exploration_table.md)
TEST(TableProcedures, MujocoMassByTiltingNeedsTheTruePivot) {
  const auto catalog = Catalog("ice-tea");
  const auto truth = DrawExplorationTruth(catalog, 6);
  auto o = Options(sim::TruthKind::kMujoco, 1);
  o.support_inset_share = 0.5 / o.mujoco.support_points_per_axis;
  const TiltEstimates e = MeasureMassAndComByTilting(catalog, truth, o);
  ASSERT_TRUE(e.mass.ok()) << e.mass.status;
  ASSERT_EQ(e.mass.samples.size(), 1u);
  EXPECT_EQ(e.mass.method, "tilt");
  EXPECT_NEAR(e.mass.value / truth.mass_kg - 1.0, 0.02, 0.02) << e.mass.value << " vs " << truth.mass_kg;
  EXPECT_NEAR(e.com_offset_x.value, truth.com_offset_m.x(), 0.001);

  o.support_inset_share = 0.0;
  const Estimate edge = MeasureMassByTilting(catalog, truth, o);
  ASSERT_TRUE(edge.ok()) << edge.status;
  EXPECT_LT(edge.value / truth.mass_kg, 0.9);
  EXPECT_GT(edge.value / truth.mass_kg, 0.8);
}

// the reference weight reads the sensor's gain (1 + scale_error = 1.02 by default, 1.05 when set), and the
// corrected mass of the ice tea lands within 1 % where the raw one carries the gain
TEST(TableProcedures, TheReferenceWeightCalibratesTheForceGain) {
  auto o = Options(sim::TruthKind::kMujoco, 2);
  o.support_inset_share = 0.5 / o.mujoco.support_points_per_axis;
  const Estimate gain = CalibrateForceGain(o);
  ASSERT_TRUE(gain.ok()) << gain.status;
  EXPECT_EQ(gain.parameter, "force_gain");
  EXPECT_EQ(gain.samples.size(), 2u);
  EXPECT_NEAR(gain.value, 1.02, 0.003);

  const auto catalog = Catalog("ice-tea");
  const auto truth = DrawExplorationTruth(catalog, 6);
  const Estimate raw = MeasureMassByTilting(catalog, truth, o);
  ASSERT_TRUE(raw.ok()) << raw.status;
  const Estimate corrected = CorrectForGain(raw, gain);
  EXPECT_NEAR(corrected.value, raw.value / gain.value, 1e-12);
  EXPECT_NEAR(corrected.samples[0], raw.samples[0] / gain.value, 1e-12);
  EXPECT_EQ(corrected.method, "tilt, gain-corrected");
  EXPECT_GT(std::abs(raw.value / truth.mass_kg - 1.0), 0.015);
  EXPECT_LT(std::abs(corrected.value / truth.mass_kg - 1.0), 0.01);
  // the std combines the spread and the gain's mean uncertainty
  EXPECT_GE(corrected.std, raw.std / gain.value - 1e-15);
  EXPECT_NEAR(corrected.std,
              corrected.value * std::hypot(raw.std / raw.value, gain.std / gain.value / std::sqrt(2.0)), 1e-12);
  // an unmeasurable gain leaves the mass alone, an unmeasurable mass stays so
  const Estimate none = Unmeasurable("force_gain", "none", "not calibrated");
  EXPECT_EQ(CorrectForGain(raw, none).value, raw.value);
  EXPECT_FALSE(CorrectForGain(Unmeasurable("mass_kg", "tilt", "slid"), gain).ok());
}

// exact truth: break-away peak → μ_s, steady sliding → μ_k, with the true mass given
TEST(TableProcedures, ExactFrictionFromPeakAndSteadySliding) {
  const auto catalog = Catalog("cereal");
  const auto truth = DrawExplorationTruth(catalog, 7);
  models::BoxParams believed = catalog;
  believed.com_offset_m.x() = truth.com_offset_m.x();  // as the tilt measures it
  const auto mu = MeasureTableFriction(believed, truth, truth.mass_kg * 1.02, Options(sim::TruthKind::kExact, 3));
  ASSERT_TRUE(mu.mu_static.ok()) << mu.mu_static.status;
  EXPECT_EQ(mu.mu_static.method, "slide, measured mass");
  EXPECT_NEAR(mu.mu_static.value / truth.mu_table.mu_static, 1.0, 0.05);
  EXPECT_NEAR(mu.mu_kinetic.value / truth.mu_table.mu_kinetic, 1.0, 0.05);
  EXPECT_GT(mu.mu_static.value, mu.mu_kinetic.value);
}

TEST(TableProcedures, BelievedMassIsNamedAndSameSeedSameNumbers) {
  const auto catalog = Catalog("ice-tea");
  const auto truth = DrawExplorationTruth(catalog, 8);
  const auto a = MeasureTableFriction(catalog, truth, kNaN, Options(sim::TruthKind::kExact, 1));
  const auto b = MeasureTableFriction(catalog, truth, kNaN, Options(sim::TruthKind::kExact, 1));
  ASSERT_TRUE(a.mu_kinetic.ok()) << a.mu_kinetic.status;
  EXPECT_EQ(a.mu_kinetic.method, "slide, believed mass");
  EXPECT_EQ(a.mu_kinetic.value, b.mu_kinetic.value);
  EXPECT_EQ(a.mu_static.value, b.mu_static.value);
  // with the believed (catalog) mass the estimate carries the mass error: μ m_true/m_believed · 1.02
  EXPECT_NEAR(a.mu_kinetic.value, truth.mu_table.mu_kinetic * truth.mass_kg / catalog.mass_kg * 1.02,
              0.05 * truth.mu_table.mu_kinetic);
}

// MuJoCo's table has one coefficient (μ_k with the default option): both estimates land on it
TEST(TableProcedures, MujocoFrictionMeasuresItsSingleCoefficient) {
  const auto catalog = Catalog("coffee");
  const auto truth = DrawExplorationTruth(catalog, 9);
  models::BoxParams believed = catalog;
  believed.com_offset_m.x() = truth.com_offset_m.x();
  const auto mu = MeasureTableFriction(believed, truth, truth.mass_kg * 1.02, Options(sim::TruthKind::kMujoco, 2));
  ASSERT_TRUE(mu.mu_kinetic.ok()) << mu.mu_kinetic.status;
  EXPECT_NEAR(mu.mu_kinetic.value / truth.mu_table.mu_kinetic, 1.0, 0.05);
  EXPECT_NEAR(mu.mu_static.value / truth.mu_table.mu_kinetic, 1.0, 0.08);
}

}  // namespace
}  // namespace oms::exploration
