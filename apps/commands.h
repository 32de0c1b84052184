// Subcommands that live in their own apps/<name>_command.cc register here; oms_main.cc adds them to the program
// and runs the one the user chose. Each returns one JSON object (printed by main as JSON or `key: value` lines) and
// throws std::exception with a one-line message on bad input (main prints it and exits 1).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "oms/geometry/pose2.h"

namespace oms::cli {

/// Runs the parsed subcommand and returns its report.
using CommandRunner = std::function<nlohmann::json()>;
/// Adds one subcommand (options bound to state the factory owns) to `app`, binds `--json` to `as_json`, and
/// returns the subcommand and how to run it.
using CommandFactory = std::function<std::pair<CLI::App*, CommandRunner>(CLI::App& app, bool& as_json)>;

/// The registered factories, in registration order.
inline std::vector<CommandFactory>& Commands() {
  static std::vector<CommandFactory> commands;
  return commands;
}

/// Registers a factory; use as `const bool registered = RegisterCommand(...);` at namespace scope.
inline bool RegisterCommand(CommandFactory factory) {
  Commands().push_back(std::move(factory));
  return true;
}

/// `oms bench monitor` (apps/monitor_command.cc): the perturbation monitor's benchmark as JSON; `object` empty:
/// every catalog object.
/// model_error, false_alarm: NaN keeps the filter's / the monitor's default.
nlohmann::json BenchMonitor(const std::string& object, int trials, long long seed, int threads, double mismatch,
                            int perturbations, double model_error, double false_alarm);

/// A controlled push as `oms push OBJECT --from --to` runs it with its defaults otherwise (apps/oms_main.cc).
struct PushRequest {
  std::string object;                        ///< catalog name or YAML file
  std::string from, to;                      ///< poses "X,Y,YAW" in W [m, m, deg]
  std::string world;                         ///< empty: exact
  long long seed = -1;                       ///< < 0: 1
  double mismatch = 0.0;
  std::string log;                           ///< non-empty: JSON Lines log
  std::string db;                            ///< non-empty: believe the knowledge base's measurements
  std::string camera_calibration = "touch";  ///< touch or none
  long long truth_seed = -1;                 ///< >= 0: the simulated object is the catalog's drawn ±30 % (as oms push)
};
/// `oms push`'s report for `request`. @throws std::exception with a one-line message on bad input.
nlohmann::json ControlledPushReport(const PushRequest& request);
/// "X,Y,YAW" [m, m, deg] as a pose in W. @throws std::invalid_argument naming `flag`.
oms::geometry::Pose2 ParsePoseText(const std::string& text, const char* flag);
/// `oms topple OBJECT`'s report (world empty: mujoco; seed < 0: 1).
nlohmann::json ToppleReport(const std::string& object, const std::string& world, long long seed,
                            const std::string& log);

}  // namespace oms::cli
