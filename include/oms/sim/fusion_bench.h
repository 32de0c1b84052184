#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "oms/models/box_params.h"
#include "oms/sim/scenario.h"

namespace oms::sim {

/// Options of RunFusionBench: controlled pushes with the simulator's default sensors and believed parameters
/// mismatched by ±mismatch, random start and goal (0.2–0.4 m away, yaw within ±45°), the estimators running
/// alongside the controller on the same readings.
struct FusionBenchOptions {
  models::BoxParams object;
  TruthKind world = TruthKind::kExact;
  int trials = 20;
  std::uint64_t seed = 1;
  double mismatch = 0.2;
  int threads = 0;  ///< 0: all cores
};

/// One estimator's error against the truth over the pushing phase of every trial.
struct EstimatorError {
  std::string name;
  double rms_position_m = 0.0;
  double rms_yaw_rad = 0.0;
  double p95_position_m = 0.0;
  double median_trial_rms_position_m = 0.0;  ///< the median over trials of each trial's RMS (robust to one bad trial)
  int worst_trial = -1;                      ///< the trial with the largest RMS position error
  double worst_trial_rms_position_m = 0.0;
};

/// The estimators compared: `filter` (prediction::PoseFilter, Kalman fusion of camera, touch and model, latency
/// compensated), `camera_predict` (seed sec. 4.5.2: believe each arriving frame, predict with the model in between),
/// `camera_predict_gated` (the same, frames more than 12 mm / 7° from the prediction ignored: the baseline without
/// the camera's outliers), `tracker` (control::PoseTracker, the controller's complementary filter),
/// `filter_force_input` (the filter predicting from the measured force direction, eq. 4.28, instead of the finger's
/// velocity and the believed friction).
struct FusionBenchResult {
  std::vector<EstimatorError> estimators;
  long samples = 0;  ///< finger steps compared
  /// trial 0's error over time since its push began: t [s] and position error [m] per estimator (same order)
  std::vector<double> trace_t_s;
  std::vector<std::vector<double>> trace_error_m;
};

/// @throws std::invalid_argument for trials < 1 or an invalid mismatch.
FusionBenchResult RunFusionBench(const FusionBenchOptions& options);

/// An SVG line plot of the trace (position error in mm over time, one line per estimator).
std::string FusionTraceSvg(const FusionBenchResult& result, const std::string& title);

}  // namespace oms::sim
