#include "oms/sim/random.h"

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>

#include "internal/format.h"

namespace oms::sim {
namespace {

// SplitMix64's output function: a bijective avalanche of 64 bits
std::uint64_t Mix(std::uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

using internal::Str;

}  // namespace

std::uint64_t StreamSeed(std::uint64_t scenario_seed, std::uint64_t stream_id) {
  constexpr std::uint64_t kGolden = 0x9E3779B97F4A7C15ULL;
  return Mix(Mix(scenario_seed) ^ Mix(stream_id + kGolden));
}

Rng::Rng(std::uint64_t seed) : engine_(seed) {}

Rng::Rng(std::uint64_t scenario_seed, std::uint64_t stream_id) : engine_(StreamSeed(scenario_seed, stream_id)) {}

double Rng::Uniform01() {
  // the top 53 bits fill a double's mantissa exactly
  return static_cast<double>(engine_() >> 11) * 0x1.0p-53;
}

double Rng::Normal(double mean, double std) {
  if (!std::isfinite(mean)) throw std::invalid_argument("Normal mean must be finite, got " + Str(mean));
  if (!std::isfinite(std) || std < 0.0) throw std::invalid_argument("Normal std must be >= 0, got " + Str(std));
  // the second value of the last pair, if one waits
  if (has_spare_) {
    has_spare_ = false;
    return mean + std * spare_;
  }
  // a fresh Box–Muller pair; 1 − u keeps the logarithm's argument in (0, 1]
  const double u1 = 1.0 - Uniform01();
  const double u2 = Uniform01();
  const double r = std::sqrt(-2.0 * std::log(u1));
  const double phi = 2.0 * std::numbers::pi * u2;
  spare_ = r * std::sin(phi);
  has_spare_ = true;
  return mean + std * (r * std::cos(phi));
}

bool Rng::Bernoulli(double p) {
  if (!(p >= 0.0 && p <= 1.0)) throw std::invalid_argument("Bernoulli p must be in [0, 1], got " + Str(p));
  return Uniform01() < p;
}

}  // namespace oms::sim
