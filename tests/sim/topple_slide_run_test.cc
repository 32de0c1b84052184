#include "oms/sim/topple_slide_run.h"

#include <cmath>
#include <cstdio>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "oms/models/box_model.h"
#include "oms/models/object_catalog.h"

namespace oms::sim {
namespace {

using mechanics::PushMode;
using ::testing::HasSubstr;

constexpr double kPi = 3.14159265358979323846;

models::BoxParams Catalog(const std::string& name) { return *models::FindCatalogObject(name); }

ToppleSlideRequest Request(const std::string& object, PushMode mode, double distance_m = 0.1) {
  ToppleSlideRequest q;
  q.object = Catalog(object);
  q.mode = mode;
  q.distance_m = distance_m;
  return q;
}

// the plan the run must use: PlanPushHeight on face −x (push +x) with the 2 cm finger
mechanics::PushHeightPlan ExpectedPlan(const models::BoxParams& p, PushMode mode) {
  const models::BoxModel model(p);
  return mechanics::PlanPushHeight(model.topple_slide(), p.dimensions_m.z(), Eigen::Vector2d::UnitX(), mode);
}

void Print(const std::string& what, const ToppleSlideResult& r) {
  std::printf("[figure] %s: height %.5f m, force %.3f N, toppled %d, slid %.5f m, base slid %.5f m, tilt max %.3f deg "
              "(tip %.2f), final %.2f deg, force max %.3f / impact %.3f / mean %.3f N, push %.4f m, %.3f s\n",
              what.c_str(), r.height_m, r.force_N, r.toppled ? 1 : 0, r.slid_m, r.base_slid_m, r.tilt_max_deg,
              r.tip_angle_deg, r.tilt_final_deg, r.max_force_N, r.impact_force_N, r.mean_force_N, r.push_m,
              r.duration_s);
}

TEST(ToppleSlideRunTest, IceTeaSlidesTenCentimetresInMujocoWithoutTipping) {
  const ToppleSlideRequest q = Request("ice-tea", PushMode::kSlide, 0.10);
  const ToppleSlideResult r = RunToppleSlide(q);
  Print("ice-tea slide 0.1 m mujoco", r);
  const auto plan = ExpectedPlan(q.object, PushMode::kSlide);
  ASSERT_TRUE(r.feasible);
  EXPECT_DOUBLE_EQ(r.height_m, plan.height_m);
  EXPECT_DOUBLE_EQ(r.finger_height_m, plan.height_m);
  EXPECT_DOUBLE_EQ(r.force_N, plan.force_N);
  EXPECT_DOUBLE_EQ(r.force_low_N, plan.force_low_N);
  EXPECT_DOUBLE_EQ(r.force_high_N, plan.force_high_N);
  EXPECT_NEAR(r.height_m, 0.02207, 1e-5);  // docs/topple_slide.md, table of sec. 7
  EXPECT_NEAR(r.slid_m, 0.10, 0.003);       // the box ends ≈ 0.8 mm short (finger contact depth)
  EXPECT_LT(r.slid_m, 0.10);
  EXPECT_NEAR(r.base_slid_m, r.slid_m, 1e-4);
  EXPECT_FALSE(r.toppled);
  EXPECT_LT(r.tilt_max_deg, 0.5);
  EXPECT_LT(std::abs(r.yaw_change_deg), 0.1);
  EXPECT_NEAR(r.push_m, 0.10, 0.002);
  // sliding at 2 cm/s takes μ_k m g (MuJoCo uses the kinetic coefficient), far below the tipping threshold force_N
  const double sliding_N = q.object.mu_table.mu_kinetic * q.object.weight_N();
  EXPECT_NEAR(r.mean_force_N, sliding_N, 0.03 * sliding_N);
  EXPECT_LT(r.max_force_N, 0.5 * r.force_N);
  EXPECT_GT(r.impact_force_N, 0.0);
  EXPECT_THAT(r.note, HasSubstr("slid"));
}

class ToppleCatalogTest : public ::testing::TestWithParam<const char*> {};

TEST_P(ToppleCatalogTest, TipsOverAtThePlannedHeightWithoutSliding) {
  const ToppleSlideRequest q = Request(GetParam(), PushMode::kTopple);
  const ToppleSlideResult r = RunToppleSlide(q);
  Print(std::string(GetParam()) + " topple mujoco", r);
  const auto plan = ExpectedPlan(q.object, PushMode::kTopple);
  ASSERT_TRUE(r.feasible);
  EXPECT_DOUBLE_EQ(r.height_m, plan.height_m);
  EXPECT_DOUBLE_EQ(r.finger_height_m, plan.height_m);
  EXPECT_DOUBLE_EQ(r.force_N, plan.force_N);
  // the tipping angle atan(d / c_z) for a centred box pushed on face −x: d = lx / 2
  const double tip = std::atan2(0.5 * q.object.dimensions_m.x(), 0.5 * q.object.dimensions_m.z()) * 180.0 / kPi;
  EXPECT_NEAR(r.tip_angle_deg, tip, 1e-9);
  EXPECT_TRUE(r.toppled);
  EXPECT_GT(r.tilt_max_deg, r.tip_angle_deg);
  EXPECT_GT(r.tilt_final_deg, 75.0);  // it fell on by itself after the finger stopped (the run stops at 80°)
  EXPECT_LT(r.base_slid_m, 0.002);    // tipped about its leading edge, which did not slide
  EXPECT_GT(r.slid_m, 0.05);          // the centre of mass swung forward
  // the push stopped when it passed the tipping angle: well short of the give-up distance (the object's height)
  EXPECT_LT(r.push_m, 0.5 * q.object.dimensions_m.z());
  // it took less than the sliding friction (μ_k m g in MuJoCo) and about the tipping threshold
  const double sliding_N = q.object.mu_table.mu_kinetic * q.object.weight_N();
  EXPECT_LT(r.max_force_N, sliding_N);
  EXPECT_GT(r.max_force_N, 0.6 * r.force_N);
  EXPECT_LT(r.max_force_N, 1.1 * r.force_N);
  EXPECT_THAT(r.note, HasSubstr("toppled"));
}

INSTANTIATE_TEST_SUITE_P(Catalog, ToppleCatalogTest, ::testing::Values("ice-tea", "coffee", "cereal"));

TEST(ToppleSlideRunTest, ToppledMeansTheTiltPassedTheTippingAngle) {
  // the ice tea needs a push of ≈ 6.5 cm to pass its tipping angle: after 1 cm it is tilted, but not toppled
  ToppleSlideRequest q = Request("ice-tea", PushMode::kTopple);
  q.topple_max_push_m = 0.01;
  q.settle_s = 0.5;
  const ToppleSlideResult r = RunToppleSlide(q);
  Print("ice-tea topple, 1 cm push", r);
  EXPECT_FALSE(r.toppled);
  EXPECT_GT(r.tilt_max_deg, 1.0);
  EXPECT_LT(r.tilt_max_deg, r.tip_angle_deg);
  EXPECT_GT(r.tilt_final_deg, 0.9 * r.tilt_max_deg);  // it stays leaning on the stopped finger
  EXPECT_NEAR(r.push_m, 0.01, 0.001);
  EXPECT_THAT(r.note, HasSubstr("did not topple"));
}

TEST(ToppleSlideRunTest, QuasiStaticWorldSlidesAndSaysItCannotTip) {
  ToppleSlideRequest q = Request("coffee", PushMode::kSlide, 0.03);
  q.world = TruthKind::kEllipsoid;
  q.settle_s = 0.1;
  const ToppleSlideResult r = RunToppleSlide(q);
  EXPECT_TRUE(r.feasible);
  EXPECT_NEAR(r.slid_m, 0.03, 0.002);
  EXPECT_FALSE(r.toppled);
  EXPECT_EQ(r.tilt_max_deg, 0.0);
  EXPECT_THAT(r.note, HasSubstr("quasi-static"));
}

TEST(ToppleSlideRunTest, RejectsBadInput) {
  // beyond the table (1.5 m) a slide is a typo that would run for hours (100 m: the mutation test's hang)
  for (double d : {0.0, -0.1, std::numeric_limits<double>::quiet_NaN(), std::numeric_limits<double>::infinity(), 1.51,
                   100.0, 1e308}) {
    ToppleSlideRequest q = Request("ice-tea", PushMode::kSlide, d);
    try {
      RunToppleSlide(q);
      ADD_FAILURE() << "distance " << d << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_THAT(e.what(), HasSubstr("distance_m"));
    }
  }
  // the distance is a slide parameter: a topple ignores it
  ToppleSlideRequest topple = Request("ice-tea", PushMode::kTopple, -1.0);
  topple.world = TruthKind::kExact;
  try {
    RunToppleSlide(topple);
    ADD_FAILURE() << "topple in the exact world accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("mujoco"));
  }
  ToppleSlideRequest speed = Request("ice-tea", PushMode::kSlide);
  speed.speed_mps = 0.0;
  EXPECT_THROW(RunToppleSlide(speed), std::invalid_argument);
  ToppleSlideRequest mass = Request("ice-tea", PushMode::kSlide);
  mass.object.mass_kg = -1.0;
  EXPECT_THROW(RunToppleSlide(mass), std::invalid_argument);
  ToppleSlideRequest gap = Request("ice-tea", PushMode::kSlide);
  gap.gap_m = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(RunToppleSlide(gap), std::invalid_argument);
  EXPECT_THROW(models::ResolveObject("no-such-box"), std::invalid_argument);  // what the CLI resolves names with
}

TEST(ToppleSlideRunTest, InfeasiblePlanIsAResultNotARun) {
  // a low wide box can only slide, a tall thin one only topple (docs/topple_slide.md, sec. 7)
  ToppleSlideRequest low = Request("ice-tea", PushMode::kTopple);
  low.object.name = "low";
  low.object.dimensions_m = {0.1, 0.1, 0.03};
  const ToppleSlideResult r = RunToppleSlide(low);
  EXPECT_FALSE(r.feasible);
  EXPECT_FALSE(r.toppled);
  EXPECT_EQ(r.duration_s, 0.0);
  EXPECT_EQ(r.note, ExpectedPlan(low.object, PushMode::kTopple).message);
  EXPECT_FALSE(r.note.empty());

  ToppleSlideRequest thin = Request("ice-tea", PushMode::kSlide);
  thin.object.dimensions_m = {0.01, 0.1, 0.3};
  thin.object.mu_table = {0.5, 0.5};
  const ToppleSlideResult t = RunToppleSlide(thin);
  EXPECT_FALSE(t.feasible);
  EXPECT_EQ(t.duration_s, 0.0);
  EXPECT_THROW(MakeToppleSlideScenario(thin, t.plan), std::invalid_argument);
}

TEST(ToppleSlideRunTest, LogEndsWithTheResult) {
  ToppleSlideRequest q = Request("cereal", PushMode::kTopple);
  std::ostringstream out;
  JsonlLog log(out);
  const ToppleSlideResult r = RunToppleSlide(q, &log);
  std::istringstream in(out.str());
  std::string line, first, last;
  std::getline(in, first);
  last = first;
  while (std::getline(in, line)) last = line;
  const auto header = nlohmann::json::parse(first);
  EXPECT_EQ(header["truth"], "mujoco");
  EXPECT_DOUBLE_EQ(header["finger_height_m"].get<double>(), r.height_m);
  const auto j = nlohmann::json::parse(last);
  EXPECT_EQ(j["stream"], "topple_slide");
  EXPECT_EQ(j["mode"], "topple");
  EXPECT_EQ(j["toppled"], true);
  EXPECT_DOUBLE_EQ(j["height_m"].get<double>(), r.height_m);
  EXPECT_DOUBLE_EQ(j["tilt_max_deg"].get<double>(), r.tilt_max_deg);
  EXPECT_DOUBLE_EQ(j["slid_m"].get<double>(), r.slid_m);
}

TEST(ToppleSlideRunTest, ScenarioStartsBeforeTheFaceAtThePlannedHeight) {
  const ToppleSlideRequest q = Request("coffee", PushMode::kSlide, 0.05);
  const auto plan = ExpectedPlan(q.object, PushMode::kSlide);
  const Scenario s = MakeToppleSlideScenario(q, plan);
  const double face_x = 0.6 - 0.5 * q.object.dimensions_m.x();
  EXPECT_DOUBLE_EQ(s.finger_height_m, plan.height_m);
  EXPECT_NEAR(s.finger_start_W.x(), face_x - 0.01 - q.gap_m, 1e-12);
  EXPECT_NEAR(s.finger_start_W.y(), 0.0, 1e-12);
  ASSERT_EQ(s.waypoints.size(), 1u);
  EXPECT_NEAR(s.waypoints[0].to_W.x(), face_x - 0.01 + 0.05, 1e-12);
  EXPECT_EQ(s.truth, TruthKind::kMujoco);
  EXPECT_EQ(PushModeName(PushMode::kSlide), "slide");
  EXPECT_EQ(PushModeName(PushMode::kTopple), "topple");
}

}  // namespace
}  // namespace oms::sim
