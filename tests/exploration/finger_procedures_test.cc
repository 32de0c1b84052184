#include "oms/exploration/finger_procedures.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "oms/models/object_catalog.h"
#include "oms/sim/random.h"
#include "oms/sim/sensors.h"

namespace oms::exploration {
namespace {

constexpr double kDegToRad = 0.017453292519943295;

models::BoxParams Catalog(const char* name) { return *models::FindCatalogObject(name); }

void ExpectThrowsWith(const std::function<void()>& f, const std::string& text) {
  try {
    f();
    FAIL() << "expected a throw containing '" << text << "'";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find(text), std::string::npos) << e.what();
  }
}

TEST(FingerProcedureOptions, ValidateNamesTheBadFieldAndValue) {
  EXPECT_NO_THROW(FingerProcedureOptions{}.Validate());
  FingerProcedureOptions o;
  o.repetitions = 0;
  ExpectThrowsWith([&] { o.Validate(); }, "repetitions must be >= 1, got 0");
  o = FingerProcedureOptions{};
  o.push_speed_mps = -1.0;
  ExpectThrowsWith([&] { o.Validate(); }, "push_speed_mps must be > 0, got -1");
  o = FingerProcedureOptions{};
  o.max_angle_rad = 2.0;
  ExpectThrowsWith([&] { o.Validate(); }, "max_angle_rad must be in (0, π/2), got 2");
  o = FingerProcedureOptions{};
  o.poke_span_share = 0.5;
  ExpectThrowsWith([&] { o.Validate(); }, "poke_span_share");
}

TEST(FingerProcedures, BadObjectThrows) {
  models::BoxParams bad = Catalog("coffee");
  bad.mass_kg = -1.0;
  ExpectThrowsWith([&] { MeasureFingerFriction(bad, Catalog("coffee"), FingerProcedureOptions{}); }, "mass");
  ExpectThrowsWith([&] { MeasureCopOffset(Catalog("coffee"), bad, FingerProcedureOptions{}); }, "mass");
}

TEST(FingerExplorationScenario, ExactTruthHidesTheOffsetFromTheCamera) {
  const models::BoxParams truth = DrawExplorationTruth(Catalog("coffee"), 3);
  ASSERT_GT(truth.com_offset_m.head<2>().norm(), 1e-4);
  const sim::Scenario s = MakeFingerExplorationScenario(truth, FingerProcedureOptions{}, 5);
  EXPECT_EQ(s.truth, sim::TruthKind::kExact);
  EXPECT_TRUE(s.object.com_offset_m.isZero());  // O = G: what the camera tracks
  EXPECT_EQ(s.exact.com_offset_m, truth.com_offset_m.head<2>());
  EXPECT_EQ(s.object.mu_finger.mu_static, truth.mu_finger.mu_static);
  EXPECT_EQ(s.object.mass_kg, truth.mass_kg);
  EXPECT_EQ(s.seed, 5u);
  // the simulator's default sensors: noisy, biased, late
  EXPECT_EQ(s.force_sensor.noise_std_N, sim::ForceSensorParams{}.noise_std_N);
  EXPECT_EQ(s.camera.latency_s, sim::CameraParams{}.latency_s);
  EXPECT_GT(s.camera.outlier_probability, 0.0);
}

TEST(FingerFrictionTrial, OneTrialOnIceTeaFindsBothCoefficients) {
  const models::BoxParams catalog = Catalog("ice-tea");
  const models::BoxParams truth = DrawExplorationTruth(catalog, 7);
  ASSERT_GT(truth.mu_finger.mu_static - truth.mu_finger.mu_kinetic, 0.1);  // a clear stick-slip jump
  FingerProcedureOptions o;
  sim::World world(MakeFingerExplorationScenario(truth, o, sim::StreamSeed(1, 0)));
  const FingerFrictionTrial t = RunFingerFrictionTrial(world, catalog, o);
  ASSERT_TRUE(t.ok) << t.status;
  EXPECT_NEAR(t.mu_static, truth.mu_finger.mu_static, 0.06 * truth.mu_finger.mu_static);
  EXPECT_NEAR(t.mu_kinetic, truth.mu_finger.mu_kinetic, 0.02 * truth.mu_finger.mu_kinetic);
  for (int side = 0; side < 2; ++side) {
    EXPECT_GT(t.mu_static_side[side], t.mu_kinetic_side[side]) << side;
    EXPECT_NEAR(t.mu_kinetic_side[side], truth.mu_finger.mu_kinetic, 0.06 * truth.mu_finger.mu_kinetic) << side;
  }
}

TEST(FingerFrictionTrial, EqualCoefficientsGiveNoJump) {
  const models::BoxParams catalog = Catalog("coffee");
  models::BoxParams truth = catalog;
  truth.mu_finger = {0.8, 0.8};
  FingerProcedureOptions o;
  sim::World world(MakeFingerExplorationScenario(truth, o, sim::StreamSeed(2, 0)));
  const FingerFrictionTrial t = RunFingerFrictionTrial(world, catalog, o);
  ASSERT_TRUE(t.ok) << t.status;
  EXPECT_NEAR(t.mu_kinetic, 0.8, 0.02);
  EXPECT_NEAR(t.mu_static, 0.8, 0.05);
}

TEST(FingerFrictionTrial, ForceSensorGainErrorDoesNotMatter) {
  // friction is a ratio of two components of one force: a gain error of 20 % leaves it (the noise, added after the
  // gain, is the same draw in both runs)
  const models::BoxParams catalog = Catalog("coffee");
  const models::BoxParams truth = DrawExplorationTruth(catalog, 4);
  FingerProcedureOptions o;
  sim::Scenario s = MakeFingerExplorationScenario(truth, o, 9);
  sim::World nominal(s);
  s.force_sensor.scale_error = 0.2;
  sim::World scaled(s);
  const FingerFrictionTrial a = RunFingerFrictionTrial(nominal, catalog, o);
  const FingerFrictionTrial b = RunFingerFrictionTrial(scaled, catalog, o);
  ASSERT_TRUE(a.ok && b.ok) << a.status << b.status;
  EXPECT_NEAR(a.mu_kinetic, b.mu_kinetic, 0.01 * a.mu_kinetic);
  EXPECT_NEAR(a.mu_static, b.mu_static, 0.03 * a.mu_static);
}

TEST(CopOffsetTrial, OneTrialOnCoffeeFindsTheHiddenOffset) {
  const models::BoxParams catalog = Catalog("coffee");
  const models::BoxParams truth = DrawExplorationTruth(catalog, 7);
  ASSERT_GT(std::abs(truth.com_offset_m.x()), 0.003);
  ASSERT_GT(std::abs(truth.com_offset_m.y()), 0.003);
  FingerProcedureOptions o;
  sim::World world(MakeFingerExplorationScenario(truth, o, sim::StreamSeed(13, 0)));
  const CopOffsetTrial t = RunCopOffsetTrial(world, catalog, o);
  ASSERT_TRUE(t.ok) << t.status;
  EXPECT_EQ(t.pokes, 14);
  EXPECT_NEAR(t.p_GP.x(), truth.com_offset_m.x(), 0.0015);
  EXPECT_NEAR(t.p_GP.y(), truth.com_offset_m.y(), 0.0015);
  // the camera's default calibration error seen from the world near (0.6, 0): true − camera ≈ (−1.5, −2.1) mm
  EXPECT_NEAR(t.camera_offset_W.x(), -0.0015, 0.0007);
  EXPECT_NEAR(t.camera_offset_W.y(), -0.0021, 0.0007);
}

TEST(CopOffsetTrial, CentredBoxGivesZero) {
  const models::BoxParams catalog = Catalog("ice-tea");
  FingerProcedureOptions o;
  sim::World world(MakeFingerExplorationScenario(catalog, o, 21));
  const CopOffsetTrial t = RunCopOffsetTrial(world, catalog, o);
  ASSERT_TRUE(t.ok) << t.status;
  EXPECT_NEAR(t.p_GP.x(), 0.0, 0.0015);
  EXPECT_NEAR(t.p_GP.y(), 0.0, 0.0015);
}

TEST(MeasureCopOffset, TruthsThatCannotHideAnOffsetAreUnmeasurable) {
  FingerProcedureOptions o;
  o.world = sim::TruthKind::kMujoco;
  const CopOffsetEstimates e = MeasureCopOffset(Catalog("cereal"), Catalog("cereal"), o);
  EXPECT_FALSE(e.x.ok());
  EXPECT_FALSE(e.y.ok());
  EXPECT_EQ(e.x.parameter, "cop_offset_x_m");
  EXPECT_EQ(e.y.parameter, "cop_offset_y_m");
  EXPECT_EQ(e.x.method, "poke");
  EXPECT_NE(e.x.status.find("mujoco"), std::string::npos) << e.x.status;
}

TEST(MeasureFingerFriction, TwoRepetitionsSummarized) {
  const models::BoxParams catalog = Catalog("cereal");
  const models::BoxParams truth = DrawExplorationTruth(catalog, 7);
  FingerProcedureOptions o;
  o.repetitions = 2;
  const FingerFrictionEstimates e = MeasureFingerFriction(catalog, truth, o);
  ASSERT_TRUE(e.mu_static.ok() && e.mu_kinetic.ok());
  EXPECT_EQ(e.mu_static.parameter, "mu_finger_static");
  EXPECT_EQ(e.mu_kinetic.parameter, "mu_finger_kinetic");
  EXPECT_EQ(e.mu_kinetic.method, "press-slide");
  ASSERT_EQ(e.mu_kinetic.samples.size(), 2u);
  EXPECT_NE(e.mu_kinetic.samples[0], e.mu_kinetic.samples[1]);  // fresh worlds, different noise
  EXPECT_NEAR(e.mu_static.value, truth.mu_finger.mu_static, 0.06 * truth.mu_finger.mu_static);
  EXPECT_NEAR(e.mu_kinetic.value, truth.mu_finger.mu_kinetic, 0.02 * truth.mu_finger.mu_kinetic);
}

// what a frame corrected by the calibration `measured` still reads wrong, for a camera whose true error is `truth`:
// the residual transform R = X̂⁻¹ X (a corrected frame reads R · X_WO)
geometry::Pose2 Residual(const geometry::Pose2& measured, const geometry::Pose2& truth) {
  return measured.Inverse() * truth;
}

double WorkspaceMax(const geometry::Pose2& R) {
  double worst = 0.0;
  for (const double x : {0.2, 1.3}) {
    for (const double y : {-0.8, 0.3}) {
      const Eigen::Vector2d p(x, y);
      worst = std::max(worst, (R * p - p).norm());
    }
  }
  return worst;
}

TEST(CameraCalibration, TouchesRecoverTheDefaultCameraError) {
  // the default camera error is 0.3° about W's origin plus (1.5, −1) mm: ≈ 4 mm at the workspace; the touches
  // leave a tenth of a millimetre at the box and under a millimetre anywhere the benchmark pushes
  const geometry::Pose2 truth = sim::CameraParams{}.calibration_offset;
  FingerProcedureOptions o;
  for (const std::uint64_t seed : {1u, 2u, 3u}) {
    o.seed = seed;
    const CameraCalibration c = CalibrateCamera(o);
    ASSERT_TRUE(c.ok) << c.status;
    EXPECT_EQ(c.touches, 6);
    const geometry::Pose2 R = Residual(c.X_hatW_W, truth);
    EXPECT_LT((R * c.X_WO_box.translation() - c.X_WO_box.translation()).norm(), 3e-4) << "seed " << seed;
    EXPECT_LT(std::abs(R.theta()), 0.06 * kDegToRad) << "seed " << seed;
    EXPECT_LT(WorkspaceMax(R), 1e-3) << "seed " << seed;
    EXPECT_LT(c.rms_residual_m, 3e-4);
    EXPECT_NEAR(c.X_WO_box.x(), kCameraCalibrationPose_W.x(), 5e-4);
    EXPECT_NEAR(c.X_WO_box.y(), kCameraCalibrationPose_W.y(), 5e-4);
  }
}

TEST(CameraCalibration, FindsAnErrorItWasNotToldAbout) {
  // another camera error, another place: the procedure reads only the world's readings
  const models::BoxParams box = CameraCalibrationBox();
  const geometry::Pose2 X_WO(0.9, -0.4, 0.5);
  FingerProcedureOptions o;
  sim::Scenario s = MakeCameraCalibrationScenario(box, X_WO, o, 11);
  s.camera.calibration_offset = geometry::Pose2(-0.003, 0.002, -0.6 * kDegToRad);
  sim::World world(s);
  const CameraCalibration c = RunCameraCalibration(world, box, o);
  ASSERT_TRUE(c.ok) << c.status;
  const geometry::Pose2 R = Residual(c.X_hatW_W, s.camera.calibration_offset);
  EXPECT_LT((R * X_WO.translation() - X_WO.translation()).norm(), 3e-4);
  EXPECT_LT(std::abs(R.theta()), 0.06 * kDegToRad);
  // uncorrected, the frames there were off by the whole error
  EXPECT_GT((s.camera.calibration_offset * X_WO.translation() - X_WO.translation()).norm(), 6e-3);
}

TEST(CameraCalibration, WithIdealSensorsOnlyTheTouchesOwnNudgeRemains) {
  const models::BoxParams box = CameraCalibrationBox();
  FingerProcedureOptions o;
  sim::Scenario s = MakeCameraCalibrationScenario(box, kCameraCalibrationPose_W, o, 5);
  s.camera.xy_std_m = 0.0;
  s.camera.yaw_std_rad = 0.0;
  s.camera.outlier_probability = 0.0;
  s.finger_sensor.position_std_m = 0.0;
  sim::World world(s);
  const CameraCalibration c = RunCameraCalibration(world, box, o);
  ASSERT_TRUE(c.ok) << c.status;
  const geometry::Pose2 R = Residual(c.X_hatW_W, s.camera.calibration_offset);
  // each touch moves the box by the approach speed times the detection delay: ≈ 0.1 mm in all
  EXPECT_LT((R * kCameraCalibrationPose_W.translation() - kCameraCalibrationPose_W.translation()).norm(), 1.5e-4);
  EXPECT_LT(std::abs(R.theta()), 0.02 * kDegToRad);
  EXPECT_LT(c.rms_residual_m, 1.5e-4);
}

TEST(CameraCalibration, NoBoxWhereTheCameraSaysIsAStatusNotACrash) {
  // the camera is 5 cm off: the finger finds no face where it expects one
  const models::BoxParams box = CameraCalibrationBox();
  FingerProcedureOptions o;
  sim::Scenario s = MakeCameraCalibrationScenario(box, kCameraCalibrationPose_W, o, 3);
  s.camera.calibration_offset = geometry::Pose2(-0.05, 0.0, 0.0);
  sim::World world(s);
  const CameraCalibration c = RunCameraCalibration(world, box, o);
  EXPECT_FALSE(c.ok);
  EXPECT_NE(c.status.find("no contact"), std::string::npos) << c.status;
}

TEST(CameraCalibration, BadOptionsThrow) {
  FingerProcedureOptions o;
  o.touch_speed_mps = 0.0;
  ExpectThrowsWith([&] { CalibrateCamera(o); }, "touch_speed_mps must be > 0, got 0");
  o = FingerProcedureOptions{};
  o.calibration_touch_span_share = 0.6;
  ExpectThrowsWith([&] { CalibrateCamera(o); }, "calibration_touch_span_share");
  ExpectThrowsWith([&] { CalibrateCamera(FingerProcedureOptions{}, geometry::Pose2(std::nan(""), 0.0, 0.0)); },
                   "pose must be finite");
}

}  // namespace
}  // namespace oms::exploration
