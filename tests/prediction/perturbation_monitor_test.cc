// The perturbation monitor: χ² thresholds, false alarms on white innovations, steps found with their size and onset,
// outliers refused, and a real simulated push with and without a poke.
#include "oms/prediction/perturbation_monitor.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

#include "oms/models/object_catalog.h"
#include "oms/sim/monitor_bench.h"
#include "oms/sim/random.h"
#include "test_util.h"

namespace oms::prediction {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kFramePeriod_s = 1.0 / 15.0;

// the camera's noise at the simulator's defaults, plus a filter uncertainty of half of it
Eigen::Matrix3d CameraS() {
  const double sxy = 1e-3, syaw = 0.5 * kDeg;
  return Eigen::Vector3d(1.5 * sxy * sxy, 1.5 * sxy * sxy, 1.5 * syaw * syaw).asDiagonal();
}

// innovations of a filter whose updates absorb a share of each error (A = 0.7 I), with the stated S
struct Stream {
  sim::Rng rng;
  Eigen::Matrix3d S = CameraS();
  Eigen::Matrix3d A = 0.7 * Eigen::Matrix3d::Identity();
  std::uint64_t k = 0;
  explicit Stream(std::uint64_t seed) : rng(seed) {}
  CameraInnovation Next(const Eigen::Vector3d& mean = Eigen::Vector3d::Zero(), bool applied = true) {
    CameraInnovation c;
    c.valid = true;
    c.applied = applied;
    c.stamp_s = kFramePeriod_s * static_cast<double>(k);
    c.sequence = k++;
    c.S = S;
    c.A = applied ? A : Eigen::Matrix3d::Identity();
    const Eigen::Vector3d sd = S.diagonal().cwiseSqrt();
    c.nu = mean + Eigen::Vector3d(rng.Normal(0, sd(0)), rng.Normal(0, sd(1)), rng.Normal(0, sd(2)));
    c.nis = c.nu.dot(S.inverse() * c.nu);
    return c;
  }
};

TEST(ChiSquare, TailAndQuantileMatchTables) {
  // tables: χ²₃ 95 % = 7.8147, 99.9 % = 16.2662; χ²₉₀ 99.99 % = 145.3
  EXPECT_NEAR(ChiSquareTail(7.8147, 3.0), 0.05, 1e-5);
  EXPECT_NEAR(ChiSquareQuantileUpper(1e-3, 3.0), 16.2662, 1e-3);
  EXPECT_NEAR(ChiSquareTail(2.0, 2.0), std::exp(-1.0), 1e-12);  // χ²₂ tail is e^(−x/2)
  EXPECT_NEAR(ChiSquareTail(ChiSquareQuantileUpper(1e-4, 90.0), 90.0), 1e-4, 1e-9);
  EXPECT_EQ(ChiSquareTail(0.0, 3.0), 1.0);
  EXPECT_NE(testing::ThrownMessage([] { ChiSquareQuantileUpper(1.5, 3.0); }).find("0 < tail < 1"), std::string::npos);
}

TEST(PerturbationMonitor, ThresholdsFollowFromTheBudget) {
  const PerturbationMonitor m;
  // 5e-4 per frame over two onsets (2 and 3 frames back): χ²₃ at 2.5e-4
  EXPECT_NEAR(m.step_threshold(), ChiSquareQuantileUpper(2.5e-4, 3.0), 1e-9);
  EXPECT_NEAR(m.step_threshold(), 19.19, 0.01);
  EXPECT_NEAR(m.residual_threshold(2), ChiSquareQuantileUpper(1e-3, 3.0), 1e-9);
  EXPECT_NEAR(m.consistency_threshold(), ChiSquareQuantileUpper(1e-4, 90.0), 1e-9);
}

TEST(PerturbationMonitor, ValidatesItsParams) {
  PerturbationMonitorParams p;
  p.max_frames = 9;
  EXPECT_NE(testing::ThrownMessage([&] { PerturbationMonitor m(p); }).find("max_frames = 9"), std::string::npos);
  p = {};
  p.false_alarm_per_frame = 0.0;
  EXPECT_NE(testing::ThrownMessage([&] { PerturbationMonitor m(p); }).find("false_alarm_per_frame"),
            std::string::npos);
}

TEST(PerturbationMonitor, WhiteInnovationsStayWithinTheFalseAlarmBudget) {
  PerturbationMonitor m;
  Stream s(11);
  constexpr int kFrames = 60000;
  int perturbation = 0, wrong = 0;
  for (int i = 0; i < kFrames; ++i) {
    if (const auto a = m.OnCamera(s.Next(), s.k * kFramePeriod_s)) {
      (a->kind == AlertKind::kPerturbation ? perturbation : wrong) += 1;
    }
  }
  // budget 5e-4 per frame (30 expected; Bonferroni over correlated onsets makes it fewer), target ≤ 1e-3
  EXPECT_LE(perturbation, kFrames / 1000);
  EXPECT_GE(perturbation, kFrames / 10000);  // not absurdly conservative either
  // the consistency test: 1e-4 per frame at most
  EXPECT_LE(wrong, 15);
  EXPECT_EQ(m.frames(), kFrames);
}

TEST(PerturbationMonitor, StepFoundWithItsSizeAndOnset) {
  int found = 0;
  double worst_size_error_m = 0.0;
  for (std::uint64_t seed = 1; seed <= 50; ++seed) {
    PerturbationMonitor m;
    Stream s(100 + seed);
    for (int i = 0; i < 20; ++i) ASSERT_FALSE(m.OnCamera(s.Next(), 0.0)) << "seed " << seed << " frame " << i;
    // a 6 mm step at frame 20: the filter absorbs 30 % of the remaining error on each frame
    const Eigen::Vector3d b(0.006 * std::cos(1.0), 0.006 * std::sin(1.0), 0.0);
    const double onset_s = s.k * kFramePeriod_s;
    Eigen::Vector3d e = b;
    std::optional<Alert> alert;
    int frames = 0;
    while (!alert && frames < 3) {
      alert = m.OnCamera(s.Next(e), 0.0);
      e = s.A * e;
      ++frames;
    }
    if (!alert) continue;  // λ ≈ 41 over 3 frames: about 1 in 100 is missed at this threshold
    ++found;
    EXPECT_EQ(alert->kind, AlertKind::kPerturbation);
    EXPECT_NEAR(alert->onset_stamp_s, onset_s, 1e-12) << "seed " << seed;
    EXPECT_EQ(alert->frames, frames);
    EXPECT_GT(alert->confidence, 1.0 - 2.5e-4);
    worst_size_error_m = std::max(worst_size_error_m, std::abs(alert->size_m - 0.006));
    // what ApplyJump should add: the part of the step the filter has not absorbed yet
    EXPECT_LT((alert->jump - s.A * s.A * b).head<2>().norm(), 2.5e-3) << "seed " << seed;
    EXPECT_FALSE(alert->filter_reseeded);
  }
  EXPECT_GE(found, 48);
  // b̂ from 2 frames of noise: std about 1.2 mm / √(1 + 0.49)
  EXPECT_LT(worst_size_error_m, 3e-3);
}

TEST(PerturbationMonitor, RotationStepFound) {
  PerturbationMonitor m;
  Stream s(7);
  for (int i = 0; i < 20; ++i) m.OnCamera(s.Next(), 0.0);
  const Eigen::Vector3d b(0.0, 0.0, 4.0 * kDeg);
  auto a1 = m.OnCamera(s.Next(b), 0.0);
  auto a2 = a1 ? a1 : m.OnCamera(s.Next(s.A * b), 0.0);
  ASSERT_TRUE(a2);
  EXPECT_NEAR(a2->size_rad, 4.0 * kDeg, 1.5 * kDeg);
  EXPECT_LT(a2->size_m, 3e-3);
}

TEST(PerturbationMonitor, LoneOutlierIsNotAnAlert) {
  // without noise: a 5 cm / 10° outlier the filter gated (A = I), then normal frames
  {
    PerturbationMonitor m;
    Stream s(1);
    s.S *= 1e-12;  // noise negligible against the outlier
    for (int i = 0; i < 5; ++i) EXPECT_FALSE(m.OnCamera(s.Next(), 0.0));
    EXPECT_FALSE(m.OnCamera(s.Next(Eigen::Vector3d(0.05, 0.0, 10.0 * kDeg), false), 0.0));
    for (int i = 0; i < 4; ++i) EXPECT_FALSE(m.OnCamera(s.Next(), 0.0)) << "frame " << i << " after the outlier";
  }
  // with noise, many outliers: the alerts are the noise's (1200 frames at 5e-4: 0.6 expected), not the outliers'
  // (which would give one per outlier)
  int alerts = 0;
  for (std::uint64_t seed = 1; seed <= 300; ++seed) {
    PerturbationMonitor m;
    Stream s(1000 + seed);
    for (int i = 0; i < 5; ++i) m.OnCamera(s.Next(), 0.0);
    const double a = 0.1 * static_cast<double>(seed);
    const Eigen::Vector3d outlier(0.05 * std::cos(a), 0.05 * std::sin(a), (seed % 2 ? 10.0 : -10.0) * kDeg);
    if (m.OnCamera(s.Next(outlier, false), 0.0)) ++alerts;
    for (int i = 0; i < 3; ++i) {
      if (m.OnCamera(s.Next(), 0.0)) ++alerts;
    }
  }
  EXPECT_LE(alerts, 3);
}

TEST(PerturbationMonitor, OutlierRightAfterAJumpDoesNotHideIt) {
  // a 9° turn the filter gates (A = I), a 5 cm outlier on the next frame, the turn again: the frames around the
  // outlier agree on the jump, found on the third frame with the onset at the first
  PerturbationMonitor m;
  Stream s(9);
  for (int i = 0; i < 5; ++i) m.OnCamera(s.Next(), 0.0);
  const Eigen::Vector3d turn(0.0, 0.0, 9.0 * kDeg);
  const CameraInnovation first = s.Next(turn, false);
  EXPECT_FALSE(m.OnCamera(first, 0.0));
  EXPECT_FALSE(m.OnCamera(s.Next(turn + Eigen::Vector3d(-0.015, 0.045, 0.0), false), 0.0));
  const auto alert = m.OnCamera(s.Next(turn, false), 0.0);
  ASSERT_TRUE(alert);
  EXPECT_EQ(alert->onset_stamp_s, first.stamp_s);
  EXPECT_EQ(alert->frames, 2);
  EXPECT_NEAR(alert->size_rad, 9.0 * kDeg, 1.0 * kDeg);
}

TEST(PerturbationMonitor, ReseedIsAnAlertAndRestartsTheWindow) {
  PerturbationMonitor m;
  Stream s(3);
  for (int i = 0; i < 5; ++i) m.OnCamera(s.Next(), 0.0);
  const Eigen::Vector3d step(0.01, 0.0, 0.0);
  const CameraInnovation first = s.Next(step, false);
  EXPECT_FALSE(m.OnCamera(first, 0.0));
  CameraInnovation second = s.Next(step, false);
  second.reseeded = true;
  const auto alert = m.OnCamera(second, 1.5);
  ASSERT_TRUE(alert);
  EXPECT_TRUE(alert->filter_reseeded);
  EXPECT_EQ(alert->t_s, 1.5);
  EXPECT_EQ(alert->onset_stamp_s, first.stamp_s);
  EXPECT_NEAR(alert->size_m, 0.01, 4e-3);
  EXPECT_GT(alert->confidence, 0.999);
  // the window restarted: the next normal frames find nothing (the old innovations are gone)
  for (int i = 0; i < 3; ++i) EXPECT_FALSE(m.OnCamera(s.Next(), 0.0));
}

TEST(PerturbationMonitor, InconsistentInnovationsAreWrongParameters) {
  PerturbationMonitor m;
  Stream s(5);
  // innovations twice as large as S says, for good: no step explains them, the window of 30 frames does
  int wrong = 0, first_at = -1;
  for (int i = 0; i < 120; ++i) {
    CameraInnovation c = s.Next();
    c.nu *= 2.0;
    c.nis *= 4.0;
    if (const auto a = m.OnCamera(c, 0.0); a && a->kind == AlertKind::kWrongParameters) {
      ++wrong;
      if (first_at < 0) first_at = i;
      EXPECT_NEAR(a->size_m, 2.0 * std::sqrt(2.0 * 1.5) * 1e-3, 1e-3);
    }
  }
  // the step test fires too (each innovation is 4× its expected NIS) and takes the frames it explains out of the
  // consistency window; what remains still fills it within two windows' time
  EXPECT_GE(wrong, 1);
  EXPECT_GE(first_at, 29);
  EXPECT_LE(first_at, 60);
}

TEST(PerturbationMonitor, LostContactAfterTheDocumentedTime) {
  PerturbationMonitor m;  // 0.25 s
  EXPECT_FALSE(m.OnContact(0.0, true, true));
  EXPECT_FALSE(m.OnContact(0.1, false, true));
  EXPECT_FALSE(m.OnContact(0.34, false, true));
  const auto a = m.OnContact(0.36, false, true);
  ASSERT_TRUE(a);
  EXPECT_EQ(a->kind, AlertKind::kLostContact);
  EXPECT_DOUBLE_EQ(a->onset_stamp_s, 0.1);
  EXPECT_STREQ(AlertKindName(a->kind), "lost_contact");
  EXPECT_FALSE(m.OnContact(0.5, false, true));   // once per episode
  EXPECT_FALSE(m.OnContact(0.6, false, false));  // not expected: not lost
  EXPECT_FALSE(m.OnContact(0.7, false, true));
  EXPECT_TRUE(m.OnContact(0.96, false, true));
}

// a real push in the simulator (exact world, default sensors, believed parameters off by ±20 %)
sim::ControlledPushRequest RealPush() {
  sim::ControlledPushRequest q;
  q.truth = *models::FindCatalogObject("ice-tea");
  q.believed = sim::PerturbParams(q.truth, 0.2, 3);
  q.believed_uncertainty = 0.2;
  q.start = geometry::Pose2(0.96, -0.28, 0.0);
  q.goal = geometry::Pose2(0.7, -0.12, 0.0);
  q.seed = 3;
  q.check_feasibility = false;
  return q;
}

TEST(PerturbationMonitor, RealPushWithoutPokesRaisesNoPerturbation) {
  const sim::MonitoredPush run = sim::RunMonitoredPush(RealPush(), {}, {});
  ASSERT_GT(run.frame_stamps_s.size(), 100u);
  for (const auto& a : run.alerts) {
    EXPECT_NE(a.alert.kind, AlertKind::kPerturbation) << "at " << a.alert.t_s << " s, size " << a.alert.size_m;
  }
  // the filter's innovations are consistent: mean NIS near 3
  EXPECT_NEAR(run.nis_sum / static_cast<double>(run.nis_frames), 3.0, 1.0);
}

TEST(PerturbationMonitor, RealPushPokeOf10mmDetectedWithin3Frames) {
  sim::ControlledPushRequest q = RealPush();
  sim::Perturbation poke;
  poke.t_s = 6.0005;  // off the 1 ms step grid (see docs/monitor.md: on it the world applies a displacement twice)
  poke.d_W = Eigen::Vector2d(0.0, 0.01);
  q.perturbations.push_back(poke);
  const sim::MonitoredPush run = sim::RunMonitoredPush(q, {}, {});
  const auto first = static_cast<std::size_t>(
      std::upper_bound(run.frame_stamps_s.begin(), run.frame_stamps_s.end(), poke.t_s) - run.frame_stamps_s.begin());
  int detections = 0;
  for (const auto& a : run.alerts) {
    if (a.alert.kind != AlertKind::kPerturbation) continue;
    ASSERT_GE(a.frame, first) << "an alert before the poke at " << a.alert.t_s << " s";
    EXPECT_LT(a.frame - first, 3u);
    EXPECT_NEAR(a.alert.size_m, 0.01, 3e-3);
    EXPECT_GE(a.alert.onset_stamp_s, poke.t_s);
    ++detections;
  }
  EXPECT_EQ(detections, 1);
}

}  // namespace
}  // namespace oms::prediction
