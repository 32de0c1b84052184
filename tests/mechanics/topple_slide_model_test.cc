#include "oms/mechanics/topple_slide_model.h"

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace oms::mechanics {
namespace {

using geometry::Polygon;
using ::testing::HasSubstr;
using V2 = Eigen::Vector2d;
using V3 = Eigen::Vector3d;
constexpr double kPi = std::numbers::pi;
constexpr double kG = 9.81;

// a uniform box of base lx × ly centred at O, centre of mass at half height plus an optional offset
ToppleSlideModel Box(double lx, double ly, double lz, double mass, double mu, const V3& com_offset = V3::Zero()) {
  return ToppleSlideModel(Polygon::Rectangle(lx, ly), V3(0, 0, 0.5 * lz) + com_offset, mass, mu);
}

// the first outcome other than kNone when a force along dir at p grows from zero in small steps
StaticOutcome FirstMotion(const ToppleSlideModel& m, const V3& p, const V3& dir, double* force) {
  const double step = 1e-4 * m.weight_N();
  for (int k = 1; k < 100000; ++k) {
    const StaticPrediction s = m.Predict(p, k * step * dir);
    if (s.outcome != StaticOutcome::kNone) {
      *force = k * step;
      return s.outcome;
    }
  }
  *force = INFINITY;
  return StaticOutcome::kNone;
}

int FindHullVertex(const ToppleSlideModel& m, const V2& p) {
  for (int i = 0; i < m.hull_O().size(); ++i)
    if ((m.hull_O().vertex(i) - p).norm() < 1e-12) return i;
  return -1;
}

TEST(ToppleSlideModel, TorqueRangesOfRectangle) {
  const ToppleSlideModel m = Box(0.2, 0.1, 0.3, 1.0, 0.3);
  ASSERT_EQ(m.torque_ranges().size(), 4u);
  for (const TorqueRange& r : m.torque_ranges()) EXPECT_NEAR(r.width, 0.5 * kPi, 1e-12);
  // vertex (−0.1, −0.05): unit upward forces at (0.1,−0.05), (0.1,0.05), (−0.1,0.05) give torques
  // (0,−0.2), (0.1,−0.2), (0.1,0): the sector from −π/2 counter-clockwise to 0
  const int v = FindHullVertex(m, V2(-0.1, -0.05));
  ASSERT_GE(v, 0);
  EXPECT_NEAR(m.torque_ranges()[v].start_angle, -0.5 * kPi, 1e-12);
}

TEST(ToppleSlideModel, TorqueRangeWidthsAreInteriorAngles) {
  // triangle: the widths are the interior angles, summing to π
  const ToppleSlideModel tri(Polygon({V2(0, 0), V2(0.3, 0), V2(0.05, 0.2)}), V3(0.1, 0.05, 0.1), 1.0, 0.5);
  double sum = 0.0;
  for (int i = 0; i < 3; ++i) {
    const V2 a = tri.hull_O().vertex(i - 1) - tri.hull_O().vertex(i);
    const V2 b = tri.hull_O().vertex(i + 1) - tri.hull_O().vertex(i);
    EXPECT_NEAR(tri.torque_ranges()[i].width, std::acos(a.normalized().dot(b.normalized())), 1e-12);
    sum += tri.torque_ranges()[i].width;
  }
  EXPECT_NEAR(sum, kPi, 1e-12);
  // a non-convex L-shaped support tips over its 5-vertex hull: widths sum to 3π
  const ToppleSlideModel l(Polygon({V2(0, 0), V2(0.2, 0), V2(0.2, 0.1), V2(0.1, 0.1), V2(0.1, 0.2), V2(0, 0.2)}),
                           V3(0.08, 0.08, 0.1), 1.0, 0.5);
  ASSERT_EQ(l.hull_O().size(), 5);
  sum = 0.0;
  for (const TorqueRange& r : l.torque_ranges()) sum += r.width;
  EXPECT_NEAR(sum, 3.0 * kPi, 1e-12);
}

TEST(ToppleSlideModel, LiftingSectorIsPolarOfRange) {
  // InLiftingSector(v, T) ⇔ T · τ_u > 0 for every other hull vertex u (a rotation along T lifts all of them)
  std::mt19937_64 rng(17);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<V2> pts;
  for (int i = 0; i < 12; ++i) pts.emplace_back(u(rng), u(rng));
  const ToppleSlideModel m(Polygon::ConvexHull(pts), V3(0, 0, 0.3), 1.0, 0.5);
  const Polygon& h = m.hull_O();
  int inside = 0;
  for (int trial = 0; trial < 5000; ++trial) {
    const int v = trial % h.size();
    const V3 T(u(rng), u(rng), 0.0);
    bool lifts_all = true;
    for (int j = 0; j < h.size(); ++j) {
      if (j == v) continue;
      const V2 d = h.vertex(j) - h.vertex(v);
      lifts_all = lifts_all && T.x() * d.y() - T.y() * d.x() > 0.0;  // T · ((u − v) × ẑ)
    }
    EXPECT_EQ(m.InLiftingSector(v, T), lifts_all);
    inside += lifts_all;
  }
  EXPECT_GT(inside, 100);
}

TEST(ToppleSlideModel, ToppleBeforeSlideThreshold) {
  // uniform box pushed horizontally on its face centre line at height h: it tips first exactly when h > w/(2 μ_s)
  struct Case { double lx, ly, lz, mass; };
  int checked = 0;
  for (const Case& c : {Case{0.09, 0.09, 0.23, 0.419}, Case{0.062, 0.093, 0.18, 0.51}, Case{0.052, 0.192, 0.26, 0.241},
                        Case{0.2, 0.1, 0.6, 2.0}}) {
    for (double mu : {0.2, 0.3, 0.5, 0.8}) {
      const ToppleSlideModel m = Box(c.lx, c.ly, c.lz, c.mass, mu);
      const double h_star = c.lx / (2.0 * mu);
      if (1.05 * h_star > c.lz) continue;
      for (double factor : {0.95, 1.05}) {
        const double h = factor * h_star;
        const V3 p(-0.5 * c.lx, 0.0, h);
        double f = 0.0;
        const StaticOutcome first = FirstMotion(m, p, V3::UnitX(), &f);
        const double f_topple = c.mass * kG * 0.5 * c.lx / h, f_slide = mu * c.mass * kG;
        EXPECT_EQ(first, factor > 1.0 ? StaticOutcome::kTopple : StaticOutcome::kSlide)
            << "box " << c.lx << " mu " << mu << " h/h* " << factor;
        EXPECT_NEAR(f, std::min(f_topple, f_slide), 1.5e-4 * m.weight_N());
        EXPECT_NEAR(m.CalcToppleForce(p, V3::UnitX()), f_topple, 1e-12 * f_topple);
        EXPECT_NEAR(m.CalcSlideForce(V3::UnitX()), f_slide, 1e-12 * f_slide);
        ++checked;
      }
    }
  }
  EXPECT_GE(checked, 20);
}

TEST(ToppleSlideModel, ExactThresholdIsNoMotion) {
  const ToppleSlideModel m = Box(0.1, 0.1, 0.3, 1.0, 0.9);
  const V3 p(-0.05, 0.0, 0.25);
  const double ft = m.CalcToppleForce(p, V3::UnitX());
  EXPECT_NEAR(ft, kG * 0.05 / 0.25, 1e-14);
  EXPECT_EQ(m.Predict(p, ft * V3::UnitX()).outcome, StaticOutcome::kNone);
  EXPECT_EQ(m.Predict(p, (1.0 + 1e-6) * ft * V3::UnitX()).outcome, StaticOutcome::kTopple);
  const ToppleSlideModel low = Box(0.1, 0.1, 0.3, 1.0, 0.3);
  const V3 q(-0.05, 0.0, 0.02);
  const double fs = low.CalcSlideForce(V3::UnitX());
  EXPECT_EQ(low.Predict(q, fs * V3::UnitX()).outcome, StaticOutcome::kNone);
  EXPECT_EQ(low.Predict(q, (1.0 + 1e-6) * fs * V3::UnitX()).outcome, StaticOutcome::kSlide);
}

TEST(ToppleSlideModel, CornerPushAlongDiagonalTipsAboutOppositeVertex) {
  // square base 0.1 × 0.1, COM at 0.1; push at the top corner above (−0.05, −0.05) along (1, 1)/√2 at 0.2: the ZMP
  // runs along the diagonal, p_Z = (0.2 F / m g)(1, 1)/√2, and leaves the base at the vertex (0.05, 0.05) when
  // F = m g · 0.05√2 / 0.2
  const double mass = 0.8;
  const ToppleSlideModel m = Box(0.1, 0.1, 0.2, mass, 1.0);
  const V3 p(-0.05, -0.05, 0.2), dir = V3(1, 1, 0).normalized();
  const double ft = mass * kG * 0.05 * std::sqrt(2.0) / 0.2;
  EXPECT_NEAR(m.CalcToppleForce(p, dir), ft, 1e-12);
  const StaticPrediction s = m.Predict(p, 1.1 * ft * dir);
  EXPECT_EQ(s.outcome, StaticOutcome::kTopple);
  EXPECT_NEAR(s.p_OZ.x(), 0.2 * 1.1 * ft / (mass * kG) / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(s.p_OZ.x(), s.p_OZ.y(), 1e-15);
  ASSERT_TRUE(s.axis.has_value());
  ASSERT_EQ(s.axis->pivot_vertices.size(), 1u);
  EXPECT_EQ(s.axis->pivot_vertices[0], FindHullVertex(m, V2(0.05, 0.05)));
  EXPECT_NEAR((s.axis->point_O - V3(0.05, 0.05, 0.0)).norm(), 0.0, 1e-15);
  // torque about (0.05, 0.05): (−0.2 F/√2 + 0.05 m g, 0.2 F/√2 − 0.05 m g, ·) ∥ (−1, 1, 0)
  EXPECT_NEAR((s.axis->direction_O - V3(-1, 1, 0).normalized()).norm(), 0.0, 1e-12);
  // and the thesis's test agrees: the torque about that vertex is in its lifting sector, about no other
  for (int i = 0; i < 4; ++i)
    EXPECT_EQ(m.InLiftingSector(i, m.CalcTorqueAboutVertex(i, p, 1.1 * ft * dir)), i == s.axis->pivot_vertices[0]);
}

TEST(ToppleSlideModel, HighFaceCentrePushTipsAboutFarEdge) {
  const double mass = 0.5;
  const ToppleSlideModel m = Box(0.1, 0.08, 0.2, mass, 0.6);
  const V3 p(-0.05, 0.0, 0.19);
  const double ft = mass * kG * 0.05 / 0.19;
  const StaticPrediction s = m.Predict(p, 1.05 * ft * V3::UnitX());
  EXPECT_EQ(s.outcome, StaticOutcome::kTopple);
  ASSERT_TRUE(s.axis.has_value());
  ASSERT_EQ(s.axis->pivot_vertices.size(), 2u);
  const V2 a = m.hull_O().vertex(s.axis->pivot_vertices[0]), b = m.hull_O().vertex(s.axis->pivot_vertices[1]);
  EXPECT_NEAR((a - V2(0.05, -0.04)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((b - V2(0.05, 0.04)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((s.axis->direction_O - V3::UnitY()).norm(), 0.0, 1e-15);  // +y: positive rotation lifts −x side
  EXPECT_NEAR((s.axis->point_O - V3(0.05, 0.0, 0.0)).norm(), 0.0, 1e-15);
  EXPECT_LT(s.zmp_margin_m, 0.0);
  EXPECT_NEAR(s.p_OZ.x(), 0.05 * 1.05, 1e-12);
}

TEST(ToppleSlideModel, HandCases) {
  const double mass = 1.0, mg = mass * kG;
  const ToppleSlideModel m = Box(0.1, 0.1, 0.2, mass, 0.3);
  // small force: nothing; ZMP = c + (p_z/(m g)) f_xy
  StaticPrediction s = m.Predict(V3(-0.05, 0.01, 0.1), V3(0.5, 0.2, 0.0));
  EXPECT_EQ(s.outcome, StaticOutcome::kNone);
  EXPECT_NEAR(s.normal_force_N, mg, 1e-15);
  EXPECT_NEAR(s.p_OZ.x(), 0.1 * 0.5 / mg, 1e-15);
  EXPECT_NEAR(s.p_OZ.y(), 0.1 * 0.2 / mg, 1e-15);
  EXPECT_NEAR(s.friction_required_N, std::hypot(0.5, 0.2), 1e-15);
  EXPECT_NEAR(s.friction_available_N, 0.3 * mg, 1e-15);
  EXPECT_FALSE(s.axis.has_value());
  EXPECT_GT(s.zmp_margin_m, 0.0);
  // low push, large force: slides (friction limit 2.94 N, tipping needs m g · 0.05/0.01 = 49 N)
  s = m.Predict(V3(-0.05, 0.0, 0.01), V3(5.0, 0.0, 0.0));
  EXPECT_EQ(s.outcome, StaticOutcome::kSlide);
  EXPECT_FALSE(s.axis.has_value());
  // high and hard: both
  s = m.Predict(V3(-0.05, 0.0, 0.19), V3(5.0, 0.0, 0.0));
  EXPECT_EQ(s.outcome, StaticOutcome::kSlideAndTopple);
  EXPECT_TRUE(s.axis.has_value());
  // pulling up harder than the weight: lift-off
  s = m.Predict(V3(0.0, 0.0, 0.2), V3(0.0, 0.0, 1.01 * mg));
  EXPECT_EQ(s.outcome, StaticOutcome::kLiftOff);
  EXPECT_LT(s.normal_force_N, 0.0);
  EXPECT_EQ(s.friction_available_N, 0.0);
  // pushing down on top at x = 0.03 moves the ZMP towards it: (m g · 0 + 0.03 · 10)/(m g + 10)
  s = m.Predict(V3(0.03, 0.0, 0.2), V3(0.0, 0.0, -10.0));
  EXPECT_EQ(s.outcome, StaticOutcome::kNone);
  EXPECT_NEAR(s.normal_force_N, mg + 10.0, 1e-14);
  EXPECT_NEAR(s.p_OZ.x(), 0.3 / (mg + 10.0), 1e-15);
  // a push down with a horizontal part inside the friction cone does not slide, and CalcSlideForce agrees
  const V3 steep = V3(0.2, 0.0, -1.0).normalized();
  EXPECT_TRUE(std::isinf(m.CalcSlideForce(steep)));
  EXPECT_EQ(m.Predict(V3(0.0, 0.0, 0.2), 1000.0 * steep).outcome, StaticOutcome::kNone);
}

TEST(ToppleSlideModel, ComOffsetShiftsThreshold) {
  // COM 1 cm towards +x: pushing +x the weight's lever arm about the far edge is 0.05 − 0.01, pushing −x it is 0.06
  const double mass = 0.7;
  const ToppleSlideModel m = Box(0.1, 0.1, 0.2, mass, 0.9, V3(0.01, 0.0, 0.0));
  const double h = 0.15;
  EXPECT_NEAR(m.CalcToppleForce(V3(-0.05, 0.0, h), V3::UnitX()), mass * kG * 0.04 / h, 1e-12);
  EXPECT_NEAR(m.CalcToppleForce(V3(0.05, 0.0, h), -V3::UnitX()), mass * kG * 0.06 / h, 1e-12);
  // the balance of torques about the edge x = 0.05 for a push just above the hand value tips the object
  EXPECT_EQ(m.Predict(V3(-0.05, 0, h), 1.001 * mass * kG * 0.04 / h * V3::UnitX()).outcome, StaticOutcome::kTopple);
  EXPECT_EQ(m.Predict(V3(-0.05, 0, h), 0.999 * mass * kG * 0.04 / h * V3::UnitX()).outcome, StaticOutcome::kNone);
  // the textbook condition becomes h > d/μ_s with d = 0.04: at μ = 0.9 and h = 0.0444 it is on the edge
  const ToppleSlideModel m2 = Box(0.1, 0.1, 0.2, mass, 0.5, V3(0.01, 0.0, 0.0));
  double f = 0.0;
  EXPECT_EQ(FirstMotion(m2, V3(-0.05, 0, 0.95 * 0.04 / 0.5), V3::UnitX(), &f), StaticOutcome::kSlide);
  EXPECT_EQ(FirstMotion(m2, V3(-0.05, 0, 1.05 * 0.04 / 0.5), V3::UnitX(), &f), StaticOutcome::kTopple);
}

TEST(ToppleSlideModel, NonConvexSupportUsesHull) {
  // a U-shaped base (two feet joined at the back): a ZMP in the gap between the feet is still inside the hull
  const Polygon u({V2(-0.1, -0.1), V2(0.1, -0.1), V2(0.1, 0.1), V2(0.05, 0.1), V2(0.05, -0.05), V2(-0.05, -0.05),
                   V2(-0.05, 0.1), V2(-0.1, 0.1)});
  const ToppleSlideModel m(u, V3(0.0, -0.07, 0.1), 1.0, 1.2);
  // push +y at 0.1 m with F = m g: p_Z,y = −0.07 + 0.1 F / (m g) = 0.03, inside the gap
  const StaticPrediction s = m.Predict(V3(0.0, -0.1, 0.1), V3(0.0, kG, 0.0));
  EXPECT_NEAR(s.p_OZ.y(), 0.03, 1e-15);
  EXPECT_FALSE(u.Contains(s.p_OZ));
  EXPECT_TRUE(m.hull_O().Contains(s.p_OZ));
  EXPECT_EQ(s.outcome, StaticOutcome::kNone);
  // tipping about the hull edge y = 0.1 spanning the gap, at m g (0.1 + 0.07) / 0.1
  EXPECT_NEAR(m.CalcToppleForce(V3(0.0, -0.1, 0.1), V3::UnitY()), kG * 0.17 / 0.1, 1e-12);
}

// a random support: convex hull of random points or a random star polygon (non-convex)
Polygon RandomSupport(std::mt19937_64& rng, bool star) {
  std::uniform_real_distribution<double> u(-0.1, 0.1), r(0.03, 0.1);
  if (!star) {
    std::vector<V2> pts;
    for (int i = 0; i < 7; ++i) pts.emplace_back(u(rng), u(rng));
    return Polygon::ConvexHull(pts);
  }
  std::vector<V2> v;
  const int n = 9;
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * kPi * i / n;
    const double rad = r(rng);
    v.emplace_back(rad * std::cos(a), rad * std::sin(a));
  }
  return Polygon(v);
}

TEST(ToppleSlideModel, TorqueRangeFormulationAgreesWithZmp) {
  // over seeded random supports, centres of mass and loads: a hull vertex is the sole pivot of the ZMP rule exactly
  // when the applied torque about it lies in the lifting sector derived from its Algorithm 4.1 torque range; every
  // tipping axis lifts all hull vertices off it; and the ZMP satisfies the torque balance of eq. 4.4
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> u01(0.0, 1.0), um(-1.0, 1.0);
  int n_vertex = 0, n_edge = 0, n_none = 0;
  for (int model_i = 0; model_i < 40; ++model_i) {
    const Polygon support = RandomSupport(rng, model_i % 2 == 1);
    const Polygon hull = Polygon::ConvexHull(support.vertices());
    V2 c = V2::Zero();
    double wsum = 0.0;
    for (const V2& v : hull.vertices()) {
      const double w = u01(rng);
      c += w * v;
      wsum += w;
    }
    c /= wsum;
    const double mass = 0.2 + u01(rng), height = 0.05 + 0.3 * u01(rng);
    const ToppleSlideModel m(support, V3(c.x(), c.y(), 0.5 * height), mass, 0.2 + u01(rng));
    const double mg = m.weight_N();
    for (int load = 0; load < 250; ++load) {
      const V3 p(0.1 * um(rng), 0.1 * um(rng), height * u01(rng));
      const V3 f(mg * um(rng), mg * um(rng), mg * (u01(rng) * 1.8 - 1.0));  // f_z < 0.8 m g: contact remains
      const StaticPrediction s = m.Predict(p, f);
      ASSERT_NE(s.outcome, StaticOutcome::kLiftOff);
      // torque balance about O, horizontal part: applied + weight + reaction (−f_xy, N) at the ZMP
      const V3 z(s.p_OZ.x(), s.p_OZ.y(), 0.0);
      const V3 res = p.cross(f) + m.p_OCm().cross(V3(0, 0, -mg)) + z.cross(V3(-f.x(), -f.y(), s.normal_force_N));
      EXPECT_NEAR(res.x(), 0.0, 1e-12);
      EXPECT_NEAR(res.y(), 0.0, 1e-12);
      const bool tips = s.outcome == StaticOutcome::kTopple || s.outcome == StaticOutcome::kSlideAndTopple;
      EXPECT_EQ(tips, s.axis.has_value());
      EXPECT_EQ(tips, !m.hull_O().Contains(s.p_OZ));
      for (int v = 0; v < m.hull_O().size(); ++v) {
        const bool sole = tips && s.axis->pivot_vertices.size() == 1 && s.axis->pivot_vertices[0] == v;
        EXPECT_EQ(m.InLiftingSector(v, m.CalcTorqueAboutVertex(v, p, f)), sole)
            << "model " << model_i << " load " << load;
      }
      // edges from torques alone: (v, w) is the axis iff the torque about v has a positive component along the
      // edge, and the torque about each endpoint would press the other endpoint into the table
      const int nh = m.hull_O().size();
      for (int v = 0; v < nh; ++v) {
        const int w = (v + 1) % nh;
        const V2 e = m.hull_O().vertex(w) - m.hull_O().vertex(v);
        const V3 tau_w(e.y(), -e.x(), 0.0), tau_v(-e.y(), e.x(), 0.0);  // (w − v) × ẑ and (v − w) × ẑ
        const V3 Tv = m.CalcTorqueAboutVertex(v, p, f), Tw = m.CalcTorqueAboutVertex(w, p, f);
        const bool edge_rule = Tv.head<2>().dot(e) > 0.0 && Tv.dot(tau_w) < 0.0 && Tw.dot(tau_v) < 0.0;
        const bool is_edge = tips && s.axis->pivot_vertices.size() == 2 && s.axis->pivot_vertices[0] == v;
        EXPECT_EQ(edge_rule, is_edge) << "model " << model_i << " load " << load << " edge " << v;
      }
      if (!tips) {
        ++n_none;
        continue;
      }
      (s.axis->pivot_vertices.size() == 1 ? n_vertex : n_edge)++;
      // a positive rotation about the axis lifts every hull vertex not on it
      for (int v = 0; v < m.hull_O().size(); ++v) {
        const V3 q(m.hull_O().vertex(v).x(), m.hull_O().vertex(v).y(), 0.0);
        const double lift = s.axis->direction_O.cross(q - s.axis->point_O).z();
        const bool on_axis = std::find(s.axis->pivot_vertices.begin(), s.axis->pivot_vertices.end(), v) !=
                             s.axis->pivot_vertices.end();
        if (on_axis) {
          EXPECT_NEAR(lift, 0.0, 1e-12);
        } else {
          EXPECT_GT(lift, 0.0);
        }
      }
      // and the axis torque direction: the applied torque about the axis point tends to turn it positively
      EXPECT_GT((p - s.axis->point_O).cross(f).dot(s.axis->direction_O) +
                    (m.p_OCm() - s.axis->point_O).cross(V3(0, 0, -mg)).dot(s.axis->direction_O),
                0.0);
    }
  }
  // the sample exercises all three cases
  EXPECT_GT(n_vertex, 200);
  EXPECT_GT(n_edge, 200);
  EXPECT_GT(n_none, 200);
  std::printf("random loads: %d vertex pivots, %d edge pivots, %d no tipping\n", n_vertex, n_edge, n_none);
}

TEST(ToppleSlideModel, RectangleRangeIsItsOwnLiftingSector) {
  // for right-angled vertices the thesis's literal test ("applied torque inside the torque range") is the same
  const ToppleSlideModel m = Box(0.12, 0.07, 0.2, 1.0, 0.5);
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> a(-kPi, kPi);
  for (int trial = 0; trial < 4000; ++trial) {
    const int v = trial % 4;
    const double ang = a(rng);
    const TorqueRange& r = m.torque_ranges()[v];
    double rel = std::fmod(ang - r.start_angle, 2.0 * kPi);
    if (rel < 0) rel += 2.0 * kPi;
    EXPECT_EQ(m.InLiftingSector(v, V3(std::cos(ang), std::sin(ang), 0.0)), rel > 0.0 && rel < r.width);
  }
}

TEST(ToppleSlideModel, ToppleForceMatchesBisectionOnPredict) {
  // CalcToppleForce against bisection of Predict's tipping test, for random 3D directions and points
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> um(-1.0, 1.0), u01(0.0, 1.0);
  const ToppleSlideModel m(RandomSupport(rng, true), V3(0.005, -0.003, 0.12), 0.6, 0.4);
  const double mg = m.weight_N();
  int finite = 0, infinite = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const V3 p(0.1 * um(rng), 0.1 * um(rng), 0.25 * u01(rng));
    const V3 dir = V3(um(rng), um(rng), um(rng)).normalized();
    const double ft = m.CalcToppleForce(p, dir);
    auto tips = [&](double F) {
      const StaticPrediction s = m.Predict(p, F * dir);
      return s.outcome == StaticOutcome::kTopple || s.outcome == StaticOutcome::kSlideAndTopple;
    };
    const double f_lift = dir.z() > 0.0 ? mg / dir.z() : INFINITY;
    if (std::isinf(ft)) {
      ++infinite;
      EXPECT_FALSE(tips(std::min(1e4 * mg, 0.999 * f_lift)));
      continue;
    }
    ++finite;
    ASSERT_LT(ft, f_lift);
    EXPECT_FALSE(tips(ft * (1.0 - 1e-7)));
    if (ft * (1.0 + 1e-7) < f_lift) {
      EXPECT_TRUE(tips(ft * (1.0 + 1e-7)));
    }
    double lo = 0.0, hi = std::min(ft * 4.0, 0.5 * (ft + f_lift));  // the ZMP leaves monotonically
    for (int k = 0; k < 100; ++k) (tips(0.5 * (lo + hi)) ? hi : lo) = 0.5 * (lo + hi);
    EXPECT_NEAR(0.5 * (lo + hi), ft, 1e-6 * ft);
  }
  EXPECT_GT(finite, 100);
  EXPECT_GT(infinite, 0);
}

TEST(ToppleSlideModel, SlideForceMatchesPredict) {
  const ToppleSlideModel m = Box(0.1, 0.1, 0.1, 1.3, 0.4);
  const double mg = m.weight_N();
  for (const V3& d : {V3(1, 0, 0), V3(1, 1, 0), V3(1, 0, -0.3), V3(0.6, -0.2, 0.5), V3(-1, 0.2, -1.5)}) {
    const V3 u = d.normalized();
    const double fs = m.CalcSlideForce(u);
    EXPECT_NEAR(fs, 0.4 * mg / (u.head<2>().norm() + 0.4 * u.z()), 1e-12);
    const V3 p(0.0, 0.0, 0.0);  // at the table plane: no tipping lever
    EXPECT_EQ(m.Predict(p, (1.0 - 1e-7) * fs * u).outcome, StaticOutcome::kNone);
    EXPECT_EQ(m.Predict(p, (1.0 + 1e-7) * fs * u).outcome, StaticOutcome::kSlide);
  }
  EXPECT_TRUE(std::isinf(m.CalcSlideForce(V3(0, 0, 1))));   // no horizontal part
  EXPECT_TRUE(std::isinf(m.CalcSlideForce(V3(0.3, 0, -1))));  // inside the friction cone
}

TEST(ToppleSlideModel, Throws) {
  const Polygon sq = Polygon::Rectangle(0.1, 0.1);
  auto message = [&](auto&& make) -> std::string {
    try {
      make();
    } catch (const std::invalid_argument& e) {
      return e.what();
    }
    return "no throw";
  };
  EXPECT_THAT(message([&] { ToppleSlideModel(sq, V3(0, 0, 0.1), -1.2, 0.3); }),
              HasSubstr("mass must be finite and > 0 kg, got -1.2"));
  EXPECT_THAT(message([&] { ToppleSlideModel(sq, V3(0, 0, 0.1), 1.0, -0.3); }),
              HasSubstr("mu_static must be finite and >= 0, got -0.3"));
  EXPECT_THAT(message([&] { ToppleSlideModel(sq, V3(0, 0, 0.1), 1.0, 0.3, 0.0); }), HasSubstr("gravity"));
  EXPECT_THAT(message([&] { ToppleSlideModel(sq, V3(0.2, 0, 0.1), 1.0, 0.3); }), HasSubstr("outside the support hull"));
  EXPECT_THAT(message([&] { ToppleSlideModel(sq, V3(0, 0, -0.1), 1.0, 0.3); }), HasSubstr("z >= 0"));
  EXPECT_THAT(message([&] { ToppleSlideModel(sq, V3(0, NAN, 0.1), 1.0, 0.3); }), HasSubstr("finite"));
  const ToppleSlideModel m(sq, V3(0, 0, 0.1), 1.0, 0.3);
  EXPECT_THAT(message([&] { (void)m.Predict(V3(0, 0, 0.1), V3(NAN, 0, 0)); }), HasSubstr("must be finite"));
  EXPECT_THAT(message([&] { (void)m.CalcToppleForce(V3(0, 0, 0.1), V3::Zero()); }), HasSubstr("non-zero direction"));
  EXPECT_THAT(message([&] { (void)m.CalcSlideForce(V3::Zero()); }), HasSubstr("non-zero direction"));
}

}  // namespace
}  // namespace oms::mechanics
