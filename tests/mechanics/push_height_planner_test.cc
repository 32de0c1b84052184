#include "oms/mechanics/push_height_planner.h"

#include <cmath>
#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace oms::mechanics {
namespace {

using geometry::Polygon;
using ::testing::HasSubstr;
using V2 = Eigen::Vector2d;
using V3 = Eigen::Vector3d;
constexpr double kG = 9.81;

struct BoxSpec {
  const char* name;
  double lx, ly, lz, mass, mu;
};

ToppleSlideModel Model(const BoxSpec& b, const V3& com_offset = V3::Zero()) {
  return ToppleSlideModel(Polygon::Rectangle(b.lx, b.ly), V3(0, 0, 0.5 * b.lz) + com_offset, b.mass, b.mu);
}

bool Slides(StaticOutcome o) { return o == StaticOutcome::kSlide || o == StaticOutcome::kSlideAndTopple; }
bool Tips(StaticOutcome o) { return o == StaticOutcome::kTopple || o == StaticOutcome::kSlideAndTopple; }

TEST(PushHeightPlanner, ThesisCatalogObjects) {
  // seed table 4.2 objects pushed along +x (depth d = lx/2), default margins: h_min = 0.012 m, h_max = lz − 0.012.
  // slide:  h = 2d / (1.1 μ + d/h_min);   topple: h = 2d / (d/h_max + 0.9 μ)   (m g cancels)
  struct Expect {
    BoxSpec box;
    double h_slide, h_topple;
  };
  const Expect cases[] = {
      {{"ice tea", 0.09, 0.09, 0.23, 0.419, 0.298}, 0.0220707244102, 0.189624578129},
      {{"coffee", 0.062, 0.093, 0.18, 0.510, 0.313}, 0.0211775153992, 0.132983341334},
      {{"cereal", 0.052, 0.192, 0.26, 0.241, 0.343}, 0.0204405193988, 0.125743972168},
  };
  for (const Expect& c : cases) {
    const ToppleSlideModel m = Model(c.box);
    const double mg = c.box.mass * kG, d = 0.5 * c.box.lx, mu = c.box.mu;
    const PushHeightPlan slide = PlanPushHeight(m, c.box.lz, V2(1, 0), PushMode::kSlide);
    ASSERT_TRUE(slide.feasible) << c.box.name << ": " << slide.message;
    EXPECT_NEAR(slide.h_min_m, 0.012, 1e-15);
    EXPECT_NEAR(slide.h_max_m, c.box.lz - 0.012, 1e-15);
    EXPECT_NEAR(slide.force_low_N, 1.1 * mg * mu, 1e-12);
    EXPECT_NEAR(slide.force_high_N, mg * d / 0.012, 1e-12);
    EXPECT_NEAR(slide.force_N, 0.5 * (slide.force_low_N + slide.force_high_N), 1e-12);  // the midpoint
    EXPECT_NEAR(slide.height_m, c.h_slide, 1e-11) << c.box.name;
    const PushHeightPlan topple = PlanPushHeight(m, c.box.lz, V2(1, 0), PushMode::kTopple);
    ASSERT_TRUE(topple.feasible) << c.box.name << ": " << topple.message;
    EXPECT_NEAR(topple.force_low_N, mg * d / (c.box.lz - 0.012), 1e-12);
    EXPECT_NEAR(topple.force_high_N, 0.9 * mg * mu, 1e-12);
    EXPECT_NEAR(topple.force_N, 0.5 * (topple.force_low_N + topple.force_high_N), 1e-12);
    EXPECT_NEAR(topple.height_m, c.h_topple, 1e-11) << c.box.name;
    // the formula as printed, (F_a − F_b)/2, is negative in topple mode: it cannot be meant
    EXPECT_LT(0.5 * (topple.force_low_N - topple.force_high_N), 0.0);

    // verify with the static model at the planned heights, pushing the −x face
    const V3 p_slide(-d, 0.0, slide.height_m), p_topple(-d, 0.0, topple.height_m);
    for (double f : {(1.0 + 1e-6) * mu * mg, 1.1 * mu * mg}) {
      const StaticOutcome o = m.Predict(p_slide, V3(f, 0, 0)).outcome;
      EXPECT_EQ(o, StaticOutcome::kSlide) << c.box.name << " f " << f;
    }
    EXPECT_NEAR(m.CalcToppleForce(p_slide, V3::UnitX()), slide.force_N, 1e-9);
    for (double f : {(1.0 + 1e-6) * topple.force_N, 1.02 * topple.force_N}) {
      const StaticOutcome o = m.Predict(p_topple, V3(f, 0, 0)).outcome;
      EXPECT_EQ(o, StaticOutcome::kTopple) << c.box.name << " f " << f;
    }
    EXPECT_EQ(m.Predict(p_topple, V3((1.0 - 1e-6) * topple.force_N, 0, 0)).outcome, StaticOutcome::kNone);
  }
}

TEST(PushHeightPlanner, LowWideBoxSlidesOnly) {
  // 0.1 × 0.1 × 0.03: tipping needs ≥ m g · 0.05/0.018 = 2.78 m g at the top, far above 0.9 μ m g
  const BoxSpec b{"low", 0.1, 0.1, 0.03, 0.3, 0.4};
  const ToppleSlideModel m = Model(b);
  const double mg = b.mass * kG;
  const PushHeightPlan slide = PlanPushHeight(m, b.lz, V2(1, 0), PushMode::kSlide);
  ASSERT_TRUE(slide.feasible) << slide.message;
  EXPECT_EQ(m.Predict(V3(-0.05, 0, slide.height_m), V3(1.1 * b.mu * mg, 0, 0)).outcome, StaticOutcome::kSlide);
  const PushHeightPlan topple = PlanPushHeight(m, b.lz, V2(1, 0), PushMode::kTopple);
  EXPECT_FALSE(topple.feasible);
  EXPECT_NEAR(topple.force_low_N, mg * 0.05 / 0.018, 1e-12);
  EXPECT_NEAR(topple.force_high_N, 0.9 * b.mu * mg, 1e-12);
  EXPECT_THAT(topple.message, HasSubstr("topple-only push impossible"));
  EXPECT_THAT(topple.message, HasSubstr("8.175"));  // F_low = m g · 0.05/0.018 = 8.175 N
  EXPECT_THAT(topple.message, HasSubstr("1.059"));  // F_high = 0.9 · 0.4 · 2.943 = 1.059 N
}

TEST(PushHeightPlanner, TallThinBoxTopplesOnly) {
  // 0.01 × 0.1 × 0.3, μ = 0.5: even at h_min the tipping threshold m g · 0.005/0.012 = 0.417 m g is below the
  // sliding force 1.1 · 0.5 m g (fig. 5.2, below)
  const BoxSpec b{"thin", 0.01, 0.1, 0.3, 0.2, 0.5};
  const ToppleSlideModel m = Model(b);
  const double mg = b.mass * kG;
  const PushHeightPlan slide = PlanPushHeight(m, b.lz, V2(1, 0), PushMode::kSlide);
  EXPECT_FALSE(slide.feasible);
  EXPECT_NEAR(slide.force_low_N, 1.1 * 0.5 * mg, 1e-12);
  EXPECT_NEAR(slide.force_high_N, mg * 0.005 / 0.012, 1e-12);
  EXPECT_THAT(slide.message, HasSubstr("slide-only push impossible"));
  EXPECT_THAT(slide.message, HasSubstr("1.079"));  // 1.1 · 0.5 · 1.962
  const PushHeightPlan topple = PlanPushHeight(m, b.lz, V2(1, 0), PushMode::kTopple);
  ASSERT_TRUE(topple.feasible) << topple.message;
  EXPECT_NEAR(topple.height_m, 2.0 * 0.005 / (0.005 / 0.288 + 0.45), 1e-12);
  EXPECT_EQ(m.Predict(V3(-0.005, 0, topple.height_m), V3(1.01 * topple.force_N, 0, 0)).outcome,
            StaticOutcome::kTopple);
}

TEST(PushHeightPlanner, ObjectTooLowForFinger) {
  const BoxSpec b{"flat", 0.1, 0.1, 0.02, 0.3, 0.4};
  const PushHeightPlan p = PlanPushHeight(Model(b), b.lz, V2(1, 0), PushMode::kSlide);
  EXPECT_FALSE(p.feasible);
  EXPECT_NEAR(p.h_max_m, 0.008, 1e-15);
  EXPECT_THAT(p.message, HasSubstr("no admissible pushing height"));
  EXPECT_THAT(p.message, HasSubstr("0.012"));
}

TEST(PushHeightPlanner, HeightClampedToObject) {
  // 0.033 m tall: the midpoint height 2d/(1.1 μ + d/h_min) = 0.0222 m exceeds h_max = 0.021 m and is clamped; the
  // tipping threshold there is still above the sliding force
  const BoxSpec b{"clamp", 0.1, 0.1, 0.033, 0.3, 0.3};
  const ToppleSlideModel m = Model(b);
  const double mg = b.mass * kG;
  const PushHeightPlan p = PlanPushHeight(m, b.lz, V2(1, 0), PushMode::kSlide);
  ASSERT_TRUE(p.feasible);
  EXPECT_NEAR(p.height_m, 0.021, 1e-15);
  EXPECT_NEAR(p.force_N, mg * 0.05 / 0.021, 1e-12);
  EXPECT_THAT(p.message, HasSubstr("clamped"));
  const StaticPrediction s = m.Predict(V3(-0.05, 0, p.height_m), V3(1.1 * b.mu * mg, 0, 0));
  EXPECT_EQ(s.outcome, StaticOutcome::kSlide);
}

TEST(PushHeightPlanner, GeneralDirectionAndComOffset) {
  // the lever arm d comes from the support hull along the push direction, from the COM projection
  const BoxSpec b{"offset", 0.12, 0.08, 0.25, 0.5, 0.45};
  const ToppleSlideModel m = Model(b, V3(0.01, -0.005, 0.0));
  const V2 dir = V2(1.0, 0.5).normalized();
  for (PushMode mode : {PushMode::kSlide, PushMode::kTopple}) {
    const PushHeightPlan p = PlanPushHeight(m, b.lz, 3.0 * dir, mode);  // non-unit direction
    ASSERT_TRUE(p.feasible) << p.message;
    // a horizontal push at the planned height: CalcToppleForce gives force_N, and the predicted motion is the mode's
    const V3 p_OP(-0.06, -0.03, p.height_m), u(dir.x(), dir.y(), 0.0);
    EXPECT_NEAR(m.CalcToppleForce(p_OP, u), p.force_N, 1e-9);
    const double mg = b.mass * kG;
    if (mode == PushMode::kSlide) {
      const StaticOutcome o = m.Predict(p_OP, 1.05 * b.mu * mg * u).outcome;
      EXPECT_TRUE(Slides(o) && !Tips(o));
    } else {
      const StaticOutcome o = m.Predict(p_OP, 1.01 * p.force_N * u).outcome;
      EXPECT_TRUE(Tips(o) && !Slides(o));
    }
  }
}

TEST(PushHeightPlanner, Throws) {
  const ToppleSlideModel m = Model({"box", 0.1, 0.1, 0.2, 0.3, 0.4});
  auto message = [&](auto&& call) -> std::string {
    try {
      call();
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "no throw";
  };
  EXPECT_THAT(message([&] { PlanPushHeight(m, -0.2, V2(1, 0), PushMode::kSlide); }),
              HasSubstr("object height [m] must be finite and > 0, got -0.2"));
  EXPECT_THAT(message([&] { PlanPushHeight(m, 0.2, V2(0, 0), PushMode::kSlide); }),
              HasSubstr("push direction must be finite and non-zero"));
  PushHeightOptions bad;
  bad.finger_diameter_m = 0.0;
  EXPECT_THAT(message([&] { PlanPushHeight(m, 0.2, V2(1, 0), PushMode::kSlide, bad); }),
              HasSubstr("finger_diameter_m"));
}

}  // namespace
}  // namespace oms::mechanics
