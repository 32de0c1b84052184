#include "oms/sim/jsonl_log.h"

#include <cmath>
#include <limits>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

namespace oms::sim {
namespace {

TEST(JsonlLog, WritesOneParsableObjectPerLineAndRoundTripsDoubles) {
  std::ostringstream out;
  JsonlLog log(out);
  log.BeginHeader().Field("oms_version", "0.1.0").Field("seed", std::int64_t{42}).End();
  const double x = 0.1 + 0.2;  // not exactly representable in short decimal form
  log.Begin(0.001, "truth").Field("x_m", x).Field("contact", true).Field("name", "a \"quoted\"\nname").End();
  log.Begin(0.002, "camera").Field("yaw_rad", std::numeric_limits<double>::quiet_NaN()).Field("n", 3).End();
  EXPECT_EQ(log.records(), 3);

  std::istringstream in(out.str());
  std::string line;
  std::getline(in, line);
  const auto h = nlohmann::json::parse(line);
  EXPECT_EQ(h["type"], "header");
  EXPECT_EQ(h["seed"], 42);
  std::getline(in, line);
  const auto r = nlohmann::json::parse(line);
  EXPECT_EQ(r["stream"], "truth");
  EXPECT_EQ(r["t"].get<double>(), 0.001);
  EXPECT_EQ(r["x_m"].get<double>(), x);  // bit-exact
  EXPECT_EQ(r["contact"], true);
  EXPECT_EQ(r["name"], "a \"quoted\"\nname");
  std::getline(in, line);
  const auto c = nlohmann::json::parse(line);
  EXPECT_TRUE(c["yaw_rad"].is_null());  // NaN is not JSON: written as null
  EXPECT_EQ(c["n"], 3);
  EXPECT_FALSE(std::getline(in, line));
}

TEST(JsonlLog, PointsAreAnArrayOfTriples) {
  std::ostringstream out;
  JsonlLog log(out);
  const double xyz[6] = {0.1, 0.2, 0.3, -1.0, 0.0, 2.5};
  log.Begin(0.5, "arm").Points3("points_m", xyz, 2).End();
  log.Begin(0.6, "arm").Points3("points_m", xyz, 0).End();
  std::istringstream in(out.str());
  std::string line;
  std::getline(in, line);
  const auto r = nlohmann::json::parse(line);
  ASSERT_EQ(r["points_m"].size(), 2u);
  EXPECT_EQ(r["points_m"][0][1].get<double>(), 0.2);
  EXPECT_EQ(r["points_m"][1][2].get<double>(), 2.5);
  std::getline(in, line);
  EXPECT_TRUE(nlohmann::json::parse(line)["points_m"].empty());
}

TEST(JsonlLog, FailedStreamIsAnError) {
  std::ostringstream out;
  out.setstate(std::ios::badbit);
  JsonlLog log(out);
  EXPECT_THROW(log.Begin(0.0, "x").Field("a", 1.0).End(), std::runtime_error);
}

}  // namespace
}  // namespace oms::sim
