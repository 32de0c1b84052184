// Cost of one kinematic push on the ice-tea box: contact velocity → motion-cone check → object twist.
#include <cmath>
#include <random>
#include <vector>

#include <benchmark/benchmark.h>

#include "oms/mechanics/contact_kinematics_solver.h"
#include "oms/mechanics/ellipsoidal_limit_surface.h"
#include "oms/mechanics/planar_sliding.h"

namespace {

using oms::mechanics::PlanarSlidingModel;

// the ice-tea box of table 4.2: μ_ot = 0.269, 0.419 kg, 9 × 9 cm base; m_max from eq. 4.6 (with μρ/12)
constexpr double kMu = 0.269, kWeightN = 0.419 * 9.81, kSide = 0.09;

double RectangleMMax(double l1, double l2, double mu, double f_n) {
  const double rho = f_n / (l1 * l2);
  return mu * rho / 12.0 *
         (l2 * l2 * l2 * std::asinh(l1 / l2) + l1 * l1 * l1 * std::asinh(l2 / l1) +
          2.0 * l1 * l2 * std::sqrt(l1 * l1 + l2 * l2));
}

struct PushInput {
  Eigen::Vector2d p_OC, n_C_O, v_F_O;
  double mu;
};

// 1024 contacts on the four faces with random finger velocities (all modes) and finger friction
std::vector<PushInput> MakeInputs() {
  std::mt19937_64 rng(0xbe7c);
  std::uniform_real_distribution<double> u(-1.0, 1.0), ang(-3.14159, 3.14159), mu(0.1, 1.2);
  std::uniform_int_distribution<int> face(0, 3);
  std::vector<PushInput> inputs;
  const double h = kSide / 2;
  for (int i = 0; i < 1024; ++i) {
    PushInput in;
    const double s = u(rng) * h;
    switch (face(rng)) {
      case 0: in.p_OC = {h, s}, in.n_C_O = {-1, 0}; break;
      case 1: in.p_OC = {s, h}, in.n_C_O = {0, -1}; break;
      case 2: in.p_OC = {-h, s}, in.n_C_O = {1, 0}; break;
      default: in.p_OC = {s, -h}, in.n_C_O = {0, 1}; break;
    }
    // mostly pressing: the finger velocity within ±100° of the inward normal
    const double a = std::atan2(in.n_C_O.y(), in.n_C_O.x()) + 1.75 * ang(rng) / 3.14159;
    in.v_F_O = 0.05 * Eigen::Vector2d(std::cos(a), std::sin(a));
    in.mu = mu(rng);
    inputs.push_back(in);
  }
  return inputs;
}

void BM_PlanarSlidingPush(benchmark::State& state) {
  const PlanarSlidingModel model(kMu * kWeightN, RectangleMMax(kSide, kSide, kMu, kWeightN));
  const std::vector<PushInput> inputs = MakeInputs();
  std::size_t i = 0;
  for (auto _ : state) {
    const PushInput& in = inputs[i++ & 1023];
    benchmark::DoNotOptimize(model.CalcPush(in.p_OC, in.n_C_O, in.v_F_O, in.mu));
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_PlanarSlidingPush);

// eq. 4.28: prediction from a measured force
void BM_PlanarSlidingPushFromForce(benchmark::State& state) {
  const PlanarSlidingModel model(kMu * kWeightN, RectangleMMax(kSide, kSide, kMu, kWeightN));
  const std::vector<PushInput> inputs = MakeInputs();
  std::size_t i = 0;
  for (auto _ : state) {
    const PushInput& in = inputs[i++ & 1023];
    benchmark::DoNotOptimize(model.CalcPushFromForce(in.p_OC, in.n_C_O, in.n_C_O + 0.3 * in.v_F_O, in.v_F_O));
  }
}
BENCHMARK(BM_PlanarSlidingPushFromForce);

// the numerical reference on the same ellipsoid (Brent on the torque about C)
void BM_SolveStickingTwistEllipsoid(benchmark::State& state) {
  const oms::mechanics::EllipsoidalLimitSurface ls(kMu * kWeightN, RectangleMMax(kSide, kSide, kMu, kWeightN));
  const std::vector<PushInput> inputs = MakeInputs();
  std::size_t i = 0;
  for (auto _ : state) {
    const PushInput& in = inputs[i++ & 1023];
    benchmark::DoNotOptimize(oms::mechanics::SolveStickingTwist(ls, in.p_OC, in.v_F_O));
  }
}
BENCHMARK(BM_SolveStickingTwistEllipsoid);

}  // namespace
