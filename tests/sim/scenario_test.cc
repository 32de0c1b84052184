#include "oms/sim/scenario.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace oms::sim {
namespace {

using ::testing::HasSubstr;

const char* kMinimal = R"(
object: coffee
truth: exact
seed: 9
finger: {height_m: 0.04, start_m: [-0.1, 0.0]}
path:
  - {to_m: [0.05, 0.0], speed_mps: 0.03}
)";

std::string ErrorOf(const std::string& text) {
  try {
    ParseScenarioYaml(text, "run.yaml", OMS_SOURCE_DIR);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "<no error>";
}

TEST(Scenario, MinimalScenarioTakesTheDocumentedDefaults) {
  const Scenario s = ParseScenarioYaml(kMinimal, "run.yaml");
  EXPECT_EQ(s.object.name, "coffee");
  EXPECT_EQ(s.truth, TruthKind::kExact);
  EXPECT_EQ(s.seed, 9u);
  EXPECT_DOUBLE_EQ(s.dt_s, 1e-3);
  EXPECT_DOUBLE_EQ(s.duration_s, 10.0);
  EXPECT_DOUBLE_EQ(s.finger.radius_m, 0.01);
  EXPECT_DOUBLE_EQ(s.finger_height_m, 0.04);
  ASSERT_EQ(s.waypoints.size(), 1u);
  EXPECT_DOUBLE_EQ(s.waypoints[0].speed_mps, 0.03);
  EXPECT_DOUBLE_EQ(s.force_sensor.rate_hz, 100.0);
  EXPECT_DOUBLE_EQ(s.camera.fps, 15.0);
  EXPECT_EQ(s.exact.cells_per_axis, 32);
  EXPECT_TRUE(s.perturbations.empty());
}

TEST(Scenario, ReadsEverySection) {
  const std::string text = std::string(kMinimal) + R"(
initial_pose: {x_m: 0.5, y_m: -0.1, yaw_deg: 90}
duration_s: 4
dt_s: 0.0005
sensors:
  force: {rate_hz: 60, noise_std_N: 0.1, bias_N: [0.1, 0, 0], scale_error: 0.0, saturation_N: null}
  finger: {rate_hz: 120}
  camera: {fps: 30, latency_s: 0.1, yaw_std_deg: 1.0, calibration_offset: {x_m: 0.002, yaw_deg: 1}}
perturbations:
  - {t_s: 1.0, kind: displace, dx_m: 0.01, dyaw_deg: -5}
  - {t_s: 2.0, kind: force, f_N: [1.0, 2.0], duration_s: 0.5}
quasi_static: {breakaway_length_m: 0.002}
exact:
  cells_per_axis: 16
  com_offset_m: [0.004, -0.002]
  mu_finger: {static: 0.5, kinetic: 0.4}
  patches:
    - {polygon_m: [[0, 0], [1, 0], [1, 1], [0, 1]], mu_table: {static: 0.5, kinetic: 0.45}}
mujoco: {timestep_s: 0.001, support_points_per_axis: 5, friction: static}
)";
  // the finger starts at (−0.1, 0) which is clear of the box at (0.5, −0.1)
  const Scenario s = ParseScenarioYaml(text, "run.yaml");
  EXPECT_NEAR(s.initial_pose.theta(), std::numbers::pi / 2, 1e-15);
  EXPECT_DOUBLE_EQ(s.dt_s, 0.0005);
  EXPECT_DOUBLE_EQ(s.force_sensor.rate_hz, 60.0);
  EXPECT_FALSE(s.force_sensor.saturation_N.has_value());
  EXPECT_DOUBLE_EQ(s.finger_sensor.rate_hz, 120.0);
  EXPECT_NEAR(s.camera.yaw_std_rad, std::numbers::pi / 180, 1e-15);
  EXPECT_DOUBLE_EQ(s.camera.calibration_offset.x(), 0.002);
  ASSERT_EQ(s.perturbations.size(), 2u);
  EXPECT_EQ(s.perturbations[0].kind, Perturbation::Kind::kDisplace);
  EXPECT_NEAR(s.perturbations[0].dyaw_rad, -5 * std::numbers::pi / 180, 1e-15);
  EXPECT_EQ(s.perturbations[1].kind, Perturbation::Kind::kForce);
  EXPECT_DOUBLE_EQ(s.perturbations[1].f_W.y(), 2.0);
  EXPECT_DOUBLE_EQ(s.quasi_static.breakaway_length_m, 0.002);
  EXPECT_EQ(s.exact.cells_per_axis, 16);
  EXPECT_TRUE(s.exact.has_mu_finger);
  ASSERT_EQ(s.exact.patches.size(), 1u);
  EXPECT_DOUBLE_EQ(s.exact.patches[0].mu.mu_kinetic, 0.45);
  EXPECT_EQ(s.mujoco.support_points_per_axis, 5);
  EXPECT_EQ(s.mujoco.friction, MujocoFriction::kStatic);
}

TEST(Scenario, ObjectsByCatalogNameFileOrInline) {
  const std::string file = "object: examples/objects/book.yaml\nfinger: {height_m: 0.02, start_m: [-0.3, 0]}\n"
                           "path: [{to_m: [0, 0], speed_mps: 0.01}]\n";
  EXPECT_EQ(ParseScenarioYaml(file, "run.yaml", OMS_SOURCE_DIR).object.name, "book");
  const std::string inline_object =
      "object: {name: crate, shape: box, dimensions_m: [0.3, 0.2, 0.2], mass_kg: 2,\n"
      "         mu_table: {static: 0.4, kinetic: 0.3}, mu_finger: {static: 0.8, kinetic: 0.7}}\n"
      "finger: {height_m: 0.05, start_m: [-0.3, 0]}\npath: [{to_m: [0, 0], speed_mps: 0.01}]\n";
  EXPECT_DOUBLE_EQ(ParseScenarioYaml(inline_object, "run.yaml").object.mass_kg, 2.0);
}

TEST(Scenario, EachBadScenarioNamesTheField) {
  const std::string m = kMinimal;
  auto with = [&](const std::string& from, const std::string& to) {
    std::string s = m;
    const auto pos = s.find(from);
    EXPECT_NE(pos, std::string::npos) << from;
    return s.replace(pos, from.size(), to);
  };
  struct Case {
    std::string text, expected;
  };
  const Case cases[] = {
      {with("object: coffee", "object: teapot"), "unknown object 'teapot'"},
      {with("object: coffee\n", ""), "missing field 'object'"},
      {with("truth: exact", "truth: bullet"), "unknown truth 'bullet'"},
      {with("seed: 9", "seed: -1"), "field 'seed' must be in"},
      {with("seed: 9", "seed: many"), "field 'seed' must be an integer"},
      {with("height_m: 0.04", "height_m: .nan"), "finger.height_m' must be in"},
      {with("start_m: [-0.1, 0.0]", "start_m: [0.0, 0.0]"), "starts inside the object"},
      {with("start_m: [-0.1, 0.0]", "start_m: [-0.1]"), "finger.start_m' must be a list of 2 numbers"},
      {with("speed_mps: 0.03", "speed_mps: 0"), "path[0].speed_mps' must be in"},
      {with("speed_mps: 0.03", "sped_mps: 0.03"), "unknown field 'path[0].sped_mps'"},
      {with("path:\n  - {to_m: [0.05, 0.0], speed_mps: 0.03}\n", ""), "field 'path' is required"},
      {m + "controlled: true\n", "exclude each other"},
      {m + "goal: {x_m: 0.2}\n", "field 'goal' needs controlled: true"},
      {with("path:\n  - {to_m: [0.05, 0.0], speed_mps: 0.03}\n", "controlled: true\n"), "field 'goal' is required"},
      {with("path:\n  - {to_m: [0.05, 0.0], speed_mps: 0.03}\n", "controlled: true\ngoal: {x_m: nope}\n"),
       "goal.x_m"},
      {m + "sensors: {camera: {fps: 0}}\n", "fps"},
      {m + "sensors: {camera: {drop_probability: 1.5}}\n", "drop_probability"},
      {m + "sensors: {force: {rate_hz: -10}}\n", "rate_hz"},
      {m + "sensors: {lidar: {}}\n", "unknown field 'sensors.lidar'"},
      {m + "perturbations: [{t_s: 1, kind: explode}]\n", "perturbations[0].kind' must be displace or force"},
      {m + "perturbations: [{t_s: 99, kind: displace}]\n", "after the end of the run"},
      {m + "perturbations: [{t_s: 1, at_progress: 0.5, kind: displace}]\n", "t_s or at_progress, not both"},
      {m + "perturbations: [{at_progress: 0.5, kind: displace}]\n", "in a scenario with a goal"},
      {m + "perturbations: [{at_progress: 1.5, kind: displace}]\n", "perturbations[0].at_progress' must be in"},
      {m + "perturbations: [{at_progress: 0, kind: displace}]\n", "at_progress must lie in (0, 1)"},
      {m + "perturbations: [{t_s: 1, kind: force, duration_s: 1}]\n", "missing field 'perturbations[0].f_N'"},
      {m + "exact: {cells_per_axis: 1}\n", "exact.cells_per_axis' must be in [2, 512]"},
      {m + "exact: {com_offset_m: [0.5, 0]}\n", "exact.com_offset_m must lie inside the base"},
      {m + "exact: {patches: [{polygon_m: [[0, 0], [1, 1]], mu_table: {static: 0.3, kinetic: 0.2}}]}\n", "exact.patches[0]"},
      {m + "mujoco: {friction: sticky}\n", "mujoco.friction' must be kinetic or static"},
      {m + "dt_s: 0\n", "field 'dt_s' must be in"},
      {m + "colour: red\n", "unknown field 'colour'"},
      {"[1, 2, 3]", "expected a mapping"},
      {"object: {", "not valid YAML"},
  };
  for (const auto& c : cases) {
    const std::string err = ErrorOf(c.text);
    EXPECT_THAT(err, HasSubstr(c.expected)) << c.text;
    EXPECT_THAT(err, HasSubstr("run.yaml")) << c.text;
    EXPECT_EQ(err.find('\n'), std::string::npos) << err;
  }
}

TEST(Scenario, ShippedExamplesLoad) {
  for (const char* name : {"push_ellipsoid", "push_exact", "push_mujoco"}) {
    const Scenario s = LoadScenario(std::string(OMS_SOURCE_DIR) + "/examples/scenarios/" + name + ".yaml");
    EXPECT_FALSE(s.waypoints.empty()) << name;
  }
  EXPECT_THROW(LoadScenario("/nonexistent.yaml"), std::invalid_argument);
}

}  // namespace
}  // namespace oms::sim
