#include "oms/prediction/oms_log_replay.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "oms/geometry/polygon.h"
#include "oms/models/object_catalog.h"

namespace oms::prediction {
namespace {

[[noreturn]] void Invalid(const std::string& what) { throw std::invalid_argument(what); }

double HeaderNumber(const sim::SimLog& log, const std::string& key, double fallback) {
  const auto it = log.header.numbers.find(key);
  return it == log.header.numbers.end() ? fallback : it->second;
}

// the finger's proprioception smoothed by a local linear fit over ±half_window_s about each sample (exact for a
// constant velocity; white noise σ falls by about √(samples in the window))
std::vector<Eigen::Vector2d> SmoothedFingerPath(const std::vector<sim::FingerReading>& finger, double half_window_s) {
  std::vector<Eigen::Vector2d> out(finger.size());
  std::size_t lo = 0, hi = 0;
  for (std::size_t i = 0; i < finger.size(); ++i) {
    const double t = finger[i].stamp_s;
    while (lo < i && finger[lo].stamp_s < t - half_window_s) ++lo;
    if (hi < i) hi = i;
    while (hi + 1 < finger.size() && finger[hi + 1].stamp_s <= t + half_window_s) ++hi;
    double s0 = 0.0, s1 = 0.0, s2 = 0.0;
    Eigen::Vector2d m0 = Eigen::Vector2d::Zero(), m1 = Eigen::Vector2d::Zero();
    for (std::size_t j = lo; j <= hi; ++j) {
      const double dt = finger[j].stamp_s - t;
      const Eigen::Vector2d p = finger[j].p_WF.head<2>();
      s0 += 1.0;
      s1 += dt;
      s2 += dt * dt;
      m0 += p;
      m1 += dt * p;
    }
    const double det = s0 * s2 - s1 * s1;
    // the intercept of the least-squares line at t (a plain mean when the window has one sample)
    out[i] = det > 1e-18 ? Eigen::Vector2d((s2 * m0 - s1 * m1) / det) : Eigen::Vector2d(m0 / s0);
  }
  return out;
}

}  // namespace

LogReference ParseLogReference(const std::string& name) {
  if (name == "auto") return LogReference::kAuto;
  if (name == "truth") return LogReference::kTruth;
  if (name == "camera") return LogReference::kCamera;
  Invalid("unknown reference '" + name + "' (auto, truth or camera)");
}

const char* ToString(LogReference reference) {
  switch (reference) {
    case LogReference::kAuto: return "auto";
    case LogReference::kTruth: return "truth";
    case LogReference::kCamera: return "camera";
  }
  return "?";
}

PushRecording RecordingFromSimLog(const sim::SimLog& log, LogReference reference, int truth_stride,
                                  LogReference* used, double finger_smoothing_s) {
  if (truth_stride < 1) Invalid("truth_stride must be >= 1, got " + std::to_string(truth_stride));
  if (!(finger_smoothing_s >= 0.0)) Invalid("finger_smoothing_s must be >= 0");
  if (reference == LogReference::kAuto) reference = log.truth.empty() ? LogReference::kCamera : LogReference::kTruth;
  if (used != nullptr) *used = reference;
  // the same layout as a file of the MIT push dataset, so the same cleaning applies
  MitPushFile f;
  f.tip_pose.resize(static_cast<Eigen::Index>(log.finger.size()), 4);
  const std::vector<Eigen::Vector2d> p_WF = SmoothedFingerPath(log.finger, finger_smoothing_s);
  for (std::size_t i = 0; i < log.finger.size(); ++i) {
    f.tip_pose.row(static_cast<Eigen::Index>(i)) << log.finger[i].stamp_s, p_WF[i].x(), p_WF[i].y(), 0.0;
  }
  if (reference == LogReference::kTruth) {
    if (log.truth.empty()) Invalid(log.source + ": no truth stream to compare with (use --reference camera)");
    const std::size_t n = (log.truth.size() + static_cast<std::size_t>(truth_stride) - 1) / truth_stride;
    f.object_pose.resize(static_cast<Eigen::Index>(n), 4);
    for (std::size_t k = 0; k < n; ++k) {
      // every stride-th sample, and the last one exactly (the final pose is what is compared)
      const std::size_t i = std::min(k * static_cast<std::size_t>(truth_stride), log.truth.size() - 1);
      const std::size_t j = k + 1 == n ? log.truth.size() - 1 : i;
      const auto& s = log.truth[j];
      f.object_pose.row(static_cast<Eigen::Index>(k)) << s.t_s, s.X_WO.x(), s.X_WO.y(), s.X_WO.theta();
    }
  } else {
    if (log.camera.empty()) Invalid(log.source + ": no camera frames to compare with");
    f.object_pose.resize(static_cast<Eigen::Index>(log.camera.size()), 4);
    for (std::size_t i = 0; i < log.camera.size(); ++i) {
      const auto& c = log.camera[i];
      f.object_pose.row(static_cast<Eigen::Index>(i)) << c.stamp_s, c.X_WO.x(), c.X_WO.y(), c.X_WO.theta();
    }
  }
  if (f.tip_pose.rows() < 2) Invalid(log.source + ": fewer than 2 finger samples");
  return RecordingFromMitFile(f);
}

PushReplayParams ReplayParamsFromSimLog(const sim::SimLog& log, const PushReplayParams& base, bool keep_mu) {
  PushReplayParams p = base;
  p.pusher_radius_m = HeaderNumber(log, "finger_radius_m", p.pusher_radius_m);
  if (!keep_mu) {
    double mu_k = HeaderNumber(log, "object_mu_finger_kinetic", std::nan(""));
    double mu_s = HeaderNumber(log, "object_mu_finger_static", std::nan(""));
    if (!std::isfinite(mu_k)) {
      const auto catalog = models::FindCatalogObject(log.header.String("object"));
      if (!catalog) {
        Invalid(log.source + ": the header gives no finger friction and names no catalog object (use --mu-finger)");
      }
      mu_k = catalog->mu_finger.mu_kinetic;
      mu_s = catalog->mu_finger.mu_static;
    }
    p.mu_finger = mu_k;
    p.mu_finger_static = std::isfinite(mu_s) ? std::max(mu_s, mu_k) : mu_k;
  }
  p.Validate();
  return p;
}

FileReplay ReplayOmsLog(const std::string& path, const PushReplayParams& params, bool keep_mu,
                        LogReference reference, std::string* reference_used, PushReplayParams* params_used) {
  FileReplay f;
  f.path = path;
  try {
    const sim::SimLog log = sim::ReadSimLogFile(path, /*include_truth=*/true);
    f.shape = log.header.String("object", "box");
    const double lx = log.header.Number("object_lx_m"), ly = log.header.Number("object_ly_m");
    if (!(lx > 0.0) || !(ly > 0.0)) Invalid("object_lx_m and object_ly_m must be > 0");
    const PushReplayParams p = ReplayParamsFromSimLog(log, params, keep_mu);
    LogReference used = reference;
    const PushRecording recording = RecordingFromSimLog(log, reference, 10, &used);
    if (reference_used != nullptr) *reference_used = ToString(used);
    const PushReplayModel model(geometry::Polygon::Rectangle(lx, ly), p);
    f.dropped_samples = recording.dropped_samples;
    f.result = model.Replay(recording);
    if (params_used != nullptr) *params_used = p;
  } catch (const std::exception& e) {
    const std::string what = e.what();
    f.error = what.rfind(path, 0) == 0 ? what : path + ": " + what;
    f.result.reset();
  }
  return f;
}

}  // namespace oms::prediction
