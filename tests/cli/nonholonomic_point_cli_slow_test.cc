// `oms push --nonholonomic-point learn|model` (the law learns where the box really turns about) and
// `--plan-exact-rescues N` (the planner pushes what its own model declines when the believed object's exact surface
// reaches the goal); docs/control.md, "Session 16". Controlled pushes in `exact`: slow.
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_run.h"

namespace {

using nlohmann::json;

// The thesis' hardest start (fig. 5.10, cereal from (0.90, −0.27) to (0.7, −0.12), `exact`, believed parameters
// right): pushed on a short face, the point that moves along the push line lies 1.3 times as far ahead as the
// ellipsoid's c²/r says. Steering that point ends 0.54 mm / 0.88° off, steering the model's point 4.44 mm / 1.82°
// (session 15's result, at the edge of the success bounds).
TEST(CliNonholonomicPoint, SteeringTheLearntPointReachesTheThesisCerealStartCloser) {
  const std::string push = "push cereal --from 0.90,-0.27,0 --to 0.7,-0.12,0 --world exact --json";
  const json learnt = oms::testing::OmsJson(push);  // learn is the default
  const json model = oms::testing::OmsJson(push + " --nonholonomic-point model");
  EXPECT_EQ(learnt["nonholonomic_point_mode"], "learn");
  EXPECT_EQ(model["nonholonomic_point_mode"], "model");
  EXPECT_GT(learnt["point_gain"].get<double>(), 1.15);
  EXPECT_LT(learnt["point_gain"].get<double>(), 1.5);
  EXPECT_GT(learnt["point_gain_pairs"].get<int>(), 50);
  EXPECT_EQ(model["point_gain"].get<double>(), 1.0);
  EXPECT_EQ(model["point_gain_pairs"].get<int>(), 0);
  EXPECT_TRUE(learnt["reached"].get<bool>());
  EXPECT_LT(learnt["final_error_mm"].get<double>(), 1.5);
  EXPECT_LT(learnt["final_error_deg"].get<double>(), 1.2);
  EXPECT_GT(model["final_error_mm"].get<double>(), 3.0);
  EXPECT_GT(model["final_error_deg"].get<double>(), 1.5);
}

// Bar bench trial 86 (`oms bench control --object examples/objects/bar.yaml --trials 200 --seed 1 --world exact`,
// ±20 %): no candidate passes on the planner's ellipsoid, which declines; on the exact surface of the believed bar
// (it turns faster near a translation) one does, and pushed it reaches the goal.
TEST(CliNonholonomicPoint, ThePlannerPushesWhatTheExactSurfaceOfTheBeliefReaches) {
  const std::string push = "push " + std::string(OMS_SOURCE_DIR) +
                           "/examples/objects/bar.yaml --from 0.8894,-0.1374,162.35 --to 0.6996,-0.3176,121.58 "
                           "--world exact --mismatch 0.2 --seed 1000089 --json";
  const json declined = oms::testing::OmsJson(push + " --plan-exact-rescues 0");
  const json rescued = oms::testing::OmsJson(push);  // 3 by default
  EXPECT_EQ(declined["plan_exact_rescues"], 0);
  EXPECT_TRUE(declined["declined"].get<bool>());
  EXPECT_FALSE(declined["reached"].get<bool>());
  EXPECT_EQ(rescued["plan_exact_rescues"], 3);
  EXPECT_FALSE(rescued["declined"].get<bool>());
  EXPECT_TRUE(rescued["reached"].get<bool>()) << rescued["end_reason"];
  EXPECT_LE(rescued["final_error_mm"].get<double>(), 5.0);
  EXPECT_LE(rescued["final_error_deg"].get<double>(), 2.0);
  EXPECT_EQ(rescued["faces_touched"].get<int>(), 1);
}

}  // namespace
