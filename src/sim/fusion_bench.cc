#include "oms/sim/fusion_bench.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "oms/prediction/pose_filter.h"
#include "oms/prediction/push_predictor.h"
#include "oms/sim/controlled_push.h"
#include "oms/sim/random.h"
#include "internal/workers.h"

namespace oms::sim {
namespace {

constexpr int kEstimators = 5;
constexpr const char* kNames[kEstimators] = {"filter", "camera_predict", "camera_predict_gated", "tracker",
                                             "filter_force_input"};
constexpr std::uint64_t kFusionTrialStream = 0x667573696f6e0000ULL;  // "fusion"

struct TrialErrors {
  std::vector<double> sq_pos[kEstimators];
  double sq_yaw[kEstimators] = {};
  std::vector<double> trace_t;
  std::vector<double> trace[kEstimators];
};

ControlledPushRequest Trial(const FusionBenchOptions& o, int k) {
  Rng rng(o.seed, kFusionTrialStream + static_cast<std::uint64_t>(k));
  ControlledPushRequest q;
  q.truth = o.object;
  q.world = o.world;
  q.seed = o.seed * 1000003ULL + static_cast<std::uint64_t>(k);
  const BenchPush push = DrawBenchPush(rng);
  q.start = push.start;
  q.goal = push.goal;
  q.believed = PerturbParams(o.object, o.mismatch, q.seed);
  q.believed_uncertainty = o.mismatch;
  q.check_feasibility = false;  // every trial is pushed: the estimators are compared, not the controller
  return q;
}

TrialErrors RunTrial(const FusionBenchOptions& o, int k) {
  ControlledPushRequest q = Trial(o, k);
  const models::BoxModel believed(q.believed);
  prediction::PoseFilter filter(believed);
  prediction::PoseFilterParams force_params;
  force_params.input = prediction::PredictionInput::kFingerForce;
  prediction::PoseFilter filter_force(believed, force_params);
  prediction::CameraPredictor camera(believed);
  prediction::CameraPredictor gated(believed, prediction::PredictionInput::kFingerVelocity, {}, 0.012, 0.12);
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  TrialErrors e;
  double push_start = -1.0;
  q.observer = [&](const World& world, const Readings& r, const control::PushTask& task) {
    if (r.force) f = r.force->f_W - task.force_tare_N();
    if (r.camera) {
      filter.OnCamera(*r.camera);
      filter_force.OnCamera(*r.camera);
      camera.OnCamera(*r.camera);
      gated.OnCamera(*r.camera);
    }
    if (!r.finger) return;
    const prediction::FingerInput in = prediction::MakeFingerInput(*r.finger, f, q.task.finger_radius_m, task.touching());
    filter.Propagate(in);
    filter_force.Propagate(in);
    camera.Propagate(in);
    gated.Propagate(in);
    if (task.phase() != control::TaskPhase::kPush || !filter.initialized() || !camera.initialized()) return;
    if (push_start < 0.0) push_start = world.time();
    const geometry::Pose2& X = world.truth().X_WO;
    const geometry::Pose2 est[kEstimators] = {filter.estimate(), camera.estimate(), gated.estimate(),
                                              task.tracker().estimate(), filter_force.estimate()};
    if (k == 0) e.trace_t.push_back(world.time() - push_start);
    for (int i = 0; i < kEstimators; ++i) {
      const double dp = (est[i].translation() - X.translation()).norm();
      const double dyaw = geometry::WrapAngle(est[i].theta() - X.theta());
      e.sq_pos[i].push_back(dp * dp);
      e.sq_yaw[i] += dyaw * dyaw;
      if (k == 0) e.trace[i].push_back(dp);
    }
  };
  RunControlledPush(q);
  return e;
}

}  // namespace

FusionBenchResult RunFusionBench(const FusionBenchOptions& o) {
  internal::CheckedTrials(o.trials, "fusion bench: trials");
  if (!(o.mismatch >= 0.0 && o.mismatch < 1.0)) throw std::invalid_argument("fusion bench: mismatch must be in [0, 1)");
  std::vector<TrialErrors> per(static_cast<std::size_t>(o.trials));
  const int n_threads = internal::WorkerCount(o.threads, per.size(), "fusion bench");
  std::vector<std::thread> pool;
  std::vector<std::string> errors(static_cast<std::size_t>(n_threads));
  for (int t = 0; t < n_threads; ++t) {
    pool.emplace_back([&, t] {
      try {
        for (int k = t; k < o.trials; k += n_threads) per[static_cast<std::size_t>(k)] = RunTrial(o, k);
      } catch (const std::exception& ex) {
        errors[static_cast<std::size_t>(t)] = ex.what();
      }
    });
  }
  for (auto& th : pool) th.join();
  for (const auto& m : errors) {
    if (!m.empty()) throw std::runtime_error("fusion bench: " + m);
  }
  FusionBenchResult out;
  for (int i = 0; i < kEstimators; ++i) {
    std::vector<double> all;
    double yaw = 0.0;
    for (const auto& e : per) {
      all.insert(all.end(), e.sq_pos[i].begin(), e.sq_pos[i].end());
      yaw += e.sq_yaw[i];
    }
    EstimatorError err;
    err.name = kNames[i];
    std::vector<double> trial_rms;
    for (std::size_t k = 0; k < per.size(); ++k) {
      const auto& v = per[k].sq_pos[i];
      if (v.empty()) continue;
      double sum = 0.0;
      for (double x : v) sum += x;
      trial_rms.push_back(std::sqrt(sum / static_cast<double>(v.size())));
      if (trial_rms.back() > err.worst_trial_rms_position_m) {
        err.worst_trial_rms_position_m = trial_rms.back();
        err.worst_trial = static_cast<int>(k);
      }
    }
    if (!trial_rms.empty()) {
      const auto mid = trial_rms.begin() + static_cast<std::ptrdiff_t>(trial_rms.size() / 2);
      std::nth_element(trial_rms.begin(), mid, trial_rms.end());
      err.median_trial_rms_position_m = *mid;
    }
    if (!all.empty()) {
      double sum = 0.0;
      for (double v : all) sum += v;
      err.rms_position_m = std::sqrt(sum / static_cast<double>(all.size()));
      err.rms_yaw_rad = std::sqrt(yaw / static_cast<double>(all.size()));
      const auto p95 = all.begin() + static_cast<std::ptrdiff_t>(0.95 * static_cast<double>(all.size() - 1));
      std::nth_element(all.begin(), p95, all.end());
      err.p95_position_m = std::sqrt(*p95);
    }
    out.samples = static_cast<long>(all.size());
    out.estimators.push_back(err);
  }
  out.trace_t_s = per[0].trace_t;
  for (int i = 0; i < kEstimators; ++i) out.trace_error_m.push_back(per[0].trace[i]);
  return out;
}

std::string FusionTraceSvg(const FusionBenchResult& r, const std::string& title) {
  constexpr double kW = 800, kH = 420, kL = 70, kR = 190, kT = 40, kB = 50;
  const char* colours[kEstimators] = {"#1f77b4", "#d62728", "#ff7f0e", "#2ca02c", "#9467bd"};
  const double t_max = r.trace_t_s.empty() ? 1.0 : std::max(1e-3, r.trace_t_s.back());
  // the error axis: the 99th percentile of every line, so a few outlier spikes do not flatten the rest
  std::vector<double> all;
  for (const auto& line : r.trace_error_m) all.insert(all.end(), line.begin(), line.end());
  double e_max = 5.0;
  if (!all.empty()) {
    const auto p99 = all.begin() + static_cast<std::ptrdiff_t>(0.99 * static_cast<double>(all.size() - 1));
    std::nth_element(all.begin(), p99, all.end());
    e_max = std::max(1.0, std::ceil(1e3 * *p99));
  }
  const auto X = [&](double t) { return kL + (kW - kL - kR) * t / t_max; };
  const auto Y = [&](double e_mm) { return kT + (kH - kT - kB) * (1.0 - std::min(e_mm, e_max) / e_max); };
  std::ostringstream s;
  s.precision(5);
  s << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << kW << "\" height=\"" << kH
    << "\" font-family=\"sans-serif\" font-size=\"13\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n";
  s << "<text x=\"" << kL << "\" y=\"24\" font-size=\"15\">" << title << "</text>\n";
  for (int g = 0; g <= 5; ++g) {
    const double e = e_max * g / 5.0, y = Y(e);
    s << "<line x1=\"" << kL << "\" x2=\"" << kW - kR << "\" y1=\"" << y << "\" y2=\"" << y
      << "\" stroke=\"#ddd\"/>\n<text x=\"" << kL - 8 << "\" y=\"" << y + 4 << "\" text-anchor=\"end\">" << e
      << "</text>\n";
  }
  for (int g = 0; g <= 5; ++g) {
    const double t = t_max * g / 5.0;
    s << "<text x=\"" << X(t) << "\" y=\"" << kH - kB + 18 << "\" text-anchor=\"middle\">" << std::round(t * 10) / 10
      << "</text>\n";
  }
  s << "<text x=\"" << (kL + kW - kR) / 2 << "\" y=\"" << kH - 12 << "\" text-anchor=\"middle\">time since the push began [s]</text>\n";
  s << "<text transform=\"translate(18," << (kT + kH - kB) / 2 << ") rotate(-90)\" text-anchor=\"middle\">position error [mm]</text>\n";
  for (std::size_t i = 0; i < r.trace_error_m.size(); ++i) {
    s << "<polyline fill=\"none\" stroke-width=\"1.5\" stroke=\"" << colours[i % kEstimators] << "\" points=\"";
    const auto& line = r.trace_error_m[i];
    for (std::size_t k = 0; k < line.size() && k < r.trace_t_s.size(); k += 2) {
      s << X(r.trace_t_s[k]) << "," << Y(1e3 * line[k]) << " ";
    }
    s << "\"/>\n";
    const double ly = kT + 20.0 * static_cast<double>(i) + 10;
    s << "<line x1=\"" << kW - kR + 15 << "\" x2=\"" << kW - kR + 40 << "\" y1=\"" << ly << "\" y2=\"" << ly
      << "\" stroke-width=\"3\" stroke=\"" << colours[i % kEstimators] << "\"/>\n<text x=\"" << kW - kR + 46
      << "\" y=\"" << ly + 4 << "\">" << (i < r.estimators.size() ? r.estimators[i].name : "") << "</text>\n";
  }
  s << "</svg>\n";
  return s.str();
}

}  // namespace oms::sim
