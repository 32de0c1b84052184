// `oms push --turn-gain learn|fixed`: the law learns from the camera how fast the box really turns
// (control::TurnGainEstimator; docs/control.md, "Session 15"). Two controlled pushes in `exact`: slow.
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli_run.h"

namespace {

using nlohmann::json;

// Cereal bench trial 215 (`oms bench control --object cereal --trials 500 --seed 1 --world exact`): the controller
// believes the box 17 % shorter than it is (ly 0.159 m against 0.192 m), so its c is too small and it expects the box
// to turn faster than it does. The law learns that it turns at four fifths of the believed rate (0.81), and ends
// closer than with the model's rate: 0.33 mm / 0.30° against 0.55 mm / 0.86° (with the 4 cm final approach of
// session 14 the model's rate missed the goal: 6.1 mm / 3.9°). Both push the same candidate, the one a single noisy
// planner run chooses (`--plan-noise-checks 0`: with more noise seeds the fixed rate's planner, whose own runs turn by
// the model's rate, chooses another push).
TEST(CliTurnGain, LearnsThatABoxBelievedShortTurnsSlowerThanItsModelSays) {
  const std::string push =
      "push cereal --from 0.7806,-0.1743,-31.64 --to 0.7569,-0.5115,-18.85 --world exact --mismatch 0.2 "
      "--seed 1000218 --plan-noise-checks 0 --json";
  const json learnt = oms::testing::OmsJson(push);  // learn is the default
  const json fixed = oms::testing::OmsJson(push + " --turn-gain fixed");
  EXPECT_EQ(learnt["turn_gain_mode"], "learn");
  EXPECT_EQ(fixed["turn_gain_mode"], "fixed");
  ASSERT_EQ(learnt["believed_dimensions_m"].size(), 3u);
  EXPECT_NEAR(learnt["believed_dimensions_m"][1].get<double>(), 0.159, 0.001);
  EXPECT_NEAR(learnt["turn_gain"].get<double>(), 0.81, 0.05);
  EXPECT_GT(learnt["turn_gain_pairs"].get<int>(), 50);
  EXPECT_TRUE(learnt["reached"].get<bool>());
  EXPECT_LT(learnt["final_error_mm"].get<double>(), fixed["final_error_mm"].get<double>());
  EXPECT_LT(learnt["final_error_deg"].get<double>(), fixed["final_error_deg"].get<double>());
  EXPECT_EQ(fixed["turn_gain"].get<double>(), 1.0);
  EXPECT_EQ(fixed["turn_gain_pairs"].get<int>(), 0);
}

// The first criterion: the six start poses of the thesis' figures 5.8–5.10 (goal 0.7, −0.12, 0) succeed for
// their objects in `exact` with the default noise. The cereal start (0.90, −0.27) failed from session 4 to 14 (8–36 mm);
// with the learnt turn gain and the 6 cm final approach it ended 4.4 mm / 1.8° off (5.2 mm / 2.3° with --turn-gain
// fixed), with the learnt nonholonomic point (session 16) 0.54 mm / 0.88°.
TEST(CliTurnGain, TheThesisSixStartsReachTheGoal) {
  struct Start {
    const char* object;
    const char* from;
  };
  for (const Start& s : {Start{"ice-tea", "0.96,-0.47,0"}, Start{"ice-tea", "0.96,-0.28,0"},
                         Start{"coffee", "0.96,-0.45,0"}, Start{"coffee", "0.90,-0.25,0"},
                         Start{"cereal", "0.99,-0.42,0"}, Start{"cereal", "0.90,-0.27,0"}}) {
    SCOPED_TRACE(std::string(s.object) + " from " + s.from);
    const json j = oms::testing::OmsJson(std::string("push ") + s.object + " --from " + s.from +
                                         " --to 0.7,-0.12,0 --world exact --json");
    EXPECT_TRUE(j["reached"].get<bool>()) << j["end_reason"];
    EXPECT_LE(j["final_error_mm"].get<double>(), 5.0);
    EXPECT_LE(j["final_error_deg"].get<double>(), 2.0);
    EXPECT_EQ(j["faces_touched"].get<int>(), 1);
  }
}

}  // namespace
