// `oms bench faults` as users script it (docs/faults.md).
#include <algorithm>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "cli/cli_run.h"

namespace {

using ::testing::HasSubstr;
using nlohmann::json;
using oms::testing::CliRun;
using oms::testing::Oms;

TEST(FaultsCli, TheSuiteReportsEachKindsOutcomesAndTheLimits) {
  const CliRun r =
      Oms("bench faults --object ice-tea --trials 2 --seed 1 --faults camera_nan,camera_frozen --threads 2 --json");
  ASSERT_EQ(r.status, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["bench"], "faults");
  EXPECT_EQ(j["objects"], json::array({"ice-tea"}));
  EXPECT_EQ(j["limit_violations"], 0);
  EXPECT_EQ(j["unhandled"], 0);
  ASSERT_EQ(j["kinds"].size(), 2u);
  const json& nan = j["kinds"]["camera_nan"];
  const json& frozen = j["kinds"]["camera_frozen"];
  for (const json* k : {&nan, &frozen}) {
    EXPECT_EQ((*k)["pushes"], 2);
    EXPECT_EQ((*k)["fault_applied"], 2);
    EXPECT_EQ((*k)["completed"].get<int>() + (*k)["stopped_safely"].get<int>() + (*k)["failed"].get<int>() +
                  (*k)["unhandled"].get<int>(),
              2);
  }
  // the NaN frame is rejected and ridden through; the frozen camera trips the watchdog
  EXPECT_EQ(nan["ride_through_rate"].get<double>(), 1.0);
  EXPECT_EQ(frozen["stopped_safely"], 2);
  EXPECT_EQ(frozen["end_reasons"]["camera_stale"], 2);
}

TEST(FaultsCli, AnUnknownFaultKindIsOneErrorLineListingTheKnownOnes) {
  const CliRun r = Oms("bench faults --faults camera_nan,gremlins --json");
  EXPECT_EQ(r.status, 1);
  EXPECT_EQ(r.out, "");
  EXPECT_THAT(r.err, HasSubstr("--faults: unknown fault kind 'gremlins' (known: camera_dropout, camera_outlier,"));
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1);
}

}  // namespace
