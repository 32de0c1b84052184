#pragma once

#include <cstdint>
#include <istream>
#include <map>
#include <string>
#include <vector>

#include "oms/geometry/pose2.h"
#include "oms/sim/sensors.h"

namespace oms::sim {

/// The header record of an oms JSON Lines log (docs/simulator.md): every field as written, numbers and strings kept
/// apart, with typed accessors for the ones identification and replay need.
struct LogHeader {
  std::map<std::string, double> numbers;       ///< numeric fields (SI, units in the names)
  std::map<std::string, std::string> strings;  ///< string fields ("object", "truth", "scenario", …)

  /// The numeric field `key`. @throws std::runtime_error naming the key if the header lacks it.
  double Number(const std::string& key) const;
  /// The string field `key`, or `fallback` if absent.
  std::string String(const std::string& key, const std::string& fallback = "") const;
};

/// One "event" record (perturbations): its time, kind and numeric fields.
struct LogEvent {
  double t_s = 0.0;
  std::string kind;                        ///< "displace", "force_on", "force_off"
  std::map<std::string, double> numbers;   ///< dx_m, dy_m, dyaw_rad, fx_N, fy_N
};

/// One "truth" record: the simulator's ground truth, for test metrics only (never for an estimator).
struct LogTruthSample {
  double t_s = 0.0;
  geometry::Pose2 X_WO;   ///< object pose in W [m, rad]
  bool contact = false;
  Eigen::Vector2d p_WF = Eigen::Vector2d::Zero();  ///< true fingertip centre in W [m]
};

/// An oms log read back: the header and every stream as the sensors delivered it, in file order.
struct SimLog {
  std::string source;                   ///< file name (for messages)
  LogHeader header;
  std::vector<ForceReading> force;      ///< "force" records (stamp_s, fx_N, fy_N, fz_N)
  std::vector<FingerReading> finger;    ///< "finger" records (stamp_s, x_m … vz_mps)
  std::vector<CameraReading> camera;    ///< "camera" records (stamp_s, arrival_s, sequence, x_m, y_m, yaw_rad)
  std::vector<LogEvent> events;
  std::vector<LogTruthSample> truth;    ///< only if read with include_truth; metrics and tests only
  int records = 0;                      ///< lines parsed, header included
  bool truncated_last_line = false;     ///< the final line had no newline and did not parse (a crash mid-write):
                                        ///< it was ignored
};

/// Reads an oms JSON Lines log (the format of JsonlLog / World::SetLog). The first line must be the header
/// {"type":"header",…}; later lines are samples {"t":…,"stream":…}. Unknown streams and unknown fields are ignored
/// (newer logs stay readable). A last line without its newline that does not parse is a truncated write and is
/// ignored (truncated_last_line); any other line that does not parse, or a known stream missing a field, is an
/// error. Numbers are parsed with strtod, so the 17-digit values round-trip exactly.
/// @throws std::runtime_error "<source>:<line>: <problem>" (garbled JSON, missing field, non-finite number, no header).
SimLog ReadSimLog(std::istream& in, const std::string& source = "<stream>", bool include_truth = false);
/// ReadSimLog on a file. @throws std::runtime_error if it cannot be opened, or as ReadSimLog.
SimLog ReadSimLogFile(const std::string& path, bool include_truth = false);

}  // namespace oms::sim
