// `oms bench-monitor` (routed from `oms bench monitor`): the perturbation monitor's benchmark (docs/monitor.md).
// The trials live in the library (oms/sim/monitor_bench.h); this file only binds options and prints figures.
#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "oms/sim/monitor_bench.h"

namespace {

using nlohmann::json;

struct MonitorBenchCli {
  int trials = 50;
  long long seed = 1;
  std::string object;  // empty: every catalog object
  int threads = 0;
  int perturbations = 3;
  double mismatch = 0.2;
  double model_error = std::nan("");      // the monitor's filter: PoseFilterParams::model_error (NaN: its default)
  double false_alarm = std::nan("");      // PerturbationMonitorParams::false_alarm_per_frame (NaN: its default)
};

// NaN (no detections) prints as null, not as a number JSON cannot hold
json NumberOrNull(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json FiguresJson(const oms::sim::MonitorFigures& f) {
  json curve = json::array();
  for (const auto& b : f.curve) {
    if (b.trials == 0) continue;
    curve.push_back({{"kind", b.kind},
                     {"size_low", b.size_low},
                     {"size_high", b.size_high},
                     {"trials", b.trials},
                     {"detection_rate", b.detection_rate()}});
  }
  double size_error_median = std::nan("");
  if (!f.size_errors_mm.empty()) {
    std::vector<double> v = f.size_errors_mm;
    std::sort(v.begin(), v.end());
    size_error_median = v[v.size() / 2];
  }
  json missed = json::array();
  for (const auto& m : f.missed_strong) {
    missed.push_back({{"trial", m.trial},
                      {"kind", m.what.rotation ? "rotation" : "translation"},
                      {"size", m.what.size},
                      {"asked", m.what.asked},
                      {"t_s", m.what.t_s}});
  }
  return {{"object", f.object},
          {"trials", f.trials},
          {"failed_runs", f.failed_runs},
          {"frames", f.frames},
          {"perturbations", f.perturbations},
          {"detection_rate", f.perturbations > 0 ? static_cast<double>(f.detected) / f.perturbations : 0.0},
          {"strong", f.strong},
          {"strong_detection_rate", f.strong_detection_rate()},
          {"soft", f.soft},
          {"soft_detection_rate", f.soft_detection_rate()},
          {"false_alarms", f.false_alarms},
          {"false_alarms_per_1000_frames", f.false_alarms_per_1000_frames()},
          {"late_alerts", f.late_alerts},
          {"unperturbed_frames", f.unperturbed_frames},
          {"unperturbed_false_alarms_per_1000_frames", f.unperturbed_false_alarms_per_1000_frames()},
          {"latency_frames_median", NumberOrNull(f.latency_frames_median())},
          {"latency_frames_max", f.latency_frames_max()},
          {"reseed_detections", f.reseed_alerts},
          {"reduced_by_finger", f.reduced_by_finger},
          {"translation_size_error_mm_median", NumberOrNull(size_error_median)},
          {"wrong_parameters_alerts", f.wrong_parameters_alerts},
          {"lost_contact_alerts", f.lost_contact_alerts},
          {"nis_mean", f.nis_mean()},
          {"curve", curve},
          {"missed_strong", missed}};
}

json RunBenchMonitor(const MonitorBenchCli& cli) {
  oms::sim::MonitorBenchOptions o;
  if (!cli.object.empty()) o.objects.push_back(cli.object);
  o.trials = cli.trials;
  if (cli.seed < 0) throw std::invalid_argument("--seed must be >= 0, got " + std::to_string(cli.seed));
  o.seed = static_cast<std::uint64_t>(cli.seed);
  o.threads = cli.threads;
  o.perturbations_per_trial = cli.perturbations;
  o.mismatch = cli.mismatch;
  if (std::isfinite(cli.model_error)) o.filter.model_error = cli.model_error;
  if (std::isfinite(cli.false_alarm)) o.monitor.false_alarm_per_frame = cli.false_alarm;
  const oms::sim::MonitorBenchResult r = oms::sim::RunMonitorBench(o);
  json j = FiguresJson(r.all);
  j.erase("object");
  j["bench"] = "monitor";
  j["seed"] = o.seed;
  j["trials_per_object"] = o.trials;
  j["mismatch"] = o.mismatch;
  j["model_error"] = o.filter.model_error;
  j["false_alarm_per_frame"] = o.monitor.false_alarm_per_frame;
  j["perturbations_per_trial"] = o.perturbations_per_trial;
  j["threads"] = r.threads;
  j["step_threshold_chi2"] = r.step_threshold;
  j["consistency_threshold_chi2"] = r.consistency_threshold;
  j["objects"] = json::array();
  for (const auto& f : r.objects) j["objects"].push_back(FiguresJson(f));
  return j;
}

}  // namespace

nlohmann::json oms::cli::BenchMonitor(const std::string& object, int trials, long long seed, int threads,
                                      double mismatch, int perturbations, double model_error,
                                      double false_alarm) {
  MonitorBenchCli cli;
  cli.model_error = model_error;
  cli.false_alarm = false_alarm;
  cli.object = object;
  cli.trials = trials;
  cli.seed = seed;
  cli.threads = threads;
  cli.mismatch = mismatch;
  cli.perturbations = perturbations;
  return RunBenchMonitor(cli);
}

namespace {

const bool registered = oms::cli::RegisterCommand([](CLI::App& app, bool& as_json) {
  auto cli = std::make_shared<MonitorBenchCli>();
  auto* cmd = app.add_subcommand("bench-monitor",
                                 "the perturbation monitor on controlled pushes with injected displacements "
                                 "(oms bench monitor): detection rates, false alarms, latency");
  cmd->add_option("--trials", cli->trials, "pushes per object (default 50)");
  cmd->add_option("--seed", cli->seed, "seed of the trials (default 1)");
  cmd->add_option("--object", cli->object, "one catalog name or YAML file (default: every catalog object)");
  cmd->add_option("--threads", cli->threads, "worker threads (default: all cores)");
  cmd->add_option("--perturbations", cli->perturbations, "displacements per perturbed push, 0–4 (default 3)");
  cmd->add_option("--mismatch", cli->mismatch, "believed parameters off by up to ±F (default 0.2)");
  cmd->add_option("--model-error", cli->model_error,
                  "the monitor's filter: relative model error of the predicted motion (default: the filter's)");
  cmd->add_option("--false-alarm", cli->false_alarm,
                  "false perturbation alerts per camera frame the thresholds allow (default: the monitor's)");
  cmd->add_flag("--json", as_json, "print one JSON object");
  return std::pair<CLI::App*, oms::cli::CommandRunner>(cmd, [cli] { return RunBenchMonitor(*cli); });
});

}  // namespace
