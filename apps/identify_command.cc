// `oms identify LOG...`: identifies c = m_max/f_max, μ_finger and the centre-of-pressure offset from recorded pushes
// (oms JSON Lines logs or MIT push dataset HDF5 files) by robust nonlinear least squares (docs/identification.md).
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "shapes.h"
#include "oms/exploration/online_identification.h"
#include "oms/geometry/polygon.h"
#include "oms/mechanics/ellipsoidal_limit_surface.h"
#include "oms/models/object_catalog.h"
#include "oms/prediction/mit_push_file.h"
#include "oms/prediction/push_replay.h"
#include "oms/sim/log_reader.h"

namespace {

using nlohmann::json;
namespace ex = oms::exploration;

struct IdentifyOptions {
  std::vector<std::string> logs;
  std::string object;
  std::string shapes;
  double window_s = ex::IdentificationOptions{}.window_s;
};

using oms::cli::LoadShapes;

// --shapes, else <dir>/shapes.json, else <dir>/../shapes.json (as `oms predict`)
std::string ShapesFileFor(const std::string& log, const std::string& flag) {
  if (auto found = oms::cli::FindShapesFile(log, flag)) return *found;
  throw std::runtime_error(log + ": no shapes.json in its directory or the one above (use --shapes FILE)");
}

bool IsHdf5(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char sig[8] = {};
  in.read(sig, 8);
  return in.gcount() == 8 && std::string(sig, 8) == std::string("\x89HDF\r\n\x1a\n", 8);
}

// one file made ready for identification: its observations, the object it shows and the reference values
struct Loaded {
  std::string path;
  std::string object;  // catalog name or MIT shape: files of one object are also fitted jointly
  std::string kind;    // "oms-log" or "mit-push"
  ex::PushObservations obs;
  ex::IdentificationOptions options;
  json reference = json::object();
  json result;         // the file's own identification
  bool truncated = false;  // oms log whose last line was cut (ignored)
};

Loaded LoadOmsLog(const std::string& path, const IdentifyOptions& o) {
  Loaded l;
  l.path = path;
  l.kind = "oms-log";
  const oms::sim::SimLog log = oms::sim::ReadSimLogFile(path);
  l.truncated = log.truncated_last_line;
  l.object = o.object.empty() ? log.header.String("object") : o.object;
  if (l.object.empty()) throw std::runtime_error(path + ": the header names no object (use --object NAME)");
  // the outline from the header's dimensions (what the robot sees), centred on the geometric frame G
  const double lx = log.header.Number("object_lx_m"), ly = log.header.Number("object_ly_m");
  const oms::geometry::Polygon outline = oms::geometry::Polygon::Rectangle(lx, ly);
  if (const auto catalog = oms::models::FindCatalogObject(l.object)) {
    l.options.mu_initial = std::clamp(catalog->mu_finger.mu_kinetic, 0.0, 2.0);
    l.reference["catalog_mu_finger_kinetic"] = catalog->mu_finger.mu_kinetic;
    l.reference["catalog_mu_finger_static"] = catalog->mu_finger.mu_static;
  }
  l.reference["c_uniform_pressure_m"] =
      oms::mechanics::EllipsoidalLimitSurface::ForPolygon(outline, Eigen::Vector2d::Zero(), 1.0, 1.0).c();
  l.obs = ex::ObservationsFromSimLog(log, outline, l.options);
  return l;
}

Loaded LoadMitFile(const std::string& path, const IdentifyOptions& o,
                   std::map<std::string, std::map<std::string, oms::geometry::Polygon>>& shape_files) {
  Loaded l;
  l.path = path;
  l.kind = "mit-push";
  const std::string shapes_path = ShapesFileFor(path, o.shapes);
  if (!shape_files.contains(shapes_path)) shape_files.emplace(shapes_path, LoadShapes(shapes_path));
  const std::string shape = o.object.empty() ? oms::prediction::ShapeFromFileName(path) : o.object;
  const auto& shapes = shape_files.at(shapes_path);
  const auto it = shapes.find(shape);
  if (it == shapes.end()) throw std::runtime_error(path + ": shape '" + shape + "' is not in " + shapes_path);
  l.object = shape;
  const oms::prediction::PushRecording rec =
      oms::prediction::RecordingFromMitFile(oms::prediction::ReadMitPushFile(path));
  // Vicon poses at 250 Hz taken as frames at 50 Hz; the objects are uniform steel plates, so the centre of pressure
  // is the outline's centroid by construction and is held there (c and μ_finger are fitted)
  l.obs = ex::ObservationsFromRecording(rec, it->second, oms::prediction::PushReplayParams{}.pusher_radius_m,
                                        1.0 / 50.0, path);
  l.options.fit_offset = false;
  // Vicon poses: far below the simulated camera's noise; the model error dominates (the fit's residual variance
  // rescales the covariance), so the weights only set how yaw trades against position: 1° ≙ 1 mm
  l.options.camera_xy_std_m = 1e-3;
  l.options.camera_yaw_std_rad = 0.017453292519943295;
  l.options.mu_initial = 0.25;
  l.reference["mu_finger_calibrated_exact"] =
      oms::prediction::CalibratedMuFinger(oms::prediction::LimitSurfaceKind::kExact);
  l.reference["mu_finger_calibrated_ellipsoid"] =
      oms::prediction::CalibratedMuFinger(oms::prediction::LimitSurfaceKind::kEllipsoid);
  l.reference["c_limit_surface_m"] =
      oms::mechanics::EllipsoidalLimitSurface::ForPolygon(it->second, it->second.Centroid(), 1.0, 1.0).c();
  l.reference["centroid_m"] = {it->second.Centroid().x(), it->second.Centroid().y()};
  return l;
}

json EstimateJson(const ex::ParameterEstimate& e) {
  json j = {{"value", e.value}, {"std", std::isfinite(e.std) ? json(e.std) : json(nullptr)}};
  if (!e.status.empty()) j["status"] = e.status;
  return j;
}

json ResultJson(const ex::IdentificationResult& r) {
  return {{"c_m", EstimateJson(r.c)},
          {"mu_finger", EstimateJson(r.mu_finger)},
          {"offset_x_m", EstimateJson(r.offset_x)},
          {"offset_y_m", EstimateJson(r.offset_y)},
          {"iterations", r.iterations},
          {"initial_cost", r.initial_cost},
          {"final_cost", r.final_cost},
          {"residual_variance", std::isfinite(r.residual_variance) ? json(r.residual_variance) : json(nullptr)},
          {"rms_position_mm", r.rms_position_m * 1e3},
          {"rms_yaw_deg", r.rms_yaw_rad * 180.0 / 3.141592653589793},
          {"frames_used", r.frames_used},
          {"windows_used", r.windows_used},
          {"windows_skipped", r.windows_skipped},
          {"outlier_frames", r.outlier_frames},
          {"converged", r.converged},
          {"message", r.message}};
}

json RunIdentify(const IdentifyOptions& o) {
  ex::IdentificationOptions base;
  base.window_s = o.window_s;
  base.Validate();
  std::map<std::string, std::map<std::string, oms::geometry::Polygon>> shape_files;
  std::vector<std::optional<Loaded>> loaded;
  json files = json::array();
  int evaluated = 0;
  std::string first_error;
  // each file alone: a bad file is an error entry, the rest are still evaluated
  for (const std::string& path : o.logs) {
    json j = {{"path", path}};
    try {
      if (!std::filesystem::is_regular_file(path)) throw std::runtime_error(path + ": no such file");
      Loaded l = IsHdf5(path) ? LoadMitFile(path, o, shape_files) : LoadOmsLog(path, o);
      l.options.window_s = o.window_s;
      j["kind"] = l.kind;
      j["object"] = l.object;
      l.result = ResultJson(ex::Identify({l.obs}, l.options));
      j.update(l.result);
      j["reference"] = l.reference;
      if (l.truncated) j["truncated_last_line"] = true;
      loaded.emplace_back(std::move(l));
      ++evaluated;
    } catch (const std::exception& e) {
      j["error"] = e.what();
      if (first_error.empty()) first_error = e.what();
      loaded.emplace_back(std::nullopt);
    }
    files.push_back(j);
  }
  if (evaluated == 0) {
    throw std::runtime_error("identify: none of the " + std::to_string(o.logs.size()) +
                             " files could be evaluated; first error: " + first_error);
  }
  // all files of one object jointly
  std::map<std::string, std::vector<const Loaded*>> by_object;
  for (const auto& l : loaded) {
    if (l) by_object[l->object].push_back(&*l);
  }
  json combined = json::object();
  for (const auto& [object, list] : by_object) {
    // one file: its own fit is the joint one
    std::vector<ex::PushObservations> pushes;
    for (const Loaded* l : list) pushes.push_back(l->obs);
    json j = list.size() == 1 ? list.front()->result : ResultJson(ex::Identify(pushes, list.front()->options));
    j["files"] = static_cast<int>(list.size());
    j["reference"] = list.front()->reference;
    combined[object] = j;
  }
  return {{"files_evaluated", evaluated},
          {"files_failed", static_cast<int>(o.logs.size()) - evaluated},
          {"window_s", o.window_s},
          {"combined", combined},
          {"files", files}};
}

const bool registered = oms::cli::RegisterCommand([](CLI::App& app, bool& as_json) {
  auto options = std::make_shared<IdentifyOptions>();
  auto* cmd = app.add_subcommand("identify", "identify c = m_max/f_max, mu_finger and the centre-of-pressure offset "
                                             "from recorded pushes (oms logs or MIT push HDF5 files)");
  cmd->add_option("LOG", options->logs, "oms JSON Lines logs or MIT push files (.h5)")->required();
  cmd->add_option("--object", options->object,
                  "object name (default: the log header's object, or the MIT file name's shape)");
  cmd->add_option("--shapes", options->shapes,
                  "MIT outlines by shape name (default: shapes.json in the file's directory, else its parent)");
  cmd->add_option("--window", options->window_s, "longest contact window, each with its own start pose [s]");
  cmd->add_flag("--json", as_json, "print one JSON object");
  return std::pair<CLI::App*, oms::cli::CommandRunner>(cmd, [options] { return RunIdentify(*options); });
});

}  // namespace
