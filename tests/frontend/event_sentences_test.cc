#include "oms/frontend/event_sentences.h"

#include <numbers>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace oms::frontend {
namespace {

using ::testing::HasSubstr;
constexpr double kDeg = std::numbers::pi / 180.0;

prediction::Alert MakeAlert(prediction::AlertKind kind, double t_s, double size_m, double size_rad) {
  prediction::Alert a;
  a.kind = kind;
  a.t_s = t_s;
  a.onset_stamp_s = t_s - 0.1;
  a.size_m = size_m;
  a.size_rad = size_rad;
  return a;
}

TEST(EventSentences, OneAlertIsOneSentenceWithItsNumbers) {
  const auto a = MakeAlert(prediction::AlertKind::kPerturbation, 3.3, 0.006, 3.0 * kDeg);
  EXPECT_EQ(DescribeAlert(a, "coffee", 10.0),
            "the coffee box moved 6 mm and 3.0\xC2\xB0 off its predicted path at t = 3.2 s; the push continued");
  EXPECT_EQ(DescribeAlert(a, "ice-tea", 3.0),
            "the ice tea box moved 6 mm and 3.0\xC2\xB0 off its predicted path at t = 3.2 s, after the push");
  EXPECT_THAT(DescribeAlert(MakeAlert(prediction::AlertKind::kLostContact, 4.0, 0, 0), "cereal", 9.0),
              HasSubstr("the finger lost contact with the cereal box at t = 4.0 s"));
  EXPECT_THAT(DescribeAlert(MakeAlert(prediction::AlertKind::kWrongParameters, 4.0, 0.002, 1.1 * kDeg), "cereal", 9.0),
              HasSubstr("moves unlike its model (2.0 mm and 1.1\xC2\xB0 RMS off the prediction)"));
}

TEST(EventSentences, AlertsCloseInTimeAreToldOncePerKind) {
  std::vector<prediction::Alert> alerts;
  // a perturbation every 0.15 s from 20 s to 30 s, a wrong-parameters alert at 21 s and at 25 s among them, and one
  // perturbation alone at 40 s
  for (int k = 0; k <= 66; ++k) {
    alerts.push_back(MakeAlert(prediction::AlertKind::kPerturbation, 20.0 + 0.15 * k, 0.001 * (k % 7), 0.01 * (k % 5)));
    if (k == 7 || k == 33) alerts.push_back(MakeAlert(prediction::AlertKind::kWrongParameters, 20.0 + 0.15 * k, 0.002, 0.02));
  }
  alerts.push_back(MakeAlert(prediction::AlertKind::kPerturbation, 40.0, 0.01, 0.1));
  const auto events = GroupAlerts(alerts, "cereal", 60.0);
  ASSERT_EQ(events.size(), 4u);
  EXPECT_EQ(events[0].kind, prediction::AlertKind::kPerturbation);
  EXPECT_EQ(events[0].count, 67);
  EXPECT_DOUBLE_EQ(events[0].first_t_s, 20.0);
  EXPECT_NEAR(events[0].last_t_s, 29.9, 1e-12);
  EXPECT_DOUBLE_EQ(events[0].max_size_m, 0.006);
  EXPECT_DOUBLE_EQ(events[0].max_size_rad, 0.04);
  EXPECT_EQ(events[0].text,
            "the cereal box kept moving off its predicted path from t = 20.0 s to 29.9 s (67 alerts, up to 6 mm and "
            "2.3\xC2\xB0); the push continued");
  // the two wrong-parameters alerts are 3.9 s apart: two events, each one alert
  EXPECT_EQ(events[1].kind, prediction::AlertKind::kWrongParameters);
  EXPECT_EQ(events[1].count, 1);
  EXPECT_EQ(events[2].kind, prediction::AlertKind::kWrongParameters);
  EXPECT_EQ(events[3].count, 1);
  EXPECT_DOUBLE_EQ(events[3].first_t_s, 40.0);
  EXPECT_TRUE(GroupAlerts({}, "cereal", 1.0).empty());
}

TEST(EventSentences, TheOutcomeSaysReachedDeclinedOrWhyItStopped) {
  sim::ControlledPushResult r;
  r.reached = true;
  r.final_error_m = 0.00061;
  r.final_error_rad = 0.31 * kDeg;
  r.duration_s = 14.24;
  EXPECT_EQ(DescribePushOutcome(r, "ice-tea"), "the ice tea box reached its goal, 0.6 mm and 0.3\xC2\xB0 off, in 14.2 s");
  r.reached = false;
  r.end_reason = "time_limit";
  r.faces_touched = 2;
  EXPECT_EQ(DescribePushOutcome(r, "ice-tea"),
            "the ice tea box stopped 0.6 mm and 0.3\xC2\xB0 from its goal after 14.2 s: it ran out of time, and the "
            "finger touched 2 faces");
  r.end_reason = "passed";
  r.faces_touched = 1;
  r.disturbed_beyond_reach = true;  // what the planner said when it chose again after a poke
  r.replan_predicted_error_m = 0.0051;
  r.replan_predicted_error_rad = 2.3 * kDeg;
  EXPECT_EQ(DescribePushOutcome(r, "ice-tea"),
            "the ice tea box stopped 0.6 mm and 0.3\xC2\xB0 from its goal after 14.2 s: the box passed its goal"
            "; a disturbance had left the goal out of reach of one push (predicted 5.1 mm and 2.3\xC2\xB0 off)");
  r.declined = true;
  r.feasibility.reason = "the goal needs more turning than the way allows";
  r.feasibility.extra_distance_m = 0.12;
  EXPECT_EQ(DescribePushOutcome(r, "coffee"),
            "the coffee box was not pushed: the goal needs more turning than the way allows; it would need to start "
            "0.12 m farther from its goal");
}

}  // namespace
}  // namespace oms::frontend
