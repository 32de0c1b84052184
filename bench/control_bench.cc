// One control step — the pushing law with its motion-cone projection — and one tracker update.
// Target (issue: control): one control step ≤ 1 µs, Release build.
#include <benchmark/benchmark.h>

#include "oms/control/push_controller.h"
#include "oms/control/push_task.h"
#include "oms/models/object_catalog.h"

namespace {

using oms::geometry::Pose2;

// state.range(0): 0 the ellipsoid law (the default), 1 the law on the per-face cone-edge fit (--turn-model cone-edge),
// 2 the law on the exact surface's local table (--turn-model exact-local)
void BM_ControlStep(benchmark::State& state) {
  const oms::models::BoxModel model(*oms::models::FindCatalogObject("ice-tea"));
  oms::control::PushControllerParams params;
  if (state.range(0) == 1) params.turn_model = oms::control::TurnModel::kConeEdgeFit;
  if (state.range(0) == 2) params.turn_model = oms::control::TurnModel::kExactLocal;
  const oms::control::PushController controller(model, params);
  const Pose2 goal(0.7, -0.12, 0.0);
  // the object part-way to the goal, turned, the finger on its −x face off centre; it creeps each iteration so the
  // law never sees the same input twice
  Pose2 X(0.9, -0.3, 0.4);
  double checksum = 0.0;
  for (auto _ : state) {
    const Eigen::Vector2d p_WF = X * Eigen::Vector2d(-0.055, 0.006);
    const oms::control::PushCommand c = controller.Compute(X, p_WF, 0.01, goal);
    checksum += c.v_WF.x();
    X = X.Translated(Eigen::Vector2d(-1e-7, 1e-7));
    benchmark::DoNotOptimize(checksum);
  }
}
BENCHMARK(BM_ControlStep)->Arg(0)->Arg(1)->Arg(2);

// Building the controller: with the cone-edge turn model (state.range(0) = 1) it integrates the believed support
// (32 × 32) and solves the exact turn at both cone edges of every face; the planner builds one per simulated push
void BM_ControllerConstruction(benchmark::State& state) {
  const oms::models::BoxModel model(*oms::models::FindCatalogObject("cereal"));
  oms::control::PushControllerParams params;
  if (state.range(0) == 1) params.turn_model = oms::control::TurnModel::kConeEdgeFit;
  if (state.range(0) == 2) params.turn_model = oms::control::TurnModel::kExactLocal;  // builds its table
  for (auto _ : state) {
    const oms::control::PushController controller(model, params);
    benchmark::DoNotOptimize(controller.face_c2().data());
  }
}
BENCHMARK(BM_ControllerConstruction)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

void BM_TrackerPropagate(benchmark::State& state) {
  const oms::models::BoxModel model(*oms::models::FindCatalogObject("ice-tea"));
  oms::control::PoseTracker tracker(model);
  oms::sim::CameraReading frame;
  frame.X_WO = Pose2(0.9, -0.3, 0.4);
  tracker.OnCamera(frame);
  double t = 0.0;
  for (auto _ : state) {
    t += 0.01;
    const Eigen::Vector2d p_WF = tracker.estimate() * Eigen::Vector2d(-0.055, 0.0);
    tracker.Propagate(t, p_WF, tracker.estimate().RotateToParent(Eigen::Vector2d(0.02, 0.001)), 0.01, true);
    benchmark::DoNotOptimize(tracker.estimate());
  }
}
BENCHMARK(BM_TrackerPropagate);

}  // namespace
