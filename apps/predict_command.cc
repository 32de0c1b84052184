// `oms predict LOG...`: replays recorded pushes (MIT push dataset HDF5 files) through the quasi-static model and
// compares the predicted with the measured object path (docs/replay.md).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "shapes.h"
#include "oms/geometry/polygon.h"
#include "oms/prediction/mit_push_file.h"
#include "oms/prediction/oms_log_replay.h"
#include "oms/sim/log_reader.h"
#include "oms/prediction/push_replay.h"
#include "oms/viewer/replay_report.h"

namespace {

using nlohmann::json;
using oms::prediction::FileReplay;
using oms::prediction::PushReplayParams;
using oms::prediction::PushReplayResult;
using oms::prediction::ReplaySummary;

constexpr double kDeg = 180.0 / std::numbers::pi;

using oms::cli::LoadShapes;

json SummaryJson(const ReplaySummary& s) {
  return {{"count", s.count},
          {"mean_final_error_mm", s.mean_final_error_mm},
          {"median_final_error_mm", s.median_final_error_mm},
          {"mean_final_error_deg", s.mean_final_error_deg},
          {"median_final_error_deg", s.median_final_error_deg},
          {"mean_measured_displacement_mm", s.mean_measured_displacement_mm},
          {"mean_measured_rotation_deg", s.mean_measured_rotation_deg}};
}

json PoseJson(const oms::geometry::Pose2& X) {
  return {{"x_m", X.x()}, {"y_m", X.y()}, {"yaw_deg", X.theta() * kDeg}};
}

json ResultJson(const PushReplayResult& r) {
  json j = SummaryJson(oms::prediction::Summarize({r}));
  j.erase("count");
  j["final_error_mm"] = r.final_error_m * 1e3;
  j["final_error_deg"] = r.final_error_rad * kDeg;
  j["measured_displacement_mm"] = r.measured_displacement_m * 1e3;
  j["measured_rotation_deg"] = r.measured_rotation_rad * kDeg;
  j["predicted_displacement_mm"] = r.predicted_displacement_m * 1e3;
  j["predicted_rotation_deg"] = r.predicted_rotation_rad * kDeg;
  j["initial_gap_mm"] = r.initial_gap_m * 1e3;
  j["duration_s"] = r.t_end_s - r.t_start_s;
  j["pusher_path_mm"] = r.pusher_path_m * 1e3;
  j["steps"] = r.steps;
  j["pushing_steps"] = r.pushing_steps;
  j["slip_fraction"] = r.pushing_steps > 0 ? static_cast<double>(r.slipping_steps) / r.pushing_steps : 0.0;
  j["unconverged_steps"] = r.unconverged_steps;
  j["start_pose"] = PoseJson(r.X_WO_start);
  j["predicted_final_pose"] = PoseJson(r.X_WO_predicted);
  j["measured_final_pose"] = PoseJson(r.X_WO_measured);
  return j;
}

// the aggregate over `results` at the top of `out`, and one summary per shape under "shapes"
void AddSummaries(json& out, const std::vector<std::string>& shapes, const std::vector<PushReplayResult>& results) {
  out.update(SummaryJson(oms::prediction::Summarize(results)));
  std::map<std::string, std::vector<PushReplayResult>> by_shape;
  for (std::size_t i = 0; i < results.size(); ++i) by_shape[shapes[i]].push_back(results[i]);
  json per_shape = json::object();
  for (const auto& [name, list] : by_shape) per_shape[name] = SummaryJson(oms::prediction::Summarize(list));
  out["shapes"] = per_shape;
}

struct PredictOptions {
  std::vector<std::string> logs;
  std::string shapes;
  std::string limit_surface = "exact";
  std::optional<double> mu_finger;         // unset: the calibrated value of the chosen limit surface
  std::optional<double> mu_finger_static;  // unset: equal to mu_finger
  int grid_cells = PushReplayParams{}.grid_cells;
  std::optional<double> max_step_mm;
  std::optional<double> c_mm;  // --limit-surface ellipsoid: its c [mm] (identified); unset: the outline's  // unset: 0.5 mm for MIT files (as calibrated), 0.02 mm for oms logs
  bool calibrate = false;
  std::string reference = "auto";  // oms logs: the object path compared with (auto: truth if logged, else camera)
  std::string html;  // non-empty: an HTML replay per evaluated file (predicted vs measured paths)
};

// FILE.html → FILE-<i>.html (several reports from one --html)
std::string IndexedPath(const std::string& path, std::size_t i) {
  const std::filesystem::path p(path);
  return (p.parent_path() / (p.stem().string() + "-" + std::to_string(i) + p.extension().string())).string();
}

// one recorded push as an oms log the viewer reads (docs/viewer.md): the measured poses as the camera stream, the
// replay's predicted path as the estimate stream, the pusher as the finger, the outline in the header
void WriteRecordedPushLog(const std::string& path, const std::string& source, const std::string& shape,
                          const oms::geometry::Polygon& outline_O, const oms::prediction::PushRecording& rec,
                          const PushReplayResult& r, double pusher_radius_m, const std::string& recorded_by) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  if (!out) throw std::runtime_error("--html: cannot write " + path);
  json outline = json::array();
  Eigen::Vector2d lo = outline_O.vertices().front(), hi = lo;
  for (const auto& v : outline_O.vertices()) {
    outline.push_back({v.x(), v.y()});
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const json header = {{"type", "header"},
                       {"scenario", source},
                       {"object", shape},
                       {"truth", "recorded (" + recorded_by + ")"},
                       {"object_outline_m", outline},
                       {"object_lx_m", hi.x() - lo.x()},
                       {"object_ly_m", hi.y() - lo.y()},
                       {"object_lz_m", 0.013},
                       {"finger_radius_m", pusher_radius_m},
                       {"finger_height_m", 0.0065},
                       {"x0_m", r.X_WO_start.x()},
                       {"y0_m", r.X_WO_start.y()},
                       {"yaw0_rad", r.X_WO_start.theta()},
                       {"t0_unix_s", std::min(rec.t_pusher_s.front(), rec.t_object_s.front())}};
  out << header.dump() << "\n";
  // the dataset's clock is absolute (Unix time): the replay's starts at the recording's first sample
  const double t0 = std::min(rec.t_pusher_s.front(), rec.t_object_s.front());
  for (std::size_t i = 0; i < rec.p_WP.size(); ++i) {
    out << json{{"t", rec.t_pusher_s[i] - t0}, {"stream", "finger"}, {"x_m", rec.p_WP[i].x()}, {"y_m", rec.p_WP[i].y()},
                {"z_m", 0.0065}}.dump() << "\n";
  }
  for (std::size_t i = 0; i < rec.X_WO.size(); ++i) {
    out << json{{"t", rec.t_object_s[i] - t0}, {"stream", "camera"}, {"stamp_s", rec.t_object_s[i] - t0},
                {"x_m", rec.X_WO[i].x()}, {"y_m", rec.X_WO[i].y()}, {"yaw_rad", rec.X_WO[i].theta()}}.dump() << "\n";
  }
  for (std::size_t i = 0; i < r.path_t_s.size(); ++i) {
    out << json{{"t", r.path_t_s[i] - t0}, {"stream", "estimate"}, {"x_m", r.path_X_WO[i].x()},
                {"y_m", r.path_X_WO[i].y()}, {"yaw_rad", r.path_X_WO[i].theta()}, {"source", "predicted"}}.dump()
        << "\n";
  }
  out.flush();
  if (!out) throw std::runtime_error("--html: write failed on " + path);
}

// an oms JSON Lines log (by its name, else by its first byte) rather than an MIT push file (HDF5)
bool IsOmsLog(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".jsonl" || ext == ".ndjson") return true;
  if (ext == ".h5" || ext == ".hdf5") return false;
  std::ifstream in(path, std::ios::binary);
  char c = 0;
  return in.get(c) && c == '{';
}

std::vector<double> CalibrationGrid() {
  // μ_finger from 0 to 0.6 in steps of 0.025: spans the dataset paper's 0.25 with room either side
  std::vector<double> grid;
  for (int i = 0; i <= 24; ++i) grid.push_back(0.025 * i);
  return grid;
}

json RunPredict(const PredictOptions& o) {
  PushReplayParams params;
  params.limit_surface = oms::prediction::ParseLimitSurfaceKind(o.limit_surface);
  params.mu_finger = o.mu_finger.value_or(oms::prediction::CalibratedMuFinger(params.limit_surface));
  params.mu_finger_static = o.mu_finger_static.value_or(params.mu_finger);
  params.grid_cells = o.grid_cells;
  params.max_step_m = o.max_step_mm.value_or(PushReplayParams{}.max_step_m * 1e3) * 1e-3;
  params.min_step_m = std::min(params.min_step_m, params.max_step_m);
  params.record_path = !o.html.empty();
  if (o.c_mm) {
    if (params.limit_surface != oms::prediction::LimitSurfaceKind::kEllipsoid) {
      throw std::invalid_argument("--c-mm sets the ellipsoid's c: use it with --limit-surface ellipsoid");
    }
    params.ellipsoid_c_m = *o.c_mm * 1e-3;
  }
  params.Validate();
  // --html: the viewer bundle first, so a missing one fails before the replays
  const std::string bundle = o.html.empty() ? std::string() : oms::viewer::DefaultViewerBundlePath();
  if (!o.html.empty()) oms::viewer::LoadViewerBundle(bundle);

  // each file: its shapes file (loaded once per path; a bad one fails only the files that need it), then the replay
  std::map<std::string, std::map<std::string, oms::geometry::Polygon>> shape_files;
  std::map<std::string, std::string> shape_file_errors;
  std::vector<FileReplay> replays;
  std::vector<oms::prediction::PushRecording> recordings;  // kept for --calibrate
  std::vector<std::size_t> recording_of;                   // replay index → recording index
  const oms::prediction::LogReference reference = oms::prediction::ParseLogReference(o.reference);
  std::map<std::size_t, json> oms_log_info;  // replay index → what an oms log's replay used
  for (const std::string& log : o.logs) {
    FileReplay f;
    f.path = log;
    if (IsOmsLog(log)) {
      // an oms log: outline, pusher radius and (unless --mu-finger) finger friction from its header
      std::string used;
      // finer steps than the MIT default: the replay's step is first order in the contact's rolling, and the
      // simulated pushes turn the box by tens of degrees (docs/replay.md)
      PushReplayParams log_params = params;
      if (!o.max_step_mm) {
        log_params.max_step_m = oms::prediction::kOmsLogMaxStep_m;
        log_params.min_step_m = std::min(log_params.min_step_m, log_params.max_step_m);
      }
      PushReplayParams p;
      f = oms::prediction::ReplayOmsLog(log, log_params, o.mu_finger.has_value(), reference, &used, &p);
      json info = {{"kind", "oms-log"}, {"reference", used}};
      if (f.result) {
        info["mu_finger"] = p.mu_finger;
        info["mu_finger_static"] = p.mu_finger_static;
        info["pusher_radius_m"] = p.pusher_radius_m;
        info["max_step_mm"] = p.max_step_m * 1e3;
      }
      oms_log_info[replays.size()] = info;
      replays.push_back(std::move(f));
      continue;
    }
    const std::optional<std::string> shapes_path = oms::cli::FindShapesFile(log, o.shapes);
    if (!shapes_path) {
      f.error = log + ": no shapes.json in its directory or the one above (use --shapes FILE)";
      replays.push_back(std::move(f));
      continue;
    }
    if (!shape_files.contains(*shapes_path) && !shape_file_errors.contains(*shapes_path)) {
      try {
        shape_files.emplace(*shapes_path, LoadShapes(*shapes_path));
      } catch (const std::exception& e) {
        shape_file_errors.emplace(*shapes_path, e.what());
      }
    }
    if (const auto bad = shape_file_errors.find(*shapes_path); bad != shape_file_errors.end()) {
      f.error = log + ": " + bad->second;
      replays.push_back(std::move(f));
      continue;
    }
    f = oms::prediction::ReplayMitFile(log, shape_files.at(*shapes_path), params);
    if (f.result && o.calibrate) {
      // the file was just read successfully; read it again for the calibration's own replays
      recordings.push_back(
          oms::prediction::RecordingFromMitFile(oms::prediction::ReadMitPushFile(log)));
      recording_of.push_back(replays.size());
    }
    replays.push_back(std::move(f));
  }

  json files = json::array();
  std::vector<PushReplayResult> results;
  std::vector<std::string> shapes;
  for (std::size_t i = 0; i < replays.size(); ++i) {
    const FileReplay& f = replays[i];
    json j = {{"path", f.path}};
    if (!f.shape.empty()) j["shape"] = f.shape;
    if (const auto info = oms_log_info.find(i); info != oms_log_info.end()) j.update(info->second);
    if (f.result) {
      j.update(ResultJson(*f.result));
      j["dropped_samples"] = f.dropped_samples;
      results.push_back(*f.result);
      shapes.push_back(f.shape);
    } else {
      j["error"] = f.error;
    }
    files.push_back(j);
  }
  if (results.empty()) {
    const std::string first = replays.empty() ? std::string("no input") : replays.front().error;
    throw std::runtime_error("predict: none of the " + std::to_string(replays.size()) +
                             " files could be evaluated; first error: " + first);
  }

  json out = {{"limit_surface", oms::prediction::ToString(params.limit_surface)},
              {"c_mm", std::isfinite(params.ellipsoid_c_m) ? json(params.ellipsoid_c_m * 1e3) : json(nullptr)},
              {"mu_finger", params.mu_finger},
              {"mu_finger_static", params.mu_finger_static},
              {"pusher_radius_m", params.pusher_radius_m},
              {"grid_cells", params.grid_cells},
              {"max_step_mm", params.max_step_m * 1e3},
              {"files_evaluated", static_cast<int>(results.size())},
              {"files_failed", static_cast<int>(replays.size() - results.size())}};
  AddSummaries(out, shapes, results);
  out["files"] = files;

  if (!o.html.empty()) {
    // one report per evaluated file: FILE itself for one, FILE-<i> (i: the file's place in the list) for several
    json reports = json::array();
    for (std::size_t i = 0; i < replays.size(); ++i) {
      const FileReplay& f = replays[i];
      if (!f.result) continue;
      const std::string html = results.size() == 1 ? o.html : IndexedPath(o.html, i);
      const std::string log = html + ".log.jsonl";
      const bool oms_log = oms_log_info.contains(i);
      oms::prediction::PushRecording rec;
      std::optional<oms::geometry::Polygon> outline;
      double pusher_radius_m = params.pusher_radius_m;
      if (oms_log) {
        const oms::sim::SimLog sim_log = oms::sim::ReadSimLogFile(f.path, true);
        rec = oms::prediction::RecordingFromSimLog(sim_log, reference);
        outline.emplace(oms::geometry::Polygon::Rectangle(sim_log.header.Number("object_lx_m"),
                                                          sim_log.header.Number("object_ly_m")));
        pusher_radius_m = oms_log_info.at(i)["pusher_radius_m"].get<double>();
      } else {
        const std::string shapes_path = *oms::cli::FindShapesFile(f.path, o.shapes);
        rec = oms::prediction::RecordingFromMitFile(oms::prediction::ReadMitPushFile(f.path));
        outline.emplace(shape_files.at(shapes_path).at(f.shape));
      }
      try {
        WriteRecordedPushLog(log, f.path, f.shape, *outline, rec, *f.result, pusher_radius_m,
                             oms_log ? "oms log" : "MIT push dataset");
        oms::viewer::WriteReplayReport(log, html, bundle);
      } catch (...) {
        std::filesystem::remove(log);
        throw;
      }
      std::filesystem::remove(log);
      out["files"][i]["html"] = html;
      reports.push_back(html);
    }
    out["html"] = reports;
  }

  if (o.calibrate) {
    // grid search of μ_finger on all evaluated files, and leave-one-out: each file predicted at the μ chosen on
    // the others (docs/replay.md)
    std::vector<oms::prediction::ReplayCase> cases;
    std::vector<std::string> case_shapes;
    // (MIT files only: the oms logs each replay their own object with its own friction)
    for (std::size_t i = 0; i < recordings.size(); ++i) {
      const FileReplay& f = replays[recording_of[i]];
      const std::string shapes_path = *oms::cli::FindShapesFile(f.path, o.shapes);
      cases.push_back({f.path, f.shape, &shape_files.at(shapes_path).at(f.shape), &recordings[i]});
      case_shapes.push_back(f.shape);
    }
    const oms::prediction::MuCalibration cal =
        oms::prediction::CalibrateMuFinger(cases, CalibrationGrid(), params);
    json c = {{"objective", "mean over files of final_error_mm + final_error_deg"},
              {"mu_grid", cal.mu_grid},
              {"objective_per_mu", cal.objective},
              {"mu_best", cal.mu_best}};
    json at_best = json::object();
    AddSummaries(at_best, case_shapes, cal.best_results);
    c["at_mu_best"] = at_best;
    json loo = {{"mu_per_file", cal.loo_mu}};
    AddSummaries(loo, case_shapes, cal.loo_results);
    c["leave_one_out"] = loo;
    out["calibration"] = c;
  }
  return out;
}

const bool registered = oms::cli::RegisterCommand([](CLI::App& app, bool& as_json) {
  auto options = std::make_shared<PredictOptions>();
  auto* cmd = app.add_subcommand("predict", "replay recorded pushes (MIT push dataset HDF5, oms JSON Lines logs) "
                                            "through the quasi-static model and compare with the measured object path");
  cmd->add_option("LOG", options->logs, "recorded push files (.h5 of the MIT push dataset, .jsonl oms logs)")
      ->required();
  cmd->add_option("--reference", options->reference,
                  "oms logs: the object path to compare with: truth (simulation logs), camera, or auto (truth if "
                  "logged, else camera; default)")
      ->check(CLI::IsMember({"auto", "truth", "camera"}));
  cmd->add_option("--shapes", options->shapes,
                  "outlines by shape name (default: shapes.json in the file's directory, else its parent)");
  cmd->add_option("--limit-surface", options->limit_surface, "exact (integrated) or ellipsoid")
      ->check(CLI::IsMember({"exact", "ellipsoid"}));
  cmd->add_option("--mu-finger", options->mu_finger, 
                  "pusher-object friction coefficient (default: MIT files the calibrated 0.225 exact, 0.275 "
                  "ellipsoid; oms logs their object's, from the header or the catalog)");
  cmd->add_option("--mu-finger-static", options->mu_finger_static,
                  "static pusher-object coefficient >= --mu-finger (default: equal to it)");
  cmd->add_option("--c-mm", options->c_mm,
                  "with --limit-surface ellipsoid: the ellipsoid's c = m_max/f_max [mm], e.g. identified by "
                  "oms identify (default: integrated from the outline)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--grid", options->grid_cells, "pressure grid cells per axis (exact limit surface)");
  cmd->add_option("--max-step-mm", options->max_step_mm, "longest replay step of the pusher path [mm] (default 0.5 for MIT files, "
                  "0.02 for oms logs)");
  cmd->add_flag("--calibrate", options->calibrate,
                "also grid-search mu_finger on these files and report leave-one-out errors");
  cmd->add_option("--html", options->html,
                  "write an HTML replay of each evaluated file, predicted vs measured path (several files: "
                  "FILE-<i>.html, i its place in the list)");
  cmd->add_flag("--json", as_json, "print one JSON object");
  return std::pair<CLI::App*, oms::cli::CommandRunner>(cmd, [options] { return RunPredict(*options); });
});

}  // namespace
