#include "oms/sim/table_friction.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_util.h"

namespace oms::sim {
namespace {

using geometry::Polygon;
using mechanics::FrictionCoefficients;
using ::testing::HasSubstr;

using oms::testing::ThrownMessage;

TEST(TableFrictionTest, UniformTableGivesTheDefaultEverywhere) {
  const TableFriction table({0.3, 0.25});
  EXPECT_TRUE(table.is_uniform());
  for (const Eigen::Vector2d& p : {Eigen::Vector2d(0, 0), Eigen::Vector2d(-5, 3), Eigen::Vector2d(1e3, -1e3)}) {
    const FrictionCoefficients mu = table.At(p);
    EXPECT_EQ(mu.mu_static, 0.3);
    EXPECT_EQ(mu.mu_kinetic, 0.25);
  }
}

TEST(TableFrictionTest, PatchAppliesInsideItsPolygonOnly) {
  // a 0.2 m square centred at (0.5, 0) with μ = 0.6/0.5
  const TableFriction table({0.3, 0.25}, {{Polygon::Rectangle(0.2, 0.2, {0.5, 0.0}), {0.6, 0.5}}});
  EXPECT_FALSE(table.is_uniform());
  EXPECT_EQ(table.At({0.5, 0.0}).mu_kinetic, 0.5);
  EXPECT_EQ(table.At({0.59, 0.09}).mu_static, 0.6);
  EXPECT_EQ(table.At({0.61, 0.0}).mu_kinetic, 0.25);
  EXPECT_EQ(table.At({0.0, 0.0}).mu_static, 0.3);
  // the boundary belongs to the patch
  EXPECT_EQ(table.At({0.6, 0.0}).mu_kinetic, 0.5);
  EXPECT_EQ(table.At({0.4, 0.1}).mu_kinetic, 0.5);
}

TEST(TableFrictionTest, LaterPatchesWinWhereTheyOverlap) {
  // two overlapping squares: [0, 2]² then [1, 3]²
  const TableFriction table({0.3, 0.2}, {{Polygon::Rectangle(2.0, 2.0, {1.0, 1.0}), {0.5, 0.4}},
                                         {Polygon::Rectangle(2.0, 2.0, {2.0, 2.0}), {0.8, 0.7}}});
  EXPECT_EQ(table.At({0.5, 0.5}).mu_kinetic, 0.4);   // first only
  EXPECT_EQ(table.At({1.5, 1.5}).mu_kinetic, 0.7);   // both: the later wins
  EXPECT_EQ(table.At({2.5, 2.5}).mu_kinetic, 0.7);   // second only
  EXPECT_EQ(table.At({2.5, 0.5}).mu_kinetic, 0.2);   // neither
  EXPECT_EQ(table.At({1.5, 1.5}).mu_static, 0.8);
}

TEST(TableFrictionTest, NonConvexPatch) {
  // an L-shaped patch: the notch at (1.5, 1.5) is outside
  const TableFriction table({0.3, 0.2}, {{Polygon({{0, 0}, {2, 0}, {2, 1}, {1, 1}, {1, 2}, {0, 2}}), {0.9, 0.8}}});
  EXPECT_EQ(table.At({0.5, 1.5}).mu_kinetic, 0.8);
  EXPECT_EQ(table.At({1.5, 0.5}).mu_kinetic, 0.8);
  EXPECT_EQ(table.At({1.5, 1.5}).mu_kinetic, 0.2);
}

TEST(TableFrictionTest, InvalidCoefficientsThrowWithValues) {
  EXPECT_THAT(ThrownMessage([] { TableFriction({0.2, 0.3}); }),
              HasSubstr("default_mu: mu_kinetic must be <= mu_static, got mu_static=0.2, mu_kinetic=0.3"));
  EXPECT_THAT(ThrownMessage([] { TableFriction({0.2, 0.0}); }),
              HasSubstr("default_mu: mu_kinetic must be > 0 on the table, got mu_static=0.2, mu_kinetic=0"));
  EXPECT_THAT(ThrownMessage([] {
                TableFriction({0.3, 0.2}, {{Polygon::Rectangle(1, 1), {0.5, 0.4}},
                                           {Polygon::Rectangle(1, 1), {0.5, -0.1}}});
              }),
              HasSubstr("patches[1]: mu_kinetic must be >= 0, got mu_static=0.5, mu_kinetic=-0.1"));
  EXPECT_THAT(ThrownMessage([] { TableFriction({std::nan(""), 0.2}); }), HasSubstr("must be finite"));
}

TEST(TableFrictionTest, NonFinitePointThrows) {
  const TableFriction table({0.3, 0.2});
  EXPECT_THAT(ThrownMessage([&] { table.At({std::numeric_limits<double>::infinity(), 0.0}); }),
              HasSubstr("p_W must be finite, got (inf, 0)"));
}

}  // namespace
}  // namespace oms::sim
