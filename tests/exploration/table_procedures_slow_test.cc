// The issue-6 figures: weight by tilting and object–table friction, 10 repetitions per catalog object, truths drawn
// with DrawExplorationTruth, default sensors. Prints the table of docs/exploration_table.md and asserts the targets.

#include <cmath>
#include <cstdint>
#include <cstdio>

#include <gtest/gtest.h>

#include "oms/exploration/estimate.h"
#include "oms/exploration/table_procedures.h"
#include "oms/models/object_catalog.h"

namespace oms::exploration {
namespace {

double RelErr(double estimate, double truth) { return (estimate - truth) / truth; }

TEST(TableProceduresSlow, CatalogObjectsMeetTheTargets) {
  std::printf("| object | world | truth | estimate (mean ± std, n) | error of mean | std / truth |\n");
  std::printf("|---|---|---|---|---|---|\n");
  const auto row = [](const char* object, const char* world, const char* name, double truth, const Estimate& e) {
    std::printf("| %s | %s | %s = %.4f | %.4f ± %.4f (%zu) | %+.2f %% | %.2f %% |\n", object, world, name, truth,
                e.value, e.std, e.samples.size(), 100.0 * RelErr(e.value, truth), 100.0 * e.std / truth);
  };
  std::uint64_t truth_seed = 6;
  TableProcedureOptions calibration;
  calibration.world = sim::TruthKind::kMujoco;
  calibration.support_inset_share = 0.5 / calibration.mujoco.support_points_per_axis;
  const Estimate gain = CalibrateForceGain(calibration);
  ASSERT_TRUE(gain.ok()) << gain.status;
  std::printf("| reference | mujoco | force_gain = 1.0200 | %.4f ± %.4f (%zu) | %+.2f %% | |\n", gain.value, gain.std,
              gain.samples.size(), 100.0 * RelErr(gain.value, 1.02));
  for (const auto& catalog : models::BuiltinCatalog()) {
    const models::BoxParams truth = DrawExplorationTruth(catalog, truth_seed++);
    TableProcedureOptions o;
    o.world = sim::TruthKind::kMujoco;
    // the MuJoCo box tips about its outer row of support spheres, 1/(2n) of its length inside the edge
    o.support_inset_share = 0.5 / o.mujoco.support_points_per_axis;
    const TiltEstimates tilt = MeasureMassAndComByTilting(catalog, truth, o);
    ASSERT_TRUE(tilt.mass.ok()) << catalog.name << ": " << tilt.mass.status;
    row(catalog.name.c_str(), "mujoco", "mass_kg", truth.mass_kg, tilt.mass);
    std::printf("| %s | mujoco | com_offset_x_m = %.4f | %.4f ± %.4f | %+.2f mm | |\n", catalog.name.c_str(),
                truth.com_offset_m.x(), tilt.com_offset_x.value, tilt.com_offset_x.std,
                1e3 * (tilt.com_offset_x.value - truth.com_offset_m.x()));
    // uncorrected, the mass error shows the force sensor's +2 % gain; corrected by the reference's, the target
    EXPECT_NEAR(RelErr(tilt.mass.value, truth.mass_kg), 0.02, 0.02) << catalog.name;
    const Estimate mass = CorrectForGain(tilt.mass, gain);
    row(catalog.name.c_str(), "mujoco", "mass_kg (gain-corrected)", truth.mass_kg, mass);
    EXPECT_LT(std::abs(RelErr(mass.value, truth.mass_kg)), 0.02) << catalog.name;
    EXPECT_LT(mass.std / truth.mass_kg, 0.02) << catalog.name;

    models::BoxParams believed = catalog;
    believed.com_offset_m.x() = tilt.com_offset_x.value;
    for (const auto world : {sim::TruthKind::kExact, sim::TruthKind::kMujoco}) {
      o.world = world;
      const TableFrictionEstimates mu = MeasureTableFriction(believed, truth, tilt.mass.value, o);
      ASSERT_TRUE(mu.mu_static.ok()) << catalog.name << ": " << mu.mu_static.status;
      const bool mj = world == sim::TruthKind::kMujoco;
      // MuJoCo (kinetic option) has one table coefficient, μ_k: its break-away measures μ_k
      const double mu_s_truth = mj ? truth.mu_table.mu_kinetic : truth.mu_table.mu_static;
      row(catalog.name.c_str(), mj ? "mujoco" : "exact", mj ? "mu_s (= mu_k there)" : "mu_s", mu_s_truth,
          mu.mu_static);
      row(catalog.name.c_str(), mj ? "mujoco" : "exact", "mu_k", truth.mu_table.mu_kinetic, mu.mu_kinetic);
      EXPECT_LT(std::abs(RelErr(mu.mu_static.value, mu_s_truth)), 0.05) << catalog.name;
      EXPECT_LT(std::abs(RelErr(mu.mu_kinetic.value, truth.mu_table.mu_kinetic)), 0.05) << catalog.name;
    }
  }
}

}  // namespace
}  // namespace oms::exploration
