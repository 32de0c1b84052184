#pragma once

#include <array>
#include <cstddef>
#include <istream>
#include <string>
#include <string_view>
#include <vector>

namespace oms::viewer {

/// One stream of an oms JSON Lines log, column-wise (docs/viewer.md). `fields` are the logged field names the
/// viewer uses (fixed per stream, e.g. truth: x_m, y_m, yaw_rad, …); columns[k][i] is field k of sample i in its
/// logged unit, NaN where the record lacks it. `logged` counts the records in the log, before any decimation.
struct ReplayStream {
  std::vector<std::string> fields;
  std::vector<double> t_s;
  std::vector<std::vector<double>> columns;
  std::size_t logged = 0;

  std::size_t size() const { return t_s.size(); }
  /// The column of a field. @throws std::invalid_argument if the stream has no such field.
  const std::vector<double>& Column(std::string_view field) const;
};

/// A record kept whole: an event (stream "event") or an alert (stream "alert", or an event of kind "alert").
/// `record_json` is the record as one JSON object (without "stream").
struct ReplayEvent {
  double t_s = 0.0;
  std::string kind;
  std::string record_json;
};

/// What a log holds for the replay viewer. Poses are planar (x [m], y [m], yaw [rad]) in W; forces in N in W.
struct ReplayLog {
  std::string header_json;  ///< the header record (a JSON object), with defaults filled in (docs/viewer.md)
  ReplayStream truth;       ///< x_m y_m yaw_rad tilt_rad lift_m contact fx_N fy_N fz_N finger_x_m finger_y_m finger_z_m
  ReplayStream force;       ///< the force sensor: fx_N fy_N fz_N
  ReplayStream finger;      ///< the finger sensor: x_m y_m z_m
  ReplayStream camera;      ///< the camera: stamp_s x_m y_m yaw_rad (t is the arrival in the log)
  ReplayStream estimate;    ///< the fused/predicted pose: x_m y_m yaw_rad
  std::vector<double> arm_t_s;                                    ///< arm samples' times [s]
  std::vector<std::vector<std::array<double, 3>>> arm_points_W;   ///< per sample: joint origins p_WJ base→tip [m]
  std::size_t arm_logged = 0;
  std::vector<ReplayEvent> events;  ///< every event, in log order
  std::vector<ReplayEvent> alerts;  ///< every alert, in log order
  std::size_t lines = 0;            ///< records read (header included)
};

/// Reads an oms JSON Lines log (docs/simulator.md "Logs"): a header record first, then samples
/// {"t","stream",…}. Streams other than truth/force/finger/camera/estimate/arm/event/alert are ignored.
/// @throws std::runtime_error naming `source` and the line for: an empty input, a first record that is not the
/// header, a line that is not a JSON object, a sample without a finite "t" or a string "stream", a non-finite pose
/// or force value, times that go backwards within a stream.
ReplayLog ReadReplayLog(std::istream& in, const std::string& source);
/// ReadReplayLog on a file. @throws std::runtime_error if it cannot be opened, or as ReadReplayLog.
ReplayLog ReadReplayLogFile(const std::string& path);

/// Indices (increasing) of at most `max_samples` samples to display: the first and the last sample, and in each of
/// (max_samples − 2)/2 equal index buckets the samples where `key` is smallest and largest (min–max decimation:
/// peaks survive). All indices when key.size() ≤ max_samples. @throws std::invalid_argument if max_samples < 4.
std::vector<std::size_t> DecimationIndices(const std::vector<double>& key, std::size_t max_samples);

/// The log with every stream cut to at most `max_samples` samples by DecimationIndices (keyed on yaw for pose
/// streams, |f| for forces, the index for the finger and the arm). Events and alerts are never dropped; `logged`
/// counts stay. @throws std::invalid_argument if max_samples < 4.
ReplayLog Decimate(const ReplayLog& log, std::size_t max_samples);

struct ReplayReportOptions {
  std::size_t max_samples_per_stream = 10000;  ///< display budget per stream (≥ 4)
};

/// The viewer's data (one JSON object, docs/viewer.md): header, streams column-wise (7 significant digits),
/// the prediction error (estimate − camera at each camera stamp) and camera − truth error, events, alerts,
/// sample counts. Decimates first. Any "</" is written "<\/" so the text can sit inside a <script> element.
std::string ReplayDataJson(const ReplayLog& log, const ReplayReportOptions& options = {});

/// The self-contained report: an HTML page with the data JSON and the viewer bundle (the JavaScript that
/// `web/build.mjs` makes) inline. @throws std::invalid_argument if the bundle is empty or contains "</script".
std::string RenderReplayHtml(const ReplayLog& log, std::string_view bundle_js, const ReplayReportOptions& options = {});

/// Writes `text` to `path` atomically: to `path`.partial, then renamed. @throws std::runtime_error on failure
/// (nothing is left under `path` then).
void WriteFileAtomically(const std::string& path, std::string_view text);

/// Where the viewer bundle is: $OMS_VIEWER_BUNDLE if set, else <dir of the running program>/../share/oms/viewer.js
/// (build/bin/oms → build/share/oms/viewer.js; an installed prefix/bin/oms → prefix/share/oms/viewer.js).
std::string DefaultViewerBundlePath();
/// The bundle's text. @throws std::runtime_error "viewer bundle not built: run scripts/install-web.sh (no <path>)"
/// if the file is missing or empty.
std::string LoadViewerBundle(const std::string& path);

/// What WriteReplayReport did.
struct ReplayReportSummary {
  std::string html_path;
  std::size_t html_bytes = 0;
  std::size_t log_lines = 0;
  std::size_t events = 0;
  std::size_t alerts = 0;
};

/// Reads the log, renders it with the bundle at `bundle_path` and writes `html_path` atomically. The bundle is
/// loaded first, so a missing bundle fails before any work and never leaves a file.
/// @throws std::runtime_error as LoadViewerBundle, ReadReplayLogFile, WriteFileAtomically.
ReplayReportSummary WriteReplayReport(const std::string& log_path, const std::string& html_path,
                                      const std::string& bundle_path = DefaultViewerBundlePath(),
                                      const ReplayReportOptions& options = {});

}  // namespace oms::viewer
