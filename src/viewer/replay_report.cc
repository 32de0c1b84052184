#include "oms/viewer/replay_report.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <system_error>

#include <nlohmann/json.hpp>

#include "internal/format.h"

namespace oms::viewer {
namespace {

using nlohmann::json;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// the logged fields each stream keeps, and which of them a record must carry (finite)
struct StreamSpec {
  std::vector<std::string> fields;
  std::vector<std::string> short_names;  // the viewer's column names
  std::size_t required;                  // the first `required` fields are mandatory
};

const StreamSpec& TruthSpec() {
  static const StreamSpec s{{"x_m", "y_m", "yaw_rad", "tilt_rad", "lift_m", "contact", "fx_N", "fy_N", "fz_N",
                             "finger_x_m", "finger_y_m", "finger_z_m"},
                            {"x", "y", "yaw", "tilt", "lift", "contact", "fx", "fy", "fz", "px", "py", "pz"},
                            3};
  return s;
}
const StreamSpec& ForceSpec() {
  static const StreamSpec s{{"fx_N", "fy_N", "fz_N"}, {"fx", "fy", "fz"}, 2};
  return s;
}
const StreamSpec& FingerSpec() {
  static const StreamSpec s{{"x_m", "y_m", "z_m"}, {"x", "y", "z"}, 2};
  return s;
}
const StreamSpec& CameraSpec() {
  static const StreamSpec s{{"x_m", "y_m", "yaw_rad", "stamp_s"}, {"x", "y", "yaw", "stamp"}, 3};
  return s;
}
const StreamSpec& EstimateSpec() {
  static const StreamSpec s{{"x_m", "y_m", "yaw_rad"}, {"x", "y", "yaw"}, 3};
  return s;
}

ReplayStream EmptyStream(const StreamSpec& spec) {
  ReplayStream s;
  s.fields = spec.fields;
  s.columns.resize(spec.fields.size());
  return s;
}

std::string Where(const std::string& source, std::size_t line) { return source + ":" + std::to_string(line) + ": "; }

// one numeric (or boolean) field of a record; NaN when absent
double NumberField(const json& record, const std::string& key) {
  const auto it = record.find(key);
  if (it == record.end() || it->is_null()) return kNaN;
  if (it->is_boolean()) return it->get<bool>() ? 1.0 : 0.0;
  if (it->is_number()) return it->get<double>();
  return kNaN;
}

void Append(ReplayStream& s, const StreamSpec& spec, double t, const json& record, const std::string& where,
            const std::string& stream) {
  if (!s.t_s.empty() && t < s.t_s.back()) {
    std::ostringstream msg;
    msg << where << "time goes backwards in stream '" << stream << "': " << t << " s after " << s.t_s.back() << " s";
    throw std::runtime_error(msg.str());
  }
  for (std::size_t k = 0; k < spec.fields.size(); ++k) {
    const double v = NumberField(record, spec.fields[k]);
    if (k < spec.required && !std::isfinite(v)) {
      const auto it = record.find(spec.fields[k]);
      throw std::runtime_error(where + "stream '" + stream + "' needs a finite '" + spec.fields[k] + "', got " +
                               (it == record.end() ? std::string("nothing") : it->dump()));
    }
    if (!std::isfinite(v) && k >= spec.required && record.contains(spec.fields[k]) &&
        !record.at(spec.fields[k]).is_null()) {
      throw std::runtime_error(where + "stream '" + stream + "': '" + spec.fields[k] + "' is not a finite number: " +
                               record.at(spec.fields[k]).dump());
    }
    s.columns[k].push_back(v);
  }
  s.t_s.push_back(t);
  ++s.logged;
}

// header defaults: a replay must be able to draw the object and the finger even from an older log
void FillHeaderDefaults(json& header) {
  bool assumed = false;
  for (const char* key : {"object_lx_m", "object_ly_m", "object_lz_m"}) {
    const auto it = header.find(key);
    if (it == header.end() || !it->is_number() || !(it->get<double>() > 0.0)) {
      header[key] = 0.1;
      assumed = true;
    }
  }
  if (assumed) header["object_dimensions_assumed"] = true;
  const auto r = header.find("finger_radius_m");
  if (r == header.end() || !r->is_number() || !(r->get<double>() > 0.0)) header["finger_radius_m"] = 0.01;
}

// the event record without "stream": what the viewer lists
ReplayEvent MakeEvent(double t, const json& record) {
  json copy = record;
  copy.erase("stream");
  ReplayEvent e;
  e.t_s = t;
  const auto kind = record.find("kind");
  e.kind = kind != record.end() && kind->is_string() ? kind->get<std::string>() : std::string();
  e.record_json = copy.dump();
  return e;
}

void AppendNumber(std::string& out, double v) {
  if (!std::isfinite(v)) {
    out += "null";
    return;
  }
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof(buf), v, std::chars_format::general, 7);
  out.append(buf, r.ptr);
}

void AppendArray(std::string& out, const std::vector<double>& values) {
  out += '[';
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (i > 0) out += ',';
    AppendNumber(out, values[i]);
  }
  out += ']';
}

bool AnyFinite(const std::vector<double>& v) {
  return std::any_of(v.begin(), v.end(), [](double x) { return std::isfinite(x); });
}

// {"t":[…],"x":[…],…}: columns that hold no finite value are left out
void AppendStream(std::string& out, const ReplayStream& s, const StreamSpec& spec, bool interpolate) {
  out += "{\"t\":";
  AppendArray(out, s.t_s);
  for (std::size_t k = 0; k < spec.fields.size(); ++k) {
    if (!AnyFinite(s.columns[k])) continue;
    out += ",\"" + spec.short_names[k] + "\":";
    AppendArray(out, s.columns[k]);
  }
  if (interpolate) out += ",\"interpolate\":true";
  out += '}';
}

ReplayStream Pick(const ReplayStream& s, const std::vector<std::size_t>& keep) {
  ReplayStream out;
  out.fields = s.fields;
  out.logged = s.logged;
  out.columns.resize(s.columns.size());
  out.t_s.reserve(keep.size());
  for (const std::size_t i : keep) out.t_s.push_back(s.t_s[i]);
  for (std::size_t k = 0; k < s.columns.size(); ++k) {
    out.columns[k].reserve(keep.size());
    for (const std::size_t i : keep) out.columns[k].push_back(s.columns[k][i]);
  }
  return out;
}

std::vector<double> Magnitude(const ReplayStream& s, std::size_t first) {
  std::vector<double> m(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    double sum = 0.0;
    for (std::size_t k = first; k < first + 3; ++k) {
      const double v = s.columns[k][i];
      if (std::isfinite(v)) sum += v * v;
    }
    m[i] = std::sqrt(sum);
  }
  return m;
}

std::vector<double> IndexKey(std::size_t n) {
  std::vector<double> k(n);
  for (std::size_t i = 0; i < n; ++i) k[i] = static_cast<double>(i);
  return k;
}

// pose of a stream at time t: linear between samples (yaw along the shorter arc), held outside; false if empty
bool PoseAt(const ReplayStream& s, double t, double& x, double& y, double& yaw) {
  if (s.t_s.empty()) return false;
  const auto& xs = s.columns[0];
  const auto& ys = s.columns[1];
  const auto& yaws = s.columns[2];
  const auto it = std::upper_bound(s.t_s.begin(), s.t_s.end(), t);
  if (it == s.t_s.begin()) return false;  // before the stream's first sample: nothing to compare
  const std::size_t i = static_cast<std::size_t>(it - s.t_s.begin()) - 1;
  if (i + 1 >= s.size() || s.t_s[i + 1] <= s.t_s[i]) {
    x = xs[i];
    y = ys[i];
    yaw = yaws[i];
    return true;
  }
  const double a = (t - s.t_s[i]) / (s.t_s[i + 1] - s.t_s[i]);
  x = xs[i] + a * (xs[i + 1] - xs[i]);
  y = ys[i] + a * (ys[i + 1] - ys[i]);
  yaw = yaws[i] + a * std::remainder(yaws[i + 1] - yaws[i], 2.0 * std::numbers::pi);
  return true;
}

// {"t":[camera stamps],"xy_m":[|p_ref − p_camera|],"yaw_rad":[yaw_ref − yaw_camera wrapped]} over the camera samples
void AppendErrorVsCamera(std::string& out, const ReplayStream& camera, const ReplayStream& reference,
                         std::size_t max_samples) {
  ReplayStream e;
  e.fields = {"xy_m", "yaw_rad"};
  e.columns.resize(2);
  const auto& stamp = camera.columns[3];
  for (std::size_t i = 0; i < camera.size(); ++i) {
    const double t = std::isfinite(stamp[i]) ? stamp[i] : camera.t_s[i];
    double x = 0.0;
    double y = 0.0;
    double yaw = 0.0;
    if (!PoseAt(reference, t, x, y, yaw)) continue;
    e.t_s.push_back(t);
    e.columns[0].push_back(std::hypot(x - camera.columns[0][i], y - camera.columns[1][i]));
    e.columns[1].push_back(std::remainder(yaw - camera.columns[2][i], 2.0 * std::numbers::pi));
  }
  const ReplayStream d = Pick(e, DecimationIndices(e.columns[0], max_samples));
  out += "{\"t\":";
  AppendArray(out, d.t_s);
  out += ",\"xy_m\":";
  AppendArray(out, d.columns[0]);
  out += ",\"yaw_rad\":";
  AppendArray(out, d.columns[1]);
  out += '}';
}

std::string HtmlEscape(std::string_view s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace

const std::vector<double>& ReplayStream::Column(std::string_view field) const {
  for (std::size_t k = 0; k < fields.size(); ++k) {
    if (fields[k] == field) return columns[k];
  }
  throw std::invalid_argument("replay stream has no field '" + std::string(field) + "'");
}

namespace {

ReplayLog ReadReplayLogLines(std::istream& in, const std::string& source) {
  ReplayLog log;
  log.truth = EmptyStream(TruthSpec());
  log.force = EmptyStream(ForceSpec());
  log.finger = EmptyStream(FingerSpec());
  log.camera = EmptyStream(CameraSpec());
  log.estimate = EmptyStream(EstimateSpec());
  std::string line;
  std::size_t number = 0;
  bool have_header = false;
  double last_arm_t = -std::numeric_limits<double>::infinity();
  while (std::getline(in, line)) {
    ++number;
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = Where(source, number);
    json record;
    try {
      record = json::parse(line);
    } catch (const json::exception&) {
      throw std::runtime_error(where + "not a JSON object: " + line.substr(0, 60));
    }
    if (!record.is_object()) throw std::runtime_error(where + "not a JSON object: " + line.substr(0, 60));
    ++log.lines;
    // the header comes first, once
    if (!have_header) {
      const auto type = record.find("type");
      if (type == record.end() || *type != "header") {
        throw std::runtime_error(where + "the first record must be the header {\"type\":\"header\",…}, got: " +
                                 line.substr(0, 60));
      }
      FillHeaderDefaults(record);
      log.header_json = record.dump();
      have_header = true;
      continue;
    }
    // every sample: a finite time and a stream name
    const auto t_it = record.find("t");
    const auto stream_it = record.find("stream");
    if (t_it == record.end() || !t_it->is_number() || !std::isfinite(t_it->get<double>())) {
      throw std::runtime_error(where + "a sample needs a finite number \"t\", got " +
                               (t_it == record.end() ? std::string("nothing") : t_it->dump()));
    }
    if (stream_it == record.end() || !stream_it->is_string()) {
      throw std::runtime_error(where + "a sample needs a string \"stream\"");
    }
    const double t = t_it->get<double>();
    const std::string& stream = stream_it->get_ref<const std::string&>();
    if (stream == "truth") {
      Append(log.truth, TruthSpec(), t, record, where, stream);
    } else if (stream == "force") {
      Append(log.force, ForceSpec(), t, record, where, stream);
    } else if (stream == "finger") {
      Append(log.finger, FingerSpec(), t, record, where, stream);
    } else if (stream == "camera") {
      Append(log.camera, CameraSpec(), t, record, where, stream);
    } else if (stream == "estimate") {
      Append(log.estimate, EstimateSpec(), t, record, where, stream);
    } else if (stream == "event") {
      const ReplayEvent e = MakeEvent(t, record);
      (e.kind == "alert" ? log.alerts : log.events).push_back(e);
    } else if (stream == "alert") {
      log.alerts.push_back(MakeEvent(t, record));
    } else if (stream == "arm") {
      // the arm: "points_m": [[x, y, z], ...] joint origins in W, base to fingertip
      const auto pts = record.find("points_m");
      if (pts == record.end() || !pts->is_array() || pts->size() < 2) {
        throw std::runtime_error(where + "stream 'arm' needs \"points_m\": [[x, y, z], …] with ≥ 2 points");
      }
      if (t < last_arm_t) throw std::runtime_error(where + "time goes backwards in stream 'arm'");
      std::vector<std::array<double, 3>> points;
      for (const auto& p : *pts) {
        if (!p.is_array() || p.size() != 3 || !p[0].is_number() || !p[1].is_number() || !p[2].is_number()) {
          throw std::runtime_error(where + "stream 'arm': a point must be [x, y, z] in m, got " + p.dump());
        }
        points.push_back({p[0].get<double>(), p[1].get<double>(), p[2].get<double>()});
      }
      last_arm_t = t;
      log.arm_t_s.push_back(t);
      log.arm_points_W.push_back(std::move(points));
      ++log.arm_logged;
    }
  }
  if (!have_header) throw std::runtime_error(source + ": empty log (no header record)");
  return log;
}

}  // namespace

ReplayLog ReadReplayLog(std::istream& in, const std::string& source) {
  try {
    return ReadReplayLogLines(in, source);
  } catch (const std::runtime_error& e) {
    // the message quotes the line: keep it the one line the programs promise
    throw std::runtime_error(internal::OneLine(e.what()));
  }
}

ReplayLog ReadReplayLogFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the log");
  return ReadReplayLog(in, path);
}

std::vector<std::size_t> DecimationIndices(const std::vector<double>& key, std::size_t max_samples) {
  if (max_samples < 4) {
    throw std::invalid_argument("decimation needs max_samples >= 4, got " + std::to_string(max_samples));
  }
  const std::size_t n = key.size();
  std::vector<std::size_t> keep;
  if (n <= max_samples) {
    keep.resize(n);
    for (std::size_t i = 0; i < n; ++i) keep[i] = i;
    return keep;
  }
  // the first and last sample, then min and max of the key in each bucket of the samples between
  const std::size_t buckets = (max_samples - 2) / 2;
  keep.reserve(max_samples);
  keep.push_back(0);
  const std::size_t inner = n - 2;
  for (std::size_t b = 0; b < buckets; ++b) {
    const std::size_t lo = 1 + b * inner / buckets;
    const std::size_t hi = 1 + (b + 1) * inner / buckets;
    if (lo >= hi) continue;
    std::size_t i_min = lo;
    std::size_t i_max = lo;
    for (std::size_t i = lo; i < hi; ++i) {
      if (key[i] < key[i_min]) i_min = i;  // NaN compares false: never chosen over a number
      if (key[i] > key[i_max]) i_max = i;
    }
    keep.push_back(std::min(i_min, i_max));
    if (i_max != i_min) keep.push_back(std::max(i_min, i_max));
  }
  keep.push_back(n - 1);
  return keep;
}

ReplayLog Decimate(const ReplayLog& log, std::size_t max_samples) {
  ReplayLog out;
  out.header_json = log.header_json;
  out.lines = log.lines;
  out.events = log.events;
  out.alerts = log.alerts;
  out.truth = Pick(log.truth, DecimationIndices(log.truth.columns[2], max_samples));
  out.force = Pick(log.force, DecimationIndices(Magnitude(log.force, 0), max_samples));
  out.finger = Pick(log.finger, DecimationIndices(IndexKey(log.finger.size()), max_samples));
  out.camera = Pick(log.camera, DecimationIndices(log.camera.columns[2], max_samples));
  out.estimate = Pick(log.estimate, DecimationIndices(log.estimate.columns[2], max_samples));
  out.arm_logged = log.arm_logged;
  for (const std::size_t i : DecimationIndices(IndexKey(log.arm_t_s.size()), max_samples)) {
    out.arm_t_s.push_back(log.arm_t_s[i]);
    out.arm_points_W.push_back(log.arm_points_W[i]);
  }
  return out;
}

std::string ReplayDataJson(const ReplayLog& full, const ReplayReportOptions& options) {
  const ReplayLog log = Decimate(full, options.max_samples_per_stream);
  // the time span: every stream, event and alert
  double t0 = std::numeric_limits<double>::infinity();
  double t1 = -std::numeric_limits<double>::infinity();
  for (const ReplayStream* s : {&log.truth, &log.force, &log.finger, &log.camera, &log.estimate}) {
    if (s->t_s.empty()) continue;
    t0 = std::min(t0, s->t_s.front());
    t1 = std::max(t1, s->t_s.back());
  }
  for (const auto* list : {&log.events, &log.alerts}) {
    for (const ReplayEvent& e : *list) {
      t0 = std::min(t0, e.t_s);
      t1 = std::max(t1, e.t_s);
    }
  }
  if (!log.arm_t_s.empty()) {
    t0 = std::min(t0, log.arm_t_s.front());
    t1 = std::max(t1, log.arm_t_s.back());
  }
  if (!std::isfinite(t0)) {
    t0 = 0.0;
    t1 = 1.0;
  }
  if (t1 <= t0) t1 = t0 + 1e-3;

  std::string out;
  out.reserve(1 << 20);
  out += "{\"format\":\"oms-replay-1\",\"header\":" + log.header_json;
  out += ",\"t0\":";
  AppendNumber(out, t0);
  out += ",\"t1\":";
  AppendNumber(out, t1);
  out += ",\"truth\":";
  AppendStream(out, log.truth, TruthSpec(), true);
  out += ",\"force\":";
  AppendStream(out, log.force, ForceSpec(), false);
  out += ",\"finger\":";
  AppendStream(out, log.finger, FingerSpec(), false);
  out += ",\"camera\":";
  AppendStream(out, log.camera, CameraSpec(), false);
  out += ",\"estimate\":";
  AppendStream(out, log.estimate, EstimateSpec(), true);
  // errors from the full streams (the camera samples are compared with the undecimated estimate and truth)
  if (full.estimate.size() > 0 && full.camera.size() > 0) {
    out += ",\"error\":";
    AppendErrorVsCamera(out, full.camera, full.estimate, options.max_samples_per_stream);
  }
  if (full.truth.size() > 0 && full.camera.size() > 0) {
    out += ",\"camera_error\":";
    AppendErrorVsCamera(out, full.camera, full.truth, options.max_samples_per_stream);
  }
  out += ",\"arm\":{\"t\":";
  AppendArray(out, log.arm_t_s);
  out += ",\"points\":[";
  for (std::size_t i = 0; i < log.arm_points_W.size(); ++i) {
    if (i > 0) out += ',';
    out += '[';
    for (std::size_t k = 0; k < log.arm_points_W[i].size(); ++k) {
      if (k > 0) out += ',';
      const auto& p = log.arm_points_W[i][k];
      out += '[';
      AppendNumber(out, p[0]);
      out += ',';
      AppendNumber(out, p[1]);
      out += ',';
      AppendNumber(out, p[2]);
      out += ']';
    }
    out += ']';
  }
  out += "]}";
  for (const auto& [name, list] : {std::pair{"events", &log.events}, std::pair{"alerts", &log.alerts}}) {
    out += ",\"" + std::string(name) + "\":[";
    for (std::size_t i = 0; i < list->size(); ++i) {
      if (i > 0) out += ',';
      out += (*list)[i].record_json;
    }
    out += ']';
  }
  // how many samples the log held and how many are shown
  const std::map<std::string, std::pair<std::size_t, std::size_t>> counts = {
      {"truth", {full.truth.logged, log.truth.size()}},     {"force", {full.force.logged, log.force.size()}},
      {"finger", {full.finger.logged, log.finger.size()}},  {"camera", {full.camera.logged, log.camera.size()}},
      {"estimate", {full.estimate.logged, log.estimate.size()}}, {"arm", {full.arm_logged, log.arm_t_s.size()}}};
  std::string logged = "{";
  std::string kept = "{";
  for (const auto& [name, c] : counts) {
    if (c.first == 0) continue;
    if (logged.size() > 1) {
      logged += ',';
      kept += ',';
    }
    logged += "\"" + name + "\":" + std::to_string(c.first);
    kept += "\"" + name + "\":" + std::to_string(c.second);
  }
  out += ",\"counts\":" + logged + "},\"kept\":" + kept + "}}";
  // the text sits inside <script>: "</" only occurs inside JSON strings, where "<\/" means the same
  std::string safe;
  safe.reserve(out.size());
  for (std::size_t i = 0; i < out.size(); ++i) {
    safe += out[i];
    if (out[i] == '<' && i + 1 < out.size() && out[i + 1] == '/') safe += '\\';
  }
  return safe;
}

std::string RenderReplayHtml(const ReplayLog& log, std::string_view bundle_js, const ReplayReportOptions& options) {
  if (bundle_js.find_first_not_of(" \t\r\n") == std::string_view::npos) {
    throw std::invalid_argument("viewer bundle is empty");
  }
  std::string lower(bundle_js.size(), '\0');
  std::transform(bundle_js.begin(), bundle_js.end(), lower.begin(),
                 [](char c) { return static_cast<char>(std::tolower(static_cast<unsigned char>(c))); });
  if (lower.find("</script") != std::string::npos) {
    throw std::invalid_argument("viewer bundle contains \"</script\": it cannot be inlined");
  }
  const json header = json::parse(log.header_json);
  const std::string object = header.contains("object") && header["object"].is_string()
                                 ? header["object"].get<std::string>() : std::string("object");
  std::string html;
  html += "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n";
  html += "<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n";
  html += "<meta name=\"generator\" content=\"oms replay\">\n";
  html += "<title>oms replay — " + HtmlEscape(object) + "</title>\n</head>\n<body>\n";
  html += "<script id=\"oms-data\" type=\"application/json\">";
  html += ReplayDataJson(log, options);
  html += "</script>\n<script>\n";
  html += bundle_js;
  html += "\n</script>\n</body>\n</html>\n";
  return html;
}

void WriteFileAtomically(const std::string& path, std::string_view text) {
  const std::string partial = path + ".partial";
  {
    std::ofstream out(partial, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(path + ": cannot write (cannot create " + partial + ")");
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.close();
    if (!out) {
      std::error_code ignored;
      std::filesystem::remove(partial, ignored);
      throw std::runtime_error(path + ": write failed (disk full?)");
    }
  }
  std::error_code ec;
  std::filesystem::rename(partial, path, ec);
  if (ec) {
    std::error_code ignored;
    std::filesystem::remove(partial, ignored);
    throw std::runtime_error(path + ": cannot rename " + partial + " to it: " + ec.message());
  }
}

std::string DefaultViewerBundlePath() {
  if (const char* env = std::getenv("OMS_VIEWER_BUNDLE"); env != nullptr && *env != '\0') return env;
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return "share/oms/viewer.js";
  return (exe.parent_path() / ".." / "share" / "oms" / "viewer.js").lexically_normal().string();
}

std::string LoadViewerBundle(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string text;
  if (in) text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  if (text.find_first_not_of(" \t\r\n") == std::string::npos) {
    throw std::runtime_error("viewer bundle not built: run scripts/install-web.sh (no " + path + ")");
  }
  return text;
}

ReplayReportSummary WriteReplayReport(const std::string& log_path, const std::string& html_path,
                                      const std::string& bundle_path, const ReplayReportOptions& options) {
  const std::string bundle = LoadViewerBundle(bundle_path);
  const ReplayLog log = ReadReplayLogFile(log_path);
  const std::string html = RenderReplayHtml(log, bundle, options);
  WriteFileAtomically(html_path, html);
  ReplayReportSummary s;
  s.html_path = html_path;
  s.html_bytes = html.size();
  s.log_lines = log.lines;
  s.events = log.events.size();
  s.alerts = log.alerts.size();
  return s;
}

}  // namespace oms::viewer
