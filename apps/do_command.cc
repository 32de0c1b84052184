// `oms parse "SENTENCE"` and `oms do "SENTENCE"`: the Object Model System's front end (seed ch. 3, fig. 3.7). A
// movement sentence selects the model (planar sliding or topple/slide), the object and its properties, and the goal;
// `do` then runs it in the simulator and reports the outcome and the alerts as structured events and sentences
// (docs/action_language.md).
#include <cstdio>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "oms/frontend/action_language.h"
#include "oms/frontend/event_sentences.h"
#include "oms/geometry/pose2.h"
#include "oms/mechanics/push_height_planner.h"
#include "oms/models/object_model.h"

namespace {

using nlohmann::json;
constexpr double kDeg = 180.0 / std::numbers::pi;

// where `oms do` takes the object to be when --from is not given: the thesis' main-job start (fig. 5.8)
constexpr const char* kDefaultStart = "0.96,-0.28,0";

oms::frontend::ActionTask ParseOrThrow(const std::string& sentence) {
  const oms::frontend::ParseResult r = oms::frontend::ParseAction(sentence, oms::frontend::CatalogObjectNames());
  if (!r.ok()) throw std::invalid_argument(r.error.What());
  return *r.task;
}

json TaskJson(const std::string& sentence, const oms::frontend::ActionTask& t) {
  json goal;
  if (t.kind == oms::frontend::ActionKind::kTopple) {
    goal = {{"kind", "topple"}};
  } else if (t.p_W_goal) {
    goal = {{"kind", "place"},
            {"x_m", t.p_W_goal->x()},
            {"y_m", t.p_W_goal->y()},
            {"yaw_deg", t.yaw_goal_rad ? json(*t.yaw_goal_rad * kDeg) : json(nullptr)},
            {"dyaw_deg", t.turn_rad * kDeg}};
  } else {
    goal = {{"kind", t.yaw_goal_rad ? "relative_with_yaw" : "relative"},
            {"dx_m", t.move_W_m.x()},
            {"dy_m", t.move_W_m.y()},
            {"dyaw_deg", t.turn_rad * kDeg},
            {"yaw_deg", t.yaw_goal_rad ? json(*t.yaw_goal_rad * kDeg) : json(nullptr)},
            {"distance_defaulted", t.distance_defaulted}};
  }
  return {{"sentence", sentence},
          {"action", oms::frontend::ActionKindName(t.kind)},
          {"shape", std::string(oms::models::ResolveObjectModel(t.object)->shape())},
          {"model", oms::frontend::ActionModelName(t.kind)},
          {"verb", t.verb},
          {"object", t.object},
          {"object_words", t.object_words},
          {"goal", goal},
          {"frame", "W"},
          {"canonical", oms::frontend::CanonicalSentence(t)}};
}

// the sentence, and how to run a push (`push.object` and `push.to` come from the sentence, `push.from` defaults)
struct DoOptions {
  std::string sentence;
  oms::cli::PushRequest push;
};

std::string PoseText(const oms::geometry::Pose2& X) {
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.17g,%.17g,%.17g", X.x(), X.y(), X.theta() * kDeg);
  return buf;
}

// the pushing controller and the simulator's truths are built on boxes: another shape's model can plan, not run
void RequireBox(const oms::frontend::ActionTask& task) {
  const auto model = oms::models::ResolveObjectModel(task.object);
  if (model->box() != nullptr) return;
  std::string plan;
  if (task.kind == oms::frontend::ActionKind::kTopple) {
    const auto p = oms::mechanics::PlanPushHeight(model->topple_slide(), model->height_m(), Eigen::Vector2d(1.0, 0.0),
                                                  oms::mechanics::PushMode::kTopple);
    char buf[160];
    if (p.feasible) {
      std::snprintf(buf, sizeof buf, "its model plans the topple at %.3f m with %.2f N, ", p.height_m, p.force_N);
    } else {
      std::snprintf(buf, sizeof buf, "its model says it cannot be toppled by one finger (%s), ", p.message.c_str());
    }
    plan = buf;
  }
  throw std::invalid_argument("the " + task.object + " is a " + std::string(model->shape()) + ": " + plan +
                              (plan.empty() ? "the" : "but the") + " pushing controller and the simulator handle boxes only so far; nothing was "
                              "run (see oms describe " + task.object + ", oms plan-height " + task.object + ")");
}

json RunDo(const DoOptions& o) {
  const oms::frontend::ActionTask task = ParseOrThrow(o.sentence);
  RequireBox(task);
  json out = {{"parsed", TaskJson(o.sentence, task)}};
  json events = json::array();  // alerts grouped per kind, then the outcome
  json outcome;
  if (task.kind == oms::frontend::ActionKind::kTopple) {
    if (!o.push.from.empty()) {
      throw std::invalid_argument("--from: a topple runs where `oms topple` puts the box; leave --from out");
    }
    outcome = oms::cli::ToppleReport(task.object, o.push.world, o.push.seed, o.push.log);
    out["reached"] = outcome.at("toppled").get<bool>();
    out["declined"] = !outcome.at("feasible").get<bool>();
  } else {
    oms::cli::PushRequest q = o.push;
    q.object = task.object;
    if (q.from.empty()) q.from = kDefaultStart;
    q.to = PoseText(task.Goal(oms::cli::ParsePoseText(q.from, "--from")));
    outcome = oms::cli::ControlledPushReport(q);
    out["reached"] = outcome.at("reached");
    out["declined"] = outcome.at("declined");
    events = outcome.at("events");
  }
  if (task.kind == oms::frontend::ActionKind::kTopple) {
    events.push_back({{"t_s", outcome.at("duration_s")}, {"kind", "outcome"}, {"text", outcome.at("summary")}});
  }
  // the instance's properties as the controller believed them, each with where it came from: the robot's own
  // measurements (--db) over the catalog
  json properties = json::object();
  if (outcome.contains("believed_sources") && outcome["believed_sources"].is_object()) {
    properties = outcome["believed_sources"];
  } else {
    for (const auto& v : oms::models::ResolveObjectModel(task.object)->Parameters()) {
      properties[v.name] = {{"value", v.value}, {"source", "catalog"}};
    }
  }
  out["properties"] = properties;
  out["summary"] = outcome.at("summary");
  out["events"] = events;
  out["outcome"] = outcome;
  // the plain-text form: the task in the language's own words, then the events
  json lines = json::array({"task: " + oms::frontend::CanonicalSentence(task)});
  for (const auto& e : events) {
    char t[32];
    std::snprintf(t, sizeof t, "t = %5.1f s: ", e.at("t_s").get<double>());
    lines.push_back(t + e.at("text").get<std::string>());
  }
  out["text_lines"] = lines;
  return out;
}

const bool registered_parse = oms::cli::RegisterCommand([](CLI::App& app, bool& as_json) {
  auto sentence = std::make_shared<std::string>();
  auto* cmd = app.add_subcommand("parse", "parse a movement sentence (docs/action_language.md) into the model, the "
                                          "object and the goal, without running it");
  cmd->add_option("SENTENCE", *sentence, "e.g. \"slide the ice tea box 15 cm to the front\"")->required();
  cmd->add_flag("--json", as_json, "print one JSON object");
  return std::pair<CLI::App*, oms::cli::CommandRunner>(cmd, [sentence] {
    return TaskJson(*sentence, ParseOrThrow(*sentence));
  });
});

const bool registered_do = oms::cli::RegisterCommand([](CLI::App& app, bool& as_json) {
  auto o = std::make_shared<DoOptions>();
  auto* cmd = app.add_subcommand("do", "parse a movement sentence and carry it out in the simulator: the parsed task, "
                                       "the outcome, and the alerts as events and sentences");
  cmd->add_option("SENTENCE", o->sentence, "e.g. \"push the cereal box 10 cm left and turn it 30 degrees\"")
      ->required();
  cmd->add_option("--world", o->push.world, "truth backend (default: exact for a push, mujoco for a topple)")
      ->check(CLI::IsMember({"ellipsoid", "exact", "mujoco"}));
  cmd->add_option("--from", o->push.from, std::string("the object's pose X,Y,YAW in W before the push [m, m, deg] "
                                                 "(default ") + kDefaultStart + ")");
  cmd->add_option("--seed", o->push.seed, "random seed (default 1)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--mismatch", o->push.mismatch, "perturb each believed parameter by up to ±F, relative (default 0)")
      ->check(CLI::Range(0.0, 0.99));
  cmd->add_option("--log", o->push.log, "write the run as JSON Lines to this file");
  cmd->add_option("--db", o->push.db, "believe the robot's own measurements stored in this knowledge base");
  cmd->add_option("--truth-seed", o->push.truth_seed, "the simulated object is the catalog's drawn ±30 % with a hidden "
                                                  "centre-of-pressure offset, seeded (as oms push --truth-seed)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--camera-calibration", o->push.camera_calibration, "touch (default) or none, as for oms push")
      ->check(CLI::IsMember({"none", "touch"}));
  cmd->add_flag("--json", as_json, "print one JSON object");
  return std::pair<CLI::App*, oms::cli::CommandRunner>(cmd, [o] { return RunDo(*o); });
});

}  // namespace
