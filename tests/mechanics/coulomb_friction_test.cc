#include "oms/mechanics/coulomb_friction.h"

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace oms::mechanics {
namespace {

using ::testing::HasSubstr;

std::string ValidateMessage(FrictionCoefficients mu, std::string_view what) {
  try {
    ValidateFriction(mu, what);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no throw";
}

TEST(CoulombFriction, ValidateFriction) {
  EXPECT_NO_THROW(ValidateFriction({0.5, 0.4}, "mu_table"));
  EXPECT_NO_THROW(ValidateFriction({0.0, 0.0}, "mu_table"));
  EXPECT_NO_THROW(ValidateFriction({0.3, 0.3}, "mu_table"));
  const std::string order = ValidateMessage({0.3, 0.5}, "mu_table");
  EXPECT_THAT(order, HasSubstr("mu_table"));
  EXPECT_THAT(order, HasSubstr("mu_kinetic must be <= mu_static"));
  EXPECT_THAT(order, HasSubstr("mu_static=0.3"));
  EXPECT_THAT(order, HasSubstr("mu_kinetic=0.5"));
  EXPECT_THAT(ValidateMessage({0.3, -0.1}, "mu_finger"), HasSubstr("mu_finger: mu_kinetic must be >= 0"));
  EXPECT_THAT(ValidateMessage({NAN, 0.1}, "mu_finger"), HasSubstr("finite"));
  EXPECT_THAT(ValidateMessage({INFINITY, 0.1}, "mu_x"), HasSubstr("mu_x"));
  try {
    CoulombFriction bad({0.2, 0.4});
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("mu_kinetic must be <= mu_static"));
  }
}

TEST(CoulombFriction, MaxForce) {
  const CoulombFriction c({0.5, 0.3});
  EXPECT_DOUBLE_EQ(c.MaxForce(10.0, false), 5.0);  // static circle (fig. 4.4, larger)
  EXPECT_DOUBLE_EQ(c.MaxForce(10.0, true), 3.0);   // kinetic circle (smaller)
  EXPECT_DOUBLE_EQ(c.MaxForce(0.0, false), 0.0);
  try {
    (void)c.MaxForce(-1.0, false);
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("normal force must be finite and >= 0 N, got -1"));
  }
}

TEST(CoulombFriction, RestingSticksInsideStaticDisc) {
  const CoulombFriction c({0.5, 0.3});
  const FrictionForce f = c.CalcRestingFriction(Eigen::Vector2d(3.0, 4.0), 12.0);  // |f_t| = 5 < 6
  EXPECT_FALSE(f.sliding);
  EXPECT_DOUBLE_EQ(f.force.x(), -3.0);
  EXPECT_DOUBLE_EQ(f.force.y(), -4.0);
  // exactly on the static circle it still sticks (eq. 4.1 with equality)
  const FrictionForce edge = c.CalcRestingFriction(Eigen::Vector2d(3.0, 4.0), 10.0);
  EXPECT_FALSE(edge.sliding);
  EXPECT_DOUBLE_EQ(edge.force.x(), -3.0);
  // no load, no friction
  const FrictionForce zero = c.CalcRestingFriction(Eigen::Vector2d::Zero(), 10.0);
  EXPECT_FALSE(zero.sliding);
  EXPECT_EQ(zero.force, Eigen::Vector2d::Zero());
}

TEST(CoulombFriction, RestingBreaksLooseToKineticCircle) {
  const CoulombFriction c({0.5, 0.3});
  const FrictionForce f = c.CalcRestingFriction(Eigen::Vector2d(3.0, 4.0), 8.0);  // |f_t| = 5 > 4
  EXPECT_TRUE(f.sliding);
  // −μ_k N f̂ = −0.3·8·(0.6, 0.8)
  EXPECT_NEAR(f.force.x(), -1.44, 1e-15);
  EXPECT_NEAR(f.force.y(), -1.92, 1e-15);
  // zero normal force: any load slides and friction vanishes
  const FrictionForce lifted = c.CalcRestingFriction(Eigen::Vector2d(1.0, 0.0), 0.0);
  EXPECT_TRUE(lifted.sliding);
  EXPECT_EQ(lifted.force, Eigen::Vector2d::Zero());
}

TEST(CoulombFriction, RandomInvariants) {
  // friction never exceeds the active circle and always opposes the load / velocity
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(-10.0, 10.0), un(0.0, 20.0), umu(0.0, 1.0);
  for (int i = 0; i < 2000; ++i) {
    const double ms = umu(rng), mk = ms * umu(rng);
    const CoulombFriction c({ms, mk});
    const Eigen::Vector2d f_t(u(rng), u(rng));
    const double N = un(rng);
    const FrictionForce r = c.CalcRestingFriction(f_t, N);
    EXPECT_EQ(r.sliding, f_t.norm() > ms * N);
    EXPECT_LE(r.force.norm(), c.MaxForce(N, r.sliding) * (1.0 + 1e-12) + (r.sliding ? 0.0 : 1e-12));
    EXPECT_NEAR(r.force.x() * f_t.y() - r.force.y() * f_t.x(), 0.0, 1e-9);  // parallel
    EXPECT_LE(r.force.dot(f_t), 0.0);                                      // opposing
    const Eigen::Vector2d v(u(rng), u(rng));
    const FrictionForce s = c.CalcSlidingFriction(v, N);
    EXPECT_TRUE(s.sliding);
    EXPECT_NEAR(s.force.norm(), mk * N, 1e-12);
    EXPECT_NEAR((s.force + mk * N * v.normalized()).norm(), 0.0, 1e-12);
  }
}

TEST(CoulombFriction, SlidingIndependentOfSpeed) {
  const CoulombFriction c({0.6, 0.4});
  const FrictionForce slow = c.CalcSlidingFriction(Eigen::Vector2d(1e-6, 0.0), 5.0);
  const FrictionForce fast = c.CalcSlidingFriction(Eigen::Vector2d(100.0, 0.0), 5.0);
  EXPECT_DOUBLE_EQ(slow.force.x(), -2.0);
  EXPECT_DOUBLE_EQ(fast.force.x(), -2.0);
  try {
    (void)c.CalcSlidingFriction(Eigen::Vector2d::Zero(), 5.0);
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("sliding velocity must be finite and non-zero"));
  }
  try {
    (void)c.CalcRestingFriction(Eigen::Vector2d(NAN, 0.0), 5.0);
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("tangential force must be finite"));
  }
}

}  // namespace
}  // namespace oms::mechanics
