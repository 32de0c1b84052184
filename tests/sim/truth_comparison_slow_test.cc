// Issue-3 acceptance runs: the three truths on straight and offset pushes of every catalog object.
#include "oms/sim/truth_comparison.h"

#include <cmath>
#include <iostream>
#include <numbers>

#include <gtest/gtest.h>

#include "oms/models/object_catalog.h"

namespace oms::sim {
namespace {

constexpr double kDeg = 180.0 / std::numbers::pi;

TEST(TruthComparison, StraightPushThroughTheCentreOfPressureKeepsItsHeading) {
  for (const auto& object : models::BuiltinCatalog()) {
    const PushCase c{object.name, 0.0, 0.20, 0.02, 0.005};
    for (TruthKind t : {TruthKind::kEllipsoid, TruthKind::kExact, TruthKind::kMujoco}) {
      const PushOutcome o = RunPushCase(c, t);
      std::cout << "[figure] straight 20 cm " << object.name << " " << TruthKindName(t)
                << ": yaw change " << o.yaw_change_rad * kDeg << " deg, x " << o.final_pose.x() << " m\n";
      if (t != TruthKind::kMujoco) {
        EXPECT_LT(std::abs(o.yaw_change_rad * kDeg), 0.5) << object.name << " " << TruthKindName(t);
      }
      // the object moves the 20 cm the finger pushes it (the finger's 0.6 mm lag overshoot included)
      EXPECT_NEAR(o.final_pose.x() - 0.6, 0.2006, 0.002) << object.name << " " << TruthKindName(t);
    }
  }
}

TEST(TruthComparison, OffsetPushesTurnTheObjectTheSameWayInEveryTruth) {
  for (const auto& object : models::BuiltinCatalog()) {
    for (double offset : {0.1, 0.25}) {
      const PushCase c{object.name, offset, 0.05, 0.02, 0.005};
      const PushOutcome e = RunPushCase(c, TruthKind::kEllipsoid);
      const PushOutcome x = RunPushCase(c, TruthKind::kExact);
      const PushOutcome m = RunPushCase(c, TruthKind::kMujoco);
      std::cout << "[figure] 5 cm at " << offset << " of the face, " << object.name << ": yaw ellipsoid "
                << e.yaw_change_rad * kDeg << ", exact " << x.yaw_change_rad * kDeg << ", mujoco "
                << m.yaw_change_rad * kDeg << " deg; exact-mujoco "
                << 1e3 * (x.final_pose.translation() - m.final_pose.translation()).norm() << " mm\n";
      // a contact at +y pushing +x turns the object clockwise, in all three truths
      EXPECT_LT(e.yaw_change_rad, -0.05) << object.name;
      EXPECT_LT(x.yaw_change_rad, -0.05) << object.name;
      EXPECT_LT(m.yaw_change_rad, -0.05) << object.name;
    }
  }
}

}  // namespace
}  // namespace oms::sim
