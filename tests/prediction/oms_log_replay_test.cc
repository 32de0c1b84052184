// oms predict on oms's own logs: the replay of a simulated push against the simulator's truth and its camera, the
// parameters taken from the header, and the one-line errors of bad logs.
#include "oms/prediction/oms_log_replay.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "oms/models/object_catalog.h"
#include "oms/sim/jsonl_log.h"
#include "oms/sim/scenario.h"
#include "oms/sim/world.h"

namespace oms::prediction {
namespace {

constexpr double kDeg = 180.0 / 3.141592653589793;

// a push of the ice tea a quarter of the face off its centre, 2 cm/s for 5 s, in the exact truth with the default
// sensors (finger 0.2 mm noise, camera 1 mm / 0.3°, calibration error): the box turns about 58°
std::string RecordPush(const std::string& name, bool log_truth = true) {
  sim::Scenario s;
  s.object = *models::FindCatalogObject("ice-tea");
  s.truth = sim::TruthKind::kExact;
  s.seed = 2;
  s.duration_s = 6.0;
  s.initial_pose = geometry::Pose2(0.6, 0.0, 0.0);
  s.finger.radius_m = 0.01;
  s.finger_height_m = 0.05;
  s.finger_start_W = Eigen::Vector2d(0.54, 0.0225);
  const std::string path = ::testing::TempDir() + "/" + name;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  sim::JsonlLog log(out);
  sim::World world(s);
  world.SetLog(&log);
  for (int i = 0; i < 5000 && !world.done(); ++i) world.Step(Eigen::Vector3d(0.02, 0.0, 0.0));
  out.close();
  if (!log_truth) {
    // the same log as a robot would write it: no truth stream
    std::ifstream in(path);
    std::string all, line;
    while (std::getline(in, line)) {
      if (line.find("\"stream\":\"truth\"") == std::string::npos) all += line + "\n";
    }
    in.close();
    std::ofstream(path, std::ios::binary | std::ios::trunc) << all;
  }
  return path;
}

PushReplayParams LogParams() {
  PushReplayParams p;
  p.max_step_m = kOmsLogMaxStep_m;
  p.min_step_m = std::min(p.min_step_m, p.max_step_m);
  return p;
}

TEST(OmsLogReplay, ASimulatedPushReplaysOntoTheTruth) {
  const std::string path = RecordPush("quarter_off.jsonl");
  std::string used;
  const FileReplay f = ReplayOmsLog(path, LogParams(), /*keep_mu=*/false, LogReference::kAuto, &used);
  ASSERT_TRUE(f.result) << f.error;
  EXPECT_EQ(used, "truth");
  EXPECT_EQ(f.shape, "ice-tea");
  EXPECT_GT(f.result->measured_rotation_rad * kDeg, 40.0);
  // the same physics as the truth, the finger's readings smoothed: within a millimetre and a degree
  EXPECT_LT(f.result->final_error_m, 1e-3);
  EXPECT_LT(f.result->final_error_rad * kDeg, 1.5);

  // the parameters come from the header: the truth's finger friction, the finger's radius
  const sim::SimLog log = sim::ReadSimLogFile(path, true);
  const PushReplayParams p = ReplayParamsFromSimLog(log, LogParams(), false);
  EXPECT_EQ(p.mu_finger, 0.567);
  EXPECT_EQ(p.mu_finger_static, 0.693);
  EXPECT_EQ(p.pusher_radius_m, 0.01);
  // kept when the user gives μ
  PushReplayParams mine = LogParams();
  mine.mu_finger = mine.mu_finger_static = 0.3;
  EXPECT_EQ(ReplayParamsFromSimLog(log, mine, true).mu_finger, 0.3);

  // raw readings: the proprioception's noise, stepped literally, makes the replay worse
  const PushReplayModel model(geometry::Polygon::Rectangle(0.09, 0.09), p);
  const PushReplayResult raw = model.Replay(RecordingFromSimLog(log, LogReference::kTruth, 10, nullptr, 0.0));
  EXPECT_GT(raw.final_error_m + raw.final_error_rad * 1e-3 * kDeg,
            2.0 * (f.result->final_error_m + f.result->final_error_rad * 1e-3 * kDeg));
  std::filesystem::remove(path);
}

// the smoothing is a local linear fit: a constant-velocity path comes back exactly (ends included), and
// alternating ±0.2 mm noise on it shrinks by about the square root of the 11 samples in a ±50 ms window
TEST(OmsLogReplay, TheFingerSmoothingKeepsALineAndShrinksNoise) {
  sim::SimLog log;
  log.source = "line";
  for (int i = 0; i < 200; ++i) {
    sim::FingerReading r;
    r.stamp_s = 0.01 * i;
    r.p_WF = Eigen::Vector3d(0.5 + 0.02 * r.stamp_s, -0.1 + 0.01 * r.stamp_s, 0.05);
    log.finger.push_back(r);
    sim::CameraReading c;
    c.stamp_s = r.stamp_s;
    log.camera.push_back(c);
  }
  const PushRecording clean = RecordingFromSimLog(log, LogReference::kCamera);
  ASSERT_EQ(clean.p_WP.size(), 200u);
  for (std::size_t i = 0; i < clean.p_WP.size(); ++i) {
    EXPECT_NEAR((clean.p_WP[i] - log.finger[i].p_WF.head<2>()).norm(), 0.0, 1e-12) << i;
  }
  sim::SimLog noisy = log;
  for (std::size_t i = 0; i < noisy.finger.size(); ++i) noisy.finger[i].p_WF.x() += (i % 2 == 0 ? 2e-4 : -2e-4);
  const PushRecording smoothed = RecordingFromSimLog(noisy, LogReference::kCamera);
  for (std::size_t i = 10; i + 10 < smoothed.p_WP.size(); ++i) {
    EXPECT_LT(std::abs(smoothed.p_WP[i].x() - log.finger[i].p_WF.x()), 2e-4 / 5.0) << i;
  }
  // 0: the raw readings
  const PushRecording raw = RecordingFromSimLog(noisy, LogReference::kCamera, 10, nullptr, 0.0);
  EXPECT_EQ(raw.p_WP[7].x(), noisy.finger[7].p_WF.x());
}

TEST(OmsLogReplay, AgainstTheCameraTheErrorIsTheCamerasToo) {
  const std::string path = RecordPush("camera_only.jsonl", /*log_truth=*/false);
  std::string used;
  const FileReplay f = ReplayOmsLog(path, LogParams(), false, LogReference::kAuto, &used);
  ASSERT_TRUE(f.result) << f.error;
  EXPECT_EQ(used, "camera");
  // the first and the last frame each carry 1 mm / 0.3° of noise and the calibration's 1.5 mm / 0.3°
  EXPECT_LT(f.result->final_error_m, 8e-3);
  EXPECT_LT(f.result->final_error_rad * kDeg, 3.0);
  // no truth to compare with: one line naming the log
  const FileReplay t = ReplayOmsLog(path, LogParams(), false, LogReference::kTruth);
  EXPECT_FALSE(t.result);
  EXPECT_EQ(t.error.rfind(path, 0), 0u) << t.error;
  EXPECT_NE(t.error.find("no truth stream"), std::string::npos) << t.error;
  std::filesystem::remove(path);
}

TEST(OmsLogReplay, BadLogsGiveOneLineNamingTheFile) {
  const std::string dir = ::testing::TempDir();
  const std::string garbled = dir + "/garbled.jsonl";
  std::ofstream(garbled) << "{\"type\":\"header\",\"object\":\"ice-tea\"}\n{not json\n{\"t\":1}\n";
  const FileReplay g = ReplayOmsLog(garbled, LogParams(), false);
  EXPECT_FALSE(g.result);
  EXPECT_EQ(g.error.rfind(garbled, 0), 0u) << g.error;
  EXPECT_EQ(g.error.find('\n'), std::string::npos);

  // a header without the object's size
  const std::string sizeless = dir + "/sizeless.jsonl";
  std::ofstream(sizeless) << "{\"type\":\"header\",\"object\":\"ice-tea\"}\n";
  const FileReplay s = ReplayOmsLog(sizeless, LogParams(), false);
  EXPECT_FALSE(s.result);
  EXPECT_NE(s.error.find("object_lx_m"), std::string::npos) << s.error;

  // an object the catalog does not know, a header without finger friction: say what to give
  const std::string unknown = dir + "/unknown.jsonl";
  std::ofstream(unknown) << "{\"type\":\"header\",\"object\":\"teapot\",\"object_lx_m\":0.1,\"object_ly_m\":0.1}\n";
  const FileReplay u = ReplayOmsLog(unknown, LogParams(), false);
  EXPECT_FALSE(u.result);
  EXPECT_NE(u.error.find("--mu-finger"), std::string::npos) << u.error;
  EXPECT_THROW(ParseLogReference("vicon"), std::invalid_argument);
  for (const auto& p : {garbled, sizeless, unknown}) std::filesystem::remove(p);
}

}  // namespace
}  // namespace oms::prediction
