// `oms push --nonholonomic-point learn|model` (the law learns where the box really turns about) and
// `--plan-exact-rescues N` (the planner pushes what its own model declines when the believed object's exact surface
// reaches the goal); docs/control.md, "Session 16". Controlled pushes in `exact`: slow.
#include <cmath>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_run.h"

namespace {

using nlohmann::json;

// The thesis' hardest start (fig. 5.10, cereal from (0.90, −0.27) to (0.7, −0.12), `exact`, believed parameters
// right): pushed on a short face, the point that moves along the push line lies 1.3 times as far ahead as the
// ellipsoid's c²/r says. Steering that point ends 1.08 mm / 0.75° off, steering the model's point 6.5 mm / 1.46°,
// not reached (with session 17's contact smoothing; 0.54 / 0.88 and 4.44 / 1.82 before it).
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
  EXPECT_FALSE(model["reached"].get<bool>());
  EXPECT_GT(model["final_error_mm"].get<double>(), 3.0);
  EXPECT_GT(model["final_error_deg"].get<double>(), learnt["final_error_deg"].get<double>() + 0.4);
}

// Bar bench trial 15 (`oms bench control --object examples/objects/bar.yaml --trials 200 --seed 1 --world exact`,
// ±20 %): no candidate passes on the planner's ellipsoid, which declines, and the push it would make, forced, ends
// 9.6 mm off (16.7 mm before session 21's contact lean limit); on the exact surface of the believed bar one does (a push line leaning 17.8° on a long face), and
// pushed it reaches the goal. (Session 16's scenario, bar trial 86, passes on the own model since session 17's
// leaning push lines.)
TEST(CliNonholonomicPoint, ThePlannerPushesWhatTheExactSurfaceOfTheBeliefReaches) {
  const std::string push = "push " + std::string(OMS_SOURCE_DIR) +
                           "/examples/objects/bar.yaml --from 0.80845,-0.20823,135.229 --to 1.01288,-0.13464,113.052 "
                           "--world exact --mismatch 0.2 --seed 1000018 --json";
  const json declined = oms::testing::OmsJson(push + " --plan-exact-rescues 0");
  const json forced = oms::testing::OmsJson(push + " --plan-exact-rescues 0 --force");
  const json rescued = oms::testing::OmsJson(push);  // 8 by default
  EXPECT_EQ(declined["plan_exact_rescues"], 0);
  EXPECT_TRUE(declined["declined"].get<bool>());
  EXPECT_FALSE(declined["reached"].get<bool>());
  EXPECT_FALSE(forced["reached"].get<bool>());
  EXPECT_GT(forced["final_error_mm"].get<double>(), 7.0);  // honestly declined: forced, it fails (bound 5 mm)
  EXPECT_EQ(rescued["plan_exact_rescues"], 8);
  EXPECT_FALSE(rescued["declined"].get<bool>());
  EXPECT_TRUE(rescued["reached"].get<bool>()) << rescued["end_reason"];
  EXPECT_LE(rescued["final_error_mm"].get<double>(), 5.0);
  EXPECT_LE(rescued["final_error_deg"].get<double>(), 2.0);
  EXPECT_EQ(rescued["faces_touched"].get<int>(), 1);
  EXPECT_EQ(rescued["plan"]["face"].get<int>(), 2);
  EXPECT_GT(std::abs(rescued["plan"]["push_angle_deg"].get<double>()), 15.0);
}

}  // namespace
