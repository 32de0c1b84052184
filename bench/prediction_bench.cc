// The predictor + Kalman filter step (issue: prediction): one finger reading while the finger pushes (the model's
// push, its Jacobian, its uncertainty, the touch update), and one camera frame with the latency re-run of the steps
// since its stamp. Target: one predictor + filter step ≤ 2 µs, Release build.
#include <benchmark/benchmark.h>

#include "oms/models/object_catalog.h"
#include "oms/prediction/pose_filter.h"

namespace {

using oms::geometry::Pose2;

// the finger on face −x of the estimate, off centre (the object turns), moving into the face
oms::prediction::FingerInput Pushing(const Pose2& X, double t_s) {
  oms::prediction::FingerInput in;
  in.t_s = t_s;
  in.p_WF = X * Eigen::Vector2d(-0.055, 0.01);
  in.v_WF = X.RotateToParent(Eigen::Vector2d(0.05, 0.0));
  in.f_W = X.RotateToParent(Eigen::Vector2d(1.0, 0.1));
  in.radius_m = 0.01;
  in.touching = true;
  return in;
}

void BM_PoseFilterPushStep(benchmark::State& state) {
  const oms::models::BoxModel model(*oms::models::FindCatalogObject("ice-tea"));
  oms::prediction::PoseFilter filter(model);
  oms::sim::CameraReading frame;
  frame.X_WO = Pose2(0.9, -0.3, 0.4);
  filter.OnCamera(frame);
  double t = 0.0;
  for (auto _ : state) {
    t += 0.01;
    filter.Propagate(Pushing(filter.estimate(), t));
    benchmark::DoNotOptimize(filter.state());
  }
  if (!filter.pushing()) state.SkipWithError("the finger stopped pushing: the benchmark measures the wrong path");
}
BENCHMARK(BM_PoseFilterPushStep);

void BM_PoseFilterCameraFrame(benchmark::State& state) {
  // the object pushed through its centre at 5 cm/s (a pure translation, the model's own motion), a frame of its true
  // pose every 7 finger steps (15 fps vs 100 Hz) arriving 50 ms late: its update re-runs the 5 steps since its stamp.
  // One iteration = 7 pushing steps + 1 frame
  const oms::models::BoxModel model(*oms::models::FindCatalogObject("ice-tea"));
  oms::prediction::PoseFilter filter(model);
  const Pose2 X0(0.9, -0.3, 0.4);
  const double speed = 0.05, half = 0.5 * model.params().dimensions_m.x();
  const auto truth = [&](double t) { return X0.Translated(X0.RotateToParent(Eigen::Vector2d(speed * t, 0.0))); };
  oms::sim::CameraReading frame;
  frame.X_WO = X0;
  filter.OnCamera(frame);
  double t = 0.0;
  for (auto _ : state) {
    for (int i = 0; i < 7; ++i) {
      t += 0.01;
      const Pose2 X = truth(t);
      oms::prediction::FingerInput in;
      in.t_s = t;
      in.p_WF = X * Eigen::Vector2d(-half - 0.01, 0.0);
      in.v_WF = X.RotateToParent(Eigen::Vector2d(speed, 0.0));
      in.f_W = X.RotateToParent(Eigen::Vector2d(1.0, 0.0));
      in.touching = true;
      filter.Propagate(in);
    }
    frame.stamp_s = t - 0.05;
    frame.X_WO = truth(frame.stamp_s);
    benchmark::DoNotOptimize(filter.OnCamera(frame));
  }
  if (!filter.pushing()) state.SkipWithError("the finger stopped pushing: the benchmark measures the wrong path");
}
BENCHMARK(BM_PoseFilterCameraFrame);

}  // namespace

BENCHMARK_MAIN();
