// Cost of one quasi-static contact solve of the `exact` truth, warm-started along a realistic push: the ice-tea
// base (0.09 × 0.09 m, 0.419 kg, table μ 0.298/0.269, finger μ 0.693/0.567) pushed at 2 cm/s, 1/4 of the face off
// centre, by a finger whose direction in W turns slowly (±0.3 rad over ~30 s) while the object's pose is integrated
// at 1 kHz, so the push direction in O turns with the object too. Episodes of 10 s (10 000 steps) restart from rest.
// Target: a 10 s episode at 1 kHz ≤ 0.5 s ⇒ ≤ 50 µs per Solve (Release).
#include <cmath>

#include <benchmark/benchmark.h>

#include "oms/geometry/polygon.h"
#include "oms/geometry/pose2.h"
#include "oms/mechanics/pressure_distribution.h"
#include "oms/sim/exact_sliding_physics.h"
#include "oms/sim/table_friction.h"

namespace {

using oms::geometry::Polygon;
using oms::geometry::Pose2;
using oms::mechanics::ContactMode;
using oms::mechanics::PressureDistribution;
using oms::sim::ContactSolution;
using oms::sim::ExactSlidingPhysics;
using oms::sim::FrictionPatch;
using oms::sim::TableFriction;

constexpr double kSide = 0.09;
constexpr double kWeight = 0.419 * 9.81;
constexpr double kDt = 1e-3;
constexpr int kEpisodeSteps = 10000;

void RunPush(benchmark::State& state, ExactSlidingPhysics& physics) {
  const Eigen::Vector2d p_OC(-0.5 * kSide, 0.25 * 0.5 * kSide);
  const Eigen::Vector2d n_C_O(1.0, 0.0);
  Pose2 X_WO;
  int step = 0;
  long evaluations = 0, sliding = 0, unconverged = 0, solves = 0;
  for (auto _ : state) {
    if (step == kEpisodeSteps) {
      step = 0;
      X_WO = Pose2();
      physics.ResetWarmStart();
    }
    // the finger's direction in W turns slowly; expressed in O it also turns with the object
    const double t = step * kDt;
    const double beta = 0.3 * std::sin(0.2 * t);
    const Eigen::Vector2d v_F_W(0.02 * std::cos(beta), 0.02 * std::sin(beta));
    const Eigen::Vector2d v_F_O = X_WO.RotateToChild(v_F_W);
    const ContactSolution sol = physics.Solve(X_WO, p_OC, n_C_O, v_F_O);
    benchmark::DoNotOptimize(sol);
    X_WO = X_WO.Integrate(sol.V_WO_O, kDt);
    ++step;
    ++solves;
    evaluations += sol.iterations;
    sliding += sol.mode == ContactMode::kSlidingPositive || sol.mode == ContactMode::kSlidingNegative;
    unconverged += !sol.converged;
  }
  state.counters["points"] = physics.pressure().size();
  state.counters["evals_per_solve"] = static_cast<double>(evaluations) / static_cast<double>(solves);
  state.counters["sliding_frac"] = static_cast<double>(sliding) / static_cast<double>(solves);
  state.counters["unconverged"] = static_cast<double>(unconverged);
  // seconds of CPU for a 10 s episode at 1 kHz (the rate of episodes, inverted)
  state.counters["episode_s"] =
      benchmark::Counter(static_cast<double>(state.iterations()) / static_cast<double>(kEpisodeSteps),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

void BM_ExactSlidingPhysicsSolve(benchmark::State& state) {
  const int cells = static_cast<int>(state.range(0));
  ExactSlidingPhysics physics(PressureDistribution::Uniform(Polygon::Rectangle(kSide, kSide), kWeight, cells),
                              TableFriction({0.298, 0.269}), {0.693, 0.567});
  RunPush(state, physics);
}
BENCHMARK(BM_ExactSlidingPhysicsSolve)->Arg(24)->Arg(48)->Unit(benchmark::kMicrosecond);

// the same push over a sticky patch under part of the path: the table is resampled under every point each step
void BM_ExactSlidingPhysicsSolvePatch(benchmark::State& state) {
  const int cells = static_cast<int>(state.range(0));
  const TableFriction table({0.298, 0.269}, {FrictionPatch{Polygon::Rectangle(0.2, 0.1, {0.1, 0.05}), {0.45, 0.4}}});
  ExactSlidingPhysics physics(PressureDistribution::Uniform(Polygon::Rectangle(kSide, kSide), kWeight, cells), table,
                              {0.693, 0.567});
  RunPush(state, physics);
}
BENCHMARK(BM_ExactSlidingPhysicsSolvePatch)->Arg(24)->Arg(48)->Unit(benchmark::kMicrosecond);

}  // namespace
