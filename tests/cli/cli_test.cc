// The oms program as users script it: one JSON object on stdout with --json, one error line on stderr otherwise.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli/cli_run.h"

namespace {

using ::testing::HasSubstr;
using nlohmann::json;

using oms::testing::CliRun;
using oms::testing::Oms;
using oms::testing::Scratch;

json Json(const std::string& args) { return oms::testing::OmsJson(args); }

TEST(Cli, DescribeHasTheContractFields) {
  const json j = Json("describe ice-tea --json");
  for (const char* k : {"name", "dimensions_m", "mass_kg", "mu_table_static", "mu_table_kinetic", "mu_finger_static",
                        "mu_finger_kinetic", "f_max_N", "m_max_Nm", "c_m"}) {
    EXPECT_TRUE(j.contains(k)) << k;
  }
  EXPECT_EQ(j["name"], "ice-tea");
  EXPECT_DOUBLE_EQ(j["mass_kg"].get<double>(), 0.419);
  EXPECT_DOUBLE_EQ(j["f_max_N"].get<double>(), 0.269 * 0.419 * 9.81);
  EXPECT_NEAR(j["c_m"].get<double>(), j["m_max_Nm"].get<double>() / j["f_max_N"].get<double>(), 1e-15);
  // the unit square's mean distance from its centre is 0.382597858; the 0.09 m base scales it
  EXPECT_NEAR(j["c_m"].get<double>(), 0.09 * 0.3825978582, 1e-9);
}

TEST(Cli, DescribeReadsYamlFiles) {
  const json j = Json(std::string("describe ") + OMS_SOURCE_DIR + "/examples/objects/book.yaml --json");
  EXPECT_EQ(j["name"], "book");
  EXPECT_DOUBLE_EQ(j["f_max_N"].get<double>(), 0.30 * 0.8 * 9.81);
}

TEST(Cli, ObjectsListsTheCatalog) {
  const json j = Json("objects --json");
  ASSERT_EQ(j["objects"].size(), 3u);
  EXPECT_EQ(j["objects"][0]["name"], "ice-tea");
  EXPECT_EQ(j["objects"][2]["name"], "cereal");
}

TEST(Cli, PredictStaticOutcomesAroundTheTextbookThreshold) {
  // ice-tea: w = 0.09 m, μs = 0.298 → h* = w/(2 μs) = 0.1510 m; slide force μs m g = 1.2249 N
  const json high = Json("predict-static ice-tea --face -x --height 0.20 --force 1.0 --json");
  EXPECT_EQ(high["outcome"], "topple");  // tips at m g (w/2)/h = 0.9248 N < 1.0 N < 1.2249 N
  EXPECT_NEAR(high["topple_force_N"].get<double>(), 4.11039 * 0.045 / 0.20, 1e-9);
  const std::vector<int> far_edge_pivots = high["rotation_axis"]["pivot_vertices"];
  EXPECT_EQ(far_edge_pivots.size(), 2u);
  // pushing +x tips about the far edge x = +0.045 with the axis along +y
  EXPECT_NEAR(high["rotation_axis"]["point_O_m"][0].get<double>(), 0.045, 1e-12);
  EXPECT_NEAR(high["rotation_axis"]["direction_O"][1].get<double>(), 1.0, 1e-12);
  const json low = Json("predict-static ice-tea --face -x --height 0.05 --force 1.3 --json");
  EXPECT_EQ(low["outcome"], "slide");
  EXPECT_TRUE(low["rotation_axis"].is_null());
  EXPECT_EQ(Json("predict-static ice-tea --face -x --height 0.05 --force 0.5 --json")["outcome"], "none");
  EXPECT_EQ(Json("predict-static ice-tea --face +y --height 0.22 --force 2.0 --json")["outcome"], "slide_and_topple");
}

TEST(Cli, PlanHeightFeasibleAndInfeasible) {
  const json slide = Json("plan-height ice-tea --mode slide --json");
  EXPECT_TRUE(slide["feasible"].get<bool>());
  EXPECT_GT(slide["height_m"].get<double>(), 0.012);
  EXPECT_GT(slide["force_N"].get<double>(), 1.1 * 0.298 * 0.419 * 9.81);
  // a flat box cannot be tipped by a push from the side without sliding
  const std::string flat = Scratch("flat.yaml");
  std::ofstream(flat) << "name: tray\nshape: box\ndimensions_m: [0.3, 0.2, 0.03]\nmass_kg: 0.5\n"
                         "mu_table: {static: 0.3, kinetic: 0.25}\nmu_finger: {static: 0.6, kinetic: 0.5}\n";
  const json topple = Json("plan-height " + flat + " --mode topple --json");
  EXPECT_FALSE(topple["feasible"].get<bool>());
  EXPECT_TRUE(topple["height_m"].is_null());
  EXPECT_FALSE(topple["message"].get<std::string>().empty());
  std::remove(flat.c_str());
}

TEST(Cli, PushThroughTheCentreTranslates) {
  const json j = Json("push ice-tea --speed 0.05 --duration 2 --json");
  EXPECT_NEAR(j["final_pose"][0].get<double>(), 0.1, 1e-9);
  EXPECT_NEAR(j["final_pose"][2].get<double>(), 0.0, 1e-12);
}

TEST(Cli, LimitSurfaceReportsTheDeviation) {
  const json j = Json("limit-surface ice-tea --grid 32 --samples 200 --json");
  EXPECT_NEAR(j["exact_f_max_N"].get<double>(), j["ellipsoid_f_max_N"].get<double>(), 1e-12);
  EXPECT_NEAR(j["exact_m_max_Nm"].get<double>(), j["ellipsoid_m_max_Nm"].get<double>(),
              2e-3 * j["ellipsoid_m_max_Nm"].get<double>());
  EXPECT_GT(j["twist_angle_max_deg"].get<double>(), j["twist_angle_mean_deg"].get<double>());
}

// the faces of the cereal box: near a translation the exact surface turns it (c² + r²)/(c_h² + r²) times faster than
// the ellipse, c_h² = l²/12 along the push (uniform pressure): 3.67 on the long faces (pushed across, r = 26 mm,
// l = 52 mm), 0.96 on the short ones; at the finger cone's edges the exact turn is larger too, less so
TEST(Cli, LimitSurfaceReportsHowTheExactSurfaceTurnsAtEachFace) {
  const json j = Json("limit-surface cereal --grid 48 --samples 50 --json");
  ASSERT_EQ(j["faces"].size(), 4u);
  const double c = j["faces"][0]["c_m"].get<double>();
  for (const json& f : j["faces"]) {
    const double r = f["r_m"].get<double>();
    const bool long_face = r < 0.05;
    const double l = long_face ? 0.052 : 0.192;  // the extent along the push
    EXPECT_NEAR(f["c_translation_m"].get<double>(), l / std::sqrt(12.0), 1e-9);
    EXPECT_NEAR(f["near_translation_turn_ratio"].get<double>(), (c * c + r * r) / (l * l / 12.0 + r * r), 1e-9);
    EXPECT_NEAR(f["near_translation_turn_ratio"].get<double>(), long_face ? 3.67 : 0.96, 0.01);
    ASSERT_EQ(f["cone_edge"].size(), 2u);
    for (const json& e : f["cone_edge"]) {
      const double exact = e["turn_exact_per_m"].get<double>(), ellipse = e["turn_ellipsoid_per_m"].get<double>();
      // the + edge pushes the contact along +t and turns the object clockwise
      EXPECT_EQ(exact < 0.0, e["side"] == "+t");
      EXPECT_GT(exact / ellipse, 1.1);
      EXPECT_LT(exact / ellipse, f["near_translation_turn_ratio"].get<double>() + (long_face ? 0.0 : 0.5));
    }
  }
}

TEST(Cli, DemoRunsTheMainJobAndItsChecksAgree) {
  const json j = Json("demo --json");
  ASSERT_EQ(j["objects"].size(), 3u);
  for (const auto& o : j["objects"]) {
    if (o["plan_slide"]["feasible"].get<bool>()) {
      EXPECT_EQ(o["check_slide"], "slide") << o["name"];
    }
    if (o["plan_topple"]["feasible"].get<bool>()) {
      EXPECT_EQ(o["check_topple"], "topple") << o["name"];
    }
    EXPECT_NEAR(o["push_centre"]["final_pose"][2].get<double>(), 0.0, 1e-12);
  }
}

TEST(Cli, SimulateReportsTheContractFieldsAndWritesALog) {
  const std::string scenario = std::string(OMS_SOURCE_DIR) + "/examples/scenarios/push_ellipsoid.yaml";
  const std::string log = Scratch("run.jsonl");
  const json j = Json("simulate " + scenario + " --seed 5 --log " + log + " --json");
  EXPECT_EQ(j["world"], "ellipsoid");
  EXPECT_EQ(j["seed"], 5);
  EXPECT_NEAR(j["final_pose"]["x_m"].get<double>(), 0.8006, 1e-3);
  EXPECT_NEAR(j["final_pose"]["yaw_deg"].get<double>(), 0.0, 1e-9);
  EXPECT_NEAR(j["distance_pushed_m"].get<double>(), 0.2006, 1e-3);
  EXPECT_GT(j["contact_time_s"].get<double>(), 10.0);
  EXPECT_EQ(j["samples"]["truth"], 11000);
  EXPECT_NEAR(j["samples"]["force"].get<double>(), 1100, 2);
  std::ifstream in(log);
  std::string first;
  std::getline(in, first);
  const json header = json::parse(first);
  EXPECT_EQ(header["type"], "header");
  EXPECT_EQ(header["seed"], 5);
  int lines = 1;
  for (std::string line; std::getline(in, line);) ++lines;
  EXPECT_EQ(lines, j["log_records"].get<int>());
  std::remove(log.c_str());
  // the truth can be chosen on the command line
  EXPECT_EQ(Json("simulate " + scenario + " --world exact --json")["world"], "exact");
}

TEST(Cli, SimulateFailuresLeaveNoPartialLog) {
  const std::string bad = Scratch("bad_scenario.yaml");
  std::ofstream(bad) << "object: ice-tea\nfinger: {height_m: 0.05, start_m: [0, 0]}\npath: [{to_m: [1, 0], speed_mps: 0.1}]\n";
  const std::string log = Scratch("never.jsonl");
  const CliRun r = Oms("simulate " + bad + " --log " + log + " --json");
  EXPECT_EQ(r.status, 1);
  EXPECT_THAT(r.err, HasSubstr("starts inside the object"));
  EXPECT_FALSE(std::ifstream(log).good());
  EXPECT_FALSE(std::ifstream(log + ".partial").good());
  const CliRun unwritable = Oms("simulate " + std::string(OMS_SOURCE_DIR) +
                                "/examples/scenarios/push_ellipsoid.yaml --log /nonexistent/dir/x.jsonl --json");
  EXPECT_EQ(unwritable.status, 1);
  EXPECT_THAT(unwritable.err, HasSubstr("cannot write"));
  std::remove(bad.c_str());
}

// the main job: the contract fields of `oms push --from --to` (issue: control), in the robot frame W, degrees
TEST(Cli, ControlledPushReachesTheThesisGoalAndReportsTheContractFields) {
  const std::string log = Scratch("push.jsonl");
  const json j = Json("push ice-tea --from 0.96,-0.28,0 --to 0.7,-0.12,0 --world ellipsoid --seed 2 --log " + log +
                      " --json");
  EXPECT_TRUE(j["reached"].get<bool>());
  EXPECT_FALSE(j["declined"].get<bool>());
  EXPECT_LT(j["final_error_mm"].get<double>(), 5.0);
  EXPECT_LT(j["final_error_deg"].get<double>(), 2.0);
  EXPECT_GT(j["duration_s"].get<double>(), 5.0);
  EXPECT_EQ(j["faces_touched"].get<int>(), 1);
  EXPECT_GE(j["finger_slip_fraction"].get<double>(), 0.0);
  EXPECT_LE(j["finger_slip_fraction"].get<double>(), 1.0);
  EXPECT_NEAR(j["final_pose"]["x_m"].get<double>(), 0.7, 0.005);
  EXPECT_NEAR(j["final_pose"]["y_m"].get<double>(), -0.12, 0.005);
  EXPECT_TRUE(j["reason"].is_null());
  // a pure translation, yet the law first turns the box towards the auxiliary direction and back (50° on this push):
  // the excursion beyond the start's yaw error, and the planner's own model predicted it (ellipsoid world, no mismatch)
  EXPECT_GT(j["yaw_excursion_deg"].get<double>(), 20.0);
  EXPECT_NEAR(j["yaw_excursion_deg"].get<double>(), j["predicted_yaw_excursion_deg"].get<double>(), 3.0);
  EXPECT_EQ(j["plan_excursion_weight"].get<double>(), 0.0);  // the default
  EXPECT_EQ(j["face_choices"].get<int>(), 0);  // undisturbed: no re-choice, so no prediction of one
  EXPECT_FALSE(j["disturbed_beyond_reach"].get<bool>());
  EXPECT_TRUE(j["replan_predicted_error_mm"].is_null());
  // … all of it before its last 6 cm: there it turns 0.8° (0.13° predicted)
  EXPECT_LT(j["late_turn_deg"].get<double>(), 2.0);
  EXPECT_NEAR(j["late_turn_deg"].get<double>(), j["predicted_late_turn_deg"].get<double>(), 1.0);
  // ranked with the excursion (1 rad counts as the success bound) the planner pushes a smaller swing: 43°
  const json k = Json("push ice-tea --from 0.96,-0.28,0 --to 0.7,-0.12,0 --world ellipsoid --seed 2 "
                      "--plan-excursion-weight 1 --json");
  EXPECT_TRUE(k["reached"].get<bool>());
  EXPECT_LT(k["yaw_excursion_deg"].get<double>(), j["yaw_excursion_deg"].get<double>() - 3.0);
  std::ifstream in(log);
  std::string first;
  ASSERT_TRUE(std::getline(in, first));
  EXPECT_EQ(json::parse(first)["type"], "header");
  std::remove(log.c_str());
  // a pure rotation in place: declined with a reason, nothing pushed
  const json d = Json("push ice-tea --from 0.8,-0.2,0 --to 0.8,-0.2,30 --world ellipsoid --json");
  EXPECT_TRUE(d["declined"].get<bool>());
  EXPECT_FALSE(d["reached"].get<bool>());
  EXPECT_THAT(d["reason"].get<std::string>(), HasSubstr("own model"));
  // the old form without --from/--to is the open-loop prediction, unchanged
  EXPECT_TRUE(Json("push ice-tea --json").contains("final_pose"));
}

TEST(Cli, BenchControlReportsRates) {
  const json j = Json("bench control --object coffee --trials 4 --world ellipsoid --mismatch 0 --seed 3 --json");
  EXPECT_EQ(j["trials"].get<int>(), 4);
  const double s = j["success_rate"].get<double>(), d = j["declined_rate"].get<double>();
  EXPECT_GE(s, 0.0);
  EXPECT_LE(s + d, 1.0 + 1e-12);
  EXPECT_TRUE(j["final_error_mm"].contains("median"));
  EXPECT_TRUE(j["final_error_deg"].contains("p95"));
  EXPECT_EQ(j["plan_exact_checks"].get<int>(), 3);  // the default
  EXPECT_EQ(j["plan_saturation_weight"].get<double>(), 1.0);  // the default
  EXPECT_EQ(j["plan_excursion_weight"].get<double>(), 0.0);  // the default
  // no pokes, no disturbance: nothing re-chosen, nothing flagged
  EXPECT_EQ(j["disturbed_beyond_reach_rate"].get<double>(), 0.0);
  EXPECT_EQ(j["failed_disturbed_beyond_reach_share"].get<double>(), 0.0);
  // seeded: the same figures again
  EXPECT_EQ(Json("bench control --object coffee --trials 4 --world ellipsoid --mismatch 0 --seed 3 --json")["final_error_mm"],
            j["final_error_mm"]);
  EXPECT_EQ(Json("bench control --object coffee --trials 1 --world ellipsoid --mismatch 0 --seed 3 --plan-exact-checks 0 "
                 "--json")["plan_exact_checks"].get<int>(),
            0);
  EXPECT_EQ(Json("bench control --object coffee --trials 1 --world ellipsoid --mismatch 0 --seed 3 "
                 "--plan-saturation-weight 0.5 --json")["plan_saturation_weight"].get<double>(),
            0.5);
  EXPECT_EQ(Json("bench control --object coffee --trials 1 --world ellipsoid --mismatch 0 --seed 3 "
                 "--plan-excursion-weight 1 --json")["plan_excursion_weight"].get<double>(),
            1.0);
}

// --camera-calibration touch (the default): the calibration is run first and reported with what it left (the
// simulator's truth); none reports only the method
TEST(Cli, CameraCalibrationByTouchIsReportedWithWhatItLeft) {
  // touch is the default
  const json touch = Json("push ice-tea --from 0.96,-0.28,0 --to 0.7,-0.12,0 --world ellipsoid --json");
  const json& c = touch["camera_calibration"];
  EXPECT_EQ(c["method"], "touch");
  EXPECT_EQ(c["touches"].get<int>(), 6);
  // the default camera error is (1.5 mm, −1 mm, 0.3°)
  EXPECT_NEAR(c["x_mm"].get<double>(), 1.5, 0.6);
  EXPECT_NEAR(c["y_mm"].get<double>(), -1.0, 0.8);
  EXPECT_NEAR(c["yaw_deg"].get<double>(), 0.3, 0.06);
  EXPECT_LT(c["residual_at_box_mm"].get<double>(), 0.3);
  EXPECT_LT(c["residual_workspace_max_mm"].get<double>(), 1.0);
  EXPECT_LT(std::abs(c["residual_yaw_deg"].get<double>()), 0.06);
  EXPECT_GT(c["duration_s"].get<double>(), 10.0);
  EXPECT_TRUE(touch["reached"].get<bool>());
  const json none = Json("push ice-tea --from 0.96,-0.28,0 --to 0.7,-0.12,0 --world ellipsoid --camera-calibration "
                         "none --json");
  EXPECT_EQ(none["camera_calibration"], json({{"method", "none"}}));
  const json bench = Json("bench control --object coffee --trials 1 --world ellipsoid --mismatch 0 --seed 3 --json");
  EXPECT_EQ(bench["camera_calibration"]["method"], "touch");
  EXPECT_LT(bench["camera_calibration"]["residual_workspace_max_mm"].get<double>(), 1.0);
  // the calibration alone, at another pose
  const json alone = Json("calibrate-camera --at 0.9,-0.1,30 --seed 4 --json");
  EXPECT_EQ(alone["world"], "exact");
  EXPECT_NEAR(alone["box_pose"]["x_m"].get<double>(), 0.9, 5e-4);
  EXPECT_NEAR(alone["box_pose"]["yaw_deg"].get<double>(), 30.0, 0.1);
  EXPECT_LT(alone["residual_at_box_mm"].get<double>(), 0.3);
}

// sec. 5.1 executed in MuJoCo: the planned height, and what the box did
TEST(Cli, SlideAndToppleReportWhatTheBoxDid) {
  const json slide = Json("slide ice-tea --distance 0.05 --json");
  EXPECT_EQ(slide["world"], "mujoco");
  EXPECT_FALSE(slide["toppled"].get<bool>());
  EXPECT_NEAR(slide["slid_m"].get<double>(), 0.05, 0.003);
  EXPECT_LT(slide["tilt_max_deg"].get<double>(), 1.0);
  EXPECT_GT(slide["height_m"].get<double>(), 0.0);
  EXPECT_GT(slide["force_N"].get<double>(), 0.0);
  const json topple = Json("topple ice-tea --json");
  EXPECT_TRUE(topple["toppled"].get<bool>());
  EXPECT_GT(topple["tilt_max_deg"].get<double>(), topple["tip_angle_deg"].get<double>());
  EXPECT_GT(topple["height_m"].get<double>(), slide["height_m"].get<double>());
}

// the arm reaches a point above the table finger down, around an obstacle near the straight line from home
TEST(Cli, ReachReportsTheContractFields) {
  const json free = Json("reach 0.6,-0.4,0.9 --json");
  EXPECT_TRUE(free["reached"].get<bool>());
  EXPECT_LE(free["position_error_mm"].get<double>(), 1.0);
  EXPECT_LE(free["orientation_error_deg"].get<double>(), 1.0);
  EXPECT_TRUE(free["min_obstacle_clearance_m"].is_null());
  EXPECT_GT(free["min_joint_limit_margin_deg"].get<double>(), 0.0);
  const json around = Json("reach 0.6,-0.4,0.9 --obstacle 0.68,-0.3,0.95,0.03 --json");
  EXPECT_TRUE(around["reached"].get<bool>());
  EXPECT_GT(around["min_obstacle_clearance_m"].get<double>(), 0.03);  // outside the 3 cm safety margin
  const json far = Json("reach 3,0,1 --json");
  EXPECT_FALSE(far["reached"].get<bool>());
  EXPECT_EQ(far["status"], "out_of_reach");
}

TEST(Cli, BadInputIsOneErrorLineAndNonZeroExit) {
  struct Case {
    std::string args;
    int status;
    std::string expected;
  };
  const std::string empty = Scratch("empty.yaml");
  std::ofstream(empty) << "";
  const Case cases[] = {
      {"describe teapot --json", 1, "unknown object 'teapot'"},
      {"describe " + empty + " --json", 1, "expected a mapping"},
      {"predict-static ice-tea --face top --height 0.1 --force 1 --json", 1, "unknown face 'top'"},
      {"predict-static ice-tea --face -x --height 0.5 --force 1 --json", 1, "height must be within the face"},
      {"predict-static ice-tea --face -x --height nan --force 1 --json", 1, "finite"},
      {"predict-static ice-tea --face -x --height 0.1 --force -3 --json", 1, "--force must be in [0, 1e6] N"},
      {"predict-static ice-tea --face -x --height 0.1 --json", 2, "--force"},
      {"predict-static ice-tea --face -x --height abc --force 1 --json", 2, "--height"},
      {"plan-height ice-tea --mode fly --json", 2, "fly"},
      {"plan-height ice-tea --mode slide --finger-diameter -1 --json", 1, "finger"},
      {"limit-surface ice-tea --grid 0 --json", 1, "--grid"},
      {"frobnicate", 2, "subcommand"},
      {"", 2, "subcommand"},
      {"simulate /nonexistent.yaml --json", 1, "cannot open scenario file"},
      {"simulate " + std::string(OMS_SOURCE_DIR) + "/examples/scenarios/push_ellipsoid.yaml --world bullet --json", 2, "bullet"},
      {"bench nothing --json", 2, "nothing"},
      {"push ice-tea --from 0.9,-0.2 --to 0.7,-0.1,0 --json", 1, "--from: expected X,Y,YAW"},
      {"push ice-tea --from 0.9,-0.2,0 --to 0.7,abc,0 --json", 1, "--to: expected X,Y,YAW"},
      {"push ice-tea --from 0.9,-0.2,0 --to 0.7,-0.1,nan --json", 1, "--to: expected X,Y,YAW"},
      {"push ice-tea --from 0.9,-0.2,0 --json", 1, "--from and --to go together"},
      {"push ice-tea --from 0.9,-0.2,0 --to 0.7,-0.1,0 --workspace 1,0,-1,1 --json", 1,
       "--workspace: expected XMIN,XMAX,YMIN,YMAX"},
      {"push ice-tea --from 0.9,-0.2,0 --to 0.7,-0.1,0 --workspace 0,1.6,-1.2 --json", 1, "--workspace: expected"},
      {"push ice-tea --from 0.9,-0.2,0 --to 0.7,-0.1,0 --workspace 0,nan,-1,1 --json", 1, "--workspace: expected"},
      {"push teapot --from 0.9,-0.2,0 --to 0.7,-0.1,0 --json", 1, "unknown object 'teapot'"},
      {"push ice-tea --from 0.9,-0.2,0 --to 0.7,-0.1,0 --mismatch 2 --json", 2, "--mismatch"},
      {"push ice-tea --from 0.9,-0.2,0 --to 0.7,-0.1,0 --world bullet --json", 2, "bullet"},
      {"bench control --object ice-tea --trials 0 --json", 1, "--trials"},
      {"bench control --object ice-tea --trials 2 --plan-exact-checks -1 --json", 2, "--plan-exact-checks"},
      {"push ice-tea --from 0.9,-0.2,0 --to 0.7,-0.1,0 --plan-exact-checks abc --json", 2, "--plan-exact-checks"},
      {"bench control --object ice-tea --trials 2 --plan-saturation-weight -1 --json", 2, "--plan-saturation-weight"},
      {"push ice-tea --from 0.9,-0.2,0 --to 0.7,-0.1,0 --plan-saturation-weight nan --json", 1,
       "plan_saturation_weight must be finite"},
      {"bench control --object ice-tea --trials 2 --plan-excursion-weight -1 --json", 2, "--plan-excursion-weight"},
      {"push ice-tea --from 0.9,-0.2,0 --to 0.7,-0.1,0 --plan-excursion-weight nan --json", 1,
       "plan_excursion_weight must be finite"},
      {"push ice-tea --from 0.9,-0.2,0 --to 0.7,-0.1,0 --camera-calibration laser --json", 2, "--camera-calibration"},
      {"bench control --object ice-tea --trials 2 --camera-calibration 1 --json", 2, "--camera-calibration"},
      {"calibrate-camera --at 1,x,0 --json", 1, "--at: expected X,Y,YAW"},
      {"calibrate-camera --world table --json", 2, "--world"},
      {"slide ice-tea --distance -1 --json", 1, "distance"},
      {"slide ice-tea --json", 2, "--distance"},
      {"topple ice-tea --world exact --json", 1, "needs the 'mujoco' world"},
      {"topple teapot --json", 1, "unknown object 'teapot'"},
      {"reach 0.75,-0.2 --json", 1, "reach: expected X,Y,Z"},
      {"reach 0.75,-0.2,nan --json", 1, "reach: expected X,Y,Z"},
      {"reach 0.75,-0.2,0.9 --obstacle 1,1,1 --json", 1, "--obstacle: expected X,Y,Z,R"},
      {"reach 0.75,-0.2,0.9 --obstacle 1,1,1,0 --json", 1, "radius must be > 0"},
      {"reach 0.75,-0.2,0.9 --urdf /nonexistent.urdf --json", 1, "/nonexistent.urdf"},
      // found by the mutation test (tests/cli/cli_mutation_slow_test.cc)
      {"reach 0.6,-0.4,0.9 --obstacle 0.68,-0.3,0.95,1e308 --json", 1, "within 100 m"},
      {"reach 0.6,-0.4,0.9 --obstacle 0.6,-0.4,0.9,0.01 --json", 1, "the goal lies inside an obstacle's safety sphere"},
      {"bench control --object ice-tea --trials 1 --threads 2147483647 --json", 1, "threads must be in [0, 256]"},
      {"bench control --object ice-tea --trials 2000000 --json", 1, "--trials must be in [1, 1000000]"},
      {"push ice-tea --from 0.9,-0.2,0 --to 0.7,-0.1,0 --turn-gain sometimes --json", 2, "--turn-gain"},
      {"push ice-tea --from 0.9,-0.2,0 --to 0.7,-0.1,0 --nonholonomic-point here --json", 2, "--nonholonomic-point"},
      {"bench control --object ice-tea --trials 1 --nonholonomic-point guess --json", 2, "--nonholonomic-point"},
      {"push ice-tea --from 0.9,-0.2,0 --to 0.7,-0.1,0 --plan-exact-rescues -1 --json", 2, "--plan-exact-rescues"},
      {"bench control --object ice-tea --trials 1 --mismatch-params size --json", 1, "unknown group 'size'"},
      {"bench control --object ice-tea --trials 1 --mismatch-params mass, --json", 1, "unknown group ''"},
      {"slide ice-tea --distance 100 --json", 1, "distance_m must be in (0, 1.5] m"},
      {"push ice-tea --from 0.9,-0.2,1e308 --to 0.7,-0.1,0 --json", 1, "|YAW| <= 360"},
      {"push ice-tea --from 1e308,-0.2,0 --to 0.7,-0.1,0 --json", 1, "--from: expected X,Y,YAW"},
      {"predict-static ice-tea --face -x --height 0.1 --force 1e308 --json", 1, "--force must be in [0, 1e6] N"},
      {"push ice-tea --from 0.9,-0.2,0 --to 0.7,-0.1,0 --log --json", 2, "--log: got '--json' for its value"},
      {"explore ice-tea --repeat 1 --save --db /proc/nonexistent/kb.db --json", 1, "--db: no directory"},
      // a name with a control character and a newline (made by the shell's printf): quoted back on one line
      {"describe \"$(printf 'x\\001\\ny')\" --json", 1, "unknown object 'x\\x01\\ny'"},
  };
  for (const auto& c : cases) {
    const CliRun r = Oms(c.args);
    EXPECT_EQ(r.status, c.status) << c.args << "\n" << r.err;
    EXPECT_EQ(r.out, "") << c.args;
    EXPECT_THAT(r.err, HasSubstr(c.expected)) << c.args;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << c.args << ": " << r.err;
  }
  std::remove(empty.c_str());
}

}  // namespace
