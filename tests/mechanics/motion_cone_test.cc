#include "oms/mechanics/motion_cone.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

#include <Eigen/LU>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace oms::mechanics {
namespace {

using ::testing::HasSubstr;

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

Eigen::Vector2d Rotate(const Eigen::Vector2d& v, double angle) {
  return {std::cos(angle) * v.x() - std::sin(angle) * v.y(), std::sin(angle) * v.x() + std::cos(angle) * v.y()};
}

// a random symmetric positive definite B with condition number up to ~20
Eigen::Matrix2d RandomSpd(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> eig(0.05, 1.0), ang(-std::numbers::pi, std::numbers::pi);
  const double a = ang(rng);
  Eigen::Matrix2d R;
  R << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  return R * Eigen::Vector2d(eig(rng), eig(rng)).asDiagonal() * R.transpose();
}

std::string ThrowMessage(const Eigen::Matrix2d& B, const Eigen::Vector2d& n, double mu) {
  try {
    MotionCone cone(B, n, mu);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no throw";
}

TEST(MotionConeTest, RejectsBadInputsWithTheOffendingValues) {
  const Eigen::Matrix2d I = Eigen::Matrix2d::Identity();
  EXPECT_THAT(ThrowMessage(I, Eigen::Vector2d(0, 0), 0.5), HasSubstr("n_C_O must be finite and nonzero, got (0, 0)"));
  EXPECT_THAT(ThrowMessage(I, Eigen::Vector2d(std::nan(""), 1), 0.5), HasSubstr("n_C_O must be finite"));
  EXPECT_THAT(ThrowMessage(I, Eigen::Vector2d(0, 1), -0.2), HasSubstr("mu_finger must be >= 0, got -0.2"));
  EXPECT_THAT(ThrowMessage(I, Eigen::Vector2d(0, 1), std::nan("")), HasSubstr("mu_finger must be >= 0"));
  Eigen::Matrix2d indefinite;
  indefinite << 1, 2, 2, 1;
  EXPECT_THAT(ThrowMessage(indefinite, Eigen::Vector2d(0, 1), 0.5), HasSubstr("positive definite, got [1, 2; 2, 1]"));
  Eigen::Matrix2d asymmetric;
  asymmetric << 1, 0.1, 0, 1;
  EXPECT_THAT(ThrowMessage(asymmetric, Eigen::Vector2d(0, 1), 0.5), HasSubstr("symmetric"));
  EXPECT_EQ(ThrowMessage(I, Eigen::Vector2d(0, 1), std::numeric_limits<double>::infinity()), "no throw");
}

TEST(MotionConeTest, NamesModes) {
  EXPECT_STREQ(ToString(ContactMode::kSeparating), "separating");
  EXPECT_STREQ(ToString(ContactMode::kSticking), "sticking");
  EXPECT_STREQ(ToString(ContactMode::kSlidingPositive), "sliding+");
  EXPECT_STREQ(ToString(ContactMode::kSlidingNegative), "sliding-");
}

// B = I, n = +y, μ = 1: t = ẑ × n = (−1, 0), F± = (n ± t)/√2, the cone is the 90° wedge around +y
TEST(MotionConeTest, HandComputedIdentityCone) {
  const MotionCone cone(Eigen::Matrix2d::Identity(), Eigen::Vector2d(0, 2), 1.0);
  EXPECT_TRUE(cone.normal().isApprox(Eigen::Vector2d(0, 1)));
  EXPECT_TRUE(cone.tangent().isApprox(Eigen::Vector2d(-1, 0)));
  const double h = std::sqrt(0.5);
  EXPECT_TRUE(cone.force_edge_plus().isApprox(Eigen::Vector2d(-h, h), 1e-15));
  EXPECT_TRUE(cone.force_edge_minus().isApprox(Eigen::Vector2d(h, h), 1e-15));
  EXPECT_TRUE(cone.edge_plus().isApprox(cone.force_edge_plus()));

  // straight in: sticks, force along n
  ConeProjection p = cone.Project(Eigen::Vector2d(0, 1));
  EXPECT_EQ(p.mode, ContactMode::kSticking);
  EXPECT_TRUE(p.v_C_O.isApprox(Eigen::Vector2d(0, 1)));
  EXPECT_TRUE(p.force_dir_C_O.isApprox(Eigen::Vector2d(0, 1)));

  // (−2, 1) lies beyond F₊ = (−1, 1)/√2: v_C = (−1, 1), slip (−1, 0) = +t
  p = cone.Project(Eigen::Vector2d(-2, 1));
  EXPECT_EQ(p.mode, ContactMode::kSlidingPositive);
  EXPECT_NEAR(p.v_C_O.x(), -1.0, 1e-15);
  EXPECT_NEAR(p.v_C_O.y(), 1.0, 1e-15);
  EXPECT_TRUE(p.force_dir_C_O.isApprox(cone.force_edge_plus()));

  // (3, 1) beyond F₋: v_C = (1, 1), slip (2, 0) = −2t
  p = cone.Project(Eigen::Vector2d(3, 1));
  EXPECT_EQ(p.mode, ContactMode::kSlidingNegative);
  EXPECT_NEAR(p.v_C_O.x(), 1.0, 1e-15);
  EXPECT_NEAR(p.v_C_O.y(), 1.0, 1e-15);

  // away from or along the face: no push
  EXPECT_EQ(cone.Classify(Eigen::Vector2d(0, -1)), ContactMode::kSeparating);
  EXPECT_EQ(cone.Classify(Eigen::Vector2d(1, 0)), ContactMode::kSeparating);
  EXPECT_EQ(cone.Classify(Eigen::Vector2d(0, 0)), ContactMode::kSeparating);
  EXPECT_TRUE(cone.Project(Eigen::Vector2d(0, -1)).v_C_O.isZero(0.0));
  EXPECT_TRUE(cone.Project(Eigen::Vector2d(0, -1)).force_dir_C_O.isZero(0.0));
}

// every classification satisfies its defining conditions, over random cones and finger velocities
TEST(MotionConeTest, RandomProjectionsSatisfyTheSlipRule) {
  std::mt19937_64 rng(0x5eed01);
  std::uniform_real_distribution<double> ang(-std::numbers::pi, std::numbers::pi), mu_dist(0.0, 3.0);
  std::uniform_real_distribution<double> speed(0.01, 1.0);
  int counts[4] = {0, 0, 0, 0};
  for (int i = 0; i < 4000; ++i) {
    const Eigen::Matrix2d B = RandomSpd(rng);
    const Eigen::Vector2d n = Rotate(Eigen::Vector2d(1, 0), ang(rng));
    const double mu = mu_dist(rng);
    const MotionCone cone(B, n, mu);
    const Eigen::Vector2d t = cone.tangent();
    const Eigen::Vector2d v_F = speed(rng) * Rotate(Eigen::Vector2d(1, 0), ang(rng));
    const ConeProjection p = cone.Project(v_F);
    ++counts[static_cast<int>(p.mode)];
    const double tol = 1e-12 * v_F.norm();
    switch (p.mode) {
      case ContactMode::kSeparating:
        EXPECT_LE(v_F.dot(n), 0.0);
        break;
      case ContactMode::kSticking: {
        EXPECT_GT(v_F.dot(n), 0.0);
        EXPECT_TRUE(cone.Contains(v_F));
        EXPECT_EQ(p.v_C_O, v_F);
        // the force is in the friction cone and maps onto the finger velocity
        const Eigen::Vector2d f = p.force_dir_C_O;
        EXPECT_NEAR(f.norm(), 1.0, 1e-12);
        EXPECT_GT(f.dot(n), 0.0);
        EXPECT_LE(std::abs(f.dot(t)), mu * f.dot(n) + 1e-12);
        EXPECT_NEAR(Cross(B * f, v_F), 0.0, tol);
        EXPECT_GT((B * f).dot(v_F), 0.0);
        break;
      }
      case ContactMode::kSlidingPositive:
      case ContactMode::kSlidingNegative: {
        const bool plus = p.mode == ContactMode::kSlidingPositive;
        const Eigen::Vector2d edge = plus ? cone.edge_plus() : cone.edge_minus();
        EXPECT_FALSE(cone.Contains(v_F));
        // v_C on the edge, pointing the same way, with the finger's normal component
        EXPECT_NEAR(Cross(edge, p.v_C_O), 0.0, tol);
        EXPECT_GT(edge.dot(p.v_C_O), 0.0);
        EXPECT_NEAR(p.v_C_O.dot(n), v_F.dot(n), tol);
        // the slip is tangential, with the sign the mode names
        const Eigen::Vector2d slip = v_F - p.v_C_O;
        EXPECT_NEAR(slip.dot(n), 0.0, tol);
        EXPECT_GT(plus ? slip.dot(t) : -slip.dot(t), 0.0);
        EXPECT_EQ(p.force_dir_C_O, plus ? cone.force_edge_plus() : cone.force_edge_minus());
        break;
      }
    }
  }
  // every mode is exercised
  for (int c : counts) EXPECT_GT(c, 200);
}

// μ = 0: the only force is along n, so every push moves the contact point along B n
TEST(MotionConeTest, FrictionlessContactMovesAlongBn) {
  std::mt19937_64 rng(0x5eed02);
  std::uniform_real_distribution<double> ang(-std::numbers::pi, std::numbers::pi);
  for (int i = 0; i < 500; ++i) {
    const Eigen::Matrix2d B = RandomSpd(rng);
    const Eigen::Vector2d n = Rotate(Eigen::Vector2d(1, 0), ang(rng));
    const Eigen::Vector2d v_F = Rotate(n, 0.99 * std::numbers::pi / 2 * std::sin(ang(rng)));
    const ConeProjection p = MotionCone(B, n, 0.0).Project(v_F);
    ASSERT_NE(p.mode, ContactMode::kSeparating);
    const Eigen::Vector2d Bn = B * n;
    if (p.mode == ContactMode::kSticking) {
      // only when v_F happens to be exactly along B n
      EXPECT_NEAR(Cross(Bn, v_F), 0.0, 1e-12);
    }
    EXPECT_NEAR(Cross(Bn, p.v_C_O) / (Bn.norm() * p.v_C_O.norm()), 0.0, 1e-12);
    EXPECT_NEAR(p.v_C_O.dot(n), v_F.dot(n), 1e-12);
    EXPECT_TRUE(p.force_dir_C_O.isApprox(n, 1e-15));
  }
}

// μ → ∞: every finger velocity that a compressive force can produce (n·B⁻¹v_F > 0) sticks; beyond that line the
// finger still slips, since sticking would need a pulling force
TEST(MotionConeTest, InfiniteFrictionSticksWheneverACompressiveForceCanFollow) {
  std::mt19937_64 rng(0x5eed03);
  std::uniform_real_distribution<double> ang(-std::numbers::pi, std::numbers::pi);
  int sticks = 0, slips = 0;
  for (double mu : {1e9, std::numeric_limits<double>::infinity()}) {
    for (int i = 0; i < 1000; ++i) {
      const Eigen::Matrix2d B = RandomSpd(rng);
      const Eigen::Vector2d n = Rotate(Eigen::Vector2d(1, 0), ang(rng));
      const Eigen::Vector2d v_F = Rotate(Eigen::Vector2d(1, 0), ang(rng));
      const MotionCone cone(B, n, mu);
      const double compressive = n.dot(B.inverse() * v_F);
      const ContactMode mode = cone.Classify(v_F);
      if (v_F.dot(n) <= 0.0) {
        EXPECT_EQ(mode, ContactMode::kSeparating);
      } else if (compressive > 1e-9) {
        EXPECT_EQ(mode, ContactMode::kSticking);
        ++sticks;
      } else if (compressive < -1e-9) {
        EXPECT_TRUE(mode == ContactMode::kSlidingPositive || mode == ContactMode::kSlidingNegative);
        ++slips;
      }
    }
  }
  EXPECT_GT(sticks, 500);
  EXPECT_GT(slips, 20);
}

// crossing an edge changes v_C continuously: the stick and slip rules agree on the edge
TEST(MotionConeTest, ProjectionIsContinuousAcrossTheEdges) {
  std::mt19937_64 rng(0x5eed04);
  std::uniform_real_distribution<double> ang(-std::numbers::pi, std::numbers::pi), mu_dist(0.1, 1.0);
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector2d n = Rotate(Eigen::Vector2d(1, 0), ang(rng));
    const MotionCone cone(RandomSpd(rng), n, mu_dist(rng));
    for (const Eigen::Vector2d& edge : {cone.edge_plus(), cone.edge_minus()}) {
      if (edge.dot(n) <= 0.0) continue;
      const Eigen::Vector2d e = edge.normalized();
      const ConeProjection in = cone.Project(Rotate(e, edge == cone.edge_plus() ? -1e-9 : 1e-9));
      const ConeProjection out = cone.Project(Rotate(e, edge == cone.edge_plus() ? 1e-9 : -1e-9));
      EXPECT_EQ(in.mode, ContactMode::kSticking);
      EXPECT_NE(out.mode, ContactMode::kSticking);
      EXPECT_LT((in.v_C_O - out.v_C_O).norm(), 1e-7);
      EXPECT_LT((in.force_dir_C_O - out.force_dir_C_O).norm(), 1e-6);
    }
  }
}

}  // namespace
}  // namespace oms::mechanics
