// `oms parse` and `oms do`: the front end as users script it (docs/action_language.md).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli/cli_run.h"
#include "oms/knowledge/estimate_store.h"

namespace {

using ::testing::HasSubstr;
using nlohmann::json;
using oms::testing::CliRun;
using oms::testing::Oms;
using oms::testing::Scratch;

json Json(const std::string& args) { return oms::testing::OmsJson(args); }

// one error line on stderr, nothing on stdout, exit 1
std::string ErrorLine(const std::string& args) {
  const CliRun r = Oms(args);
  EXPECT_EQ(r.status, 1) << args << "\n" << r.out;
  EXPECT_EQ(r.out, "");
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  return r.err;
}

TEST(DoCli, ParseReportsTheModelTheObjectAndTheGoal) {
  const json j = Json("parse 'push the cereal box 10 cm left and turn it 30 degrees' --json");
  EXPECT_EQ(j["action"], "push");
  EXPECT_EQ(j["model"], "planar_sliding");
  EXPECT_EQ(j["object"], "cereal");
  EXPECT_EQ(j["object_words"], "cereal box");
  EXPECT_EQ(j["frame"], "W");
  EXPECT_EQ(j["goal"]["kind"], "relative");
  EXPECT_NEAR(j["goal"]["dx_m"].get<double>(), 0.0, 1e-15);
  EXPECT_NEAR(j["goal"]["dy_m"].get<double>(), 0.10, 1e-15);
  EXPECT_NEAR(j["goal"]["dyaw_deg"].get<double>(), 30.0, 1e-12);
  EXPECT_EQ(j["canonical"], "push the cereal box 100 mm to the left and turn it 30 degrees counterclockwise");

  const json place = Json("parse 'move the coffee box to x 0.7 y -0.12' --json");
  EXPECT_EQ(place["goal"]["kind"], "place");
  EXPECT_DOUBLE_EQ(place["goal"]["x_m"].get<double>(), 0.7);
  EXPECT_DOUBLE_EQ(place["goal"]["y_m"].get<double>(), -0.12);
  EXPECT_TRUE(place["goal"]["yaw_deg"].is_null());

  const json topple = Json("parse 'topple the coffee box' --json");
  EXPECT_EQ(topple["action"], "topple");
  EXPECT_EQ(topple["model"], "topple_slide");
  EXPECT_EQ(topple["goal"]["kind"], "topple");

  const json away = Json("parse 'push the ice tea box away' --json");
  EXPECT_EQ(away["goal"]["distance_defaulted"], true);
  EXPECT_DOUBLE_EQ(away["goal"]["dx_m"].get<double>(), 0.20);
}

TEST(DoCli, ASentenceItCannotMapIsOneLineNamingThePartAndAValidForm) {
  EXPECT_EQ(ErrorLine("parse 'slide the milk box 15 cm to the front' --json"),
            "oms: error: did not understand 'milk box' (at 10): is not an object I know (ice-tea, coffee, cereal, soda-can); "
            "say e.g. 'slide the ice tea box 15 cm to the front'\n");
  EXPECT_THAT(ErrorLine("parse 'slide the ice tea box 15 cm up'"), HasSubstr("'15 cm up' (at 22)"));
  EXPECT_THAT(ErrorLine("parse ''"), HasSubstr("the sentence is empty"));
  EXPECT_THAT(ErrorLine("do 'pull the coffee box 5 cm towards me'"), HasSubstr("only push"));
  // a bad sentence is refused before anything runs: no log is written
  const std::string log = Scratch("refused.jsonl");
  std::remove(log.c_str());
  EXPECT_THAT(ErrorLine("do 'slide the ice tea box 15 cm' --log " + log), HasSubstr("needs a direction"));
  EXPECT_FALSE(std::ifstream(log).good());
  // control characters in the sentence are escaped: the message stays one printable line (a newline is a blank)
  EXPECT_THAT(ErrorLine("parse \"$(printf 'push the coffee box 5 cm\\001 left')\""),
              HasSubstr("did not understand '\\x01' (at 24)"));
}

TEST(DoCli, DoRunsTheIssuesExamplesToTheirGoals) {
  // the issue's examples in `exact` with the simulator's default sensor noise; the topple in mujoco, where a box can
  // tip
  struct Case {
    std::string sentence;
    double x, y, yaw_deg;  // the goal from the default start (0.96, -0.28, 0)
  };
  for (const Case& c : {Case{"slide the ice tea box 15 cm to the front", 1.11, -0.28, 0.0},
                        Case{"push the cereal box 10 cm left and turn it 30 degrees", 0.96, -0.18, 30.0},
                        Case{"move the coffee box to x 0.7 y -0.12", 0.7, -0.12, 0.0},
                        Case{"push the ice tea box away", 1.16, -0.28, 0.0}}) {
    SCOPED_TRACE(c.sentence);
    const json j = Json("do '" + c.sentence + "' --world exact --json");
    EXPECT_EQ(j["reached"], true) << j["summary"];
    EXPECT_EQ(j["declined"], false);
    const json& o = j["outcome"];
    EXPECT_EQ(o["world"], "exact");
    EXPECT_NEAR(o["to"]["x_m"].get<double>(), c.x, 1e-12);
    EXPECT_NEAR(o["to"]["y_m"].get<double>(), c.y, 1e-12);
    EXPECT_NEAR(o["to"]["yaw_deg"].get<double>(), c.yaw_deg, 1e-9);
    EXPECT_LE(o["final_error_mm"].get<double>(), 5.0);
    EXPECT_LE(o["final_error_deg"].get<double>(), 2.0);
    // the last event is the outcome, in words
    ASSERT_FALSE(j["events"].empty());
    EXPECT_EQ(j["events"].back()["kind"], "outcome");
    EXPECT_THAT(j["events"].back()["text"].get<std::string>(), HasSubstr("reached its goal"));
    EXPECT_EQ(j["summary"], j["events"].back()["text"]);
  }
  const json topple = Json("do 'topple the coffee box' --json");
  EXPECT_EQ(topple["outcome"]["world"], "mujoco");
  EXPECT_EQ(topple["outcome"]["toppled"], true);
  EXPECT_EQ(topple["reached"], true);
  EXPECT_THAT(topple["summary"].get<std::string>(), HasSubstr("the coffee box toppled"));
}

TEST(DoCli, DoWithoutJsonTellsTheTaskAndTheEventsInWords) {
  const CliRun r = Oms("do 'slide the ice tea box 15 cm to the front'");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_THAT(r.out, HasSubstr("task: push the ice-tea box 150 mm to the front\n"));
  EXPECT_THAT(r.out, HasSubstr(": the ice tea box reached its goal, "));
}

TEST(DoCli, ATaskThatCannotRunIsOneErrorLine) {
  EXPECT_THAT(ErrorLine("do 'topple the coffee box' --from 0.8,-0.2,0"), HasSubstr("--from"));
  EXPECT_THAT(ErrorLine("do 'topple the coffee box' --world exact"), HasSubstr("mujoco"));
  EXPECT_THAT(ErrorLine("do 'slide the ice tea box 15 cm to the front' --from nan,0,0"), HasSubstr("--from"));
}

TEST(DoCli, TheInstanceInUseComesFromTheCatalogAndTheKnowledgeBaseWithEachValuesSource) {
  // the robot measured this ice-tea box heavier than the catalog says: its store has the mass, not the friction
  const std::string db = Scratch("do_kb.sqlite");
  std::remove(db.c_str());
  {
    auto store = oms::knowledge::EstimateStore::Open(db);
    oms::knowledge::StoredEstimate row;
    row.instance = "ice-tea";
    row.parameter = std::string(oms::knowledge::kMassKg);
    row.value = 0.45;
    row.std = 0.002;
    row.method = "tilt";
    row.time_utc = "2026-12-18T10:00:00Z";
    store.Save({row});
  }
  const json j = Json("do 'slide the ice tea box 15 cm to the front' --db " + db + " --json");
  EXPECT_EQ(j["reached"], true) << j["summary"];
  EXPECT_DOUBLE_EQ(j["properties"]["mass_kg"]["value"].get<double>(), 0.45);
  EXPECT_THAT(j["properties"]["mass_kg"]["source"].get<std::string>(), HasSubstr("measured (tilt, 2026-12-18T10:00:00Z"));
  EXPECT_DOUBLE_EQ(j["properties"]["mu_table_static"]["value"].get<double>(), 0.298);
  EXPECT_EQ(j["properties"]["mu_table_static"]["source"], "catalog");
  // without a knowledge base every value is the catalog's
  const json c = Json("parse 'slide the ice tea box 15 cm to the front' --json");
  EXPECT_FALSE(c.contains("properties"));
  EXPECT_THAT(ErrorLine("do 'slide the ice tea box 15 cm to the front' --db " + Scratch("none.sqlite")),
              HasSubstr("no such knowledge base"));
}

TEST(DoCli, AnotherShapesModelIsFoundThroughTheAssociationMapAndSaysWhatItCannotRun) {
  const json parsed = Json("parse 'topple the soda can' --json");
  EXPECT_EQ(parsed["object"], "soda-can");
  EXPECT_EQ(parsed["shape"], "cylinder");
  EXPECT_EQ(parsed["model"], "topple_slide");
  EXPECT_EQ(Json("parse 'slide the ice tea box 15 cm to the front' --json")["shape"], "box");
  // its model plans; the controller and the simulator are box-only, so `do` says so and runs nothing
  EXPECT_THAT(ErrorLine("do 'topple the soda can'"),
              HasSubstr("the soda-can is a cylinder: its model plans the topple at 0.107 m with 1.12 N, but the "
                        "pushing controller and the simulator handle boxes only so far; nothing was run"));
  EXPECT_THAT(ErrorLine("do 'push the soda can 10 cm left'"), HasSubstr("nothing was run"));
  const json can = Json("describe soda-can --json");
  EXPECT_EQ(can["shape"], "cylinder");
  EXPECT_DOUBLE_EQ(can["radius_m"].get<double>(), 0.033);
  EXPECT_NEAR(can["c_m"].get<double>(), 2.0 * 0.033 / 3.0, 1e-15);  // the disc's 2R/3
  const json plan = Json("plan-height soda-can --mode topple --json");
  EXPECT_EQ(plan["feasible"], true);
  // it tips before it slides: the force lies in the topple window below 0.9 μ_s m g
  EXPECT_NEAR(plan["force_N"].get<double>(), 0.37 * 9.81 * 0.033 / plan["height_m"].get<double>(), 1e-9);
  EXPECT_LT(plan["force_N"].get<double>(), 0.9 * 0.35 * 0.37 * 9.81);
  const json jar = Json(std::string("describe ") + OMS_SOURCE_DIR + "/examples/objects/jar.yaml --json");
  EXPECT_EQ(jar["shape"], "cylinder");
  EXPECT_DOUBLE_EQ(jar["com_height_m"].get<double>(), 0.06);
}

}  // namespace
