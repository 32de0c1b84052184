// `oms predict` as users script it: the contract fields, per-file errors, and the exit status.
#include <algorithm>
#include <array>
#include <cstdio>
#include <filesystem>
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

const std::string kData = "/work/shared/data/mit-push";

using oms::testing::CliRun;
using oms::testing::Oms;
using oms::testing::Scratch;

std::string Quote(const std::string& s) { return "'" + s + "'"; }

TEST(predict_cli, ReplaysRealFilesAndReportsABrokenOneWithoutFailing) {
  const std::string good = kData + "/abs/motion_surface=abs_shape=rect1_a=0_v=75_i=2.000_s=0.800_t=0.698.h5";
  const std::string good2 = kData + "/abs/motion_surface=abs_shape=hex_a=0_v=50_i=4.000_s=0.700_t=0.349.h5";
  if (!std::filesystem::exists(good) || !std::filesystem::exists(good2)) GTEST_SKIP() << "no MIT push sample";
  const std::string broken = Scratch("motion_surface=abs_shape=rect1_broken.h5");
  std::ofstream(broken) << "garbage";
  const CliRun r = Oms("predict " + Quote(good) + " " + Quote(broken) + " " + Quote(good2) + " --shapes " +
                       Quote(kData + "/shapes.json") + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(r.err, "");
  const json j = json::parse(r.out);
  for (const char* k : {"mean_final_error_mm", "mean_final_error_deg", "median_final_error_mm",
                        "median_final_error_deg", "mean_measured_displacement_mm", "mean_measured_rotation_deg"}) {
    EXPECT_TRUE(j.contains(k)) << k;
    EXPECT_TRUE(j["shapes"]["rect1"].contains(k)) << k;
    EXPECT_TRUE(j["files"][0].contains(k)) << k;
  }
  EXPECT_EQ(j["files_evaluated"], 2);
  EXPECT_EQ(j["files_failed"], 1);
  EXPECT_EQ(j["shapes"]["rect1"]["count"], 1);
  EXPECT_EQ(j["shapes"]["hex"]["count"], 1);
  EXPECT_THAT(j["files"][1]["error"].get<std::string>(), HasSubstr("not an HDF5 file"));
  EXPECT_LT(j["files"][0]["final_error_mm"].get<double>(), 2.0);
  EXPECT_NEAR(j["files"][0]["measured_displacement_mm"].get<double>(), 40.7, 0.5);
  // the default shapes file is found beside the data's directory: same answer without --shapes
  const CliRun d = Oms("predict " + Quote(good) + " --json");
  ASSERT_EQ(d.status, 0) << d.err;
  EXPECT_DOUBLE_EQ(json::parse(d.out)["mean_final_error_mm"].get<double>(),
                   j["files"][0]["final_error_mm"].get<double>());
}

// --html: one report per evaluated file, with the predicted path as the estimate stream next to the measured poses
// oms's own logs: oms push --log, then oms predict on it, beside an MIT file; each kind with its own parameters
TEST(predict_cli, ReplaysAnOmsLogBesideAnMitFile) {
  const std::string log = Scratch("pushed.jsonl");
  const CliRun p = Oms("push ice-tea --from 0.96,-0.28,0 --to 0.7,-0.12,0 --world exact --log " + Quote(log) + " --json");
  ASSERT_EQ(p.status, 0) << p.err;
  const std::string mit = kData + "/abs/motion_surface=abs_shape=rect1_a=0_v=75_i=2.000_s=0.800_t=0.698.h5";
  const bool have_mit = std::filesystem::exists(mit);
  const CliRun r = Oms("predict " + Quote(log) + (have_mit ? " " + Quote(mit) : std::string()) + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["files_evaluated"], have_mit ? 2 : 1);
  const json& f = j["files"][0];
  EXPECT_EQ(f["kind"], "oms-log");
  EXPECT_EQ(f["reference"], "truth");
  EXPECT_EQ(f["shape"], "ice-tea");
  EXPECT_EQ(f["mu_finger"], 0.567);  // the logged object's, not the MIT calibration's
  EXPECT_EQ(f["max_step_mm"], 0.02);
  // the push turns the box by about 68° and back; the replay, on the same physics, ends within a few mm and degrees
  EXPECT_LT(f["final_error_mm"].get<double>(), 4.0);
  EXPECT_LT(f["final_error_deg"].get<double>(), 4.0);
  EXPECT_GT(f["measured_displacement_mm"].get<double>(), 250.0);
  if (have_mit) {
    EXPECT_FALSE(j["files"][1].contains("kind"));
    EXPECT_EQ(j["mu_finger"], 0.225);
  }
  // against the camera instead
  const CliRun c = Oms("predict " + Quote(log) + " --reference camera --json");
  ASSERT_EQ(c.status, 0) << c.err;
  EXPECT_EQ(json::parse(c.out)["files"][0]["reference"], "camera");
  std::filesystem::remove(log);
}

TEST(predict_cli, HtmlReportsThePredictedAndMeasuredPathsPerFile) {
  const std::string good = kData + "/abs/motion_surface=abs_shape=rect1_a=0_v=75_i=2.000_s=0.800_t=0.698.h5";
  if (!std::filesystem::exists(good)) GTEST_SKIP() << "no MIT push sample";
  const std::filesystem::path bundle = std::filesystem::path(OMS_CLI).parent_path() / ".." / "share" / "oms" / "viewer.js";
  if (!std::filesystem::exists(bundle)) GTEST_SKIP() << "no viewer bundle (scripts/install-web.sh)";
  const std::string html = Scratch("mit.html");
  std::filesystem::remove(html);
  const CliRun r = Oms("predict " + Quote(good) + " --html " + Quote(html) + " --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  ASSERT_EQ(j["html"].size(), 1u);
  EXPECT_EQ(j["html"][0], html);
  EXPECT_EQ(j["files"][0]["html"], html);
  std::ifstream in(html);
  const std::string page((std::istreambuf_iterator<char>(in)), {});
  EXPECT_GT(page.size(), 100000u);  // the bundle and the data are inside
  EXPECT_THAT(page, HasSubstr("object_outline_m"));
  EXPECT_THAT(page, HasSubstr("recorded (MIT push dataset)"));
  EXPECT_FALSE(std::filesystem::exists(html + ".log.jsonl"));  // the intermediate log is gone
}

TEST(predict_cli, NoEvaluableFileIsOneErrorLineAndExitOne) {
  const std::string broken = Scratch("motion_surface=abs_shape=rect1_only.h5");
  std::ofstream(broken) << "garbage";
  std::ofstream(Scratch("shapes.json")) << R"({"rect1": [[-0.045, -0.045], [0.045, -0.045], [0.045, 0.045], [-0.045, 0.045]]})";
  const CliRun r = Oms("predict " + Quote(broken) + " --json");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.out, "");
  EXPECT_THAT(r.err, HasSubstr("none of the 1 files could be evaluated"));
  EXPECT_THAT(r.err, HasSubstr("not an HDF5 file"));
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
}

}  // namespace
