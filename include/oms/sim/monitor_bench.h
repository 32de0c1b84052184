#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "oms/prediction/perturbation_monitor.h"
#include "oms/prediction/pose_filter.h"
#include "oms/sim/controlled_push.h"

namespace oms::sim {

/// The perturbation monitor's benchmark (`oms bench monitor`): controlled pushes in the exact world with default
/// (noisy, delayed, miscalibrated, outlier-prone) sensors and a believed object off by ±mismatch, a PoseFilter and a
/// PerturbationMonitor running alongside (ControlledPushRequest::observer), and displacement perturbations the
/// bench alone knows about.
struct MonitorBenchOptions {
  /// catalog names or YAML paths; empty: every catalog object
  std::vector<std::string> objects;
  int trials = 50;                ///< per object
  std::uint64_t seed = 1;
  double mismatch = 0.2;          ///< the believed parameters are off by up to ±this (PerturbParams)
  int threads = 0;                ///< 0: all cores
  int perturbations_per_trial = 3;
  /// share of the trials without any perturbation (for the false-alarm rate of an undisturbed push)
  double unperturbed_share = 0.25;
  /// sizes drawn: translation in [min, max] mm in a random direction, or rotation in [min, max] degrees (even odds);
  /// half of them uniform over the whole range (the curve), a quarter in the soft band 2–3 and a quarter in the
  /// strong band 5–max, so both rates rest on enough events
  double min_size = 0.5;
  double max_size = 10.0;
  /// a detection counts when the alert comes on one of the first `window_frames` camera frames stamped after the
  /// perturbation; alerts with no perturbation in the previous `window_frames` frames are false alarms
  int window_frames = 3;
  prediction::PoseFilterParams filter;
  prediction::PerturbationMonitorParams monitor;

  /// @throws std::invalid_argument naming the field.
  void Validate() const;
};

/// One alert of a monitored push and the camera frame that raised it.
struct MonitoredAlert {
  prediction::Alert alert;
  std::size_t frame = 0;  ///< index into MonitoredPush::frame_stamps_s
};

/// A controlled push with a PoseFilter and a PerturbationMonitor running alongside: the monitor's perturbation
/// alerts are applied to the filter (ApplyJump, unless the filter re-seeded itself), OnContact is fed the task's
/// touch against "the task is in its push phase".
struct MonitoredPush {
  ControlledPushResult push;
  std::vector<double> frame_stamps_s;   ///< stamps of the frames the monitor saw (valid innovations), in arrival order
  std::vector<MonitoredAlert> alerts;   ///< every alert, every kind, in order
  double nis_sum = 0.0;                 ///< Σ NIS over applied frames
  std::int64_t nis_frames = 0;
  /// per request perturbation: how the truth's pose really changed over its step (x [m], y [m], yaw [rad]; zero if
  /// it never came) — a displacement into the finger is pushed back out of it, so it can be far less than asked
  std::vector<Eigen::Vector3d> effective_jumps;
};

/// Runs `request` (its observer is replaced) with a filter believing request.believed.
/// @throws what RunControlledPush and PoseFilter throw.
/// With `log`: the push is logged (RunControlledPush) and every alert is written into the same log when it is
/// raised, as {"t", "stream":"alert", "kind", "onset_s", "size_m", "size_rad", "confidence", "frames"}.
MonitoredPush RunMonitoredPush(ControlledPushRequest request, const prediction::PoseFilterParams& filter,
                               const prediction::PerturbationMonitorParams& monitor, JsonlLog* log = nullptr);

/// One displacement the bench injects (known to the bench only).
struct InjectedPerturbation {
  bool rotation = false;  ///< a turn about O (else a translation in a random direction)
  double size = 0.0;      ///< mm or degrees: asked for; after the run, what the truth really did (see effective_jumps)
  double asked = 0.0;     ///< mm or degrees asked for
  double t_s = 0.0;
};

/// The bench's trial `trial` of object number `object_index` (for reproducing one): the request and what it injects.
ControlledPushRequest MakeMonitorBenchTrial(const models::BoxParams& object, const MonitorBenchOptions& options,
                                            int object_index, int trial, std::vector<InjectedPerturbation>& injected);

/// A strong perturbation the monitor missed (to look at).
struct MissedPerturbation {
  int trial = 0;
  InjectedPerturbation what;
};

/// Detection rate over a band of perturbation sizes.
struct MonitorCurveBin {
  std::string kind;       ///< "translation" (sizes in mm) or "rotation" (degrees)
  double size_low = 0.0, size_high = 0.0;
  int trials = 0;         ///< perturbations in the band
  int detected = 0;
  double detection_rate() const { return trials > 0 ? static_cast<double>(detected) / trials : 0.0; }
};

/// The figures of one object (or of all together).
struct MonitorFigures {
  std::string object;
  int trials = 0, failed_runs = 0;
  std::int64_t frames = 0;              ///< camera frames the monitor saw (valid innovations)
  std::int64_t unperturbed_frames = 0;  ///< … in the trials without perturbations
  int strong = 0, strong_detected = 0;  ///< perturbations ≥ 5 mm or ≥ 5°
  int soft = 0, soft_detected = 0;      ///< 2–3 mm or 2–3°
  int perturbations = 0, detected = 0;
  /// perturbation alerts with no perturbation within the previous window_frames frames (late detections included)
  int false_alarms = 0;
  int late_alerts = 0;                  ///< … of them, within 30 frames after a perturbation (a late detection)
  int unperturbed_false_alarms = 0;     ///< perturbation alerts in the trials without perturbations
  int wrong_parameters_alerts = 0, lost_contact_alerts = 0;
  int reseed_alerts = 0;                ///< detections the filter's re-seed made
  int reduced_by_finger = 0;            ///< perturbations the finger's contact cut to less than 80 % of the asked size
  std::vector<int> latencies_frames;    ///< per detection: which frame after the perturbation (1 = the first)
  double nis_sum = 0.0;                 ///< Σ NIS over applied frames (its mean should be 3)
  std::int64_t nis_frames = 0;
  std::vector<double> size_errors_mm;   ///< |estimated − true| translation of detected translation steps
  std::vector<MonitorCurveBin> curve;
  std::vector<MissedPerturbation> missed_strong;

  double strong_detection_rate() const { return strong > 0 ? static_cast<double>(strong_detected) / strong : 0.0; }
  double soft_detection_rate() const { return soft > 0 ? static_cast<double>(soft_detected) / soft : 0.0; }
  double false_alarms_per_1000_frames() const { return frames > 0 ? 1000.0 * false_alarms / frames : 0.0; }
  double unperturbed_false_alarms_per_1000_frames() const {
    return unperturbed_frames > 0 ? 1000.0 * unperturbed_false_alarms / unperturbed_frames : 0.0;
  }
  double nis_mean() const { return nis_frames > 0 ? nis_sum / nis_frames : 0.0; }
  double latency_frames_median() const;
  int latency_frames_max() const;
};

struct MonitorBenchResult {
  MonitorFigures all;                  ///< every object together
  std::vector<MonitorFigures> objects;
  int threads = 1;
  double step_threshold = 0.0;         ///< the monitor's χ² thresholds (the same for every object)
  double consistency_threshold = 0.0;
};

/// Runs the benchmark. Deterministic for a seed (trials are independent; threads only share the work).
/// @throws std::invalid_argument for bad options or unknown objects.
MonitorBenchResult RunMonitorBench(const MonitorBenchOptions& options);

}  // namespace oms::sim
