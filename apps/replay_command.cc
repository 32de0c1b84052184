// `oms replay LOG --html FILE`: the replay viewer — one self-contained HTML page (3D scene + plots) made from an oms
// JSON Lines log (docs/viewer.md).
#include <memory>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "oms/viewer/replay_report.h"

namespace {

struct ReplayOptions {
  std::string log;
  std::string html;
  std::string bundle;
  std::size_t max_samples = oms::viewer::ReplayReportOptions{}.max_samples_per_stream;
};

nlohmann::json RunReplay(const ReplayOptions& o) {
  oms::viewer::ReplayReportOptions options;
  options.max_samples_per_stream = o.max_samples;
  const std::string bundle = o.bundle.empty() ? oms::viewer::DefaultViewerBundlePath() : o.bundle;
  const oms::viewer::ReplayReportSummary s = oms::viewer::WriteReplayReport(o.log, o.html, bundle, options);
  return {{"log", o.log},
          {"html", s.html_path},
          {"html_bytes", s.html_bytes},
          {"log_records", s.log_lines},
          {"events", s.events},
          {"alerts", s.alerts}};
}

const bool registered = oms::cli::RegisterCommand([](CLI::App& app, bool& as_json) {
  auto options = std::make_shared<ReplayOptions>();
  auto* cmd = app.add_subcommand("replay", "write a self-contained HTML replay (3D scene + plots) of an oms log");
  cmd->add_option("LOG", options->log, "an oms JSON Lines log (oms push/simulate --log)")->required();
  cmd->add_option("--html", options->html, "the HTML file to write")->required();
  cmd->add_option("--bundle", options->bundle,
                  "the viewer bundle (default: $OMS_VIEWER_BUNDLE, else ../share/oms/viewer.js beside the program)");
  cmd->add_option("--max-samples", options->max_samples, "display budget per stream (default 10000; events and "
                                                         "alerts are always kept)")
      ->check(CLI::Range(std::size_t{4}, std::size_t{10000000}));
  cmd->add_flag("--json", as_json, "print one JSON object");
  return std::pair<CLI::App*, oms::cli::CommandRunner>(cmd, [options] { return RunReplay(*options); });
});

}  // namespace
