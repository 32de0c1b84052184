#include "oms/exploration/online_identification.h"

#include <cmath>
#include <cstdio>
#include <sstream>

#include <gtest/gtest.h>

#include "oms/exploration/estimate.h"
#include "oms/mechanics/ellipsoidal_limit_surface.h"
#include "oms/mechanics/pressure_distribution.h"
#include "oms/models/object_catalog.h"
#include "oms/sim/jsonl_log.h"
#include "oms/sim/log_reader.h"
#include "oms/sim/scenario.h"
#include "oms/sim/world.h"
#include "exploration/identification_pushes.h"
#include "test_util.h"

namespace oms::exploration {
namespace {

using namespace identification_pushes;  // PushScenario, RunAndRead, IceTea, Outline, Print

TEST(OnlineIdentificationTest, PredictionMatchesTheEllipsoidTruthWithTheTrueParameters) {
  models::BoxParams object = IceTea();
  object.mu_finger = {0.35, 0.35};
  const sim::SimLog log = RunAndRead(PushScenario(sim::TruthKind::kEllipsoid, object, 0.5, 0.06, 0.0, 3), true);
  PushObservations obs = ObservationsFromSimLog(log, Outline(object));
  // replace the camera frames by the truth at the same instants: the prediction alone is tested
  std::vector<geometry::Pose2> truth_at;
  for (double t : obs.t_camera_s) {
    const auto it = std::lower_bound(log.truth.begin(), log.truth.end(), t - 1e-9,
                                     [](const sim::LogTruthSample& s, double v) { return s.t_s < v; });
    truth_at.push_back(it->X_WO);
  }
  const int n = static_cast<int>(obs.t_camera_s.size());
  SlidingParams truth_params;
  truth_params.c_m = models::BoxModel(object).sliding().c();
  truth_params.mu_finger = 0.35;
  const std::vector<geometry::Pose2> predicted =
      PredictFramePoses(obs, truth_params, {}, 0, n - 1, truth_at.front());
  const double turned = std::abs(geometry::WrapAngle(truth_at.back().theta() - truth_at.front().theta()));
  EXPECT_GT(turned, 0.3);  // the push turns the box by more than 17°
  // over the whole 3.5 s push (open loop), the prediction from readings stays within 0.3 mm and 0.2° of the truth
  double sum_p2 = 0.0, sum_y2 = 0.0;
  for (std::size_t k = 0; k < predicted.size(); ++k) {
    const double e_p = (predicted[k].translation() - truth_at[k].translation()).norm();
    const double e_y = std::abs(geometry::WrapAngle(predicted[k].theta() - truth_at[k].theta()));
    EXPECT_LT(e_p, 0.3e-3) << k;
    EXPECT_LT(e_y, 0.2 * M_PI / 180) << k;
    sum_p2 += e_p * e_p;
    sum_y2 += e_y * e_y;
  }
  // rms 0.06 mm and 0.03° (docs/identification.md)
  EXPECT_LT(std::sqrt(sum_p2 / n), 0.1e-3);
  EXPECT_LT(std::sqrt(sum_y2 / n), 0.05 * M_PI / 180);
}



TEST(OnlineIdentificationTest, RecoversCAndMuFromAnEllipsoidTruth) {
  // the ellipsoid truth is the model itself: what is left is the camera's noise, drops and outliers
  models::BoxParams object = IceTea();
  object.mu_finger = {0.35, 0.35};  // the catalog says 0.567: the fit starts from 0.3
  const double c_true = models::BoxModel(object).sliding().c();
  const IdentificationResult r = Identify(Pushes(sim::TruthKind::kEllipsoid, object, Eigen::Vector2d::Zero(), {}));
  Print("ellipsoid truth", r);
  std::printf("  truth: c %.5f, mu 0.35, offset (0, 0)\n", c_true);
  EXPECT_TRUE(r.converged) << r.message;
  for (const ParameterEstimate* e : {&r.c, &r.mu_finger, &r.offset_x, &r.offset_y}) EXPECT_TRUE(e->ok()) << e->status;
  EXPECT_NEAR(r.c.value, c_true, 0.12 * c_true);
  EXPECT_NEAR(r.mu_finger.value, 0.35, 0.035);
  EXPECT_NEAR(r.offset_x.value, 0.0, 3e-3);
  EXPECT_NEAR(r.offset_y.value, 0.0, 2e-3);
  // the stds are consistent with the errors
  EXPECT_LT(std::abs(r.c.value - c_true), 3 * r.c.std);
  EXPECT_LT(std::abs(r.mu_finger.value - 0.35), 3 * r.mu_finger.std);
  EXPECT_LT(std::abs(r.offset_x.value), 3 * r.offset_x.std);
  EXPECT_LT(std::abs(r.offset_y.value), 3 * r.offset_y.std);
  // the residuals are the camera's noise (1 mm, 0.5°) and the outliers are caught
  EXPECT_LT(r.rms_position_m, 1.6e-3);
  EXPECT_LT(r.rms_yaw_rad, 0.6 * M_PI / 180);
  EXPECT_GT(r.frames_used, 200);
}

TEST(OnlineIdentificationTest, RecoversTheOffsetFromAnExactTruth) {
  // the truth drawn away from the catalog; its centre of mass becomes the exact truth's centre of pressure, and the
  // object's own frame stays the geometric one (what the camera tracks)
  const models::BoxParams drawn = DrawExplorationTruth(IceTea(), 7);
  models::BoxParams object = drawn;
  object.com_offset_m.setZero();
  const Eigen::Vector2d p_GO = drawn.com_offset_m.head<2>();
  const IdentificationResult r = Identify(Pushes(sim::TruthKind::kExact, object, p_GO, {0.33, 0.3}));
  Print("exact truth", r);
  const auto pressure = mechanics::PressureDistribution::Linear(Outline(object).Translated(-p_GO),
                                                                Eigen::Vector2d::Zero(), object.weight_N(), 32);
  const double c_integrated = mechanics::EllipsoidalLimitSurface::ForPressure(pressure, 1.0).c();
  std::printf("  truth: c of the integrated ellipsoid %.5f, mu 0.33 static / 0.30 kinetic, offset (%.5f, %.5f)\n",
              c_integrated, p_GO.x(), p_GO.y());
  EXPECT_TRUE(r.converged) << r.message;
  EXPECT_NEAR(r.offset_x.value, p_GO.x(), 2e-3);
  EXPECT_NEAR(r.offset_y.value, p_GO.y(), 2e-3);
  EXPECT_LT(std::abs(r.offset_x.value - p_GO.x()), 3 * r.offset_x.std);
  EXPECT_LT(std::abs(r.offset_y.value - p_GO.y()), 3 * r.offset_y.std);
  // one μ for the truth's static/kinetic pair: it lands between them, within 10 %
  EXPECT_NEAR(r.mu_finger.value, 0.315, 0.0315);
  // the exact surface turns a box more easily near translation than its ellipsoid (docs/simulator.md): the
  // effective c is smaller than the integrated one, but of its size
  EXPECT_LT(r.c.value, 1.1 * c_integrated);
  EXPECT_GT(r.c.value, 0.6 * c_integrated);
}

TEST(OnlineIdentificationTest, AStraightCentredPushDoesNotSeeTheOffsetAlongItNorC) {
  models::BoxParams object = IceTea();
  const sim::SimLog log = RunAndRead(PushScenario(sim::TruthKind::kEllipsoid, object, 0.0, 0.06, 0.0, 21));
  const IdentificationResult r = Identify({ObservationsFromSimLog(log, Outline(object))});
  Print("straight", r);
  EXPECT_TRUE(r.converged) << r.message;
  // the offset along the push is not seen, and without a turn c is not either (the fit wanders along the valley
  // c² + |r|² = const of eq. 4.22; μ then takes whatever value keeps the finger on the push line)
  EXPECT_NE(r.offset_x.status.find("not identifiable"), std::string::npos) << r.offset_x.status;
  EXPECT_NE(r.c.status.find("not identifiable"), std::string::npos) << r.c.status;
  // the object did not turn, and across the push the centre of pressure is seen to lie on the push line
  EXPECT_NEAR(r.offset_y.value, 0.0, 2e-3);
}

TEST(OnlineIdentificationTest, NoContactGivesStatusesAndNoFit) {
  models::BoxParams object = IceTea();
  sim::Scenario s = PushScenario(sim::TruthKind::kEllipsoid, object, 0.0, 0.06, 180.0, 2);  // moves away
  const IdentificationResult r = Identify({ObservationsFromSimLog(RunAndRead(s), Outline(object))});
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.windows_used, 0);
  EXPECT_EQ(r.frames_used, 0);
  EXPECT_GE(r.windows_skipped, 1);
  EXPECT_NE(r.c.status.find("not identifiable"), std::string::npos);
  EXPECT_TRUE(std::isnan(r.mu_finger.std));
}

TEST(OnlineIdentificationTest, BadInputThrowsNamingTheValue) {
  IdentificationOptions o;
  o.window_s = -1.0;
  EXPECT_EQ(testing::ThrownMessage([&] { o.Validate(); }), "identification option window_s must be > 0, got -1");
  EXPECT_EQ(testing::ThrownMessage([] { Identify({}); }), "identification needs at least one push");
  PushObservations p;
  p.name = "p";
  p.t_finger_s = {0.0, 0.0};
  p.p_WF = {Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()};
  p.t_camera_s = {0.0, 1.0};
  p.X_WG = {geometry::Pose2(), geometry::Pose2()};
  EXPECT_EQ(testing::ThrownMessage([&] { Identify({p}); }),
            "p: finger times must increase, got 0 then 0 s at sample 1");
}

}  // namespace
}  // namespace oms::exploration
