#include "oms/sim/monitor_bench.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <thread>

#include "internal/format.h"
#include "oms/control/push_task.h"
#include "oms/models/object_catalog.h"
#include "oms/sim/random.h"
#include "internal/workers.h"

namespace oms::sim {
namespace {

constexpr double kDegPerRad = 180.0 / std::numbers::pi;
// a later alert within this many frames of a perturbation is a late detection (still counted as a false alarm)
constexpr int kLateFrames = 30;
// curve bin edges [mm or degrees]: finer where the detection rate changes
constexpr double kEdges[] = {0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0, 5.0, 7.5, 10.0};

struct Injected : InjectedPerturbation {
  bool counted = false;   // the run lasted long enough to see it
  bool detected = false;
  int latency_frames = 0;
  double size_error = 0.0;  // |estimated − true| in the perturbation's unit
};

struct TrialOutcome {
  int trial = 0;
  bool failed = false;
  bool unperturbed = false;
  std::int64_t frames = 0;
  std::vector<Injected> injected;
  int false_alarms = 0, late_alerts = 0, wrong_parameters = 0, lost_contact = 0, reseed_detections = 0;
  double nis_sum = 0.0;
  std::int64_t nis_frames = 0;
};

}  // namespace

// a random push like the control benchmark's: start pose; goal 0.2–0.4 m away, yaw within ±45° of the start
ControlledPushRequest MakeMonitorBenchTrial(const models::BoxParams& object, const MonitorBenchOptions& o,
                                            int object_index, int trial, std::vector<InjectedPerturbation>& injected) {
  Rng rng(o.seed, 0x6d6f6e69746f7200ULL + 100000ULL * static_cast<std::uint64_t>(object_index) +
                      static_cast<std::uint64_t>(trial));  // "monitor" stream per trial
  ControlledPushRequest q;
  q.truth = object;
  q.world = TruthKind::kExact;
  q.seed = o.seed * 1000003ULL + 7919ULL * static_cast<std::uint64_t>(object_index) + static_cast<std::uint64_t>(trial);
  const BenchPush push = DrawBenchPush(rng);
  q.start = push.start;
  q.goal = push.goal;
  q.believed = PerturbParams(object, o.mismatch, q.seed);
  q.believed_uncertainty = o.mismatch;
  // the monitor watches the push, not the plan: skip the own-model planning runs (they do not change the push's
  // statistics the monitor sees, only which pushing point is taken)
  q.check_feasibility = false;

  // the perturbations: the push starts about 2.5 s in and lasts 10–15 s; 2.5–4 s apart so that windows never overlap
  const bool unperturbed = rng.Uniform01() < o.unperturbed_share;
  double t = 4.0 + 2.0 * rng.Uniform01();
  for (int k = 0; k < o.perturbations_per_trial && !unperturbed; ++k) {
    InjectedPerturbation in;
    in.rotation = rng.Uniform01() < 0.5;
    const double band = rng.Uniform01(), u = rng.Uniform01();
    if (band < 0.5) {
      in.size = o.min_size + (o.max_size - o.min_size) * u;
    } else if (band < 0.75) {
      in.size = 2.0 + u;
    } else {
      in.size = 5.0 + (o.max_size - 5.0) * u;
    }
    in.t_s = t;
    in.asked = in.size;
    Perturbation p;
    p.kind = Perturbation::Kind::kDisplace;
    p.t_s = t;
    const double a = std::numbers::pi * (2.0 * rng.Uniform01() - 1.0);
    if (in.rotation) {
      p.dyaw_rad = (a < 0.0 ? -1.0 : 1.0) * in.size / kDegPerRad;
    } else {
      p.d_W = 1e-3 * in.size * Eigen::Vector2d(std::cos(a), std::sin(a));
    }
    q.perturbations.push_back(p);
    injected.push_back(in);
    t += 2.5 + 1.5 * rng.Uniform01();
  }
  return q;
}

namespace {

TrialOutcome RunTrial(const models::BoxParams& object, const MonitorBenchOptions& o, int object_index, int trial) {
  TrialOutcome out;
  out.trial = trial;
  std::vector<InjectedPerturbation> injected;
  const ControlledPushRequest q = MakeMonitorBenchTrial(object, o, object_index, trial, injected);
  out.unperturbed = injected.empty();
  for (const InjectedPerturbation& p : injected) out.injected.push_back(Injected{p});
  MonitoredPush run;
  try {
    run = RunMonitoredPush(q, o.filter, o.monitor);
  } catch (const std::exception&) {
    out.failed = true;
    return out;
  }
  for (std::size_t i = 0; i < out.injected.size(); ++i) {
    const Eigen::Vector3d& e = run.effective_jumps[i];
    out.injected[i].size = out.injected[i].rotation ? std::abs(e(2)) * kDegPerRad : 1e3 * e.head<2>().norm();
  }
  const std::vector<double>& frame_stamps = run.frame_stamps_s;
  out.frames = static_cast<std::int64_t>(frame_stamps.size());
  out.nis_sum = run.nis_sum;
  out.nis_frames = run.nis_frames;
  std::vector<const MonitoredAlert*> alerts;
  for (const MonitoredAlert& a : run.alerts) {
    if (a.alert.kind == prediction::AlertKind::kPerturbation) alerts.push_back(&a);
    if (a.alert.kind == prediction::AlertKind::kWrongParameters) ++out.wrong_parameters;
    if (a.alert.kind == prediction::AlertKind::kLostContact) ++out.lost_contact;
  }

  // each perturbation: the first frame stamped after it, and the window of frames a detection may come in
  std::vector<int> matched(alerts.size(), 0);  // 0 false, 1 detection, 2 late
  const auto n_frames = frame_stamps.size();
  for (Injected& in : out.injected) {
    const auto first = static_cast<std::size_t>(
        std::upper_bound(frame_stamps.begin(), frame_stamps.end(), in.t_s) - frame_stamps.begin());
    const auto window = static_cast<std::size_t>(o.window_frames);
    if (first + window > n_frames) continue;  // the run ended before the monitor could see it
    in.counted = true;
    for (std::size_t k = 0; k < alerts.size(); ++k) {
      if (alerts[k]->frame < first) continue;
      const std::size_t lag = alerts[k]->frame - first;
      if (lag < window && !in.detected && matched[k] == 0) {
        in.detected = true;
        in.latency_frames = static_cast<int>(lag) + 1;
        in.size_error = in.rotation ? std::abs(alerts[k]->alert.size_rad * kDegPerRad - in.size)
                                    : std::abs(1e3 * alerts[k]->alert.size_m - in.size);
        matched[k] = 1;
        if (alerts[k]->alert.filter_reseeded) ++out.reseed_detections;
      } else if (lag >= window && lag < static_cast<std::size_t>(kLateFrames) && matched[k] == 0) {
        matched[k] = 2;
      }
    }
  }
  for (const int m : matched) {
    if (m != 1) ++out.false_alarms;
    if (m == 2) ++out.late_alerts;
  }
  return out;
}

void Accumulate(const TrialOutcome& t, MonitorFigures& f) {
  ++f.trials;
  if (t.failed) {
    ++f.failed_runs;
    return;
  }
  f.frames += t.frames;
  if (t.unperturbed) f.unperturbed_frames += t.frames;
  f.false_alarms += t.false_alarms;
  f.late_alerts += t.late_alerts;
  if (t.unperturbed) f.unperturbed_false_alarms += t.false_alarms;
  f.wrong_parameters_alerts += t.wrong_parameters;
  f.lost_contact_alerts += t.lost_contact;
  f.reseed_alerts += t.reseed_detections;
  f.nis_sum += t.nis_sum;
  f.nis_frames += t.nis_frames;
  for (const Injected& in : t.injected) {
    if (!in.counted) continue;
    ++f.perturbations;
    if (in.size < 0.8 * in.asked) ++f.reduced_by_finger;
    if (in.detected) {
      ++f.detected;
      f.latencies_frames.push_back(in.latency_frames);
      if (!in.rotation) f.size_errors_mm.push_back(in.size_error);
    }
    if (in.size >= 5.0) {
      ++f.strong;
      if (in.detected) ++f.strong_detected;
      if (!in.detected) f.missed_strong.push_back({t.trial, in});
    }
    if (in.size >= 2.0 && in.size <= 3.0) {
      ++f.soft;
      if (in.detected) ++f.soft_detected;
    }
    for (MonitorCurveBin& b : f.curve) {
      const bool last = b.size_high >= kEdges[std::size(kEdges) - 1];
      if ((b.kind == "rotation") == in.rotation && in.size >= b.size_low &&
          (in.size < b.size_high || (last && in.size <= b.size_high))) {
        ++b.trials;
        if (in.detected) ++b.detected;
      }
    }
  }
}

MonitorFigures EmptyFigures(const std::string& name) {
  MonitorFigures f;
  f.object = name;
  for (const char* kind : {"translation", "rotation"}) {
    for (std::size_t i = 0; i + 1 < std::size(kEdges); ++i) f.curve.push_back({kind, kEdges[i], kEdges[i + 1]});
  }
  return f;
}

}  // namespace

MonitoredPush RunMonitoredPush(ControlledPushRequest q, const prediction::PoseFilterParams& filter_params,
                               const prediction::PerturbationMonitorParams& monitor_params, JsonlLog* log) {
  MonitoredPush out;
  const auto record = [&](double t_s, const prediction::Alert& a) {
    if (log == nullptr) return;
    log->Begin(t_s, "alert").Field("kind", prediction::AlertKindName(a.kind)).Field("onset_s", a.onset_stamp_s)
        .Field("size_m", a.size_m).Field("size_rad", a.size_rad).Field("confidence", a.confidence)
        .Field("frames", a.frames).End();
  };
  const models::BoxModel believed(q.believed);
  prediction::PoseFilter filter(believed, filter_params);
  prediction::PerturbationMonitor monitor(monitor_params);
  out.frame_stamps_s.reserve(1024);
  Eigen::Vector3d f_W = Eigen::Vector3d::Zero();
  const double radius_m = q.task.finger_radius_m;
  out.effective_jumps.assign(q.perturbations.size(), Eigen::Vector3d::Zero());
  double t_prev = -1.0;
  Eigen::Vector3d X_prev = Eigen::Vector3d::Zero();
  q.observer = [&](const World& world, const Readings& r, const control::PushTask& task) {
    // metrics only: what each perturbation really did to the truth over its step
    const Eigen::Vector3d X_now = world.truth().X_WO.vector();
    for (std::size_t i = 0; i < q.perturbations.size(); ++i) {
      const double t_p = q.perturbations[i].t_s;
      if (t_prev >= 0.0 && t_prev <= t_p && t_p < world.time()) {
        out.effective_jumps[i] = X_now - X_prev;
        out.effective_jumps[i](2) = geometry::WrapAngle(out.effective_jumps[i](2));
      }
    }
    t_prev = world.time();
    X_prev = X_now;
    // the finger's force with the task's tare removed, as the task itself sees it
    if (r.force) f_W = r.force->f_W - task.force_tare_N();
    if (r.camera) {
      const prediction::CameraInnovation inn = filter.OnCamera(*r.camera);
      if (inn.valid) {
        out.frame_stamps_s.push_back(inn.stamp_s);
        if (inn.applied) {
          out.nis_sum += inn.nis;
          ++out.nis_frames;
        }
      }
      if (const auto alert = monitor.OnCamera(inn, world.time())) {
        out.alerts.push_back({*alert, out.frame_stamps_s.size() - 1});
        record(world.time(), *alert);
        // the estimate jumps with the object; a re-seed already did
        if (alert->kind == prediction::AlertKind::kPerturbation && !alert->filter_reseeded) {
          filter.ApplyJump(alert->jump, alert->jump_covariance);
        }
      }
    }
    if (r.finger) {
      const prediction::FingerInput in = prediction::MakeFingerInput(*r.finger, f_W, radius_m, task.touching());
      filter.Propagate(in);
      if (const auto alert = monitor.OnContact(in.t_s, in.touching, task.phase() == control::TaskPhase::kPush)) {
        out.alerts.push_back({*alert, out.frame_stamps_s.empty() ? 0 : out.frame_stamps_s.size() - 1});
        record(world.time(), *alert);
      }
    }
  };
  out.push = RunControlledPush(q, log);
  return out;
}

void MonitorBenchOptions::Validate() const {
  internal::CheckedTrials(trials, "--trials");
  if (!(mismatch >= 0.0 && mismatch < 1.0)) {
    throw std::invalid_argument("mismatch must be in [0, 1), got " + internal::Str(mismatch));
  }
  if (perturbations_per_trial < 0 || perturbations_per_trial > 4) {
    throw std::invalid_argument("perturbations_per_trial must be in [0, 4], got " +
                                std::to_string(perturbations_per_trial));
  }
  if (!(unperturbed_share >= 0.0 && unperturbed_share <= 1.0)) {
    throw std::invalid_argument("unperturbed_share must be in [0, 1], got " + internal::Str(unperturbed_share));
  }
  if (!(min_size > 0.0 && min_size < max_size && max_size >= 5.0 && max_size <= 20.0)) {
    throw std::invalid_argument("need 0 < min_size < max_size, 5 <= max_size <= 20, got " + internal::Str(min_size) +
                                ", " + internal::Str(max_size));
  }
  if (window_frames < 1) throw std::invalid_argument("window_frames must be >= 1, got " + std::to_string(window_frames));
  filter.Validate();
  monitor.Validate();
}

double MonitorFigures::latency_frames_median() const {
  if (latencies_frames.empty()) return std::nan("");
  std::vector<int> v = latencies_frames;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

int MonitorFigures::latency_frames_max() const {
  return latencies_frames.empty() ? 0 : *std::max_element(latencies_frames.begin(), latencies_frames.end());
}

MonitorBenchResult RunMonitorBench(const MonitorBenchOptions& options) {
  options.Validate();
  std::vector<models::BoxParams> objects;
  if (options.objects.empty()) {
    objects = models::BuiltinCatalog();
  } else {
    for (const std::string& name : options.objects) objects.push_back(models::ResolveObject(name));
  }
  MonitorBenchResult result;
  const prediction::PerturbationMonitor probe(options.monitor);
  result.step_threshold = probe.step_threshold();
  result.consistency_threshold = probe.consistency_threshold();

  // every (object, trial) pair is independent: threads take them round-robin, results land by index
  const std::size_t per_object = static_cast<std::size_t>(options.trials);
  std::vector<TrialOutcome> outcomes(objects.size() * per_object);
  const int n_threads = internal::WorkerCount(options.threads, outcomes.size(), "monitor bench");
  result.threads = n_threads;
  std::vector<std::thread> pool;
  for (int t = 0; t < n_threads; ++t) {
    pool.emplace_back([&, t] {
      for (std::size_t i = static_cast<std::size_t>(t); i < outcomes.size(); i += static_cast<std::size_t>(n_threads)) {
        outcomes[i] = RunTrial(objects[i / per_object], options, static_cast<int>(i / per_object),
                               static_cast<int>(i % per_object));
      }
    });
  }
  for (std::thread& th : pool) th.join();

  result.all = EmptyFigures("all");
  for (std::size_t k = 0; k < objects.size(); ++k) {
    MonitorFigures f = EmptyFigures(objects[k].name);
    for (std::size_t i = 0; i < per_object; ++i) {
      Accumulate(outcomes[k * per_object + i], f);
      Accumulate(outcomes[k * per_object + i], result.all);
    }
    result.objects.push_back(std::move(f));
  }
  return result;
}

}  // namespace oms::sim
