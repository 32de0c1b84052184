// A 10 s episode at 1 kHz (a 2 cm/s push, 1/4 of the face off centre, ice-tea box, default sensors) for each truth.
// Targets (issue 3): ellipsoid ≤ 2 ms, exact ≤ 0.5 s, mujoco ≤ 5 s, Release build.
#include <benchmark/benchmark.h>

#include "oms/sim/truth_comparison.h"
#include "oms/sim/world.h"

namespace {

using oms::sim::TruthKind;

oms::sim::Scenario TenSecondPush(TruthKind truth) {
  oms::sim::PushCase c{"ice-tea", 0.25, 0.19, 0.02, 0.005};
  oms::sim::Scenario s = oms::sim::MakePushScenario(c, truth);
  s.duration_s = 10.0;
  return s;
}

void Episode(benchmark::State& state, TruthKind truth) {
  const oms::sim::Scenario s = TenSecondPush(truth);
  double yaw = 0.0;
  for (auto _ : state) {
    const oms::sim::RunSummary r = oms::sim::RunScripted(s);
    yaw += r.yaw_change_rad;
    benchmark::ClobberMemory();
  }
  state.counters["steps"] = 10000;
  state.counters["yaw_change_rad"] = yaw / static_cast<double>(state.iterations());
}

void BM_EpisodeEllipsoid(benchmark::State& state) { Episode(state, TruthKind::kEllipsoid); }
void BM_EpisodeExact(benchmark::State& state) { Episode(state, TruthKind::kExact); }
void BM_EpisodeMujoco(benchmark::State& state) { Episode(state, TruthKind::kMujoco); }

BENCHMARK(BM_EpisodeEllipsoid)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_EpisodeExact)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_EpisodeMujoco)->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
