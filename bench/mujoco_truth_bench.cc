#include <benchmark/benchmark.h>

#include "oms/models/object_catalog.h"
#include "oms/sim/mujoco_truth.h"

namespace {

// a 10 s episode at 1 kHz: the finger pushes the centre of the ice tea's face −x at 2 cm/s, 5 cm above the table
void BM_MujocoTruthEpisode10s(benchmark::State& state) {
  const oms::models::BoxParams p = *oms::models::FindCatalogObject("ice-tea");
  oms::sim::MujocoTruth truth(p, 0.01);
  double x_final = 0.0;
  for (auto _ : state) {
    truth.Reset(oms::geometry::Pose2());
    oms::sim::FingerState finger;
    finger.p_WF = Eigen::Vector3d(-0.5 * p.dimensions_m.x() - 0.011, 0.0, 0.05);
    finger.v_WF = Eigen::Vector3d(0.02, 0.0, 0.0);
    for (int k = 0; k < 10000; ++k) {
      truth.Step(finger, 1e-3);
      finger.p_WF += finger.v_WF * 1e-3;
    }
    x_final = truth.state().X_WO.x();
    // ClobberMemory, not DoNotOptimize(x_final): this GCC's "+m,r" asm constraint corrupts a double lvalue
    benchmark::ClobberMemory();
  }
  state.counters["x_final_mm"] = benchmark::Counter(1e3 * x_final);
  state.counters["steps"] = 10000;
}
BENCHMARK(BM_MujocoTruthEpisode10s)->Unit(benchmark::kMillisecond)->Iterations(3);

}  // namespace
