// The exploration and knowledge commands as a user scripts them: oms explore --save, then oms push / bench control
// believing what was stored; oms identify on a log oms wrote; bad files give one line and touch nothing.
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli/cli_run.h"

namespace oms::testing {
namespace {

using nlohmann::json;

std::string ReadAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

TEST(ExploreCli, MeasuresStoresAndAPushBelievesTheStoredValues) {
  const std::string db = Scratch("kb.db");
  std::filesystem::remove(db);
  const CliRun r = Oms("explore coffee --seed 3 --repeat 2 --save --db " + db + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  // every parameter of the contract, measured against the drawn truth (not the catalog's 0.51 kg)
  for (const char* k : {"mass_kg", "mu_table_static", "mu_table_kinetic", "mu_finger_static", "mu_finger_kinetic"}) {
    ASSERT_TRUE(j[k]["value"].is_number()) << k << ": " << j[k].dump();
    EXPECT_LT(std::abs(j[k]["relative_error"].get<double>()), 0.05) << k;
    EXPECT_GE(j[k]["std"].get<double>(), 0.0);
  }
  EXPECT_NE(j["mass_kg"]["truth"].get<double>(), 0.51);
  ASSERT_TRUE(j["cop_offset_m"]["value"].is_array());
  EXPECT_LT(j["cop_offset_m"]["error_m"].get<double>(), 0.002);
  EXPECT_EQ(j["saved"]["rows"], 7);

  // a push believes the measurements, and says so per parameter
  const CliRun p = Oms("push coffee --from 0.96,-0.28,0 --to 0.7,-0.12,0 --truth-seed 3 --db " + db + " --json");
  ASSERT_EQ(p.status, 0) << p.err;
  const json pj = json::parse(p.out);
  EXPECT_EQ(pj["truth_seed"], 3);
  EXPECT_EQ(pj["believed_sources"]["mass_kg"]["value"], j["mass_kg"]["value"]);
  EXPECT_EQ(pj["believed_sources"]["mass_kg"]["source"].get<std::string>().rfind("measured", 0), 0u);
  EXPECT_EQ(pj["believed_sources"]["mu_finger_kinetic"]["value"], j["mu_finger_kinetic"]["value"]);
}

// the force sensor is calibrated on the reference weight once and stored; a later exploration with that knowledge
// base uses the stored gain and names it as the source
TEST(ExploreCli, TheForceCalibrationIsStoredAndReused) {
  const std::string db = Scratch("calibration.db");
  std::filesystem::remove(db);
  const CliRun a = Oms("explore ice-tea --seed 4 --repeat 2 --calibrate-force --save --db " + db + " --json");
  ASSERT_EQ(a.status, 0) << a.err;
  const json ja = json::parse(a.out);
  EXPECT_EQ(ja["force_gain"]["source"], "measured now");
  EXPECT_NEAR(ja["force_gain"]["value"].get<double>(), 1.02, 0.003);
  EXPECT_EQ(ja["saved"]["rows"], 8);  // the seven of the object and the gain
  EXPECT_LT(std::abs(ja["mass_kg"]["relative_error"].get<double>()), 0.01);
  EXPECT_GT(ja["mass_uncorrected_kg"]["relative_error"].get<double>(), 0.015);

  const CliRun b = Oms("explore coffee --seed 4 --repeat 1 --db " + db + " --json");
  ASSERT_EQ(b.status, 0) << b.err;
  const json jb = json::parse(b.out);
  EXPECT_EQ(jb["force_gain"]["source"].get<std::string>().rfind("knowledge base " + db, 0), 0u) << jb["force_gain"];
  EXPECT_EQ(jb["force_gain"]["value"], ja["force_gain"]["value"]);
  EXPECT_NEAR(jb["mass_kg"]["value"].get<double>() * ja["force_gain"]["value"].get<double>(),
              jb["mass_uncorrected_kg"]["value"].get<double>(), 1e-9);

  // without a knowledge base nothing is corrected, and the output says why
  const CliRun c = Oms("explore coffee --seed 4 --repeat 1 --json");
  ASSERT_EQ(c.status, 0) << c.err;
  const json jc = json::parse(c.out);
  EXPECT_EQ(jc["force_gain"]["source"], "none");
  EXPECT_TRUE(jc["force_gain"]["value"].is_null());
  EXPECT_EQ(jc["mass_kg"]["value"], jc["mass_uncorrected_kg"]["value"]);
  // the table friction divides the sensor's force by the sensor's weight: the gain cancels, calibrated or not
  EXPECT_EQ(jb["mu_table_kinetic"]["value"], jc["mu_table_kinetic"]["value"]);
  EXPECT_EQ(jb["mu_table_static"]["value"], jc["mu_table_static"]["value"]);
}

// what the mujoco world cannot show gets a status and no number: its one friction coefficient per pair has no
// break-away peak and no stick/slip, and its camera sees the centre of mass
TEST(ExploreCli, InMujocoWhatCannotBeMeasuredSaysWhy) {
  const CliRun r = Oms("explore ice-tea --world mujoco --repeat 1 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  for (const char* k : {"mu_table_static", "mu_finger_static", "mu_finger_kinetic", "cop_offset_m"}) {
    EXPECT_TRUE(j[k]["value"].is_null()) << k;
    EXPECT_TRUE(j[k]["status"].is_string()) << k;
  }
  EXPECT_LT(std::abs(j["mass_kg"]["relative_error"].get<double>()), 0.05);
  EXPECT_LT(std::abs(j["mu_table_kinetic"]["relative_error"].get<double>()), 0.05);
}

TEST(ExploreCli, ACorruptKnowledgeBaseIsOneLineAndStaysUntouched) {
  const std::string db = Scratch("corrupt.db");
  {
    std::ofstream out(db, std::ios::binary);
    out << "this is not a database\n";
  }
  const std::string before = ReadAll(db);
  const CliRun r = Oms("explore ice-tea --repeat 1 --save --db " + db + " --json");
  EXPECT_EQ(r.status, 1);
  EXPECT_NE(r.err.find("not an SQLite database"), std::string::npos) << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_EQ(ReadAll(db), before);
  const CliRun p = Oms("push ice-tea --from 0.96,-0.28,0 --to 0.7,-0.12,0 --db " + db + " --json");
  EXPECT_EQ(p.status, 1);
  EXPECT_EQ(ReadAll(db), before);
  const CliRun missing = Oms("push ice-tea --from 0.96,-0.28,0 --to 0.7,-0.12,0 --db " + Scratch("none.db"));
  EXPECT_EQ(missing.status, 1);
  EXPECT_NE(missing.err.find("no such knowledge base"), std::string::npos) << missing.err;
  EXPECT_FALSE(std::filesystem::exists(Scratch("none.db")));
  EXPECT_NE(Oms("explore ice-tea --repeat 0").status, 0);
  EXPECT_NE(Oms("explore no-such-object").status, 0);
}

TEST(ExploreCli, IdentifyEvaluatesTheGoodLogAndNamesTheBadOne) {
  const std::string log = Scratch("push.jsonl"), bad = Scratch("bad.jsonl");
  ASSERT_EQ(Oms("push ice-tea --from 0.96,-0.28,0 --to 0.7,-0.12,0 --world exact --log " + log).status, 0);
  {
    std::ofstream out(bad);
    out << "{\"type\":\"header\"\n garbage\n";
  }
  const CliRun r = Oms("identify " + log + " " + bad + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["files_evaluated"], 1);
  EXPECT_EQ(j["files_failed"], 1);
  EXPECT_TRUE(j["files"][1].contains("error"));
  EXPECT_FALSE(j["files"][0].contains("error"));
  const CliRun all_bad = Oms("identify " + bad + " --json");
  EXPECT_EQ(all_bad.status, 1);
  EXPECT_EQ(std::count(all_bad.err.begin(), all_bad.err.end(), '\n'), 1) << all_bad.err;
}

}  // namespace
}  // namespace oms::testing
