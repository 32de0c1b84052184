#include "oms/sim/world.h"

#include <cmath>
#include <numbers>
#include <sstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace oms::sim {
namespace {

using ::testing::HasSubstr;

Scenario Example(const std::string& name) {
  return LoadScenario(std::string(OMS_SOURCE_DIR) + "/examples/scenarios/" + name + ".yaml");
}

std::string LogOf(const Scenario& s, RunSummary* summary = nullptr) {
  std::ostringstream out;
  JsonlLog log(out);
  const RunSummary r = RunScripted(s, &log);
  if (summary) *summary = r;
  return out.str();
}

TEST(World, SameSeedSameLogByteForByte) {
  const Scenario s = Example("push_exact");  // exact truth, camera dropouts, a perturbation
  const std::string a = LogOf(s), b = LogOf(s);
  EXPECT_GT(a.size(), 100000u);
  EXPECT_EQ(a, b);
  Scenario other = s;
  other.seed = s.seed + 1;
  EXPECT_NE(LogOf(other), a) << "the seed drives the sensor noise";
}

TEST(World, LogHasAHeaderThenOneRecordPerSampleOfEachStream) {
  Scenario s = Example("push_ellipsoid");
  s.duration_s = 2.0;
  RunSummary r;
  const std::string text = LogOf(s, &r);
  std::istringstream in(text);
  std::string line;
  std::getline(in, line);
  const auto header = nlohmann::json::parse(line);
  EXPECT_EQ(header["type"], "header");
  EXPECT_EQ(header["seed"], 1);
  EXPECT_EQ(header["truth"], "ellipsoid");
  EXPECT_EQ(header["object"], "ice-tea");
  std::map<std::string, int> count;
  double last_t = 0;
  while (std::getline(in, line)) {
    const auto rec = nlohmann::json::parse(line);
    ++count[rec["stream"].get<std::string>()];
    EXPECT_GE(rec["t"].get<double>(), last_t);
    last_t = rec["t"].get<double>();
  }
  EXPECT_EQ(count["truth"], 2000);
  EXPECT_EQ(count["force"], r.force_samples);
  EXPECT_EQ(count["finger"], r.finger_samples);
  EXPECT_EQ(count["camera"], r.camera_samples);
  EXPECT_NEAR(r.force_samples, 200, 1);  // 100 Hz for 2 s
  // 15 fps for 2 s, minus 50 ms of latency, minus ~5% dropped frames
  EXPECT_GT(r.camera_samples, 20);
  EXPECT_LE(r.camera_samples, 30);
  EXPECT_EQ(r.log_records, 1 + count["truth"] + count["force"] + count["finger"] + count["camera"]);
}

TEST(World, ScriptedFingerFollowsItsPathAndStops) {
  Scenario s = Example("push_ellipsoid");
  s.finger.time_constant_s = 0.0;  // no lag: the finger ends exactly on its last waypoint
  const RunSummary r = RunScripted(s);
  EXPECT_NEAR(r.finger_travel_m, 0.205, 1e-9);
  EXPECT_NEAR(r.distance_pushed_m, 0.200, 1e-6);
  EXPECT_NEAR(r.yaw_change_rad, 0.0, 1e-12);
  EXPECT_NEAR(r.contact_time_s, 11.0 - 0.25, 0.01);  // touches after 5 mm at 2 cm/s, stays touching at rest
}

TEST(World, DisplacementPerturbationMovesTheObjectAtItsTime) {
  Scenario s = Example("push_ellipsoid");
  s.duration_s = 1.0;
  s.waypoints = {{s.finger_start_W, 0.01}};  // the finger stays away
  Perturbation p;
  p.t_s = 0.5;
  p.d_W = {0.01, -0.02};
  p.dyaw_rad = 0.1;
  s.perturbations = {p};
  const RunSummary r = RunScripted(s);
  EXPECT_NEAR(r.final_pose.x(), 0.61, 1e-12);
  EXPECT_NEAR(r.final_pose.y(), -0.02, 1e-12);
  EXPECT_NEAR(r.final_pose.theta(), 0.1, 1e-12);
}

TEST(World, ADisplacementOnTheStepGridIsAppliedOnce) {
  // t0 + dt and the next step's t0 = (k + 1)·dt must be the same number, else a time on the grid falls in two steps
  Scenario s = Example("push_ellipsoid");
  s.duration_s = 1.0;
  s.waypoints = {{s.finger_start_W, 0.01}};
  s.perturbations.clear();
  for (int k = 1; k <= 900; ++k) {
    Perturbation p;
    p.t_s = k * s.dt_s;  // exactly on the grid (k·dt, the world's own clock)
    p.d_W = {1e-5, 0.0};
    s.perturbations.push_back(p);
  }
  const RunSummary r = RunScripted(s);
  EXPECT_NEAR(r.final_pose.x(), 0.6 + 900 * 1e-5, 1e-12);
}

// "mid-push" whatever the push's timing: a displacement at a share of the way to the goal comes at the first step at
// which the object is that much closer to it, and once
TEST(World, ADisplacementAtProgressComesWhenThatShareOfTheWayIsCovered) {
  Scenario s = Example("push_ellipsoid");  // the box at x = 0.6 m, the finger 5 mm behind its −x face
  s.goal = geometry::Pose2(0.80, 0.0, 0.0);
  Perturbation p;
  p.at_progress = 0.5;
  p.d_W = {0.0, 0.01};
  s.perturbations = {p};
  World w(s);
  int jumps = 0;
  double x_at_jump = 0.0;
  for (int k = 0; k < 20000 && w.truth().X_WO.x() < 0.76; ++k) {
    const double y_before = w.truth().X_WO.y();
    w.Step(Eigen::Vector3d(0.02, 0.0, 0.0));
    if (std::abs(w.truth().X_WO.y() - y_before) > 0.005) {
      ++jumps;
      x_at_jump = w.truth().X_WO.x();
    }
  }
  EXPECT_EQ(jumps, 1);
  EXPECT_NEAR(x_at_jump, 0.70, 1e-4);  // 0.1 m from the goal: half of the 0.2 m
  // a timed one would need a time; a progress one needs a goal and a displacement, in (0, 1)
  Scenario bad = s;
  bad.goal.reset();
  EXPECT_THROW(bad.Validate(), std::invalid_argument);
  bad = s;
  bad.perturbations[0].at_progress = 1.0;
  EXPECT_THROW(bad.Validate(), std::invalid_argument);
  bad = s;
  bad.perturbations[0].kind = Perturbation::Kind::kForce;
  EXPECT_THROW(bad.Validate(), std::invalid_argument);
}

TEST(World, ControlledScenarioCannotRunScripted) {
  Scenario s = Example("push_ellipsoid");
  s.waypoints.clear();
  s.controlled = true;
  try {
    RunScripted(s);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("controlled"));
  }
}

TEST(World, NonFiniteCommandIsRejectedAtTheBoundary) {
  World w(Example("push_ellipsoid"));
  EXPECT_THROW(w.Step(Eigen::Vector3d(NAN, 0, 0)), std::invalid_argument);
}

}  // namespace
}  // namespace oms::sim
