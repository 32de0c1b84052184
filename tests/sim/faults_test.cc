#include "oms/sim/faults.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <utility>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "oms/models/object_catalog.h"
#include "oms/sim/controlled_push.h"

namespace oms::sim {
namespace {

using ::testing::HasSubstr;

Fault Make(Fault::Kind kind, double t_s) {
  Fault f;
  f.kind = kind;
  f.t_s = t_s;
  return f;
}

// a stream of readings: a camera frame every 10 steps, a force and a finger reading every step
Readings At(int step) {
  Readings r;
  const double t = 0.01 * step;
  r.force = ForceReading{t, static_cast<std::uint64_t>(step), Eigen::Vector3d(0.1 * step, 0.0, 0.0)};
  r.finger = FingerReading{t, static_cast<std::uint64_t>(step), Eigen::Vector3d(0.001 * step, 0.0, 0.02),
                           Eigen::Vector3d(0.1, 0.0, 0.0)};
  if (step % 10 == 0) {
    r.camera = CameraReading{t - 0.05, t, static_cast<std::uint64_t>(step / 10), geometry::Pose2(0.8, -0.2, 0.1)};
  }
  return r;
}

TEST(FaultInjector, NothingHappensBeforeThePushStarts) {
  FaultInjector inj({Make(Fault::Kind::kCameraNan, 0.0), Make(Fault::Kind::kFingerStall, 0.0)}, 1);
  Readings r = At(10);
  inj.ApplyToReadings(0.1, r);
  EXPECT_TRUE(r.camera->X_WO.vector().allFinite());
  EXPECT_EQ(inj.ApplyToCommand(0.1, Eigen::Vector3d(0.01, 0, 0)), Eigen::Vector3d(0.01, 0, 0));
  EXPECT_EQ(inj.faults_applied(), 0);
  EXPECT_FALSE(inj.push_started());
}

TEST(FaultInjector, EachKindChangesWhatItSaysAndNothingElse) {
  // a dropout of 3 frames from 1 s after the push started at 0.5 s: frames at 1.5, 1.6, 1.7 s are lost, 1.8 s is not
  {
    Fault f = Make(Fault::Kind::kCameraDropout, 1.0);
    f.frames = 3;
    FaultInjector inj({f}, 1);
    inj.StartPush(0.5);
    int lost = 0;
    for (int step = 140; step <= 180; ++step) {
      Readings r = At(step);
      const bool had = r.camera.has_value();
      inj.ApplyToReadings(0.01 * step, r);
      if (had && !r.camera) {
        ++lost;
        EXPECT_GE(step, 150);
        EXPECT_LE(step, 170);
      }
      EXPECT_TRUE(r.force.has_value());
    }
    EXPECT_EQ(lost, 3);
  }
  // an outlier: the first frame 5 cm and 10° off, the next one untouched
  {
    FaultInjector inj({Make(Fault::Kind::kCameraOutlier, 0.0)}, 1);
    inj.StartPush(0.0);
    Readings a = At(10), b = At(20);
    inj.ApplyToReadings(0.1, a);
    inj.ApplyToReadings(0.2, b);
    EXPECT_NEAR((a.camera->X_WO.translation() - Eigen::Vector2d(0.8, -0.2)).norm(), 0.05, 1e-12);
    EXPECT_NEAR(std::abs(a.camera->X_WO.theta() - 0.1), 10.0 * std::numbers::pi / 180.0, 1e-12);
    EXPECT_EQ(b.camera->X_WO.vector(), geometry::Pose2(0.8, -0.2, 0.1).vector());
  }
  // a frozen camera repeats the last frame it delivered: its stamp and sequence stop, its arrival does not
  {
    Fault f = Make(Fault::Kind::kCameraFrozen, 0.15);
    f.duration_s = 0.2;
    FaultInjector inj({f}, 1);
    inj.StartPush(0.0);
    Readings r10 = At(10), r20 = At(20), r30 = At(30), r40 = At(40);
    inj.ApplyToReadings(0.1, r10);
    inj.ApplyToReadings(0.2, r20);
    inj.ApplyToReadings(0.3, r30);
    inj.ApplyToReadings(0.4, r40);
    EXPECT_EQ(r20.camera->stamp_s, r10.camera->stamp_s);
    EXPECT_EQ(r30.camera->sequence, r10.camera->sequence);
    EXPECT_DOUBLE_EQ(r30.camera->arrival_s, 0.3);
    EXPECT_EQ(r40.camera->sequence, 4u);  // after the fault: live again
  }
  // the force: frozen (value and sequence), stuck (one value, sequences advance), offset, NaN once
  {
    Fault frozen = Make(Fault::Kind::kForceFrozen, 0.1), stuck = Make(Fault::Kind::kForceStuck, 0.1);
    frozen.duration_s = stuck.duration_s = 0.05;
    FaultInjector a({frozen}, 1), b({stuck}, 1);
    a.StartPush(0.0);
    b.StartPush(0.0);
    for (int step = 9; step <= 13; ++step) {
      Readings ra = At(step), rb = At(step);
      a.ApplyToReadings(0.01 * step, ra);
      b.ApplyToReadings(0.01 * step, rb);
      if (step >= 10 && step <= 13) {
        EXPECT_EQ(ra.force->sequence, 9u) << step;
        EXPECT_DOUBLE_EQ(ra.force->f_W.x(), 0.9);
        EXPECT_EQ(rb.force->sequence, static_cast<std::uint64_t>(step));
        EXPECT_DOUBLE_EQ(rb.force->f_W.x(), 0.9);
      }
    }
    Fault offset = Make(Fault::Kind::kForceOffset, 0.0);
    offset.offset_N = 0.5;
    FaultInjector c({offset, Make(Fault::Kind::kForceNan, 0.05)}, 1);
    c.StartPush(0.0);
    Readings r1 = At(1), r6 = At(6), r7 = At(7);
    c.ApplyToReadings(0.01, r1);
    c.ApplyToReadings(0.06, r6);
    c.ApplyToReadings(0.07, r7);
    EXPECT_DOUBLE_EQ(r1.force->f_W.x(), 0.1 + 0.5);
    EXPECT_TRUE(std::isnan(r6.force->f_W.x()));
    EXPECT_DOUBLE_EQ(r7.force->f_W.x(), 0.7 + 0.5);
    EXPECT_EQ(c.faults_applied(), 2);
  }
  // a stalled finger gets no velocity for the fault's duration
  {
    Fault f = Make(Fault::Kind::kFingerStall, 1.0);
    f.duration_s = 0.5;
    FaultInjector inj({f}, 1);
    inj.StartPush(0.0);
    const Eigen::Vector3d v(0.01, 0.0, 0.0);
    EXPECT_EQ(inj.ApplyToCommand(0.9, v), v);
    EXPECT_EQ(inj.ApplyToCommand(1.2, v), Eigen::Vector3d::Zero());
    EXPECT_EQ(inj.ApplyToCommand(1.5, v), v);
  }
  // a camera clock that jumps ahead: every stamp from the fault on, nothing before
  {
    Fault f = Make(Fault::Kind::kCameraClockJump, 0.15);
    f.jump_s = 5.0;
    FaultInjector inj({f}, 1);
    inj.StartPush(0.0);
    Readings r10 = At(10), r20 = At(20), r30 = At(30);
    inj.ApplyToReadings(0.1, r10);
    inj.ApplyToReadings(0.2, r20);
    inj.ApplyToReadings(0.3, r30);
    EXPECT_DOUBLE_EQ(r10.camera->stamp_s, 0.05);
    EXPECT_DOUBLE_EQ(r20.camera->stamp_s, 0.15 + 5.0);
    EXPECT_DOUBLE_EQ(r30.camera->stamp_s, 0.25 + 5.0);
    EXPECT_EQ(r30.camera->sequence, 3u);
  }
  // a frozen finger sensor repeats its last reading, value and sequence, for the fault's duration
  {
    Fault f = Make(Fault::Kind::kFingerFrozen, 0.1);
    f.duration_s = 0.055;
    FaultInjector inj({f}, 1);
    inj.StartPush(0.0);
    for (int step = 9; step <= 16; ++step) {
      Readings r = At(step);
      inj.ApplyToReadings(0.01 * step, r);
      const int expected = step >= 10 && step <= 15 ? 9 : step;
      EXPECT_EQ(r.finger->sequence, static_cast<std::uint64_t>(expected)) << step;
      EXPECT_DOUBLE_EQ(r.finger->p_WF.x(), 0.001 * expected) << step;
    }
  }
  // a shoved finger: for pushed_s it goes at pushed_speed_mps against the way it was commanded, then obeys again
  {
    Fault f = Make(Fault::Kind::kFingerPushed, 1.0);
    f.pushed_s = 0.2;
    f.pushed_speed_mps = 0.15;
    FaultInjector inj({f}, 1);
    inj.StartPush(0.0);
    const Eigen::Vector3d v(0.0, 0.02, 0.0);
    EXPECT_EQ(inj.ApplyToCommand(0.99, v), v);
    EXPECT_TRUE(inj.ApplyToCommand(1.0, v).isApprox(Eigen::Vector3d(0.0, -0.15, 0.0)));
    EXPECT_TRUE(inj.ApplyToCommand(1.19, Eigen::Vector3d(0.05, 0.0, 0.0)).isApprox(Eigen::Vector3d(0.0, -0.15, 0.0)));
    EXPECT_EQ(inj.ApplyToCommand(1.2, v), v);
    EXPECT_EQ(inj.faults_applied(), 1);
  }
}

// a uniform factor on the table's friction scales the limit surface: in a quasi-static truth the object moves as
// before and the finger's force is that factor times as large (docs/faults.md, object_stuck)
TEST(ScaleTableFriction, TriplesTheFingersForceAndLeavesTheMotionInAQuasiStaticTruth) {
  for (const TruthKind truth : {TruthKind::kEllipsoid, TruthKind::kExact}) {
    Scenario s;
    s.object = *models::FindCatalogObject("ice-tea");
    s.truth = truth;
    s.initial_pose = geometry::Pose2(0.6, 0.0, 0.0);
    s.duration_s = 3.0;
    s.finger_height_m = 0.03;
    // 5 mm behind the −x face, 2 cm off the centre line: the box turns as it goes
    s.finger_start_W = Eigen::Vector2d(0.6 - 0.5 * s.object.dimensions_m.x() - 0.015, 0.02);
    World plain(s), stuck(s);
    stuck.ScaleTableFriction(3.0);
    double f_plain = 0.0, f_stuck = 0.0;
    for (int k = 0; k < 2000; ++k) {
      plain.Step(Eigen::Vector3d(0.02, 0.0, 0.0));
      stuck.Step(Eigen::Vector3d(0.02, 0.0, 0.0));
      f_plain = std::max(f_plain, plain.truth().f_W.head<2>().norm());
      f_stuck = std::max(f_stuck, stuck.truth().f_W.head<2>().norm());
    }
    SCOPED_TRACE(stuck.truth_name());
    EXPECT_GT(plain.truth().X_WO.x(), 0.62);  // it was pushed
    EXPECT_NEAR(plain.truth().X_WO.theta(), stuck.truth().X_WO.theta(), 1e-9);
    EXPECT_LT((plain.truth().X_WO.translation() - stuck.truth().X_WO.translation()).norm(), 1e-9);
    EXPECT_NEAR(f_stuck, 3.0 * f_plain, 1e-9 * f_plain);
    EXPECT_THROW(stuck.ScaleTableFriction(0.0), std::invalid_argument);
  }
}

TEST(FaultInjector, BadFaultsAreRefusedNamingTheField) {
  Fault f = Make(Fault::Kind::kCameraDropout, -1.0);
  EXPECT_THAT([&] { FaultInjector inj({f}, 1); },
              ::testing::ThrowsMessage<std::invalid_argument>(HasSubstr("fault camera_dropout: t_s")));
  f = Make(Fault::Kind::kFingerStall, 1.0);
  f.duration_s = std::nan("");
  EXPECT_THROW(FaultInjector({f}, 1), std::invalid_argument);
  EXPECT_EQ(ParseFaultKind("force_stuck"), Fault::Kind::kForceStuck);
  EXPECT_FALSE(ParseFaultKind("gremlins"));
  for (const auto k : AllFaultKinds()) EXPECT_EQ(ParseFaultKind(FaultKindName(k)), k);
}

// the documented reactions on a real push (docs/faults.md): an ice-tea box from the main job's start, faults 2 s into
// the push. Ridden through: a 10-frame dropout, an outlier, NaN frames and readings. Stopped safely: a frozen camera
// (watchdog, 1 s) and a force sensor whose value freezes while its stamps advance.
ControlledPushRequest MainJob() {
  ControlledPushRequest q;
  q.truth = *models::FindCatalogObject("ice-tea");
  q.believed = q.truth;
  q.start = geometry::Pose2(0.96, -0.28, 0.0);
  q.goal = geometry::Pose2(0.7, -0.12, 0.0);
  q.world = TruthKind::kExact;
  q.seed = 3;
  return q;
}

TEST(FaultsInAPush, DropoutsOutliersAndNanAreRiddenThrough) {
  const ControlledPushResult clean = RunControlledPush(MainJob());
  ASSERT_TRUE(clean.reached);
  EXPECT_EQ(clean.readings_rejected, 0);
  Fault dropout = Make(Fault::Kind::kCameraDropout, 2.0);
  dropout.frames = 10;
  for (const Fault& f : {dropout, Make(Fault::Kind::kCameraOutlier, 2.0), Make(Fault::Kind::kCameraNan, 2.0),
                         Make(Fault::Kind::kForceNan, 2.0)}) {
    SCOPED_TRACE(FaultKindName(f.kind));
    ControlledPushRequest q = MainJob();
    q.faults = {f};
    const ControlledPushResult r = RunControlledPush(q);
    EXPECT_EQ(r.faults_applied, 1);
    EXPECT_TRUE(r.reached) << r.end_reason << " " << 1e3 * r.final_error_m << " mm";
    EXPECT_FALSE(r.nonfinite_command);
    EXPECT_LE(r.max_contact_force_N, r.force_limit_N);
    if (f.kind == Fault::Kind::kCameraNan || f.kind == Fault::Kind::kForceNan) {
      EXPECT_EQ(r.readings_rejected, 1);  // rejected at the boundary, counted
    }
  }
}

TEST(FaultsInAPush, AFrozenCameraOrForceSensorStopsThePushSafely) {
  Fault camera = Make(Fault::Kind::kCameraFrozen, 2.0);
  camera.duration_s = 3.0;
  Fault force = Make(Fault::Kind::kForceStuck, 2.0);
  force.duration_s = 3.0;
  for (const auto& [f, reason] : {std::pair{camera, "camera_stale"}, std::pair{force, "force_stale"}}) {
    SCOPED_TRACE(FaultKindName(f.kind));
    ControlledPushRequest q = MainJob();
    q.faults = {f};
    const ControlledPushResult r = RunControlledPush(q);
    EXPECT_FALSE(r.reached);
    EXPECT_EQ(r.end_reason, reason);
    EXPECT_GT(r.readings_rejected, 10);
    EXPECT_EQ(r.force_over_limit_s, 0.0);
    // it stopped within the watchdog's time of the fault (the push began about 2.5 s in) and retreated: the
    // object did not move on
    EXPECT_LT(r.push_time_s, 2.0 + 1.5);
  }
}

// a camera clock that jumps (ahead: frames from the future; back: frames older than the last one) and a frozen finger
// sensor stop the push by their watchdogs; the frozen finger stops where it is, without the retreat, which would be a
// move blind to where the finger is
TEST(FaultsInAPush, AJumpingCameraClockOrAFrozenFingerStopsThePushSafely) {
  Fault ahead = Make(Fault::Kind::kCameraClockJump, 2.0), back = ahead;
  ahead.jump_s = 5.0;
  back.jump_s = -5.0;
  Fault finger = Make(Fault::Kind::kFingerFrozen, 2.0);
  finger.duration_s = 3.0;
  for (const auto& [f, reason] :
       {std::pair{ahead, "camera_stale"}, std::pair{back, "camera_stale"}, std::pair{finger, "finger_stale"}}) {
    SCOPED_TRACE(std::string(FaultKindName(f.kind)) + " " + std::to_string(f.jump_s));
    ControlledPushRequest q = MainJob();
    q.faults = {f};
    const ControlledPushResult r = RunControlledPush(q);
    EXPECT_FALSE(r.reached);
    EXPECT_EQ(r.end_reason, reason);
    EXPECT_GT(r.readings_rejected, 10);
    EXPECT_EQ(r.force_over_limit_s, 0.0);
    EXPECT_LT(r.push_time_s, 2.0 + 1.5);
  }
}

// a shoved finger loses the contact and comes back to it (ridden through); a stuck object (friction ×3) needs more
// force than the limit and the push stops there; an object taken away leaves no camera frame and the push stops
TEST(FaultsInAPush, AShovedFingerIsRiddenThroughAStuckOrTakenObjectStopsThePush) {
  {
    ControlledPushRequest q = MainJob();
    q.faults = {Make(Fault::Kind::kFingerPushed, 2.0)};
    const ControlledPushResult r = RunControlledPush(q);
    EXPECT_EQ(r.faults_applied, 1);
    EXPECT_TRUE(r.reached) << r.end_reason << " " << 1e3 * r.final_error_m << " mm";
  }
  {
    Fault f = Make(Fault::Kind::kObjectStuck, 2.0);
    f.duration_s = 2.0;
    ControlledPushRequest q = MainJob();
    q.faults = {f};
    const ControlledPushResult r = RunControlledPush(q);
    EXPECT_EQ(r.end_reason, "force_limit");
    EXPECT_GT(r.max_contact_force_N, r.force_limit_N);
    EXPECT_LE(r.force_over_limit_s, 0.02);
  }
  {
    ControlledPushRequest q = MainJob();
    q.faults = {Make(Fault::Kind::kObjectTaken, 2.0)};
    const ControlledPushResult r = RunControlledPush(q);
    EXPECT_EQ(r.end_reason, "camera_stale");
    EXPECT_GT(r.final_pose.y(), 4.0);  // it is gone
    EXPECT_EQ(r.force_over_limit_s, 0.0);
  }
}

// a limit below what the push needs (ice tea slides at about 1.2 N): the planner's own-model runs hit it too, so
// the goal is declined; pushed anyway, the task stops at the limit and retreats, and the truth's force stays above
// it no longer than the reaction the fault suite allows (20 ms)
TEST(FaultsInAPush, TheForceLimitStopsAPushThatNeedsMore) {
  ControlledPushRequest q = MainJob();
  q.max_force_N = 0.6;
  q.run_declined = true;
  const ControlledPushResult r = RunControlledPush(q);
  EXPECT_TRUE(r.declined);
  EXPECT_EQ(r.end_reason, "force_limit");
  EXPECT_FALSE(r.reached);
  EXPECT_DOUBLE_EQ(r.force_limit_N, 0.6);
  EXPECT_GT(r.max_contact_force_N, 0.6);
  EXPECT_LE(r.force_over_limit_s, 0.02);
  // without the fault or the low limit, the same push stays under the default limit all along
  const ControlledPushResult clean = RunControlledPush(MainJob());
  EXPECT_EQ(clean.force_over_limit_s, 0.0);
  EXPECT_LT(clean.max_contact_force_N, clean.force_limit_N);
}

// the main job backwards, away from the robot, with the workspace ending at x = 0.9 m: at the goal the finger would
// be at x ≈ 0.905 m. The planner's own-model runs stop at the limit too, so the goal is declined; pushed anyway, the
// finger stops before the edge. With the default workspace the finger never leaves it
TEST(FaultsInAPush, TheFingerStaysInItsWorkspace) {
  ControlledPushRequest q = MainJob();
  std::swap(q.start, q.goal);
  q.workspace_max_W_m.x() = 0.9;
  const ControlledPushResult declined = RunControlledPush(q);
  EXPECT_TRUE(declined.declined);
  EXPECT_THAT(declined.feasibility.reason, HasSubstr("workspace_limit"));
  q.run_declined = true;
  const ControlledPushResult forced = RunControlledPush(q);
  EXPECT_EQ(forced.end_reason, "workspace_limit");
  EXPECT_FALSE(forced.reached);
  EXPECT_EQ(forced.workspace_exceeded_m, 0.0);
  ControlledPushRequest free = MainJob();
  std::swap(free.start, free.goal);
  const ControlledPushResult r = RunControlledPush(free);
  EXPECT_EQ(r.workspace_exceeded_m, 0.0);
  EXPECT_NE(r.end_reason, "workspace_limit");
}

TEST(ForceLimit, TwiceTheSlidingForceWithTwoNewtonsAtLeast) {
  const auto tea = *models::FindCatalogObject("ice-tea");
  EXPECT_DOUBLE_EQ(ForceLimit(tea), 2.0 * tea.mu_table.mu_static * tea.weight_N());
  const auto cereal = *models::FindCatalogObject("cereal");
  EXPECT_DOUBLE_EQ(ForceLimit(cereal), std::max(2.0, 2.0 * cereal.mu_table.mu_static * cereal.weight_N()));
}

}  // namespace
}  // namespace oms::sim
