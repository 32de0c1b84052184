#pragma once

#include <string>

#include "oms/prediction/push_replay.h"
#include "oms/sim/log_reader.h"

namespace oms::prediction {

/// Which recorded object path an oms log's replay is compared with.
enum class LogReference {
  kAuto,    ///< the simulator's truth stream when the log has one, else the camera
  kTruth,   ///< the truth stream (simulation logs only)
  kCamera,  ///< the camera frames at their stamps (what the robot saw: noise and calibration error included)
};

/// "auto", "truth" or "camera". @throws std::invalid_argument otherwise, naming the value.
LogReference ParseLogReference(const std::string& name);
const char* ToString(LogReference reference);

/// How far either side of a finger sample its proprioception is smoothed for a replay [s]. The kinematic replay
/// takes every step of the pusher literally: the simulated finger's 0.2 mm white noise at 100 Hz, replayed raw,
/// makes tangential jitter of the order of the normal advance and spurious slips (a scripted 1/4-off-centre push
/// of the ice tea: 8.9 mm / 15.7° off the truth raw, 0.12 mm / 0.04° with the true finger path; docs/replay.md).
inline constexpr double kDefaultFingerSmoothing_s = 0.05;

/// The replay step for oms logs [m] (PushReplayParams::max_step_m; the MIT default 0.5 mm is what μ_finger was
/// calibrated with). The replay's step is first order in the contact's rolling: on a controlled ice-tea push that
/// turns the box −68° and back, the replay with the true finger path ends 7.5 / 4.2 / 1.7 mm off the truth at
/// 0.5 / 0.2 / 0.05 mm steps (docs/replay.md).
inline constexpr double kOmsLogMaxStep_m = 0.02e-3;

/// The recording held by an oms JSON Lines log (docs/simulator.md): the pusher path is the finger's proprioception
/// (the "finger" stream, its x, y at the stamps) smoothed by a local linear fit over ±finger_smoothing_s (0: raw),
/// the object path the truth stream (every `truth_stride`-th record and the last) or the camera frames at their
/// stamps. Non-finite and out-of-order samples are dropped as in CleanStream. `used` (if not null) receives the
/// reference actually used (kAuto resolved).
/// @throws std::invalid_argument if the chosen stream is absent (a truth reference on a log without one) or
///         unusable, naming the log.
PushRecording RecordingFromSimLog(const sim::SimLog& log, LogReference reference, int truth_stride = 10,
                                  LogReference* used = nullptr, double finger_smoothing_s = kDefaultFingerSmoothing_s);

/// The replay parameters of an oms log: `base` with the pusher radius of the header (finger_radius_m) and, unless
/// `keep_mu`, the finger friction of the header's object (object_mu_finger_kinetic / _static, written since the
/// prediction issue's log version), else of the catalog object the header names.
/// @throws std::invalid_argument if neither gives a finger friction and keep_mu is false.
PushReplayParams ReplayParamsFromSimLog(const sim::SimLog& log, const PushReplayParams& base, bool keep_mu);

/// Replays one oms log: the outline is the header's object_lx_m × object_ly_m rectangle about O (the box's
/// geometric centre, where the logged poses are), `params` as ReplayParamsFromSimLog. Never throws for bad input:
/// a log that cannot be read, lacks what the replay needs or has invalid streams gives an entry with `error` set
/// (one line, naming the file). FileReplay::shape is the header's object name. `reference_used` and `params_used`
/// (if not null) receive the reference and the parameters the replay ran with (unchanged when it failed).
FileReplay ReplayOmsLog(const std::string& path, const PushReplayParams& params, bool keep_mu,
                        LogReference reference = LogReference::kAuto, std::string* reference_used = nullptr,
                        PushReplayParams* params_used = nullptr);

}  // namespace oms::prediction
