// Cost of one limit-surface evaluation (load for a twist), the inner call of every prediction and control step.
// Target: exact surface on a 64×64 grid ≤ 20 µs per call in Release.
#include <array>
#include <cmath>
#include <cstddef>

#include <benchmark/benchmark.h>

#include "oms/geometry/polygon.h"
#include "oms/mechanics/ellipsoidal_limit_surface.h"
#include "oms/mechanics/exact_limit_surface.h"
#include "oms/mechanics/pressure_distribution.h"

namespace {

using oms::geometry::Polygon;
using oms::geometry::Twist2;
using oms::mechanics::EllipsoidalLimitSurface;
using oms::mechanics::ExactLimitSurface;
using oms::mechanics::PressureDistribution;

// ice-tea box of the seed: 0.09 m × 0.09 m base, 0.419 kg, object–table μ = 0.269
constexpr double kSide = 0.09;
constexpr double kNormalForce = 0.419 * 9.81;
constexpr double kMu = 0.269;

// twists whose directions sweep the sphere, cycled through so that nothing can be hoisted or constant-folded and
// the trigonometry of making them stays out of the timed loop
const std::array<Twist2, 1024>& SweepingTwists() {
  static const std::array<Twist2, 1024> twists = [] {
    std::array<Twist2, 1024> out;
    for (std::size_t k = 0; k < out.size(); ++k) {
      const double a = 0.37 * static_cast<double>(k);
      const double b = 0.0061 * static_cast<double>(k) - 1.5;
      out[k] = Twist2(0.05 * std::cos(a) * std::cos(b), 0.05 * std::sin(a) * std::cos(b), 0.8 * std::sin(b));
    }
    return out;
  }();
  return twists;
}

void BM_ExactLimitSurfaceWrench64(benchmark::State& state) {
  const ExactLimitSurface ls(PressureDistribution::Uniform(Polygon::Rectangle(kSide, kSide), kNormalForce, 64), kMu);
  const auto& twists = SweepingTwists();
  std::size_t k = 0;
  for (auto _ : state) {
    Twist2 V = twists[k++ % twists.size()];
    benchmark::DoNotOptimize(V);
    auto F = ls.CalcWrench(V);
    benchmark::DoNotOptimize(F);
  }
  state.counters["points"] = ls.pressure().size();
  state.SetItemsProcessed(state.iterations() * ls.pressure().size());
}
BENCHMARK(BM_ExactLimitSurfaceWrench64);

void BM_EllipsoidWrench(benchmark::State& state) {
  const auto ls = EllipsoidalLimitSurface::ForRectangle(kSide, kSide, kMu, kNormalForce);
  const auto& twists = SweepingTwists();
  std::size_t k = 0;
  for (auto _ : state) {
    Twist2 V = twists[k++ % twists.size()];
    benchmark::DoNotOptimize(V);
    auto F = ls.CalcWrench(V);
    benchmark::DoNotOptimize(F);
  }
}
BENCHMARK(BM_EllipsoidWrench);

}  // namespace
