#pragma once

#include <cstdint>
#include <random>

namespace oms::sim {

/// Seed of one random stream, derived from the scenario's seed and the stream's id by two rounds of SplitMix64
/// (Steele, Lea & Flood 2014): s = mix(mix(scenario_seed) ⊕ mix(stream_id + φ)), φ = 0x9E3779B97F4A7C15.
/// Different ids give statistically independent streams; the same pair always gives the same seed.
std::uint64_t StreamSeed(std::uint64_t scenario_seed, std::uint64_t stream_id);

/// The simulator's random-number source: std::mt19937_64 (whose output the C++ standard fixes bit for bit) with
/// samplers written here, so a seeded run gives the same numbers with any standard library (std::*_distribution
/// are implementation-defined). Every sampler consumes a fixed number of engine draws, documented per method.
/// Not thread-safe; copyable (a copy continues the same sequence).
class Rng {
 public:
  /// An engine seeded with `seed` (std::mt19937_64's single-integer seeding).
  explicit Rng(std::uint64_t seed);
  /// An engine seeded with StreamSeed(scenario_seed, stream_id): one independent stream per sensor.
  Rng(std::uint64_t scenario_seed, std::uint64_t stream_id);

  /// The next raw 64-bit engine output.
  std::uint64_t NextU64() { return engine_(); }

  /// Uniform on [0, 1) with 53 random bits: (u64 >> 11) · 2⁻⁵³. One engine draw; exact on every platform.
  double Uniform01();

  /// Normal sample mean + std·z by the Box–Muller transform: from u₁ ∈ (0, 1], u₂ ∈ [0, 1),
  ///   z₀ = √(−2 ln u₁) cos 2πu₂,  z₁ = √(−2 ln u₁) sin 2πu₂.
  /// The pair costs two engine draws; z₁ is kept for the next call, so calls alternate between drawing two and zero.
  /// Reproducible to the last bit wherever std::log/cos/sin are (glibc; other libms may differ by an ulp).
  /// @throws std::invalid_argument unless mean is finite and std is finite and >= 0.
  double Normal(double mean, double std);

  /// True with probability p: Uniform01() < p. One engine draw whatever p is (p = 0 never, p = 1 always true).
  /// @throws std::invalid_argument unless 0 <= p <= 1.
  bool Bernoulli(double p);

 private:
  std::mt19937_64 engine_;
  bool has_spare_ = false;  // a z₁ from the last Box–Muller pair is waiting
  double spare_ = 0.0;
};

}  // namespace oms::sim
