// Faults in a push whose checks take several pushes: in the main suite, not in the sanitizer pass (faults_test.cc
// has the rest).
#include <cstdio>
#include <numbers>
#include <utility>

#include <gtest/gtest.h>

#include "oms/models/object_catalog.h"
#include "oms/sim/controlled_push.h"
#include "oms/sim/faults.h"

namespace oms::sim {
namespace {

// a finger shoved off the face (here 6 cm, for 0.4 s): the task re-places it for the pose the object is in, as after a
// poke, instead of coming straight back to wherever the shove left it — maybe near a corner, where the rest of the
// push failed. Two pushes that fail coming straight back (6.0 mm and 7.0 mm off, believed parameters ±20 % off);
// `oms bench faults --faults finger_pushed --trials 34 --seed 1`: 78 of 92 ridden through that way, 89 of 92 now.
TEST(FaultsInAPush, AFingerShovedOffTheFaceIsReplacedAndTheGoalReached) {
  for (const auto& [object, t] : {std::pair{"ice-tea", 3.0}, std::pair{"coffee", 1.5}}) {
    SCOPED_TRACE(object);
    ControlledPushRequest q;
    q.start = geometry::Pose2(0.96, -0.28, 0.0);  // the main job's start, a goal turned by 30°
    q.world = TruthKind::kExact;
    q.seed = 3;
    q.truth = *models::FindCatalogObject(object);
    q.believed = PerturbParams(q.truth, 0.2, 7);
    q.goal = geometry::Pose2(0.7, -0.12, 30.0 * std::numbers::pi / 180.0);
    Fault f;
    f.kind = Fault::Kind::kFingerPushed;
    f.t_s = t;
    f.pushed_s = 0.4;
    q.faults = {f};
    const ControlledPushResult r = RunControlledPush(q);
    EXPECT_EQ(r.faults_applied, 1);
    EXPECT_TRUE(r.reached) << r.end_reason << " " << 1e3 * r.final_error_m << " mm";
    q.task.replace_after_loss_gap_m = 1e9;  // the old reaction: straight back to the face
    const ControlledPushResult old = RunControlledPush(q);
    std::printf("%s shoved at %.1f s: %.1f mm, %.2f deg (coming straight back: %.1f mm, %.2f deg)\n", object, t,
                1e3 * r.final_error_m, r.final_error_rad * 180 / std::numbers::pi, 1e3 * old.final_error_m,
                old.final_error_rad * 180 / std::numbers::pi);
    EXPECT_LT(r.final_error_m, old.final_error_m);
  }
}

}  // namespace
}  // namespace oms::sim
