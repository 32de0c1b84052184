// Subcommands that live in their own apps/<name>_command.cc register here; oms_main.cc adds them to the program
// and runs the one the user chose. Each returns one JSON object (printed by main as JSON or `key: value` lines) and
// throws std::exception with a one-line message on bad input (main prints it and exits 1).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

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

}  // namespace oms::cli
