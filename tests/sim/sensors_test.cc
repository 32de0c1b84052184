#include "oms/sim/sensors.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace oms::sim {
namespace {

using ::testing::HasSubstr;
using geometry::Pose2;

constexpr double kDeg = std::numbers::pi / 180.0;

// sensors with every corruption switched off
ForceSensorParams IdealForce() {
  ForceSensorParams p;
  p.noise_std_N = 0;
  p.bias_N.setZero();
  p.scale_error = 0;
  p.saturation_N.reset();
  return p;
}

CameraParams IdealCamera() {
  CameraParams p;
  p.xy_std_m = 0;
  p.yaw_std_rad = 0;
  p.calibration_offset = Pose2();
  p.drop_probability = 0;
  p.outlier_probability = 0;
  return p;
}

// the world's clock: t = n·dt from an integer step counter, as the World keeps it
int CountForceSamples(double rate_hz, double dt, double t_end, std::vector<double>* stamps = nullptr) {
  ForceSensorParams p = IdealForce();
  p.rate_hz = rate_hz;
  ForceSensor s(p, 1);
  int count = 0;
  const auto steps = static_cast<long>(std::floor(t_end / dt + 1e-9));
  for (long n = 0; n <= steps; ++n) {
    if (auto r = s.Sample(n * dt, Eigen::Vector3d::Zero())) {
      EXPECT_EQ(r->sequence, static_cast<std::uint64_t>(count));
      if (stamps) stamps->push_back(r->stamp_s);
      ++count;
    }
  }
  EXPECT_EQ(s.samples_taken(), static_cast<std::uint64_t>(count));
  return count;
}

// std of a sample
double Std(const std::vector<double>& v) {
  double m = 0, m2 = 0;
  for (double x : v) m += x;
  m /= static_cast<double>(v.size());
  for (double x : v) m2 += (x - m) * (x - m);
  return std::sqrt(m2 / static_cast<double>(v.size() - 1));
}
double Mean(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m += x;
  return m / static_cast<double>(v.size());
}

std::string Message(auto&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no throw";
}

// ---- timing ----

TEST(SensorTiming, RatesOverTenSecondsWithAMillisecondStep) {
  // samples at t = 0, 0.01, …, 10.00: 1001 at 100 Hz; 60 Hz: k/60 ≤ 10 → 601; 120 Hz → 1201
  std::vector<double> stamps;
  EXPECT_EQ(CountForceSamples(100.0, 1e-3, 10.0, &stamps), 1001);
  // the grid falls on world steps here: every stamp is k/100 to rounding
  for (std::size_t k = 0; k < stamps.size(); ++k) ASSERT_NEAR(stamps[k], k / 100.0, 1e-12);
  EXPECT_EQ(CountForceSamples(60.0, 1e-3, 10.0), 601);
  EXPECT_EQ(CountForceSamples(120.0, 1e-3, 10.0), 1201);
}

TEST(SensorTiming, RatesWithAStepThatDoesNotDivideThePeriod) {
  // dt = 0.7 ms: the last step is 14285·0.7 ms = 9.9995 s, so the sample at 10 s is not reached → 1000
  std::vector<double> stamps;
  EXPECT_EQ(CountForceSamples(100.0, 7e-4, 10.0, &stamps), 1000);
  // sample k is taken at the first step at or after k/100, lagging it by less than one step, never drifting
  for (std::size_t k = 0; k < stamps.size(); ++k) {
    ASSERT_GE(stamps[k], k / 100.0 - 1e-9) << k;
    ASSERT_LT(stamps[k], k / 100.0 + 7e-4) << k;
  }
  // 60 Hz: k/60 ≤ 9.9995 → k ≤ 599 → 600; 120 Hz: k ≤ 1199 → 1200
  EXPECT_EQ(CountForceSamples(60.0, 7e-4, 10.0), 600);
  EXPECT_EQ(CountForceSamples(120.0, 7e-4, 10.0), 1200);
}

TEST(SensorTiming, AStepLongerThanThePeriodTakesTheLatestGridPointAndCountsTheSkipped) {
  ForceSensor s(IdealForce(), 1);  // 100 Hz
  ASSERT_TRUE(s.Sample(0.0, Eigen::Vector3d::Zero()));
  // from 0 to 0.035 s the grid points 0.01, 0.02, 0.03 pass: one reading (k = 3), two skipped
  auto r = s.Sample(0.035, Eigen::Vector3d::Zero());
  ASSERT_TRUE(r);
  EXPECT_EQ(r->sequence, 3u);
  EXPECT_EQ(s.samples_skipped(), 2u);
  EXPECT_FALSE(s.Sample(0.039, Eigen::Vector3d::Zero()));
  EXPECT_TRUE(s.Sample(0.040, Eigen::Vector3d::Zero()));
  EXPECT_EQ(s.samples_taken(), 3u);
}

TEST(SensorTiming, RepeatedTimeGivesNoSecondReadingAndBackwardsTimeThrows) {
  FingerSensor s(FingerSensorParams{}, 1);
  EXPECT_TRUE(s.Sample(0.0, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()));
  EXPECT_FALSE(s.Sample(0.0, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()));
  EXPECT_THAT(Message([&] { s.Sample(-0.001, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()); }),
              HasSubstr("t_s must not decrease, got -0.001 after 0"));
}

// ---- force ----

TEST(ForceSensor, NoiseStatisticsMatchBiasAndStd) {
  // 20k readings of a zero force: per axis mean ≈ bias (4σ/√n), std ≈ noise_std (4σ/√(2n))
  ForceSensorParams p;
  p.noise_std_N = 0.04;
  p.bias_N = Eigen::Vector3d(0.05, -0.04, 0.03);
  p.scale_error = 0.02;
  ForceSensor s(p, 2024);
  std::vector<double> axis[3];
  for (int n = 0; axis[0].size() < 20000; ++n) {
    if (auto r = s.Sample(n * 1e-3, Eigen::Vector3d::Zero())) {
      for (int i = 0; i < 3; ++i) axis[i].push_back(r->f_W[i]);
    }
  }
  const double n = 20000;
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(Mean(axis[i]), p.bias_N[i], 4 * 0.04 / std::sqrt(n)) << i;
    EXPECT_NEAR(Std(axis[i]), 0.04, 4 * 0.04 / std::sqrt(2 * n)) << i;
  }
  // the axes' noises are independent: correlation of x and y below 4/√n
  double sxy = 0;
  for (std::size_t k = 0; k < axis[0].size(); ++k) sxy += (axis[0][k] - 0.05) * (axis[1][k] + 0.04);
  EXPECT_LT(std::abs(sxy / n / (0.04 * 0.04)), 4 / std::sqrt(n));
}

TEST(ForceSensor, ScaleErrorBiasAndSaturationWithoutNoise) {
  ForceSensorParams p = IdealForce();
  p.scale_error = 0.05;
  p.bias_N = Eigen::Vector3d(0.1, 0.0, -0.2);
  p.saturation_N = 3.0;
  ForceSensor s(p, 1);
  // (1.05·2 + 0.1, 1.05·(−1), 1.05·0.5 − 0.2) = (2.2, −1.05, 0.325)
  auto r = s.Sample(0.0, Eigen::Vector3d(2.0, -1.0, 0.5));
  ASSERT_TRUE(r);
  EXPECT_NEAR(r->f_W.x(), 2.2, 1e-15);
  EXPECT_NEAR(r->f_W.y(), -1.05, 1e-15);
  EXPECT_NEAR(r->f_W.z(), 0.325, 1e-15);
  // 1.05·4 + 0.1 = 4.3 → clipped to 3; 1.05·(−5) = −5.25 → −3
  r = s.Sample(0.01, Eigen::Vector3d(4.0, -5.0, 0.0));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->f_W.x(), 3.0);
  EXPECT_EQ(r->f_W.y(), -3.0);
  EXPECT_NEAR(r->f_W.z(), -0.2, 1e-15);
}

TEST(ForceSensor, ScaleErrorMeasuredFromNoisyReadings) {
  // a least-squares gain through the bias-corrected readings recovers 1 + scale_error
  ForceSensorParams p;
  p.scale_error = -0.03;
  p.saturation_N.reset();
  ForceSensor s(p, 5);
  double num = 0, den = 0;
  for (int n = 0; n < 200000; ++n) {
    const double f = 5.0 * std::sin(0.37 * n * 1e-3);
    if (auto r = s.Sample(n * 1e-3, Eigen::Vector3d(f, 0, 0))) {
      num += (r->f_W.x() - p.bias_N.x()) * f;
      den += f * f;
    }
  }
  // 2000 samples with Σf² ≈ 2000·12.5: gain std = σ/√Σf² ≈ 1.9e-4
  EXPECT_NEAR(num / den, 0.97, 1e-3);
}

TEST(ForceSensor, DefaultsAreTheDocumentedOnes) {
  const ForceSensorParams p;
  EXPECT_EQ(p.rate_hz, 100.0);
  EXPECT_EQ(p.noise_std_N, 0.03);
  EXPECT_EQ(p.bias_N, Eigen::Vector3d(0.05, -0.04, 0.03));
  EXPECT_EQ(p.scale_error, 0.02);
  ASSERT_TRUE(p.saturation_N);
  EXPECT_EQ(*p.saturation_N, 20.0);
  EXPECT_NO_THROW(p.Validate());
}

TEST(ForceSensor, NonFiniteTruthIsRejected) {
  ForceSensor s(ForceSensorParams{}, 1);
  EXPECT_THAT(Message([&] { s.Sample(0.0, Eigen::Vector3d(0, std::nan(""), 0)); }),
              HasSubstr("ForceSensor: f_true_W must be finite, got (0, nan, 0)"));
  EXPECT_THAT(Message([&] { s.Sample(std::numeric_limits<double>::infinity(), Eigen::Vector3d::Zero()); }),
              HasSubstr("t_s must be finite, got inf"));
}

// ---- finger ----

TEST(FingerSensor, NoiseStatisticsAndRate) {
  FingerSensorParams p;
  p.position_std_m = 5e-4;
  p.velocity_std_mps = 2e-3;
  FingerSensor s(p, 11);
  const Eigen::Vector3d p_true(0.4, -0.1, 0.03), v_true(0.02, 0.0, -0.01);
  std::vector<double> px, vz;
  int n_steps = 0;
  for (int n = 0; px.size() < 20000; ++n, ++n_steps) {
    if (auto r = s.Sample(n * 1e-3, p_true, v_true)) {
      px.push_back(r->p_WF.x());
      vz.push_back(r->v_WF.z());
    }
  }
  // 100 Hz on a 1 ms world: one reading per 10 steps
  EXPECT_EQ(n_steps, 199991);
  const double n = 20000;
  EXPECT_NEAR(Mean(px), 0.4, 4 * 5e-4 / std::sqrt(n));
  EXPECT_NEAR(Std(px), 5e-4, 4 * 5e-4 / std::sqrt(2 * n));
  EXPECT_NEAR(Mean(vz), -0.01, 4 * 2e-3 / std::sqrt(n));
  EXPECT_NEAR(Std(vz), 2e-3, 4 * 2e-3 / std::sqrt(2 * n));
}

TEST(FingerSensor, NoiselessReadingIsTheTruthAndNonFiniteIsRejected) {
  FingerSensorParams p;
  p.position_std_m = 0;
  p.velocity_std_mps = 0;
  FingerSensor s(p, 3);
  auto r = s.Sample(0.0, Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(-1, 0, 1));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->p_WF, Eigen::Vector3d(1, 2, 3));
  EXPECT_EQ(r->v_WF, Eigen::Vector3d(-1, 0, 1));
  EXPECT_THAT(Message([&] {
                s.Sample(0.01, Eigen::Vector3d::Zero(), Eigen::Vector3d(std::numeric_limits<double>::infinity(), 0, 0));
              }),
              HasSubstr("v_WF_true must be finite"));
}

// ---- camera ----

// a pose ramp: x = 0.1 + 0.02 t, y = −0.05 + 0.01 t, θ = 0.2 + 0.5 t
Pose2 Ramp(double t) { return Pose2(0.1 + 0.02 * t, -0.05 + 0.01 * t, 0.2 + 0.5 * t); }

TEST(CameraSensor, LatencyOnARampWithAMillisecondStep) {
  CameraSensor cam(IdealCamera(), 1);  // 15 fps, 50 ms
  int frames = 0;
  for (int n = 0; n <= 10000; ++n) {
    const double t = n * 1e-3;
    if (auto r = cam.Sample(t, Ramp(t))) {
      // arrival − latency is the capture time, and the pose is the truth then, exactly
      EXPECT_NEAR(r->arrival_s - r->stamp_s, 0.05, 1e-12);
      EXPECT_NEAR(r->arrival_s, t, 1e-12);  // 50 ms is a whole number of 1 ms steps
      const Pose2 truth = Ramp(r->arrival_s - 0.05);
      EXPECT_NEAR(r->X_WO.x(), truth.x(), 1e-12);
      EXPECT_NEAR(r->X_WO.y(), truth.y(), 1e-12);
      EXPECT_NEAR(r->X_WO.theta(), truth.theta(), 1e-12);
      // captured at the first step at or after k/15
      EXPECT_GE(r->stamp_s, r->sequence / 15.0 - 1e-9);
      EXPECT_LT(r->stamp_s, r->sequence / 15.0 + 1e-3);
      EXPECT_EQ(r->sequence, static_cast<std::uint64_t>(frames));
      ++frames;
    }
  }
  // captures at k/15 ≤ 10 → k ≤ 150; those arriving by 10 s have k/15 + 0.05 ≤ 10 → k ≤ 149: 150 frames
  EXPECT_EQ(frames, 150);
  EXPECT_EQ(cam.frames_captured(), 151u);
  EXPECT_EQ(cam.frames_delivered(), 150u);
}

TEST(CameraSensor, LatencyOnARampWithAStepThatDividesNothing) {
  CameraParams p = IdealCamera();
  p.latency_s = 0.0437;
  CameraSensor cam(p, 1);
  int frames = 0;
  for (int n = 0; n <= 14285; ++n) {
    const double t = n * 7e-4;
    if (auto r = cam.Sample(t, Ramp(t))) {
      // the frame is delivered at the first step after its arrival time, and describes arrival − latency
      EXPECT_LE(r->arrival_s, t + 1e-9);
      EXPECT_GT(r->arrival_s, t - 7e-4);
      const Pose2 truth = Ramp(r->arrival_s - p.latency_s);
      EXPECT_NEAR(r->X_WO.x(), truth.x(), 1e-12);
      EXPECT_NEAR(r->X_WO.theta(), truth.theta(), 1e-12);
      ++frames;
    }
  }
  EXPECT_EQ(frames, 150);  // k/15 + 0.0437 ≤ 9.9995 → k ≤ 149
}

TEST(CameraSensor, ZeroLatencyDeliversAtCapture) {
  CameraParams p = IdealCamera();
  p.latency_s = 0;
  CameraSensor cam(p, 1);
  auto r = cam.Sample(0.0, Ramp(0.0));
  ASSERT_TRUE(r);
  EXPECT_EQ(r->stamp_s, 0.0);
  EXPECT_EQ(r->arrival_s, 0.0);
  EXPECT_NEAR(r->X_WO.theta(), 0.2, 1e-15);
}

TEST(CameraSensor, CalibrationOffsetIsComposedOnTheWorldSide) {
  CameraParams p = IdealCamera();
  p.latency_s = 0;
  p.calibration_offset = Pose2(0.01, -0.02, 0.05);
  CameraSensor cam(p, 1);
  auto r = cam.Sample(0.0, Pose2(0.3, 0.1, 0.2));
  ASSERT_TRUE(r);
  // X_cal * X_WO: p = (0.01, −0.02) + R(0.05)(0.3, 0.1), θ = 0.05 + 0.2
  const double c = std::cos(0.05), s = std::sin(0.05);
  EXPECT_NEAR(r->X_WO.x(), 0.01 + c * 0.3 - s * 0.1, 1e-15);
  EXPECT_NEAR(r->X_WO.y(), -0.02 + s * 0.3 + c * 0.1, 1e-15);
  EXPECT_NEAR(r->X_WO.theta(), 0.25, 1e-15);
  // and not on the object side, which would give (0.3, 0.1) + R(0.2)(0.01, −0.02)
  EXPECT_GT(std::abs(r->X_WO.x() - (0.3 + std::cos(0.2) * 0.01 + std::sin(0.2) * 0.02)), 1e-3);
}

TEST(CameraSensor, NoiseStatisticsOver20kFrames) {
  CameraParams p = IdealCamera();
  p.xy_std_m = 1e-3;
  p.yaw_std_rad = 0.5 * kDeg;
  p.latency_s = 0;
  p.fps = 100;  // 20k frames in 200 s of a 10 ms world
  CameraSensor cam(p, 42);
  const Pose2 truth(0.5, 0.2, 3.1);  // near ±π: the yaw error must be taken modulo 2π
  std::vector<double> ex, ey, eyaw;
  for (int n = 0; ex.size() < 20000; ++n) {
    if (auto r = cam.Sample(n * 0.01, truth)) {
      ex.push_back(r->X_WO.x() - 0.5);
      ey.push_back(r->X_WO.y() - 0.2);
      eyaw.push_back(geometry::WrapAngle(r->X_WO.theta() - 3.1));
    }
  }
  const double n = 20000;
  EXPECT_NEAR(Mean(ex), 0, 4 * 1e-3 / std::sqrt(n));
  EXPECT_NEAR(Mean(ey), 0, 4 * 1e-3 / std::sqrt(n));
  EXPECT_NEAR(Mean(eyaw), 0, 4 * 0.5 * kDeg / std::sqrt(n));
  EXPECT_NEAR(Std(ex), 1e-3, 4 * 1e-3 / std::sqrt(2 * n));
  EXPECT_NEAR(Std(ey), 1e-3, 4 * 1e-3 / std::sqrt(2 * n));
  EXPECT_NEAR(Std(eyaw), 0.5 * kDeg, 4 * 0.5 * kDeg / std::sqrt(2 * n));
  // readings stay wrapped to (−π, π]
  for (double e : eyaw) ASSERT_LT(std::abs(e), 0.1);
}

TEST(CameraSensor, DropoutRateWithinBinomialBounds) {
  CameraParams p = IdealCamera();
  p.drop_probability = 0.2;
  p.latency_s = 0;
  CameraSensor cam(p, 9);
  int delivered = 0, n = 0;
  for (; cam.frames_captured() < 10000; ++n) delivered += cam.Sample(n * 1e-3, Ramp(0)).has_value();
  // 10k frames, 4σ binomial bound √(p(1−p)/N) = 0.004 → ±0.016
  const double rate = 1.0 - delivered / 10000.0;
  EXPECT_NEAR(rate, 0.2, 4 * std::sqrt(0.2 * 0.8 / 10000));
  EXPECT_EQ(cam.frames_dropped() + cam.frames_delivered(), 10000u);
  EXPECT_EQ(cam.frames_delivered(), static_cast<std::uint64_t>(delivered));
}

TEST(CameraSensor, DroppedFramesLeaveGapsInTheSequenceAndTheOthersUntouched) {
  // the seven draws per frame are the same whatever the probabilities: frames delivered with drops are
  // identical to the same frames without drops
  CameraParams noisy = IdealCamera();
  noisy.xy_std_m = 1e-3;
  noisy.latency_s = 0;
  CameraParams dropping = noisy;
  dropping.drop_probability = 0.3;
  CameraSensor a(noisy, 4), b(dropping, 4);
  int gaps = 0;
  std::uint64_t last = 0;
  for (int n = 0; n < 20000; ++n) {
    auto ra = a.Sample(n * 1e-3, Ramp(0));
    auto rb = b.Sample(n * 1e-3, Ramp(0));
    if (rb) {
      ASSERT_TRUE(ra);
      EXPECT_EQ(ra->sequence, rb->sequence);
      EXPECT_EQ(ra->X_WO.x(), rb->X_WO.x());
      if (rb->sequence > last + 1) ++gaps;
      last = rb->sequence;
    }
  }
  EXPECT_GT(gaps, 20);
}

TEST(CameraSensor, OutlierRateAndSize) {
  CameraParams p = IdealCamera();
  p.outlier_probability = 0.05;
  p.outlier_xy_m = 0.05;
  p.outlier_yaw_rad = 10 * kDeg;
  p.latency_s = 0;
  CameraSensor cam(p, 13);
  const Pose2 truth(0.4, 0.0, 0.0);
  int outliers = 0, frames = 0, positive_yaw = 0;
  double sum_cos = 0, sum_sin = 0;
  for (int n = 0; frames < 10000; ++n) {
    if (auto r = cam.Sample(n * 1e-3, truth)) {
      ++frames;
      const Eigen::Vector2d d = r->X_WO.translation() - truth.translation();
      if (d.norm() == 0.0) {
        EXPECT_EQ(r->X_WO.theta(), 0.0);
        continue;
      }
      // every outlier jumps exactly 5 cm and ±10°
      ++outliers;
      EXPECT_NEAR(d.norm(), 0.05, 1e-12);
      EXPECT_NEAR(std::abs(r->X_WO.theta()), 10 * kDeg, 1e-12);
      positive_yaw += r->X_WO.theta() > 0;
      sum_cos += d.x() / 0.05;
      sum_sin += d.y() / 0.05;
    }
  }
  EXPECT_EQ(cam.frames_outliers(), static_cast<std::uint64_t>(outliers));
  EXPECT_NEAR(outliers / 10000.0, 0.05, 4 * std::sqrt(0.05 * 0.95 / 10000));
  // random sign and uniform direction: a fair coin, and a mean unit vector of length ~1/√N
  EXPECT_NEAR(static_cast<double>(positive_yaw) / outliers, 0.5, 4 * 0.5 / std::sqrt(outliers));
  EXPECT_LT(std::hypot(sum_cos, sum_sin) / outliers, 4 / std::sqrt(outliers));
}

TEST(CameraSensor, DefaultsAreTheDocumentedOnes) {
  const CameraParams p;
  EXPECT_EQ(p.fps, 15.0);
  EXPECT_EQ(p.xy_std_m, 1e-3);
  EXPECT_NEAR(p.yaw_std_rad, 0.5 * kDeg, 1e-17);
  EXPECT_EQ(p.latency_s, 0.05);
  EXPECT_EQ(p.calibration_offset.x(), 0.0015);
  EXPECT_EQ(p.calibration_offset.y(), -0.001);
  EXPECT_NEAR(p.calibration_offset.theta(), 0.3 * kDeg, 1e-17);
  EXPECT_EQ(p.drop_probability, 0.05);
  EXPECT_EQ(p.outlier_probability, 0.01);
  EXPECT_EQ(p.outlier_xy_m, 0.05);
  EXPECT_NEAR(p.outlier_yaw_rad, 10 * kDeg, 1e-16);
  EXPECT_NO_THROW(p.Validate());
  const FingerSensorParams f;
  EXPECT_EQ(f.rate_hz, 100.0);
  EXPECT_EQ(f.position_std_m, 2e-4);
  EXPECT_EQ(f.velocity_std_mps, 1e-3);
}

TEST(CameraSensor, DefaultsRunAndKeepTheRingBounded) {
  // with every corruption on at its default for 60 s the ring never overflows; 901 captures at k/15 ≤ 60
  CameraSensor cam(CameraParams{}, 77);
  for (int n = 0; n <= 60000; ++n) cam.Sample(n * 1e-3, Ramp(n * 1e-3));
  EXPECT_EQ(cam.frames_captured(), 901u);
  EXPECT_EQ(cam.frames_skipped(), 0u);
  // every non-dropped frame but the last (in flight) has arrived
  EXPECT_EQ(cam.frames_delivered() + cam.frames_dropped() + 1, 901u);
}

TEST(CameraSensor, LongWorldStepsDeliverTheNewestFrame) {
  CameraParams p = IdealCamera();
  p.latency_s = 0.05;
  CameraSensor cam(p, 1);
  // a 0.2 s step spans three frame periods: one capture per step, the others skipped
  for (int n = 0; n <= 50; ++n) {
    const double t = n * 0.2;
    if (auto r = cam.Sample(t, Ramp(t))) {
      EXPECT_NEAR(r->X_WO.x(), Ramp(r->stamp_s).x(), 1e-12);
      EXPECT_NEAR(r->arrival_s, r->stamp_s + 0.05, 1e-12);
    }
  }
  EXPECT_EQ(cam.frames_captured(), 51u);
  EXPECT_EQ(cam.frames_delivered(), 50u);  // the frame captured at 10 s has not yet arrived
  EXPECT_EQ(cam.frames_skipped(), 100u);   // 151 grid points k/15 ≤ 10 minus the 51 captured
}

TEST(CameraSensor, TheRingNeverOverflowsWhateverTheWorldStep) {
  // 1000 fps with 1 s latency: ~1000 frames in flight; world steps around, equal to and beyond the period
  CameraParams p = IdealCamera();
  p.fps = 1000;
  p.latency_s = 1.0;
  for (double dt : {3e-4, 9.9e-4, 1e-3, 1.01e-3, 1.9e-3, 2.5e-3}) {
    CameraSensor cam(p, 1);
    std::uint64_t last_sequence = 0;
    const auto steps = static_cast<int>(3.0 / dt);
    for (int n = 0; n <= steps; ++n) {
      std::optional<CameraReading> r;
      ASSERT_NO_THROW(r = cam.Sample(n * dt, Ramp(n * dt))) << dt;
      if (r) {
        EXPECT_GE(n * dt, r->arrival_s - 1e-9);
        EXPECT_LT(n * dt, r->arrival_s + dt);
        if (cam.frames_delivered() > 1) {
          EXPECT_GT(r->sequence, last_sequence);
        }
        last_sequence = r->sequence;
      }
    }
    // every captured frame is delivered, overtaken in one step, or still in flight (captured within 1 s of the end)
    EXPECT_GT(cam.frames_delivered(), 0u);
    EXPECT_LE(cam.frames_captured() - cam.frames_delivered(), 1001u + cam.frames_skipped()) << dt;
  }
}

TEST(CameraSensor, NonFinitePoseIsRejected) {
  CameraSensor cam(CameraParams{}, 1);
  EXPECT_THAT(Message([&] { cam.Sample(0.0, Pose2(std::nan(""), 0, 0)); }),
              HasSubstr("CameraSensor: X_WO_true must be finite, got (nan, 0, 0)"));
}

// ---- seeds and streams ----

TEST(SensorStreams, SameSeedGivesIdenticalSequencesAndOtherStreamsDiffer) {
  auto run = [](std::uint64_t seed, std::uint64_t stream) {
    ForceSensor s(ForceSensorParams{}, seed, stream);
    std::vector<double> out;
    for (int n = 0; n < 2000; ++n) {
      if (auto r = s.Sample(n * 1e-3, Eigen::Vector3d(1, 0, 0))) out.push_back(r->f_W.x());
    }
    return out;
  };
  EXPECT_EQ(run(5, kForceStreamId), run(5, kForceStreamId));
  const std::vector<double> a = run(5, kForceStreamId), b = run(5, 17), c = run(6, kForceStreamId);
  ASSERT_EQ(a.size(), 200u);
  int same_b = 0, same_c = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    same_b += a[i] == b[i];
    same_c += a[i] == c[i];
  }
  EXPECT_EQ(same_b, 0);
  EXPECT_EQ(same_c, 0);

  // cameras too, with every corruption on
  auto frames = [](std::uint64_t stream) {
    CameraSensor cam(CameraParams{}, 5, stream);
    std::vector<double> out;
    for (int n = 0; n < 20000; ++n) {
      if (auto r = cam.Sample(n * 1e-3, Ramp(n * 1e-3))) out.push_back(r->X_WO.x() + 10.0 * r->sequence);
    }
    return out;
  };
  EXPECT_EQ(frames(kCameraStreamId), frames(kCameraStreamId));
  EXPECT_NE(frames(kCameraStreamId), frames(kCameraStreamId + 1));
}

// ---- validation ----

TEST(SensorParams, ValidateNamesTheFieldAndTheValue) {
  ForceSensorParams f;
  f.rate_hz = -5;
  EXPECT_THAT(Message([&] { f.Validate(); }), HasSubstr("ForceSensorParams.rate_hz must be finite and > 0, got -5"));
  f = {};
  f.noise_std_N = -0.1;
  EXPECT_THAT(Message([&] { f.Validate(); }),
              HasSubstr("ForceSensorParams.noise_std_N must be finite and >= 0, got -0.1"));
  f = {};
  f.bias_N.y() = std::numeric_limits<double>::infinity();
  EXPECT_THAT(Message([&] { f.Validate(); }), HasSubstr("ForceSensorParams.bias_N must be finite, got inf"));
  f = {};
  f.scale_error = -1.0;
  EXPECT_THAT(Message([&] { f.Validate(); }),
              HasSubstr("ForceSensorParams.scale_error must be finite and > -1, got -1"));
  f = {};
  f.saturation_N = 0.0;
  EXPECT_THAT(Message([&] { f.Validate(); }),
              HasSubstr("ForceSensorParams.saturation_N must be finite and > 0, got 0"));

  FingerSensorParams g;
  g.rate_hz = std::nan("");
  EXPECT_THAT(Message([&] { g.Validate(); }), HasSubstr("FingerSensorParams.rate_hz must be finite and > 0, got nan"));
  g = {};
  g.velocity_std_mps = -1;
  EXPECT_THAT(Message([&] { g.Validate(); }), HasSubstr("FingerSensorParams.velocity_std_mps"));

  CameraParams c;
  c.fps = 0;
  EXPECT_THAT(Message([&] { c.Validate(); }), HasSubstr("CameraParams.fps must be finite and > 0, got 0"));
  c = {};
  c.fps = 5000;
  EXPECT_THAT(Message([&] { c.Validate(); }), HasSubstr("CameraParams.fps must be <= 1000, got 5000"));
  c = {};
  c.drop_probability = 1.5;
  EXPECT_THAT(Message([&] { c.Validate(); }), HasSubstr("CameraParams.drop_probability must be in [0, 1], got 1.5"));
  c = {};
  c.outlier_probability = -0.01;
  EXPECT_THAT(Message([&] { c.Validate(); }),
              HasSubstr("CameraParams.outlier_probability must be in [0, 1], got -0.01"));
  c = {};
  c.latency_s = 2;
  EXPECT_THAT(Message([&] { c.Validate(); }), HasSubstr("CameraParams.latency_s must be <= 1, got 2"));
  c = {};
  c.yaw_std_rad = -0.1;
  EXPECT_THAT(Message([&] { c.Validate(); }), HasSubstr("CameraParams.yaw_std_rad must be finite and >= 0, got -0.1"));
  c = {};
  c.calibration_offset = Pose2(0, std::numeric_limits<double>::infinity(), 0);
  EXPECT_THAT(Message([&] { c.Validate(); }), HasSubstr("CameraParams.calibration_offset.y must be finite, got inf"));
  c = {};
  c.outlier_xy_m = -0.05;
  EXPECT_THAT(Message([&] { c.Validate(); }), HasSubstr("CameraParams.outlier_xy_m"));

  // the constructors validate
  c = {};
  c.fps = -1;
  EXPECT_THAT(Message([&] { CameraSensor cam(c, 1); }), HasSubstr("CameraParams.fps"));
  f = {};
  f.rate_hz = 0;
  EXPECT_THAT(Message([&] { ForceSensor s(f, 1); }), HasSubstr("ForceSensorParams.rate_hz"));
  g = {};
  g.position_std_m = -2;
  EXPECT_THAT(Message([&] { FingerSensor s(g, 1); }), HasSubstr("FingerSensorParams.position_std_m"));
}

}  // namespace
}  // namespace oms::sim
