#include "oms/sim/log_reader.h"

#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "oms/models/object_catalog.h"
#include "oms/sim/jsonl_log.h"
#include "oms/sim/scenario.h"
#include "oms/sim/world.h"
#include "oms/viewer/replay_report.h"

namespace oms::sim {
namespace {

// a short scripted push of ice tea with default sensors (noise, drops, outliers) and one displace event
Scenario ShortPush() {
  Scenario s;
  s.object = *models::FindCatalogObject("ice-tea");
  s.truth = TruthKind::kEllipsoid;
  s.seed = 5;
  s.duration_s = 1.5;
  s.initial_pose = geometry::Pose2(0.6, 0.0, 0.0);
  s.finger.radius_m = 0.01;
  s.finger_height_m = 0.05;
  s.finger_start_W = Eigen::Vector2d(0.54, 0.01);
  s.waypoints.push_back({Eigen::Vector2d(0.58, 0.01), 0.02});
  Perturbation p;
  p.t_s = 1.0;
  p.d_W = Eigen::Vector2d(0.0, 0.002);
  s.perturbations.push_back(p);
  return s;
}

// runs the scenario stepping the world itself, keeping every reading it returned, and its log
struct Recorded {
  std::string log;
  std::vector<ForceReading> force;
  std::vector<FingerReading> finger;
  std::vector<CameraReading> camera;
};

Recorded Record(const Scenario& s) {
  Recorded out;
  std::ostringstream buffer;
  JsonlLog log(buffer);
  World world(s);
  world.SetLog(&log);
  while (!world.done()) {
    const Readings& r = world.Step(Eigen::Vector3d(0.02, 0.0, 0.0));
    if (r.force) out.force.push_back(*r.force);
    if (r.finger) out.finger.push_back(*r.finger);
    if (r.camera) out.camera.push_back(*r.camera);
  }
  out.log = buffer.str();
  return out;
}

TEST(LogReaderTest, RoundTripGivesTheReadingsBitForBit) {
  const Recorded rec = Record(ShortPush());
  std::istringstream in(rec.log);
  const SimLog log = ReadSimLog(in, "push.jsonl", true);
  EXPECT_FALSE(log.truncated_last_line);
  EXPECT_EQ(log.header.String("object"), "ice-tea");
  EXPECT_EQ(log.header.String("truth"), "ellipsoid");
  EXPECT_EQ(log.header.Number("object_lx_m"), 0.09);
  EXPECT_EQ(log.header.Number("finger_radius_m"), 0.01);
  EXPECT_EQ(log.header.Number("x0_m"), 0.6);
  ASSERT_EQ(log.force.size(), rec.force.size());
  ASSERT_EQ(log.finger.size(), rec.finger.size());
  ASSERT_EQ(log.camera.size(), rec.camera.size());
  ASSERT_GT(rec.camera.size(), 15u);
  // 17 significant digits: every double comes back exactly
  for (std::size_t i = 0; i < rec.force.size(); ++i) {
    EXPECT_EQ(log.force[i].stamp_s, rec.force[i].stamp_s);
    EXPECT_EQ(log.force[i].f_W, rec.force[i].f_W) << i;
  }
  for (std::size_t i = 0; i < rec.finger.size(); ++i) {
    EXPECT_EQ(log.finger[i].stamp_s, rec.finger[i].stamp_s);
    EXPECT_EQ(log.finger[i].p_WF, rec.finger[i].p_WF) << i;
    EXPECT_EQ(log.finger[i].v_WF, rec.finger[i].v_WF) << i;
  }
  for (std::size_t i = 0; i < rec.camera.size(); ++i) {
    EXPECT_EQ(log.camera[i].stamp_s, rec.camera[i].stamp_s);
    EXPECT_EQ(log.camera[i].arrival_s, rec.camera[i].arrival_s);
    EXPECT_EQ(log.camera[i].sequence, rec.camera[i].sequence);
    EXPECT_EQ(log.camera[i].X_WO.x(), rec.camera[i].X_WO.x()) << i;
    EXPECT_EQ(log.camera[i].X_WO.y(), rec.camera[i].X_WO.y()) << i;
    EXPECT_EQ(log.camera[i].X_WO.theta(), rec.camera[i].X_WO.theta()) << i;
  }
  ASSERT_EQ(log.events.size(), 1u);
  EXPECT_EQ(log.events[0].kind, "displace");
  EXPECT_EQ(log.events[0].numbers.at("dy_m"), 0.002);
  EXPECT_EQ(log.truth.size(), 1500u);  // one per step
}

TEST(LogReaderTest, TruthIsOnlyReadWhenAsked) {
  std::istringstream in(Record(ShortPush()).log);
  EXPECT_TRUE(ReadSimLog(in).truth.empty());
}

TEST(LogReaderTest, ATruncatedLastLineIsReportedAndIgnored) {
  const Recorded rec = Record(ShortPush());
  std::istringstream full(rec.log);
  const SimLog all = ReadSimLog(full);
  // cut the log in the middle of its last record
  const std::string cut = rec.log.substr(0, rec.log.size() - 20);
  std::istringstream in(cut);
  const SimLog log = ReadSimLog(in, "cut.jsonl");
  EXPECT_TRUE(log.truncated_last_line);
  EXPECT_EQ(log.records, all.records - 1);
  EXPECT_FALSE(all.truncated_last_line);
}

TEST(LogReaderTest, AGarbledLineIsAnErrorWithItsLineNumber) {
  std::string text = Record(ShortPush()).log;
  // break line 3 (the header is line 1)
  std::size_t pos = 0;
  for (int i = 0; i < 2; ++i) pos = text.find('\n', pos) + 1;
  text.insert(pos + 5, "#garbage");
  std::istringstream in(text);
  try {
    ReadSimLog(in, "bad.jsonl");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("bad.jsonl:3: not a JSON object (", 0), 0u) << e.what();
  }
}

// a line the readers quote in their message may hold any bytes: the message stays one line (the fuzzer's find,
// fuzz/corpus/oms_log/found_carriage_return_in_error.jsonl: a header with a carriage return and NULs)
TEST(LogReaderTest, AnErrorQuotingAGarbledLineIsOneLine) {
  const std::string path = std::string(OMS_SOURCE_DIR) + "/fuzz/corpus/oms_log/found_carriage_return_in_error.jsonl";
  for (const bool viewer : {false, true}) {
    SCOPED_TRACE(viewer ? "viewer::ReadReplayLogFile" : "ReadSimLogFile");
    try {
      if (viewer) {
        viewer::ReadReplayLogFile(path);
      } else {
        ReadSimLogFile(path);
      }
      FAIL() << "no exception";
    } catch (const std::runtime_error& e) {
      const std::string m = e.what();
      EXPECT_EQ(m.rfind(path + ":1: not a JSON object", 0), 0u) << m;
      EXPECT_EQ(m.find_first_of(std::string("\n\r\0", 3)), std::string::npos) << m;
      // the viewer's reader quotes the line: its carriage return is written as an escape
      if (viewer) {
        EXPECT_NE(m.find("\\r"), std::string::npos) << m;
      }
    }
  }
}

TEST(LogReaderTest, MissingHeaderOrFieldIsAnError) {
  std::istringstream no_header(R"({"t":0.01,"stream":"force","stamp_s":0.01,"fx_N":1,"fy_N":2,"fz_N":3})"
                               "\n");
  EXPECT_THROW(
      {
        try {
          ReadSimLog(no_header, "x.jsonl");
        } catch (const std::runtime_error& e) {
          EXPECT_STREQ(e.what(), "x.jsonl:1: the first record is not the log header");
          throw;
        }
      },
      std::runtime_error);
  std::istringstream missing(R"({"type":"header","object":"box"})"
                             "\n"
                             R"({"t":0.01,"stream":"force","stamp_s":0.01,"fx_N":1,"fy_N":2})"
                             "\n");
  try {
    ReadSimLog(missing, "y.jsonl");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "y.jsonl:2: missing field 'fz_N'");
  }
  std::istringstream empty("");
  EXPECT_THROW(ReadSimLog(empty, "z.jsonl"), std::runtime_error);
  EXPECT_THROW(ReadSimLogFile("/nonexistent/log.jsonl"), std::runtime_error);
}

}  // namespace
}  // namespace oms::sim
