// The planned path of the pushing controller: shortest bounded-curvature forward paths (docs/control.md).
#include "oms/control/dubins_path.h"

#include <cmath>
#include <numbers>
#include <string>

#include <gtest/gtest.h>

#include "oms/sim/random.h"
#include "test_util.h"

namespace oms::control {
namespace {

constexpr double kPi = std::numbers::pi;

double Wrap(double a) { return std::remainder(a, 2.0 * kPi); }

PathPose RandomPose(sim::Rng& rng, double extent) {
  PathPose p;
  p.p = Eigen::Vector2d(extent * (2.0 * rng.Uniform01() - 1.0), extent * (2.0 * rng.Uniform01() - 1.0));
  p.psi = kPi * (2.0 * rng.Uniform01() - 1.0);
  return p;
}

// Every path ends at its goal, with the goal heading, and is as long as its pieces: checked for random poses and
// radii, with and without a lead-in.
TEST(DubinsPath, EndsAtTheGoalForRandomPoses) {
  sim::Rng rng(11);
  for (int i = 0; i < 2000; ++i) {
    const PathPose s = RandomPose(rng, 0.5), g = RandomPose(rng, 0.5);
    const double R = 0.05 + 0.6 * rng.Uniform01();
    const double lead = (i % 2) ? 0.05 : 0.0;
    const DubinsPath path = DubinsPath::Shortest(s, g, R, lead);
    const PathPose end = path.At(path.length_m());
    EXPECT_NEAR((end.p - g.p).norm(), 0.0, 1e-7) << i;
    EXPECT_NEAR(Wrap(end.psi - g.psi), 0.0, 1e-7) << i;
    EXPECT_GE(path.length_m() + 1e-9, (g.p - s.p).norm());
    double sum = 0.0;
    for (int k = 0; k < path.size(); ++k) sum += path.segment(k).length_m;
    EXPECT_NEAR(sum, path.length_m(), 1e-12);
    if (lead > 0.0) {
      EXPECT_EQ(path.segment(path.size() - 1).turn, 0);
      EXPECT_NEAR(Wrap(path.At(path.length_m() - 0.5 * lead).psi - g.psi), 0.0, 1e-9);
    }
  }
}

// The path is smooth and of the stated curvature: the heading's finite difference is the curvature, the position's
// is the unit heading vector.
TEST(DubinsPath, CurvatureAndTangentMatchFiniteDifferences) {
  sim::Rng rng(12);
  for (int i = 0; i < 300; ++i) {
    const double R = 0.1 + 0.4 * rng.Uniform01();
    const DubinsPath path = DubinsPath::Shortest(RandomPose(rng, 0.4), RandomPose(rng, 0.4), R);
    const double h = 1e-6;
    const double s = h + (path.length_m() - 2.0 * h) * rng.Uniform01();
    const PathPose a = path.At(s - h), b = path.At(s + h), m = path.At(s);
    EXPECT_NEAR(Wrap(b.psi - a.psi) / (2.0 * h), path.CurvatureAt(s), 1e-4 / R) << i;
    const Eigen::Vector2d tangent = (b.p - a.p) / (2.0 * h);
    EXPECT_NEAR(tangent.x(), std::cos(m.psi), 1e-5);
    EXPECT_NEAR(tangent.y(), std::sin(m.psi), 1e-5);
    EXPECT_NEAR(std::abs(path.CurvatureAt(s)) * R, std::abs(path.CurvatureAt(s)) > 0 ? 1.0 : 0.0, 1e-12);
  }
}

// A path run backwards with the headings turned by π is a forward path between the turned poses, so the shortest
// length is symmetric under that reversal: an independent check that no shorter word is missed on either side.
TEST(DubinsPath, ShortestLengthIsSymmetricUnderReversal) {
  sim::Rng rng(13);
  for (int i = 0; i < 1000; ++i) {
    const PathPose s = RandomPose(rng, 0.5), g = RandomPose(rng, 0.5);
    const double R = 0.05 + 0.5 * rng.Uniform01();
    PathPose rs = g, rg = s;
    rs.psi += kPi;
    rg.psi += kPi;
    EXPECT_NEAR(DubinsPath::Shortest(s, g, R).length_m(), DubinsPath::Shortest(rs, rg, R).length_m(), 1e-7) << i;
  }
}

// Cases with a known answer: straight ahead; a quarter circle to the left; a U-turn onto the parallel lane 2R
// away (a half circle); a lead-in on a straight line.
TEST(DubinsPath, KnownCases) {
  const double R = 0.2;
  PathPose s;
  PathPose g;
  g.p = Eigen::Vector2d(0.5, 0.0);
  DubinsPath straight = DubinsPath::Shortest(s, g, R);
  EXPECT_NEAR(straight.length_m(), 0.5, 1e-12);
  EXPECT_EQ(std::string(straight.word().data()), "S");

  g.p = Eigen::Vector2d(R, R);
  g.psi = 0.5 * kPi;
  DubinsPath quarter = DubinsPath::Shortest(s, g, R);
  EXPECT_NEAR(quarter.length_m(), 0.5 * kPi * R, 1e-9);
  EXPECT_EQ(std::string(quarter.word().data()), "L");

  g.p = Eigen::Vector2d(0.0, 2.0 * R);
  g.psi = kPi;
  DubinsPath u_turn = DubinsPath::Shortest(s, g, R);
  EXPECT_NEAR(u_turn.length_m(), kPi * R, 1e-9);

  // a lead-in of 0.1 before a goal 0.5 ahead: still a straight line of 0.5
  g.p = Eigen::Vector2d(0.5, 0.0);
  g.psi = 0.0;
  DubinsPath lead = DubinsPath::Shortest(s, g, R, 0.1);
  EXPECT_NEAR(lead.length_m(), 0.5, 1e-12);
}

// The projection finds the arc length of a point near the path (offset along the normal), within a window.
TEST(DubinsPath, ProjectionRecoversTheArcLength) {
  sim::Rng rng(14);
  for (int i = 0; i < 500; ++i) {
    const double R = 0.1 + 0.4 * rng.Uniform01();
    const DubinsPath path = DubinsPath::Shortest(RandomPose(rng, 0.4), RandomPose(rng, 0.4), R, 0.03);
    const double s = path.length_m() * rng.Uniform01();
    const PathPose p = path.At(s);
    const double offset = 0.01 * (2.0 * rng.Uniform01() - 1.0);
    const Eigen::Vector2d q = p.p + offset * Eigen::Vector2d(-std::sin(p.psi), std::cos(p.psi));
    const double found = path.Project(q, s - 0.03, s + 0.03);
    // off the path's ends the foot is the end itself; inside, the normal offset maps back to s
    EXPECT_NEAR((path.At(found).p - q).norm(), std::abs(offset), 1e-9) << i;
    EXPECT_NEAR(found, s, 1e-7 + (s < 1e-6 || s > path.length_m() - 1e-6 ? 1e-3 : 0.0)) << i;
  }
}

TEST(DubinsPath, RejectsBadInput) {
  PathPose s, g;
  EXPECT_NE(testing::ThrownMessage([&] { DubinsPath::Shortest(s, g, 0.0); }).find("radius"), std::string::npos);
  EXPECT_NE(testing::ThrownMessage([&] { DubinsPath::Shortest(s, g, 0.1, -1.0); }).find("lead-in"),
            std::string::npos);
  g.psi = std::nan("");
  EXPECT_NE(testing::ThrownMessage([&] { DubinsPath::Shortest(s, g, 0.1); }).find("finite"), std::string::npos);
}

}  // namespace
}  // namespace oms::control
