// `oms push --turn-model cone-edge`: the law turns the box by the per-face c fitted to the exact surface at the
// finger cone's edge (docs/control.md, "Session 14"); `--turn-model exact-local`: by the exact surface's local c²
// where the finger is and for how hard it turns ("Session 18"). Controlled pushes in `exact`: slow.
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_run.h"

namespace {

using nlohmann::json;

// Cereal bench trial 1 (`oms bench control --object cereal --trials 100 --seed 1 --world exact --mismatch 0`): the
// box pushed across its long face and turned 30°. With the model's one c the law passes the goal 7.6 mm off (16 mm
// and 5° before session 17's contact smoothing; its own model predicted 1 mm: the exact surface turns the box faster
// than it believes); with the cone-edge fit, whose own model is that fit, it is reached within 1.3 mm (0.3 mm before)
TEST(CliTurnModel, TheConeEdgeFitReachesABroadsideGoalTheEllipsoidLawMisses) {
  const std::string push =
      "push cereal --from 0.6561,-0.2165,2.61 --to 0.8734,-0.1184,32.59 --world exact --seed 1000004 --json";
  const json ellipsoid = oms::testing::OmsJson(push);
  const json fitted = oms::testing::OmsJson(push + " --turn-model cone-edge");
  EXPECT_EQ(ellipsoid["turn_model"], "ellipsoid");
  EXPECT_EQ(fitted["turn_model"], "cone-edge");
  EXPECT_FALSE(ellipsoid["reached"].get<bool>());
  EXPECT_GT(ellipsoid["final_error_mm"].get<double>(), 6.0);
  EXPECT_TRUE(fitted["reached"].get<bool>());
  EXPECT_LT(fitted["final_error_mm"].get<double>(), 2.0);
  EXPECT_LT(fitted["final_error_deg"].get<double>(), 1.0);
  EXPECT_EQ(fitted["faces_touched"].get<int>(), 1);
}

// The bar (examples/objects/bar.yaml) pushed on its long face, near the foot of O, and turned 38° (bar bench trial
// 47 without mismatch). There the exact surface turns the box up to 4 times as fast per lateral ratio as the
// ellipsoid: the ellipsoid law ends 6.1 mm off; the law on the exact surface's local table reaches it within 1.3 mm.
TEST(CliTurnModel, TheExactLocalTableReachesALongFaceGoalOfTheBarTheEllipsoidLawMisses) {
  const std::string push =
      "push " OMS_SOURCE_DIR
      "/examples/objects/bar.yaml --from 0.6741789264851487,-0.2899380192653605,14.809839702303185"
      " --to 0.6288091024054502,-0.500672490643779,-22.844330781917183"
      " --world exact --seed 1000050 --mismatch 0 --json";
  const json ellipsoid = oms::testing::OmsJson(push);
  const json local = oms::testing::OmsJson(push + " --turn-model exact-local");
  EXPECT_EQ(local["turn_model"], "exact-local");
  EXPECT_FALSE(ellipsoid["reached"].get<bool>());
  EXPECT_GT(ellipsoid["final_error_mm"].get<double>(), 5.0);
  EXPECT_TRUE(local["reached"].get<bool>());
  EXPECT_LT(local["final_error_mm"].get<double>(), 2.5);
  EXPECT_LT(local["final_error_deg"].get<double>(), 1.0);
  EXPECT_EQ(local["faces_touched"].get<int>(), 1);
  EXPECT_EQ(local["plan"]["face"].get<int>(), 2);
}

}  // namespace
