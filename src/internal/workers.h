#pragma once

// Private helper of the benches that run independent trials on a pool of threads.

#include <algorithm>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <thread>

namespace oms::internal {

/// The most worker threads a bench starts (a request beyond it is an error, not a clamp: it is a typo).
inline constexpr int kMaxWorkerThreads = 256;

/// The most trials a bench runs (more is a typo: a million pushes take days).
inline constexpr int kMaxBenchTrials = 1000000;

/// `trials` if in [1, kMaxBenchTrials]. @throws std::invalid_argument naming `what` otherwise.
inline int CheckedTrials(int trials, const std::string& what) {
  if (trials < 1 || trials > kMaxBenchTrials) {
    throw std::invalid_argument(what + " must be in [1, " + std::to_string(kMaxBenchTrials) + "], got " +
                                std::to_string(trials));
  }
  return trials;
}

/// Worker threads for `jobs` independent jobs: `requested`, or every core for 0, and never more than one per job.
/// @throws std::invalid_argument for requested < 0 or > kMaxWorkerThreads.
inline int WorkerCount(int requested, std::size_t jobs, const std::string& what) {
  if (requested < 0 || requested > kMaxWorkerThreads) {
    throw std::invalid_argument(what + ": threads must be in [0, " + std::to_string(kMaxWorkerThreads) +
                                "] (0: every core), got " + std::to_string(requested));
  }
  const int cores = static_cast<int>(std::thread::hardware_concurrency());  // 0 if unknown
  const int n = std::clamp(requested > 0 ? requested : cores, 1, kMaxWorkerThreads);
  return static_cast<int>(std::max<std::size_t>(1, std::min(static_cast<std::size_t>(n), jobs)));
}

}  // namespace oms::internal
