// The oms command-line program: a thin layer over the library. Every subcommand builds one JSON object; with --json
// it is printed as JSON on stdout, otherwise as `key: value` lines. Errors: one line on stderr, exit 1 (bad input)
// or 2 (bad usage).
#include <cmath>
#include <numbers>
#include <optional>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <iostream>
#include <stdexcept>
#include <string>
#include <thread>
#include <tuple>
#include <utility>
#include <vector>
#include <algorithm>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "internal/format.h"
#include "internal/workers.h"
#include "oms/exploration/estimate.h"
#include "oms/frontend/event_sentences.h"
#include "oms/exploration/finger_procedures.h"
#include "oms/knowledge/estimate_store.h"
#include "oms/mechanics/exact_limit_surface.h"
#include "oms/mechanics/limit_surface_comparison.h"
#include "oms/mechanics/pressure_distribution.h"
#include "oms/mechanics/push_height_planner.h"
#include "oms/models/box_model.h"
#include "oms/models/object_catalog.h"
#include "oms/models/object_model.h"
#include "oms/models/quasi_static_push.h"
#include "oms/robot/reach.h"
#include "oms/sim/controlled_push.h"
#include "oms/sim/fusion_bench.h"
#include "oms/sim/jsonl_log.h"
#include "oms/sim/monitor_bench.h"
#include "oms/sim/random.h"
#include "oms/sim/topple_slide_run.h"
#include "oms/sim/truth_comparison.h"
#include "oms/sim/world.h"
#include "oms/viewer/replay_report.h"

namespace {

using nlohmann::json;
using oms::models::BoxModel;
using oms::models::BoxParams;

json Vec(const Eigen::Vector3d& v) { return json::array({v.x(), v.y(), v.z()}); }
json Vec(const Eigen::Vector2d& v) { return json::array({v.x(), v.y()}); }

double Finite(double v, const char* flag) {
  if (!std::isfinite(v)) throw std::invalid_argument(std::string(flag) + " must be a finite number");
  return v;
}

// The report, whole or not at all: made in memory first. Text that is not UTF-8 (a garbled path quoted back) is
// written with U+FFFD in JSON, and every text value as one line.
void Print(const json& j, bool as_json) {
  constexpr auto kReplace = json::error_handler_t::replace;
  std::string text;
  if (as_json) {
    text = j.dump(-1, ' ', false, kReplace) + "\n";
  } else {
    for (const auto& [k, v] : j.items())
      text += k + ": " + (v.is_string() ? oms::internal::OneLine(v.get<std::string>()) : v.dump(-1, ' ', false, kReplace)) + "\n";
  }
  std::cout << text;
}

json ObjectJson(const BoxParams& p) {
  const BoxModel model(p);
  return {{"name", p.name},
          {"shape", "box"},
          {"dimensions_m", Vec(p.dimensions_m)},
          {"mass_kg", p.mass_kg},
          {"com_offset_m", Vec(p.com_offset_m)},
          {"mu_table_static", p.mu_table.mu_static},
          {"mu_table_kinetic", p.mu_table.mu_kinetic},
          {"mu_finger_static", p.mu_finger.mu_static},
          {"mu_finger_kinetic", p.mu_finger.mu_kinetic},
          {"weight_N", p.weight_N()},
          {"f_max_N", model.limit_surface().f_max()},
          {"m_max_Nm", model.limit_surface().m_max()},
          {"c_m", model.limit_surface().c()}};
}

std::string OutcomeName(oms::mechanics::StaticOutcome o) {
  using oms::mechanics::StaticOutcome;
  switch (o) {
    case StaticOutcome::kNone: return "none";
    case StaticOutcome::kSlide: return "slide";
    case StaticOutcome::kTopple: return "topple";
    case StaticOutcome::kSlideAndTopple: return "slide_and_topple";
    case StaticOutcome::kLiftOff: return "lift_off";
  }
  return "unknown";
}

json PredictStatic(const BoxModel& model, oms::models::Face face, double height, double force, double offset) {
  // beyond a meganewton the products of the model overflow long before they mean anything for a box
  if (!(force >= 0.0 && force <= 1e6)) {
    throw std::invalid_argument("--force must be in [0, 1e6] N, got " + oms::internal::Str(force));
  }
  const auto fp = model.PointOnFace(face, offset, height);
  const Eigen::Vector3d f_O(force * fp.n_in_O.x(), force * fp.n_in_O.y(), 0.0);
  const auto pred = model.topple_slide().Predict(fp.p_OP, f_O);
  const Eigen::Vector3d dir(fp.n_in_O.x(), fp.n_in_O.y(), 0.0);
  json j = {{"object", model.params().name},
            {"face", std::string(oms::models::FaceName(face))},
            {"point_O_m", Vec(fp.p_OP)},
            {"force_O_N", Vec(f_O)},
            {"outcome", OutcomeName(pred.outcome)},
            {"normal_force_N", pred.normal_force_N},
            {"center_of_pressure_O_m", Vec(pred.p_OZ)},
            {"friction_required_N", pred.friction_required_N},
            {"friction_available_N", pred.friction_available_N},
            {"slide_force_N", model.topple_slide().CalcSlideForce(dir)},
            {"topple_force_N", nullptr}};
  const double ft = model.topple_slide().CalcToppleForce(fp.p_OP, dir);
  if (std::isfinite(ft)) j["topple_force_N"] = ft;
  if (pred.axis) {
    j["rotation_axis"] = {{"point_O_m", Vec(pred.axis->point_O)},
                          {"direction_O", Vec(pred.axis->direction_O)},
                          {"pivot_vertices", std::vector<int>(pred.axis->pivot_vertices.begin(), pred.axis->pivot_vertices.end())}};
  } else {
    j["rotation_axis"] = nullptr;
  }
  return j;
}

// an Object Model that is not a box (through the association map): its shape and parameters
json ShapeObjectJson(const oms::models::ObjectModel& m) {
  json j = {{"name", m.name()}, {"shape", std::string(m.shape())}, {"height_m", m.height_m()}};
  for (const auto& v : m.Parameters()) j[v.name] = v.value;
  j["weight_N"] = m.mass_kg() * oms::models::kGravity;
  return j;
}

// the pushing height of a model that is not a box: it has no faces, the push goes along +x of O
json ShapePlanHeight(const oms::models::ObjectModel& m, const std::string& mode, double finger_diameter) {
  oms::mechanics::PushHeightOptions opt;
  opt.finger_diameter_m = finger_diameter;
  const auto pm = mode == "slide" ? oms::mechanics::PushMode::kSlide : oms::mechanics::PushMode::kTopple;
  const auto plan = oms::mechanics::PlanPushHeight(m.topple_slide(), m.height_m(), Eigen::Vector2d(1.0, 0.0), pm, opt);
  return {{"object", m.name()},
          {"shape", std::string(m.shape())},
          {"mode", mode},
          {"push_direction_O", json::array({1.0, 0.0})},
          {"feasible", plan.feasible},
          {"height_m", plan.feasible ? json(plan.height_m) : json(nullptr)},
          {"force_N", plan.feasible ? json(plan.force_N) : json(nullptr)},
          {"force_low_N", plan.force_low_N},
          {"force_high_N", plan.force_high_N},
          {"h_min_m", plan.h_min_m},
          {"h_max_m", plan.h_max_m},
          {"message", plan.message}};
}

json PlanHeight(const BoxModel& model, const std::string& mode, double finger_diameter, oms::models::Face face) {
  oms::mechanics::PushHeightOptions opt;
  opt.finger_diameter_m = finger_diameter;
  const auto fp = model.PointOnFace(face, 0.0, 0.5 * model.params().dimensions_m.z());
  const auto m = mode == "slide" ? oms::mechanics::PushMode::kSlide : oms::mechanics::PushMode::kTopple;
  const auto plan = oms::mechanics::PlanPushHeight(model.topple_slide(), model.params().dimensions_m.z(), fp.n_in_O, m, opt);
  json j = {{"object", model.params().name},
            {"mode", mode},
            {"face", std::string(oms::models::FaceName(face))},
            {"feasible", plan.feasible},
            {"height_m", nullptr},
            {"force_N", nullptr},
            {"force_low_N", plan.force_low_N},
            {"force_high_N", plan.force_high_N},
            {"h_min_m", plan.h_min_m},
            {"h_max_m", plan.h_max_m},
            {"message", plan.message}};
  if (plan.feasible) {
    j["height_m"] = plan.height_m;
    j["force_N"] = plan.force_N;
  }
  return j;
}

json LimitSurfaceReport(const BoxModel& model, int grid, int samples) {
  if (grid < 2 || grid > 2048) throw std::invalid_argument("--grid must be in [2, 2048], got " + std::to_string(grid));
  if (samples < 1 || samples > 1000000) throw std::invalid_argument("--samples must be in [1, 1e6], got " + std::to_string(samples));
  const auto& p = model.params();
  const double mu = p.mu_table.mu_kinetic;
  const auto pressure = p.com_offset_m.head<2>().isZero()
                            ? oms::mechanics::PressureDistribution::Uniform(model.support_O(), p.weight_N(), grid)
                            : oms::mechanics::PressureDistribution::Linear(model.support_O(), Eigen::Vector2d::Zero(),
                                                                           p.weight_N(), grid);
  const oms::mechanics::ExactLimitSurface exact(pressure, mu);
  const auto dev = oms::mechanics::CompareLimitSurfaces(exact, model.limit_surface(), samples);
  // each face at its centre (the foot of O): how much more the exact surface turns the object than the ellipse,
  // near a translation (closed form, per unit of the contact's lateral speed) and at the finger cone's two edges
  // (μ_k of the finger; docs/limit_surface.md, "Turning at a contact")
  json faces = json::array();
  const Eigen::Matrix2d J = model.CalcPressureSecondMoment();
  const double c = model.limit_surface().c();
  const double mu_f = p.mu_finger.mu_kinetic;
  // (none for a frictionless finger: its cone has no edges to compare)
  const std::vector<oms::mechanics::FaceTurning> turnings =
      mu_f > 0.0 ? oms::mechanics::CompareTurningAtFaces(exact, model.limit_surface(), model.support_O(), mu_f)
                 : std::vector<oms::mechanics::FaceTurning>{};
  for (const auto& f : turnings) {
    const double r = f.p_OC.norm();
    const double c2_h = f.n_in_O.dot(J * f.n_in_O);
    json edge_turns = json::array();
    for (const auto* turn : {&f.plus, &f.minus}) {
      if (!turn->converged) throw std::runtime_error("limit-surface: the exact turn at a face did not converge");
      edge_turns.push_back({{"side", turn == &f.plus ? "+t" : "-t"},
                            {"turn_exact_per_m", turn->turn_exact_per_m},
                            {"turn_ellipsoid_per_m", turn->turn_ellipsoid_per_m},
                            {"lateral_exact", turn->lateral_exact},
                            {"lateral_ellipsoid", turn->lateral_ellipsoid}});
    }
    faces.push_back({{"edge", f.edge},
                     {"n_in_O", {f.n_in_O.x() + 0.0, f.n_in_O.y() + 0.0}},  // no −0
                     {"r_m", r},
                     {"c_m", c},
                     {"c_translation_m", std::sqrt(c2_h)},
                     {"near_translation_turn_ratio", (c * c + r * r) / (c2_h + r * r)},
                     {"mu_finger", mu_f},
                     {"cone_edge", edge_turns}});
  }
  return {{"object", p.name},
          {"grid", grid},
          {"samples", dev.samples},
          {"faces", faces},
          {"ellipsoid_f_max_N", model.limit_surface().f_max()},
          {"ellipsoid_m_max_Nm", model.limit_surface().m_max()},
          {"exact_f_max_N", exact.f_max()},
          {"exact_m_max_Nm", exact.m_max()},
          {"twist_angle_mean_deg", dev.mean_deg},
          {"twist_angle_p95_deg", dev.p95_deg},
          {"twist_angle_max_deg", dev.max_deg}};
}

json Push(const BoxModel& model, double offset, double speed, double duration) {
  if (!(speed > 0) || speed > 1.0) throw std::invalid_argument("--speed must be in (0, 1] m/s, got " + std::to_string(speed));
  if (!(duration > 0) || duration > 600) throw std::invalid_argument("--duration must be in (0, 600] s, got " + std::to_string(duration));
  oms::models::PushRolloutOptions opt;
  opt.duration_s = duration;
  const auto r = oms::models::RollOutStraightPush(model, oms::geometry::Pose2(), oms::models::Face::kNegX, offset,
                                                  Eigen::Vector2d(speed, 0.0), opt);
  return {{"object", model.params().name},
          {"offset_m", offset},
          {"speed_mps", speed},
          {"duration_s", r.duration_s},
          {"final_pose", {r.X_WO_final.x(), r.X_WO_final.y(), r.X_WO_final.theta()}},
          {"final_yaw_deg", r.X_WO_final.theta() * 180.0 / std::numbers::pi},
          {"finger_travel_m", r.finger_travel_m},
          {"finger_slip_m", r.slip_distance_m},
          {"contact_lost", r.contact_lost},
          {"steps", r.steps}};
}

json Demo() {
  json objects = json::array();
  for (const auto& p : oms::models::BuiltinCatalog()) {
    const BoxModel model(p);
    json o = ObjectJson(p);
    const json slide = PlanHeight(model, "slide", 0.02, oms::models::Face::kNegX);
    const json topple = PlanHeight(model, "topple", 0.02, oms::models::Face::kNegX);
    o["plan_slide"] = slide;
    o["plan_topple"] = topple;
    // check each feasible plan against the static model: a force just past the sliding force at the slide height
    // slides; the planned force at the topple height topples
    if (slide["feasible"].get<bool>()) {
      const double f = 1.05 * model.topple_slide().CalcSlideForce(Eigen::Vector3d::UnitX());
      o["check_slide"] = PredictStatic(model, oms::models::Face::kNegX, slide["height_m"].get<double>(), f, 0.0)["outcome"];
    }
    if (topple["feasible"].get<bool>()) {
      o["check_topple"] = PredictStatic(model, oms::models::Face::kNegX, topple["height_m"].get<double>(),
                                        1.02 * topple["force_N"].get<double>(), 0.0)["outcome"];
    }
    o["push_centre"] = Push(model, 0.0, 0.05, 2.0);
    o["push_offset_1cm"] = Push(model, 0.01, 0.05, 2.0);
    objects.push_back(o);
  }
  return {{"demo", "box object model on the built-in catalog"}, {"objects", objects}};
}

// the demo as a short report a person reads
void PrintDemoText(const json& demo) {
  std::printf("oms demo: the box Object Model on the built-in catalog (SI units)\n");
  for (const auto& o : demo["objects"]) {
    const auto& d = o["dimensions_m"];
    std::printf("\n%s: %.3f x %.3f x %.3f m, %.3f kg, f_max %.3f N, m_max %.4f N m, c %.4f m\n",
                o["name"].get<std::string>().c_str(), d[0].get<double>(), d[1].get<double>(), d[2].get<double>(),
                o["mass_kg"].get<double>(), o["f_max_N"].get<double>(), o["m_max_Nm"].get<double>(),
                o["c_m"].get<double>());
    for (const char* mode : {"slide", "topple"}) {
      const json& plan = o[std::string("plan_") + mode];
      if (plan["feasible"].get<bool>()) {
        std::printf("  %-6s only: %s (static model at that height: %s)\n", mode,
                    plan["message"].get<std::string>().c_str(),
                    o[std::string("check_") + mode].get<std::string>().c_str());
      } else {
        std::printf("  %-6s only: not possible (%s)\n", mode, plan["message"].get<std::string>().c_str());
      }
    }
    const json& a = o["push_centre"];
    const json& b = o["push_offset_1cm"];
    std::printf("  push 2 s at 5 cm/s on face -x: through the centre of pressure -> x %+.4f m, yaw %+.2f deg;"
                " 1 cm off-centre -> x %+.4f m, y %+.4f m, yaw %+.2f deg, finger slip %.4f m\n",
                a["final_pose"][0].get<double>(), a["final_yaw_deg"].get<double>(), b["final_pose"][0].get<double>(),
                b["final_pose"][1].get<double>(), b["final_yaw_deg"].get<double>(), b["finger_slip_m"].get<double>());
  }
}

// runs a scripted scenario; the log goes to a temporary file renamed into place only when the run completes
// runs `run` with a JSON Lines log on `log_path` (none if empty). The log is written to FILE.partial and renamed when
// complete, so a failed run never leaves a truncated file under the asked name
template <typename Run>
void WithLog(const std::string& log_path, Run&& run) {
  if (log_path.empty()) {
    run(nullptr);
    return;
  }
  const std::string tmp = log_path + ".partial";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::invalid_argument("--log: cannot write " + tmp);
    oms::sim::JsonlLog log(out);
    try {
      run(&log);
    } catch (...) {
      out.close();
      std::filesystem::remove(tmp);
      throw;
    }
    out.flush();
    if (!out) throw std::runtime_error("--log: write failed on " + tmp);
  }
  std::filesystem::rename(tmp, log_path);
}

// WithLog, then the self-contained HTML replay of the log when `html` is set (docs/viewer.md): the viewer bundle is
// checked before the run, so a missing one fails at once; without --log the log goes to a temporary file next to
// the report. Returns the report's path, or null.
template <typename Run>
json WithLogAndHtml(std::string log_path, const std::string& html, Run&& run) {
  if (html.empty()) {
    WithLog(log_path, run);
    return nullptr;
  }
  const std::string bundle = oms::viewer::DefaultViewerBundlePath();
  oms::viewer::LoadViewerBundle(bundle);
  const bool temporary = log_path.empty();
  if (temporary) log_path = html + ".log.jsonl";
  WithLog(log_path, run);
  try {
    oms::viewer::WriteReplayReport(log_path, html, bundle);
  } catch (...) {
    if (temporary) std::filesystem::remove(log_path);
    throw;
  }
  if (temporary) std::filesystem::remove(log_path);
  return html;
}

json Simulate(const std::string& path, const std::string& world, long long seed, const std::string& log_path,
              const std::string& html) {
  oms::sim::Scenario s = oms::sim::LoadScenario(path);
  if (!world.empty()) s.truth = oms::sim::ParseTruthKind(world);
  if (seed >= 0) s.seed = static_cast<std::uint64_t>(seed);
  s.Validate();
  if (s.controlled) {
    // the controller drives the finger to the scenario's goal
    oms::sim::ControlledPushResult c;
    std::int64_t records = 0;
    const json report = WithLogAndHtml(log_path, html, [&](oms::sim::JsonlLog* log) {
      c = oms::sim::RunControlledScenario(s, log);
      records = log ? log->records() : 0;
    });
    const double deg = 180.0 / std::numbers::pi;
    return {{"scenario", path},
            {"object", s.object.name},
            {"world", std::string(oms::sim::TruthKindName(s.truth))},
            {"seed", s.seed},
            {"controlled", true},
            {"goal", {{"x_m", s.goal->x()}, {"y_m", s.goal->y()}, {"yaw_deg", s.goal->theta() * deg}}},
            {"final_pose", {{"x_m", c.final_pose.x()}, {"y_m", c.final_pose.y()}, {"yaw_deg", c.final_pose.theta() * deg}}},
            {"distance_pushed_m", (c.final_pose.translation() - s.initial_pose.translation()).norm()},
            {"reached", c.reached},
            {"declined", c.declined},
            {"end_reason", c.end_reason},
            {"final_error_mm", 1e3 * c.final_error_m},
            {"final_error_deg", c.final_error_rad * deg},
            {"faces_touched", c.faces_touched},
            {"finger_slip_fraction", c.finger_slip_fraction},
            {"contact_time_s", c.push_time_s},
            {"duration_s", c.duration_s},
            {"log", log_path.empty() ? json(nullptr) : json(log_path)},
            {"log_records", records},
            {"html", report}};
  }
  oms::sim::RunSummary r;
  const json report = WithLogAndHtml(log_path, html, [&](oms::sim::JsonlLog* log) { r = oms::sim::RunScripted(s, log); });
  const double deg = 180.0 / std::numbers::pi;
  return {{"scenario", path},
          {"object", s.object.name},
          {"world", std::string(oms::sim::TruthKindName(s.truth))},
          {"seed", s.seed},
          {"final_pose", {{"x_m", r.final_pose.x()}, {"y_m", r.final_pose.y()}, {"yaw_deg", r.final_pose.theta() * deg}}},
          {"distance_pushed_m", r.distance_pushed_m},
          {"yaw_change_deg", r.yaw_change_rad * deg},
          {"contact_time_s", r.contact_time_s},
          {"max_tilt_deg", r.max_tilt_rad * deg},
          {"finger_travel_m", r.finger_travel_m},
          {"duration_s", static_cast<double>(r.steps) * s.dt_s},
          {"samples", {{"truth", r.truth_samples}, {"force", r.force_samples}, {"finger", r.finger_samples},
                       {"camera", r.camera_samples}}},
          {"log", log_path.empty() ? json(nullptr) : json(log_path)},
          {"log_records", r.log_records},
          {"html", report}};
}

// the three truths on the standard pushes: final poses and their differences
json BenchTruths() {
  using oms::sim::TruthKind;
  const double deg = 180.0 / std::numbers::pi;
  json cases = json::array();
  for (const auto& c : oms::sim::StandardPushCases()) {
    json row = {{"object", c.object}, {"offset_fraction", c.offset_fraction}, {"push_m", c.push_m},
                {"speed_mps", c.speed_mps}};
    oms::sim::PushOutcome out[3];
    const TruthKind kinds[3] = {TruthKind::kEllipsoid, TruthKind::kExact, TruthKind::kMujoco};
    for (int k = 0; k < 3; ++k) {
      out[k] = oms::sim::RunPushCase(c, kinds[k]);
      row[std::string(oms::sim::TruthKindName(kinds[k]))] = {
          {"x_m", out[k].final_pose.x()}, {"y_m", out[k].final_pose.y()},
          {"yaw_change_deg", out[k].yaw_change_rad * deg}, {"max_tilt_deg", out[k].max_tilt_rad * deg}};
    }
    auto diff = [&](int a, int b) {
      return json{{"position_mm", 1e3 * (out[a].final_pose.translation() - out[b].final_pose.translation()).norm()},
                  {"yaw_deg", (out[a].yaw_change_rad - out[b].yaw_change_rad) * deg}};
    };
    row["exact_minus_mujoco"] = diff(1, 2);
    row["exact_minus_ellipsoid"] = diff(1, 0);
    cases.push_back(row);
  }
  return {{"bench", "truths"}, {"cases", cases}};
}


constexpr double kDeg = 180.0 / std::numbers::pi;

// exactly n finite comma-separated numbers, e.g. "X,Y,Z"
std::vector<double> ParseNumbers(const std::string& text, std::size_t n, const char* flag, const char* form) {
  std::vector<double> v;
  std::size_t pos = 0;
  while (true) {
    const std::size_t end = text.find(',', pos);
    const std::string part = text.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
    std::size_t used = 0;
    double x = 0.0;
    try {
      x = std::stod(part, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != part.size() || !std::isfinite(x)) break;
    v.push_back(x);
    if (end == std::string::npos) {
      if (v.size() == n) return v;
      break;
    }
    pos = end + 1;
  }
  throw std::invalid_argument(std::string(flag) + ": expected " + form + ", got '" + text + "'");
}

// `oms reach`: the arm brings its fingertip to a point in W, finger down, around spherical obstacles
json Reach(const std::string& target, const std::vector<std::string>& obstacles, const std::string& urdf) {
  oms::robot::ReachRequest q;
  const std::vector<double> p = ParseNumbers(target, 3, "reach", "X,Y,Z in metres");
  q.p_WT_goal = Eigen::Vector3d(p[0], p[1], p[2]);
  for (const std::string& o : obstacles) {
    const std::vector<double> v = ParseNumbers(o, 4, "--obstacle", "X,Y,Z,R in metres");
    if (!(v[3] > 0.0)) throw std::invalid_argument("--obstacle: the radius must be > 0, got '" + o + "'");
    q.obstacles.push_back(oms::robot::ReachObstacle{Eigen::Vector3d(v[0], v[1], v[2]), v[3]});
  }
  q.urdf_path = urdf;
  const oms::robot::ReachResult r = oms::robot::RunReach(q);
  const auto finite_or_null = [](double x) { return std::isfinite(x) ? json(x) : json(nullptr); };
  return {{"reached", r.reached},
          {"status", oms::robot::ToString(r.status)},
          {"message", std::string(r.message)},
          {"target_m", {p[0], p[1], p[2]}},
          {"final_m", {r.p_WT_final.x(), r.p_WT_final.y(), r.p_WT_final.z()}},
          {"position_error_mm", r.position_error_mm},
          {"orientation_error_deg", r.orientation_error_deg},
          {"min_obstacle_clearance_m", finite_or_null(r.min_obstacle_clearance_m)},
          {"min_safety_clearance_m", finite_or_null(r.min_safety_clearance_m)},
          {"min_joint_limit_margin_deg", r.min_joint_limit_margin_deg},
          {"duration_s", r.duration_s}};
}

// "A,B,…": exactly n comma-separated finite numbers, or nothing
std::optional<std::vector<double>> ParseNumbers(const std::string& text, std::size_t n) {
  std::vector<double> v;
  std::size_t pos = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t end = text.find(',', pos);
    if ((i + 1 < n) != (end != std::string::npos)) return std::nullopt;
    const std::string part = text.substr(pos, end == std::string::npos ? std::string::npos : end - pos);
    std::size_t used = 0;
    double x = 0.0;
    try {
      x = std::stod(part, &used);
    } catch (const std::exception&) {
      return std::nullopt;
    }
    if (used == 0 || used != part.size() || !std::isfinite(x)) return std::nullopt;
    v.push_back(x);
    pos = end + 1;
  }
  return v;
}

// "X,Y,YAW" [m, m, deg] in W: a pose on a table near the robot (|X|, |Y| <= 100 m), a yaw of at most one turn
oms::geometry::Pose2 ParsePose(const std::string& text, const char* flag) {
  const auto v = ParseNumbers(text, 3);
  if (!v || !(std::abs((*v)[0]) <= 100.0) || !(std::abs((*v)[1]) <= 100.0) || !(std::abs((*v)[2]) <= 360.0)) {
    throw std::invalid_argument(std::string(flag) + ": expected X,Y,YAW (metres, metres, degrees; |X|, |Y| <= 100, "
                                "|YAW| <= 360), got '" + text + "'");
  }
  return {(*v)[0], (*v)[1], (*v)[2] / kDeg};
}

// "XMIN,XMAX,YMIN,YMAX" [m] in W, a non-empty rectangle
std::pair<Eigen::Vector2d, Eigen::Vector2d> ParseWorkspace(const std::string& text) {
  const auto v = ParseNumbers(text, 4);
  if (!v || !((*v)[0] < (*v)[1]) || !((*v)[2] < (*v)[3])) {
    throw std::invalid_argument("--workspace: expected XMIN,XMAX,YMIN,YMAX in metres with XMIN < XMAX and YMIN < YMAX, "
                                "got '" + text + "'");
  }
  return {Eigen::Vector2d((*v)[0], (*v)[2]), Eigen::Vector2d((*v)[1], (*v)[3])};
}

json PoseJson(const oms::geometry::Pose2& X) {
  return {{"x_m", X.x()}, {"y_m", X.y()}, {"yaw_deg", X.theta() * kDeg}};
}

json ControlledPushJson(const oms::sim::ControlledPushRequest& q, const oms::sim::ControlledPushResult& r) {
  json j = {{"object", q.truth.name},
            {"world", std::string(oms::sim::TruthKindName(q.world))},
            {"seed", q.seed},
            {"from", PoseJson(q.start)},
            {"to", PoseJson(q.goal)},
            {"reached", r.reached},
            {"declined", r.declined},
            {"end_reason", r.end_reason},
            {"final_pose", PoseJson(r.final_pose)},
            {"final_error_mm", 1e3 * r.final_error_m},
            {"final_error_deg", r.final_error_rad * kDeg},
            {"duration_s", r.duration_s},
            {"push_time_s", r.push_time_s},
            {"faces_touched", r.faces_touched},
            {"faces_touched_estimated", r.faces_touched_estimated},
            {"finger_slip_fraction", r.finger_slip_fraction},
            {"cone_limited_fraction", r.cone_limited_fraction},
            {"late_turn_deg", r.late_turn_rad * kDeg},
            {"yaw_excursion_deg", r.yaw_excursion_rad * kDeg},
            {"face_choices", r.face_choices},
            {"disturbed_beyond_reach", r.disturbed_beyond_reach},
            {"replan_predicted_error_mm", r.face_choices > 0 ? json(1e3 * r.replan_predicted_error_m) : json(nullptr)},
            {"replan_predicted_error_deg", r.face_choices > 0 ? json(r.replan_predicted_error_rad * kDeg) : json(nullptr)},
            {"turn_gain", r.turn_gain},
            {"turn_gain_pairs", r.turn_gain_pairs},
            {"point_gain", r.point_gain},
            {"point_gain_pairs", r.point_gain_pairs},
            // what the controller believed (the truth perturbed by --mismatch), against the truth
            {"believed_dimensions_m",
             {q.believed.dimensions_m.x(), q.believed.dimensions_m.y(), q.believed.dimensions_m.z()}},
            {"believed_mu_finger", {q.believed.mu_finger.mu_static, q.believed.mu_finger.mu_kinetic}},
            {"camera_outliers_rejected", r.camera_outliers_rejected},
            {"readings_rejected", r.readings_rejected},
            {"max_contact_force_N", r.max_contact_force_N},
            {"force_limit_N", r.force_limit_N},
            {"max_finger_speed_mps", r.max_finger_speed_mps},
            {"workspace_m", {{"x_min", q.workspace_min_W_m.x()}, {"x_max", q.workspace_max_W_m.x()},
                             {"y_min", q.workspace_min_W_m.y()}, {"y_max", q.workspace_max_W_m.y()}}},
            {"workspace_exceeded_m", r.workspace_exceeded_m},
            {"predicted_error_mm", 1e3 * r.feasibility.predicted_error_m},
            {"predicted_error_deg", r.feasibility.predicted_error_rad * kDeg},
            {"predicted_late_turn_deg", r.feasibility.predicted_late_turn_rad * kDeg},
            {"predicted_yaw_excursion_deg", r.feasibility.predicted_yaw_excursion_rad * kDeg}};
  j["reason"] = r.declined ? json(r.feasibility.reason) : json(nullptr);
  // what the planner chose to push (face −1: the task chose by its own planned paths)
  const oms::control::PushTaskParams& plan = r.feasibility.task;
  j["plan"] = {{"face", plan.face_edge},
               {"push_angle_deg", plan.push_angle_rad * kDeg},
               {"homing_gain", plan.controller.homing_gain},
               {"guidance", oms::control::ToString(plan.controller.guidance)},
               {"candidates_tried", r.feasibility.candidates_tried}};
  j["extra_distance_m"] = r.declined && r.feasibility.extra_distance_m > 0 ? json(r.feasibility.extra_distance_m)
                                                                           : json(nullptr);
  j["arm"] = r.arm_used ? json{{"start_tilt_deg", r.arm_tilt_deg},
                               {"max_tilt_deg", r.max_tilt_deg},
                               {"max_joint_speed_rad_s", r.max_joint_speed_rad_s},
                               {"min_joint_limit_margin_deg", r.min_joint_limit_margin_deg},
                               {"max_orientation_error_deg", r.max_orientation_error_deg},
                               {"max_tip_speed_shortfall_mps", r.max_tip_speed_shortfall_mps},
                               {"force_rms_error_N", r.force_rms_error_N},
                               {"joint_impedance", q.arm_options.joint_impedance},
                               {"max_deflection_mm", r.max_arm_deflection_mm}}
                        : json(nullptr);
  return j;
}

// Which object instance the simulator pushes and what the controller believes of it (--truth-seed, --db).
struct BeliefOptions {
  long long truth_seed = -1;  ///< >= 0: the truth is the catalog object drawn ±30 % (exploration::DrawExplorationTruth)
  std::string db;             ///< non-empty: the belief takes the robot's own measurements from this knowledge base
};

struct Instance {
  BoxParams truth;                                        // the simulated object (its offset hidden, see below)
  Eigen::Vector2d true_cop_offset_m = Eigen::Vector2d::Zero();
  BoxParams belief;                                       // what the controller starts from (before --mismatch)
  bool belief_is_truth = true;                            // no --truth-seed, no --db: the historical behaviour
  json sources = nullptr;                                 // with --db: where each believed value came from
};

Instance ResolveInstance(const std::string& object, const BeliefOptions& b) {
  Instance in;
  const BoxParams catalog = oms::models::ResolveObject(object);
  in.truth = catalog;
  if (b.truth_seed >= 0) {
    in.truth = oms::exploration::DrawExplorationTruth(catalog, static_cast<std::uint64_t>(b.truth_seed));
    // the drawn centre of mass is the exact world's hidden offset: the camera sees the box, not its pressure centre
    in.true_cop_offset_m = in.truth.com_offset_m.head<2>() - catalog.com_offset_m.head<2>();
    in.truth.com_offset_m = catalog.com_offset_m;
  }
  in.belief = catalog;
  in.belief_is_truth = b.truth_seed < 0 && b.db.empty();
  if (!b.db.empty()) {
    if (!std::filesystem::exists(b.db)) throw std::invalid_argument("--db: no such knowledge base: " + b.db);
    const auto store = oms::knowledge::EstimateStore::Open(b.db);
    std::vector<oms::knowledge::ParamSource> sources;
    in.belief = oms::knowledge::ApplyMeasured(catalog, store.Latest(catalog.name), &sources);
    in.sources = json::object();
    for (const auto& src : sources) in.sources[src.parameter] = {{"value", src.value}, {"source", src.source}};
  }
  return in;
}

// --camera-calibration: "none" leaves the camera's calibration error to the estimators' priors; "touch" first has
// the robot touch its calibration box at the workspace centre, in a world of the same kind with the simulator's
// default sensors (those the pushes use), and corrects every frame of the push by what it measured
// (docs/exploration_finger.md, "Camera calibration")
struct CameraCalibrationChoice {
  std::string method = "none";
  oms::exploration::CameraCalibration cal;
};

// what is left of the calibration error after the touch calibration, per axis and in rotation: the priors of the
// estimators, a 1-σ size, not tuned (measured in `exact`: 0.1–0.2 mm at the box, ≤ 0.81 mm at the workspace's far
// corners, ≤ 0.04°; in `mujoco` 0.68 mm at the box: docs/exploration_finger.md, section 3)
constexpr double kCalibrationResidualStd_m = 5e-4;
constexpr double kCalibrationResidualStd_rad = 0.05 / kDeg;

CameraCalibrationChoice CalibrateCameraFor(const std::string& method, oms::sim::TruthKind kind, std::uint64_t seed) {
  CameraCalibrationChoice c;
  c.method = method;
  if (method == "none") return c;
  if (method != "touch") throw std::invalid_argument("--camera-calibration must be none or touch, got '" + method + "'");
  oms::exploration::FingerProcedureOptions o;
  o.world = kind;
  o.seed = oms::sim::StreamSeed(seed, 0x63616c6962ULL);  // "calib"
  c.cal = oms::exploration::CalibrateCamera(o);
  if (!c.cal.ok) throw std::runtime_error("the camera calibration by touch failed: " + c.cal.status);
  return c;
}

void ApplyCameraCalibration(const CameraCalibrationChoice& c, oms::sim::ControlledPushRequest& q) {
  if (c.method != "touch") return;
  oms::control::UseCameraCalibration(q.task, c.cal.X_hatW_W, kCalibrationResidualStd_m, kCalibrationResidualStd_rad);
}

// the calibration and, from the simulator's truth (the default camera's error), what it left: at the calibration
// box, and the largest over the workspace the control benchmark's goals span (x 0.2–1.3 m, y −0.8–0.3 m)
json CameraCalibrationJson(const CameraCalibrationChoice& c) {
  if (c.method != "touch") return {{"method", c.method}};
  const oms::geometry::Pose2 X_true = oms::sim::CameraParams{}.calibration_offset;
  const oms::geometry::Pose2 R = c.cal.X_hatW_W.Inverse() * X_true;  // a corrected frame reads R · X_WO
  const auto residual = [&](const Eigen::Vector2d& p) { return (R * p - p).norm(); };
  double worst = 0.0;
  for (const double x : {0.2, 1.3}) {
    for (const double y : {-0.8, 0.3}) worst = std::max(worst, residual(Eigen::Vector2d(x, y)));
  }
  return {{"method", c.method},
          {"x_mm", 1e3 * c.cal.X_hatW_W.x()},
          {"y_mm", 1e3 * c.cal.X_hatW_W.y()},
          {"yaw_deg", c.cal.X_hatW_W.theta() * kDeg},
          {"touches", c.cal.touches},
          {"rms_gap_mm", 1e3 * c.cal.rms_residual_m},
          {"duration_s", c.cal.duration_s},
          {"residual_at_box_mm", 1e3 * residual(c.cal.X_WO_box.translation())},
          {"residual_workspace_max_mm", 1e3 * worst},
          {"residual_yaw_deg", R.theta() * kDeg}};
}

oms::control::TurnModel ParseTurnModel(const std::string& name) {
  if (name == "ellipsoid") return oms::control::TurnModel::kEllipsoid;
  if (name == "cone-edge") return oms::control::TurnModel::kConeEdgeFit;
  if (name == "exact-local") return oms::control::TurnModel::kExactLocal;
  throw std::invalid_argument("--turn-model must be ellipsoid, cone-edge or exact-local, got '" + name +
                              "'");
}

// --turn-gain: learn (the law adapts its turn gain to the camera during the push) or fixed (the model's)
bool ParseTurnGain(const std::string& name) {
  if (name == "learn") return true;
  if (name == "fixed") return false;
  throw std::invalid_argument("--turn-gain must be learn or fixed, got '" + name + "'");
}

// --nonholonomic-point: learn (the law learns where the point it steers really is) or model (c²/r)
bool ParseNonholonomicPoint(const std::string& name) {
  if (name == "learn") return true;
  if (name == "model") return false;
  throw std::invalid_argument("--nonholonomic-point must be learn or model, got '" + name + "'");
}

json ControlledPush(const std::string& object, const std::string& from, const std::string& to,
                    const std::string& world, long long seed, double mismatch, bool force, const std::string& log_path,
                    bool arm, bool impedance, const std::string& estimator, const BeliefOptions& belief,
                    const std::string& html, int plan_exact_checks, double plan_saturation_weight,
                    const std::string& camera_calibration, const std::string& workspace = "",
                    const std::string& turn_model = "ellipsoid", const std::string& turn_gain = "learn",
                    const std::string& point = "learn", int plan_exact_rescues = 8,
                    double plan_excursion_weight = 0.0, int plan_noise_checks = 2) {
  oms::sim::ControlledPushRequest q;
  q.task.controller.turn_model = ParseTurnModel(turn_model);
  q.task.adapt_turn_gain = ParseTurnGain(turn_gain);
  q.task.adapt_point = ParseNonholonomicPoint(point);
  if (!workspace.empty()) std::tie(q.workspace_min_W_m, q.workspace_max_W_m) = ParseWorkspace(workspace);
  q.plan_exact_checks = plan_exact_checks;
  q.plan_noise_checks = plan_noise_checks;
  q.plan_exact_rescues = plan_exact_rescues;
  q.plan_saturation_weight = plan_saturation_weight;
  q.plan_excursion_weight = plan_excursion_weight;
  q.task.estimator = oms::control::ParsePoseEstimator(estimator);
  const Instance inst = ResolveInstance(object, belief);
  q.truth = inst.truth;
  q.true_cop_offset_m = inst.true_cop_offset_m;
  q.start = ParsePose(from, "--from");
  q.goal = ParsePose(to, "--to");
  q.world = world.empty() ? oms::sim::TruthKind::kExact : oms::sim::ParseTruthKind(world);
  q.seed = seed >= 0 ? static_cast<std::uint64_t>(seed) : 1;
  q.believed = oms::sim::PerturbParams(inst.belief_is_truth ? q.truth : inst.belief, mismatch, q.seed);
  q.believed_uncertainty = mismatch;
  q.run_declined = force;
  q.arm = arm || impedance;
  q.arm_options.joint_impedance = impedance;
  const CameraCalibrationChoice calibration = CalibrateCameraFor(camera_calibration, q.world, q.seed);
  ApplyCameraCalibration(calibration, q);
  oms::sim::ControlledPushResult r;
  // the perturbation monitor watches the push alongside (its own filter; it changes nothing in the control) and
  // its alerts go to the log and the report
  oms::sim::MonitoredPush m;
  const json report = WithLogAndHtml(log_path, html, [&](oms::sim::JsonlLog* log) {
    m = oms::sim::RunMonitoredPush(q, oms::prediction::PoseFilterParams{},
                                   oms::prediction::PerturbationMonitorParams{}, log);
  });
  r = m.push;
  json j = ControlledPushJson(q, r);
  j["camera_calibration"] = CameraCalibrationJson(calibration);
  j["html"] = report;
  json alerts = json::array();
  for (const auto& a : m.alerts) {
    alerts.push_back({{"t_s", a.alert.t_s},
                      {"text", oms::frontend::DescribeAlert(a.alert, q.truth.name, r.duration_s)},
                      {"kind", oms::prediction::AlertKindName(a.alert.kind)},
                      {"onset_s", a.alert.onset_stamp_s},
                      {"size_mm", 1e3 * a.alert.size_m},
                      {"size_deg", a.alert.size_rad * kDeg},
                      {"confidence", a.alert.confidence}});
  }
  j["alerts"] = alerts;
  // for the high level: the alerts grouped per kind and told in words, then the outcome
  std::vector<oms::prediction::Alert> raw;
  for (const auto& a : m.alerts) raw.push_back(a.alert);
  json events = json::array();
  for (const auto& e : oms::frontend::GroupAlerts(raw, q.truth.name, r.duration_s)) {
    events.push_back({{"t_s", e.first_t_s},
                      {"until_s", e.last_t_s},
                      {"kind", oms::prediction::AlertKindName(e.kind)},
                      {"alerts", e.count},
                      {"max_size_mm", 1e3 * e.max_size_m},
                      {"max_size_deg", e.max_size_rad * kDeg},
                      {"text", e.text}});
  }
  j["summary"] = oms::frontend::DescribePushOutcome(r, q.truth.name);
  events.push_back({{"t_s", r.duration_s}, {"kind", "outcome"}, {"text", j["summary"]}});
  j["events"] = events;
  j["mismatch"] = mismatch;
  j["plan_exact_checks"] = q.plan_exact_checks;
  j["plan_noise_checks"] = q.plan_noise_checks;
  j["plan_exact_rescues"] = q.plan_exact_rescues;
  j["plan_saturation_weight"] = q.plan_saturation_weight;
  j["plan_excursion_weight"] = q.plan_excursion_weight;
  j["turn_model"] = oms::control::ToString(q.task.controller.turn_model);
  j["turn_gain_mode"] = q.task.adapt_turn_gain ? "learn" : "fixed";
  j["nonholonomic_point_mode"] = q.task.adapt_turn_gain && q.task.adapt_point ? "learn" : "model";
  j["estimator"] = oms::control::ToString(q.task.estimator);
  j["log"] = log_path.empty() ? json(nullptr) : json(log_path);
  j["truth_seed"] = belief.truth_seed >= 0 ? json(belief.truth_seed) : json(nullptr);
  j["believed_sources"] = inst.sources;
  return j;
}

// a random trial of the control benchmark: start pose, and a goal 0.2–0.4 m away with a yaw within ±45° of the start
oms::sim::ControlledPushRequest BenchTrial(const Instance& inst, oms::sim::TruthKind world, std::uint64_t seed,
                                           int trial, double mismatch, int pokes, bool pokes_at_progress,
                                           const oms::sim::MismatchGroups& groups = {}) {
  const BoxParams& object = inst.truth;
  oms::sim::Rng rng(seed, 0x62656e6368000000ULL + static_cast<std::uint64_t>(trial));  // "bench" stream per trial
  oms::sim::ControlledPushRequest q;
  q.truth = object;
  q.world = world;
  q.seed = seed * 1000003ULL + static_cast<std::uint64_t>(trial);
  const oms::sim::BenchPush push = oms::sim::DrawBenchPush(rng);
  q.start = push.start;
  q.goal = push.goal;
  q.true_cop_offset_m = inst.true_cop_offset_m;
  q.believed = oms::sim::PerturbParams(inst.belief_is_truth ? object : inst.belief, mismatch, q.seed, groups);
  q.believed_uncertainty = mismatch;
  // strong pokes mid-push: the object jumps 10 mm in a random direction and turns by ±10°, 3 s apart from 6 s on
  // (the push starts about 2.5 s in and lasts 10–15 s)
  for (int k = 0; k < pokes; ++k) {
    oms::sim::Perturbation p;
    p.kind = oms::sim::Perturbation::Kind::kDisplace;
    p.t_s = 6.0 + 3.0 * k;
    // --poke-at progress: at k/(pokes + 1) of the way to the goal instead (1/3 and 2/3 for two)
    if (pokes_at_progress) p.at_progress = static_cast<double>(k + 1) / static_cast<double>(pokes + 1);
    const double a = std::numbers::pi * (2.0 * rng.Uniform01() - 1.0);
    p.d_W = 0.01 * Eigen::Vector2d(std::cos(a), std::sin(a));
    p.dyaw_rad = (rng.Uniform01() < 0.5 ? -10.0 : 10.0) / kDeg;
    q.perturbations.push_back(p);
  }
  return q;
}

// --threads: the given count, or every core; no more than one per push
int BenchThreads(int threads, std::size_t pushes) { return oms::internal::WorkerCount(threads, pushes, "--threads"); }

// runs every request on `n_threads` threads (request i on thread i mod n): its result, or the message of what it threw
void RunPushes(const std::vector<oms::sim::ControlledPushRequest>& reqs, int n_threads,
               std::vector<oms::sim::ControlledPushResult>& res, std::vector<std::string>& errors) {
  res.assign(reqs.size(), {});
  errors.assign(reqs.size(), {});
  std::vector<std::thread> pool;
  for (int t = 0; t < n_threads; ++t) {
    pool.emplace_back([&, t] {
      for (std::size_t i = static_cast<std::size_t>(t); i < reqs.size(); i += static_cast<std::size_t>(n_threads)) {
        try {
          res[i] = oms::sim::RunControlledPush(reqs[i]);
        } catch (const std::exception& e) {
          errors[i] = e.what();
        }
      }
    });
  }
  for (auto& th : pool) th.join();
}

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const double idx = p * static_cast<double>(v.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(idx)), hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (v[hi] - v[lo]) * (idx - static_cast<double>(lo));
}

json BenchControl(const std::string& object, int trials, const std::string& world, long long seed, double mismatch,
                  int threads, bool list_trials, int pokes, bool arm, bool impedance, const std::string& estimator,
                  const BeliefOptions& belief, int plan_exact_checks, double plan_saturation_weight,
                  const std::string& camera_calibration, const std::string& poke_at,
                  const std::string& turn_model = "ellipsoid", const std::string& mismatch_params = "all",
                  const std::string& turn_gain = "learn", const std::string& point = "learn",
                  int plan_exact_rescues = 8, double plan_excursion_weight = 0.0, int plan_noise_checks = 2) {
  oms::internal::CheckedTrials(trials, "--trials");
  const oms::control::TurnModel turn = ParseTurnModel(turn_model);
  const bool learn_turn_gain = ParseTurnGain(turn_gain);
  const bool learn_point = ParseNonholonomicPoint(point);
  const oms::sim::MismatchGroups groups = oms::sim::ParseMismatchGroups(mismatch_params);
  const Instance inst = ResolveInstance(object, belief);
  const BoxParams& p = inst.truth;
  const auto kind = world.empty() ? oms::sim::TruthKind::kExact : oms::sim::ParseTruthKind(world);
  const std::uint64_t s = seed >= 0 ? static_cast<std::uint64_t>(seed) : 1;
  std::vector<oms::sim::ControlledPushRequest> reqs;
  if (pokes < 0 || pokes > 5) throw std::invalid_argument("--pokes must be in [0, 5]");
  // one calibration for the whole benchmark, as a robot calibrates its camera once for a session
  const CameraCalibrationChoice calibration = CalibrateCameraFor(camera_calibration, kind, s);
  for (int i = 0; i < trials; ++i) {
    reqs.push_back(BenchTrial(inst, kind, s, i, mismatch, pokes, poke_at == "progress", groups));
    reqs.back().run_declined = true;  // push the declined ones anyway: is declining honest?
    reqs.back().arm = arm || impedance;
    reqs.back().arm_options.joint_impedance = impedance;
    reqs.back().task.estimator = oms::control::ParsePoseEstimator(estimator);
    reqs.back().plan_exact_checks = plan_exact_checks;
    reqs.back().plan_noise_checks = plan_noise_checks;
    reqs.back().plan_exact_rescues = plan_exact_rescues;
    reqs.back().plan_saturation_weight = plan_saturation_weight;
    reqs.back().plan_excursion_weight = plan_excursion_weight;
    reqs.back().task.controller.turn_model = turn;
    reqs.back().task.adapt_turn_gain = learn_turn_gain;
    reqs.back().task.adapt_point = learn_point;
    ApplyCameraCalibration(calibration, reqs.back());
  }
  const int n_threads = BenchThreads(threads, reqs.size());
  std::vector<oms::sim::ControlledPushResult> res;
  std::vector<std::string> errors;
  RunPushes(reqs, n_threads, res, errors);
  int success = 0, declined = 0, failed_run = 0, attempted = 0, declined_but_reached = 0;
  // pushes a disturbance left out of one-shot reach by the planner's own prediction: how many, how many were reached
  // anyway, and how many of the attempted pushes that failed
  int beyond_reach = 0, beyond_reach_but_reached = 0, attempted_failed = 0, attempted_failed_beyond_reach = 0;
  std::vector<double> err_mm, err_deg, dur;
  json list = json::array();
  for (std::size_t i = 0; i < reqs.size(); ++i) {
    if (!errors[i].empty()) {
      ++failed_run;
      if (list_trials) list.push_back({{"trial", i}, {"error", errors[i]}});
      continue;
    }
    const auto& r = res[i];
    if (r.declined) {
      ++declined;
      if (r.reached) ++declined_but_reached;
    } else {
      ++attempted;
      err_mm.push_back(1e3 * r.final_error_m);
      err_deg.push_back(r.final_error_rad * kDeg);
      dur.push_back(r.duration_s);
    }
    if (r.reached && !r.declined) ++success;
    if (r.disturbed_beyond_reach) {
      ++beyond_reach;
      if (r.reached) ++beyond_reach_but_reached;
    }
    if (!r.declined && !r.reached) {
      ++attempted_failed;
      if (r.disturbed_beyond_reach) ++attempted_failed_beyond_reach;
    }
    if (list_trials) {
      json j = ControlledPushJson(reqs[i], r);
      j["trial"] = i;
      list.push_back(j);
    }
  }
  const double n = static_cast<double>(trials);
  json j = {{"bench", "control"},
            {"object", p.name},
            {"world", std::string(oms::sim::TruthKindName(kind))},
            {"seed", s},
            {"trials", trials},
            {"mismatch", mismatch},
            {"mismatch_params", mismatch_params},
            {"pokes", pokes},
            {"poke_at", poke_at},
            {"arm", arm || impedance},
            {"joint_impedance", impedance},
            {"estimator", estimator},
            {"success_rate", success / n},
            {"success_rate_attempted", attempted > 0 ? success / static_cast<double>(attempted) : 0.0},
            {"declined_rate", declined / n},
            {"declined_forced_success_rate", declined > 0 ? declined_but_reached / static_cast<double>(declined) : 0.0},
            {"disturbed_beyond_reach_rate", beyond_reach / n},
            {"disturbed_beyond_reach_success_rate",
             beyond_reach > 0 ? beyond_reach_but_reached / static_cast<double>(beyond_reach) : 0.0},
            {"failed_disturbed_beyond_reach_share",
             attempted_failed > 0 ? attempted_failed_beyond_reach / static_cast<double>(attempted_failed) : 0.0},
            {"errors", failed_run},
            {"final_error_mm", {{"median", Percentile(err_mm, 0.5)}, {"p95", Percentile(err_mm, 0.95)}}},
            {"final_error_deg", {{"median", Percentile(err_deg, 0.5)}, {"p95", Percentile(err_deg, 0.95)}}},
            {"duration_s", {{"median", Percentile(dur, 0.5)}}},
            {"threads", n_threads},
            {"truth_seed", belief.truth_seed >= 0 ? json(belief.truth_seed) : json(nullptr)},
            {"believed_sources", inst.sources},
            {"plan_exact_checks", plan_exact_checks},
            {"plan_noise_checks", plan_noise_checks},
            {"plan_exact_rescues", plan_exact_rescues},
            {"plan_saturation_weight", plan_saturation_weight},
            {"plan_excursion_weight", plan_excursion_weight},
            {"turn_model", oms::control::ToString(turn)},
            {"turn_gain_mode", turn_gain},
            {"nonholonomic_point_mode", learn_turn_gain && learn_point ? "learn" : "model"},
            {"camera_calibration", CameraCalibrationJson(calibration)}};
  if (list_trials) j["trial_results"] = list;
  return j;
}

// oms bench faults (docs/faults.md): every fault kind in seeded control-benchmark pushes of every catalog object; per
// kind the outcomes, the limit violations and the ride-through rate among the pushes that reach without the fault
json BenchFaults(const std::string& object, int trials, const std::string& world, long long seed, double mismatch,
                 int threads, const std::string& kinds_text, bool list_trials) {
  oms::internal::CheckedTrials(trials, "--trials");
  std::vector<oms::sim::Fault::Kind> kinds;
  if (kinds_text.empty()) {
    kinds = oms::sim::AllFaultKinds();
  } else {
    std::size_t from = 0;
    while (from <= kinds_text.size()) {
      const std::size_t comma = std::min(kinds_text.find(',', from), kinds_text.size());
      const std::string name = kinds_text.substr(from, comma - from);
      const auto k = oms::sim::ParseFaultKind(name);
      if (!k) {
        std::string known;
        for (const auto kk : oms::sim::AllFaultKinds()) known += (known.empty() ? "" : ", ") + std::string(oms::sim::FaultKindName(kk));
        throw std::invalid_argument("--faults: unknown fault kind '" + name + "' (known: " + known + ")");
      }
      kinds.push_back(*k);
      from = comma + 1;
    }
  }
  const auto kind = world.empty() ? oms::sim::TruthKind::kExact : oms::sim::ParseTruthKind(world);
  const std::uint64_t s = seed >= 0 ? static_cast<std::uint64_t>(seed) : 1;
  const CameraCalibrationChoice calibration = CalibrateCameraFor("touch", kind, s);
  std::vector<std::string> objects;
  if (object.empty()) {
    for (const auto& p : oms::models::BuiltinCatalog()) objects.push_back(p.name);
  } else {
    objects.push_back(object);
  }
  // one job per (object, trial, fault kind or none): the trial's push as the control benchmark draws it, the fault at
  // a seeded time 1–4 s into the push (a dropout of 1–10 frames)
  struct Job {
    std::size_t object = 0;
    int trial = 0;
    int kind = -1;  // -1: the baseline push, without the fault
    oms::sim::ControlledPushRequest q;
  };
  std::vector<Job> jobs;
  for (std::size_t o = 0; o < objects.size(); ++o) {
    const Instance inst = ResolveInstance(objects[o], BeliefOptions{});
    for (int i = 0; i < trials; ++i) {
      const oms::sim::ControlledPushRequest base = BenchTrial(inst, kind, s, i, mismatch, 0, false);
      oms::sim::Rng rng(s, 0x6661756c7400ULL + static_cast<std::uint64_t>(i));  // "fault" stream per trial
      const double t_fault = 1.0 + 3.0 * rng.Uniform01();
      const int frames = 1 + static_cast<int>(10.0 * rng.Uniform01()) % 10;
      for (int k = -1; k < static_cast<int>(kinds.size()); ++k) {
        Job job{o, i, k, base};
        ApplyCameraCalibration(calibration, job.q);
        if (k >= 0) {
          oms::sim::Fault f;
          f.kind = kinds[static_cast<std::size_t>(k)];
          f.t_s = t_fault;
          f.frames = frames;
          f.duration_s = f.kind == oms::sim::Fault::Kind::kCameraFrozen || f.kind == oms::sim::Fault::Kind::kObjectStuck
                             ? 2.0
                             : 1.0;
          job.q.faults.push_back(f);
        }
        jobs.push_back(std::move(job));
      }
    }
  }
  std::vector<oms::sim::ControlledPushRequest> reqs;
  for (const Job& job : jobs) reqs.push_back(job.q);
  const int n_threads = BenchThreads(threads, reqs.size());
  std::vector<oms::sim::ControlledPushResult> res;
  std::vector<std::string> errors;
  RunPushes(reqs, n_threads, res, errors);
  // the baseline of each (object, trial)
  std::map<std::pair<std::size_t, int>, std::size_t> baseline;
  for (std::size_t i = 0; i < jobs.size(); ++i) {
    if (jobs[i].kind < 0) baseline[{jobs[i].object, jobs[i].trial}] = i;
  }
  const auto is_safety_stop = [](const std::string& reason) {
    return reason == "camera_stale" || reason == "force_stale" || reason == "finger_stale" || reason == "force_limit";
  };
  json per_kind = json::object();
  json list = json::array();
  int total_violations = 0, total_unhandled = 0;
  for (std::size_t k = 0; k < kinds.size(); ++k) {
    int pushes = 0, completed = 0, stopped_safely = 0, failed = 0, violations = 0, unhandled = 0, applied = 0;
    int baseline_reached = 0, ridden_through = 0;
    std::map<std::string, int> reasons;
    for (std::size_t i = 0; i < jobs.size(); ++i) {
      if (jobs[i].kind != static_cast<int>(k)) continue;
      ++pushes;
      const auto& r = res[i];
      const std::size_t b = baseline.at({jobs[i].object, jobs[i].trial});
      const bool base_ok = errors[b].empty() && res[b].reached;
      std::string outcome;
      if (!errors[i].empty() || r.nonfinite_command) {
        ++unhandled;
        outcome = "unhandled";
      } else {
        // the force limit holds when the truth's force never stays above it for longer than the controller's
        // reaction (two force readings, 20 ms); the speed limit when the finger never exceeds its speed limit
        const bool violation =
            r.force_over_limit_s > 0.02 || r.max_finger_speed_mps > 0.5 + 1e-9 || r.workspace_exceeded_m > 0.0;
        if (violation) ++violations;
        if (r.faults_applied > 0) ++applied;
        if (r.reached) {
          ++completed;
          outcome = "completed";
        } else if (is_safety_stop(r.end_reason)) {
          ++stopped_safely;
          outcome = "stopped_safely";
        } else {
          ++failed;
          outcome = "failed";
        }
        ++reasons[r.declined ? "declined" : r.end_reason];
      }
      if (base_ok) {
        ++baseline_reached;
        if (outcome == "completed") ++ridden_through;
      }
      if (list_trials) {
        list.push_back({{"object", objects[jobs[i].object]},
                        {"trial", jobs[i].trial},
                        {"fault", oms::sim::FaultKindName(kinds[k])},
                        {"fault_t_s", jobs[i].q.faults.front().t_s},
                        {"outcome", outcome},
                        {"end_reason", errors[i].empty() ? json(r.end_reason) : json(errors[i])},
                        {"baseline_reached", base_ok},
                        {"final_error_mm", 1e3 * r.final_error_m},
                        {"final_error_deg", r.final_error_rad * kDeg},
                        {"max_contact_force_N", r.max_contact_force_N},
                        {"force_limit_N", r.force_limit_N},
                        {"readings_rejected", r.readings_rejected}});
      }
    }
    total_violations += violations;
    total_unhandled += unhandled;
    json jr = json::object();
    for (const auto& [reason, count] : reasons) jr[reason] = count;
    per_kind[oms::sim::FaultKindName(kinds[k])] = {
        {"pushes", pushes},
        {"fault_applied", applied},
        {"completed", completed},
        {"recovered", ridden_through},
        {"stopped_safely", stopped_safely},
        {"failed", failed},
        {"limit_violations", violations},
        {"unhandled", unhandled},
        {"baseline_reached", baseline_reached},
        {"ride_through_rate", baseline_reached > 0 ? ridden_through / static_cast<double>(baseline_reached) : 0.0},
        {"end_reasons", jr}};
  }
  int baseline_reached_all = 0;
  for (const auto& [key, i] : baseline) baseline_reached_all += errors[i].empty() && res[i].reached ? 1 : 0;
  json j = {{"bench", "faults"},
            {"objects", objects},
            {"world", std::string(oms::sim::TruthKindName(kind))},
            {"seed", s},
            {"trials", trials},
            {"mismatch", mismatch},
            {"threads", n_threads},
            {"baseline_success_rate", baseline_reached_all / static_cast<double>(baseline.size())},
            {"limit_violations", total_violations},
            {"unhandled", total_unhandled},
            {"kinds", per_kind}};
  if (list_trials) j["trial_results"] = list;
  return j;
}

// oms bench fusion: the Kalman filter's fused estimate against believing the camera and predicting in between
json BenchFusion(const std::string& object, int trials, const std::string& world, long long seed, double mismatch,
                 int threads, const std::string& plot_path) {
  oms::sim::FusionBenchOptions o;
  o.object = oms::models::ResolveObject(object);
  o.world = world.empty() ? oms::sim::TruthKind::kExact : oms::sim::ParseTruthKind(world);
  o.trials = trials;
  o.seed = seed >= 0 ? static_cast<std::uint64_t>(seed) : 1;
  o.mismatch = mismatch;
  o.threads = threads;
  const oms::sim::FusionBenchResult r = oms::sim::RunFusionBench(o);
  json est = json::object();
  for (const auto& e : r.estimators) {
    est[e.name] = {{"rms_position_mm", 1e3 * e.rms_position_m},
                   {"rms_yaw_deg", e.rms_yaw_rad * kDeg},
                   {"p95_position_mm", 1e3 * e.p95_position_m},
                   {"median_trial_rms_position_mm", 1e3 * e.median_trial_rms_position_m},
                   {"worst_trial", e.worst_trial},
                   {"worst_trial_rms_position_mm", 1e3 * e.worst_trial_rms_position_m}};
  }
  const auto rms = [&](const char* name) { return est[name]["rms_position_mm"].get<double>(); };
  json j = {{"bench", "fusion"},
            {"object", o.object.name},
            {"world", std::string(oms::sim::TruthKindName(o.world))},
            {"seed", o.seed},
            {"trials", trials},
            {"mismatch", mismatch},
            {"samples", r.samples},
            {"estimators", est},
            {"filter_rms_reduction_vs_camera_predict", 1.0 - rms("filter") / rms("camera_predict")},
            {"filter_rms_reduction_vs_camera_predict_gated", 1.0 - rms("filter") / rms("camera_predict_gated")},
            {"plot", plot_path.empty() ? json(nullptr) : json(plot_path)}};
  if (!plot_path.empty()) {
    // write next to the target and rename: a failed write never leaves a half plot under the name asked for
    const std::string tmp = plot_path + ".tmp";
    {
      std::ofstream f(tmp);
      f << oms::sim::FusionTraceSvg(r, "oms bench fusion: " + o.object.name + ", trial 0, " +
                                           std::string(oms::sim::TruthKindName(o.world)) + " world");
      if (!f) throw std::runtime_error("cannot write " + tmp);
    }
    std::filesystem::rename(tmp, plot_path);
  }
  return j;
}

// oms slide / oms topple: the planned height executed in a world (mujoco by default)
json ToppleSlide(const std::string& object, oms::mechanics::PushMode mode, double distance, const std::string& world,
                 long long seed, const std::string& log_path) {
  oms::sim::ToppleSlideRequest q;
  q.object = oms::models::ResolveObject(object);
  q.mode = mode;
  if (mode == oms::mechanics::PushMode::kSlide) q.distance_m = distance;
  q.world = world.empty() ? oms::sim::TruthKind::kMujoco : oms::sim::ParseTruthKind(world);
  q.seed = seed >= 0 ? static_cast<std::uint64_t>(seed) : 1;
  oms::sim::ToppleSlideResult r;
  WithLog(log_path, [&](oms::sim::JsonlLog* log) { r = oms::sim::RunToppleSlide(q, log); });
  json j = {{"object", q.object.name},
            {"mode", std::string(oms::sim::PushModeName(mode))},
            {"world", std::string(oms::sim::TruthKindName(q.world))},
            {"feasible", r.feasible},
            {"note", r.note},
            {"height_m", r.feasible ? json(r.height_m) : json(nullptr)},
            {"force_N", r.feasible ? json(r.force_N) : json(nullptr)},
            {"force_low_N", r.force_low_N},
            {"force_high_N", r.force_high_N},
            {"tip_angle_deg", r.tip_angle_deg},
            {"toppled", r.toppled},
            {"slid_m", r.slid_m},
            {"base_slid_m", r.base_slid_m},
            {"tilt_max_deg", r.tilt_max_deg},
            {"tilt_final_deg", r.tilt_final_deg},
            {"yaw_change_deg", r.yaw_change_deg},
            {"max_force_N", r.max_force_N},
            {"mean_force_N", r.mean_force_N},
            {"impact_force_N", r.impact_force_N},
            {"push_m", r.push_m},
            {"duration_s", r.duration_s},
            {"log", log_path.empty() ? json(nullptr) : json(log_path)}};
  if (mode == oms::mechanics::PushMode::kSlide) j["distance_m"] = q.distance_m;
  j["summary"] = oms::frontend::DescribeToppleOutcome(r, q.object.name);
  return j;
}

}  // namespace

namespace oms::cli {

json ControlledPushReport(const PushRequest& request) {
  BeliefOptions belief;
  belief.db = request.db;
  belief.truth_seed = request.truth_seed;
  return ControlledPush(request.object, request.from, request.to, request.world, request.seed, request.mismatch,
                        false, request.log, false, false, "filter", belief, "", 3, 1.0, request.camera_calibration);
}

oms::geometry::Pose2 ParsePoseText(const std::string& text, const char* flag) { return ParsePose(text, flag); }

json ToppleReport(const std::string& object, const std::string& world, long long seed, const std::string& log) {
  return ToppleSlide(object, oms::mechanics::PushMode::kTopple, 0.0, world, seed, log);
}

}  // namespace oms::cli

int main(int argc, char** argv) {
  CLI::App app{"oms — the Object Model System: compact physical models of objects for pushing"};
  app.require_subcommand(1);
  bool as_json = false;
  std::string object;

  auto* objects_cmd = app.add_subcommand("objects", "list the built-in catalog");
  objects_cmd->add_flag("--json", as_json, "print one JSON object");

  auto* describe = app.add_subcommand("describe", "an object's parameters and limit surface");
  describe->add_option("OBJECT", object, "catalog name or YAML file")->required();
  describe->add_flag("--json", as_json, "print one JSON object");

  std::string face = "-x", mode;
  double height = 0, force = 0, offset = 0, finger_diameter = 0.02, speed = 0.05, duration = 2.0;
  int grid = 64, samples = 2000;
  auto* predict = app.add_subcommand("predict-static", "topple / slide prediction for a horizontal push on a face");
  predict->add_option("OBJECT", object, "catalog name or YAML file")->required();
  predict->add_option("--face", face, "face pushed into: +x, -x, +y, -y")->required();
  predict->add_option("--height", height, "pushing height above the table [m]")->required();
  predict->add_option("--force", force, "force magnitude [N]")->required();
  predict->add_option("--offset", offset, "offset along the face from its centre [m] (+y on x faces, +x on y faces)");
  predict->add_flag("--json", as_json, "print one JSON object");

  auto* plan = app.add_subcommand("plan-height", "pushing height to slide only or topple only (thesis sec. 5.1)");
  plan->add_option("OBJECT", object, "catalog name or YAML file")->required();
  plan->add_option("--mode", mode, "slide or topple")->required()->check(CLI::IsMember({"slide", "topple"}));
  plan->add_option("--finger-diameter", finger_diameter, "fingertip diameter along the table normal [m]");
  plan->add_option("--face", face, "face pushed into (default -x: pushing forward)");
  plan->add_flag("--json", as_json, "print one JSON object");

  auto* ls = app.add_subcommand("limit-surface", "exact vs ellipsoidal limit surface");
  ls->add_option("OBJECT", object, "catalog name or YAML file")->required();
  ls->add_option("--grid", grid, "integration cells per axis (default 64)");
  ls->add_option("--samples", samples, "twist directions sampled (default 2000)");
  ls->add_flag("--json", as_json, "print one JSON object");

  auto* push = app.add_subcommand("push", "with --from/--to: push the object to a goal pose in the simulator (the main job); without: a quasi-static push on face -x predicted by the planar sliding model");
  push->add_option("OBJECT", object, "catalog name or YAML file")->required();
  push->add_option("--offset", offset, "contact offset along the face from its centre [m]");
  push->add_option("--speed", speed, "finger speed along +x [m/s] (default 0.05)");
  push->add_option("--duration", duration, "push duration [s] (default 2)");
  push->add_flag("--json", as_json, "print one JSON object");
  std::string push_from, push_to, push_world, push_log;
  long long push_seed = -1;
  double push_mismatch = 0.0;
  bool push_force = false;
  push->add_option("--from", push_from, "controlled push: start pose X,Y,YAW in W [m, m, deg]");
  push->add_option("--to", push_to, "controlled push: goal pose X,Y,YAW in W [m, m, deg]");
  push->add_option("--world", push_world, "truth backend for the controlled push (default exact)")
      ->check(CLI::IsMember({"ellipsoid", "exact", "mujoco"}));
  push->add_option("--seed", push_seed, "random seed (default 1)")->check(CLI::NonNegativeNumber);
  push->add_option("--mismatch", push_mismatch, "perturb each believed parameter by up to ±F, relative (default 0)")
      ->check(CLI::Range(0.0, 0.99));
  push->add_option("--log", push_log, "write the run as JSON Lines to this file");
  std::string push_html;
  push->add_option("--html", push_html, "with --from/--to: write a self-contained HTML replay of the run (docs/viewer.md)");
  push->add_flag("--force", push_force, "push even if the feasibility check declines the goal");
  int push_exact_checks = 3;
  push->add_option("--plan-exact-checks", push_exact_checks,
                   "with --from/--to: re-run this many of the planner's best passing pushes on the exact limit surface "
                   "of the believed object and push the best there (default 3; 0: the own model alone)")
      ->check(CLI::Range(0, 100));
  int push_noise_checks = 2;
  push->add_option("--plan-noise-checks", push_noise_checks,
                   "with --from/--to: run those pushes this many more times on the planner's own model with the "
                   "sensors' noise (seeds of its own) and judge each by its worst run (default 2; 0: one noisy run)")
      ->check(CLI::Range(0, 100));
  int push_exact_rescues = 8;
  push->add_option("--plan-exact-rescues", push_exact_rescues,
                   "with --from/--to: when no push passes on the planner's own model, re-run this many of its best on "
                   "the exact limit surface of the believed object and push the best that passes there instead of "
                   "declining (default 8; 0: decline)")
      ->check(CLI::Range(0, 100));
  double push_saturation_weight = 1.0;
  push->add_option("--plan-saturation-weight", push_saturation_weight,
                   "with --from/--to: rank the planner's passing pushes by their final error plus this times the share "
                   "of the push clipped to the motion cone (default 1; 0: by the final error alone)")
      ->check(CLI::Range(0.0, 100.0));
  double push_excursion_weight = 0.0;
  push->add_option("--plan-excursion-weight", push_excursion_weight,
                   "with --from/--to: rank the planner's passing pushes also by this times how far a push turns the box "
                   "away from its goal yaw beyond the start's error, in radians (yaw_excursion_deg; default 0: not "
                   "by it)")
      ->check(CLI::Range(0.0, 100.0));
  std::string push_turn_model = "ellipsoid";
  push->add_option("--turn-model", push_turn_model,
                   "with --from/--to: what the law turns the box by: ellipsoid (the model's one c, default), "
                   "cone-edge (per face, the c that matches the exact surface's turn at the finger cone's edge) or "
                   "exact-local (the exact surface of the believed object where the finger is, a table per face)")
      ->check(CLI::IsMember({"ellipsoid", "cone-edge", "exact-local"}));
  std::string push_turn_gain = "learn";
  push->add_option("--turn-gain", push_turn_gain,
                   "with --from/--to: learn (the law learns how fast the box really turns from the camera during the "
                   "push, the default) or fixed (the model's turn rate throughout; docs/control.md)")
      ->check(CLI::IsMember({"learn", "fixed"}));
  std::string push_point = "learn";
  push->add_option("--nonholonomic-point", push_point,
                   "with --from/--to: learn (the law learns from the camera where the point that moves along the push "
                   "line really is, the default; needs --turn-gain learn) or model (c²/r of the model; docs/control.md)")
      ->check(CLI::IsMember({"learn", "model"}));
  bool push_arm = false;
  push->add_flag("--arm", push_arm, "with --from/--to: push through the simulated arm (VFclik IK, force from joint torques)");
  bool push_impedance = false;
  push->add_flag("--impedance", push_impedance, "with --from/--to: through the arm with joint impedance (the contact deflects it); implies --arm");
  BeliefOptions push_belief;
  push->add_option("--truth-seed", push_belief.truth_seed, "with --from/--to: the simulated object is the catalog's drawn ±30 % (mass, friction) with a hidden centre-of-pressure offset, seeded (as `oms explore --seed`)")
      ->check(CLI::NonNegativeNumber);
  push->add_option("--db", push_belief.db, "with --from/--to: believe the robot's own measurements stored in this knowledge base (`oms explore --save`) over the catalog");
  std::string push_camera_calibration = "touch";
  push->add_option("--camera-calibration", push_camera_calibration,
                   "with --from/--to: touch (first calibrate the camera by touching the robot's calibration box; the "
                   "default) or none (the estimators learn the camera's calibration error during the push only)")
      ->check(CLI::IsMember({"none", "touch"}));
  std::string push_workspace;
  push->add_option("--workspace", push_workspace,
                   "with --from/--to: the finger's workspace XMIN,XMAX,YMIN,YMAX in W [m] (default 0,1.6,-1.2,1.2): "
                   "the push stops before the finger leaves it, and the planner declines a goal whose push would");
  std::string push_estimator = "filter";
  push->add_option("--estimator", push_estimator, "with --from/--to: the pose estimate the law runs on: tracker (complementary filter), filter (Kalman fusion) or camera (believe each frame, predict in between)")
      ->check(CLI::IsMember({"tracker", "filter", "camera"}));

  std::string scenario_path, world, log_path;
  long long seed = -1;
  auto* simulate = app.add_subcommand("simulate", "run a scenario in the simulator (scripted finger path, or controlled to a goal)");
  simulate->add_option("SCENARIO", scenario_path, "scenario YAML file")->required();
  simulate->add_option("--world", world, "truth backend: ellipsoid, exact or mujoco (default: the scenario's)")
      ->check(CLI::IsMember({"ellipsoid", "exact", "mujoco"}));
  simulate->add_option("--seed", seed, "random seed (default: the scenario's)")->check(CLI::NonNegativeNumber);
  simulate->add_option("--log", log_path, "write the run as JSON Lines to this file");
  std::string simulate_html;
  simulate->add_option("--html", simulate_html, "write a self-contained HTML replay of the run (docs/viewer.md)");
  simulate->add_flag("--json", as_json, "print one JSON object");

  auto* bench = app.add_subcommand("bench", "figures: compare the simulator's truths on standard pushes");
  std::string bench_what;
  bench->add_option("WHAT", bench_what, "what to measure: truths, control, fusion (the fused estimate vs believing the camera), monitor (perturbation detection), or faults (the fault suite)")
      ->required()
      ->check(CLI::IsMember({"truths", "control", "fusion", "monitor", "faults"}));
  std::string bench_object = "ice-tea", bench_world;
  int bench_trials = 100, bench_threads = 0, bench_pokes = 0;
  long long bench_seed = -1;
  double bench_mismatch = 0.2;
  bool bench_list = false;
  bench->add_option("--object", bench_object, "control: catalog name or YAML file (default ice-tea)");
  bench->add_option("--trials", bench_trials, "control: number of random trials (default 100)");
  bench->add_option("--world", bench_world, "control: truth backend (default exact)")
      ->check(CLI::IsMember({"ellipsoid", "exact", "mujoco"}));
  bench->add_option("--seed", bench_seed, "control: random seed (default 1)")->check(CLI::NonNegativeNumber);
  bench->add_option("--mismatch", bench_mismatch, "control: believed-parameter mismatch ±F (default 0.2)")
      ->check(CLI::Range(0.0, 0.99));
  bench->add_option("--threads", bench_threads, "control: worker threads (default: all cores)");
  int bench_exact_checks = 3;
  bench->add_option("--plan-exact-checks", bench_exact_checks,
                    "control: re-run this many of the planner's best passing pushes on the exact limit surface of the "
                    "believed object and push the best there (default 3; 0: the own model alone)")
      ->check(CLI::Range(0, 100));
  int bench_noise_checks = 2;
  bench->add_option("--plan-noise-checks", bench_noise_checks,
                    "control: run those pushes this many more times on the planner's own model with the sensors' "
                    "noise (seeds of its own) and judge each by its worst run (default 2; 0: one noisy run)")
      ->check(CLI::Range(0, 100));
  int bench_exact_rescues = 8;
  bench->add_option("--plan-exact-rescues", bench_exact_rescues,
                    "control: when no push passes on the planner's own model, re-run this many of its best on the "
                    "exact limit surface of the believed object and push the best that passes there (default 8; 0: "
                    "decline)")
      ->check(CLI::Range(0, 100));
  double bench_saturation_weight = 1.0;
  bench->add_option("--plan-saturation-weight", bench_saturation_weight,
                    "control: rank the planner's passing pushes by their final error plus this times the share of the "
                    "push clipped to the motion cone (default 1; 0: by the final error alone)")
      ->check(CLI::Range(0.0, 100.0));
  double bench_excursion_weight = 0.0;
  bench->add_option("--plan-excursion-weight", bench_excursion_weight,
                    "control: rank the planner's passing pushes also by this times how far a push turns the box away "
                    "from its goal yaw beyond the start's error, in radians (yaw_excursion_deg; default 0: not by "
                    "it)")
      ->check(CLI::Range(0.0, 100.0));
  std::string bench_turn_model = "ellipsoid";
  bench->add_option("--turn-model", bench_turn_model,
                    "control: what the law turns the box by: ellipsoid (the model's one c, default), cone-edge (per "
                    "face, the c that matches the exact surface's turn at the finger cone's edge) or exact-local (the "
                    "exact surface of the believed object where the finger is, a table per face; docs/control.md)")
      ->check(CLI::IsMember({"ellipsoid", "cone-edge", "exact-local"}));
  std::string bench_turn_gain = "learn";
  bench->add_option("--turn-gain", bench_turn_gain,
                    "control: learn (the law learns the box's turn gain from the camera during the push, default) or "
                    "fixed (the model's)")
      ->check(CLI::IsMember({"learn", "fixed"}));
  std::string bench_point = "learn";
  bench->add_option("--nonholonomic-point", bench_point,
                    "control: learn (the law learns where the point that moves along the push line really is, "
                    "default) or model (c²/r of the model)")
      ->check(CLI::IsMember({"learn", "model"}));
  std::string bench_mismatch_params = "all";
  bench->add_option("--mismatch-params", bench_mismatch_params,
                    "control: which believed parameters --mismatch perturbs, comma-separated: dimensions (or one of "
                    "lx, ly, lz), mass, mu-table, mu-finger or all (default all; the same draws whatever is chosen)");
  bench->add_flag("--list", bench_list, "control, faults: include every trial's result");
  std::string bench_faults;
  bench->add_option("--faults", bench_faults, "faults: the fault kinds, comma-separated (default all: camera_dropout, "
                                              "camera_outlier, camera_nan, camera_frozen, force_frozen, force_stuck, "
                                              "force_offset, force_nan, finger_stall, camera_clock_jump, finger_frozen, "
                                              "finger_pushed, object_stuck, object_taken)");
  bench->add_option("--pokes", bench_pokes, "control: strong pokes (10 mm, 10 deg) per trial, 3 s apart from 6 s (default 0)");
  std::string bench_poke_at = "time";
  bench->add_option("--poke-at", bench_poke_at,
                    "control: when the pokes come: time (at 6 s, 9 s, …; the default) or progress (at 1/(K+1), "
                    "2/(K+1), … of the way to the goal: mid-push whatever the push's timing)")
      ->check(CLI::IsMember({"time", "progress"}));
  bool bench_arm = false;
  bench->add_flag("--arm", bench_arm, "control: push through the simulated arm");
  bool bench_impedance = false;
  bench->add_flag("--impedance", bench_impedance, "control: through the arm with joint impedance; implies --arm");
  std::string bench_camera_calibration = "touch";
  bench->add_option("--camera-calibration", bench_camera_calibration,
                    "control: touch (calibrate the camera once by touching the robot's calibration box before the "
                    "trials; the default) or none (the estimators learn it during each push only)")
      ->check(CLI::IsMember({"none", "touch"}));
  std::string bench_estimator = "filter";
  bench->add_option("--estimator", bench_estimator, "control: the pose estimate the law runs on: tracker, filter or camera")
      ->check(CLI::IsMember({"tracker", "filter", "camera"}));
  BeliefOptions bench_belief;
  bench->add_option("--truth-seed", bench_belief.truth_seed, "control: the simulated object is the catalog's drawn ±30 % with a hidden centre-of-pressure offset, seeded (as `oms explore --seed`)")
      ->check(CLI::NonNegativeNumber);
  bench->add_option("--db", bench_belief.db, "control: believe the robot's own measurements stored in this knowledge base over the catalog");
  double bench_model_error = std::nan(""), bench_false_alarm = std::nan("");
  bench->add_option("--model-error", bench_model_error,
                    "monitor: the monitor's filter's relative model error of the predicted motion (default: the filter's)");
  bench->add_option("--false-alarm", bench_false_alarm,
                    "monitor: false perturbation alerts per camera frame the thresholds allow (default: the monitor's)");
  std::string bench_plot;
  bench->add_option("--plot", bench_plot, "fusion: write trial 0's position error over time as an SVG plot to this file");
  bench->add_flag("--json", as_json, "print one JSON object");

  std::string ts_world, ts_log;
  long long ts_seed = -1;
  double slide_distance = std::nan("");
  auto* slide_cmd = app.add_subcommand("slide", "slide the object by pushing at the planned sliding height (sec. 5.1)");
  slide_cmd->add_option("OBJECT", object, "catalog name or YAML file")->required();
  slide_cmd->add_option("--distance", slide_distance, "how far to push [m]")->required();
  auto* topple_cmd = app.add_subcommand("topple", "topple the object by pushing at the planned toppling height");
  topple_cmd->add_option("OBJECT", object, "catalog name or YAML file")->required();
  for (auto* c : {slide_cmd, topple_cmd}) {
    c->add_option("--world", ts_world, "truth backend (default mujoco; only mujoco can tip)")
        ->check(CLI::IsMember({"ellipsoid", "exact", "mujoco"}));
    c->add_option("--seed", ts_seed, "random seed (default 1)")->check(CLI::NonNegativeNumber);
    c->add_option("--log", ts_log, "write the run as JSON Lines to this file");
    c->add_flag("--json", as_json, "print one JSON object");
  }

  std::string reach_target, reach_urdf;
  std::vector<std::string> reach_obstacles;
  auto* reach = app.add_subcommand("reach", "the arm (VFclik + damped least squares) brings the fingertip to a point, finger down");
  reach->add_option("TARGET", reach_target, "X,Y,Z of the fingertip in W [m]")->required();
  reach->add_option("--obstacle", reach_obstacles, "X,Y,Z,R of a spherical obstacle [m] (repeatable)");
  reach->add_option("--urdf", reach_urdf, "the arm's URDF (default: $OMS_ROBOT_URDF or the repository's KUKA LWR 4)");
  reach->add_flag("--json", as_json, "print one JSON object");

  auto* calibrate = app.add_subcommand("calibrate-camera", "the robot calibrates the simulator's camera by touching its calibration box of known size (as --camera-calibration touch does before a push)");
  std::string calibrate_world, calibrate_at = "0.75,-0.25,0";
  long long calibrate_seed = -1;
  calibrate->add_option("--world", calibrate_world, "truth backend (default exact)")
      ->check(CLI::IsMember({"ellipsoid", "exact", "mujoco"}));
  calibrate->add_option("--seed", calibrate_seed, "random seed of the sensors (default 1)")->check(CLI::NonNegativeNumber);
  calibrate->add_option("--at", calibrate_at, "the calibration box's pose X,Y,YAW in W [m, m, deg] (default 0.75,-0.25,0)");
  calibrate->add_flag("--json", as_json, "print one JSON object");

  auto* demo = app.add_subcommand("demo", "the main job: the box model on the built-in catalog");
  demo->add_flag("--json", as_json, "print one JSON object");

  // subcommands defined in their own files (apps/*_command.cc)
  std::vector<std::pair<CLI::App*, oms::cli::CommandRunner>> external;
  for (const auto& factory : oms::cli::Commands()) external.push_back(factory(app, as_json));

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "oms: error: " << oms::internal::OneLine(e.what()) << " (see oms --help)\n";
    return 2;
  }
  // an option followed by another instead of its value (`--log --json`) takes the other as its value: no option of
  // oms has a value that starts with "--", so that is a missing value, not a file named "--json"
  for (const CLI::App* sub : app.get_subcommands()) {
    for (const CLI::Option* opt : sub->get_options()) {
      for (const std::string& value : opt->results()) {
        if (value.rfind("--", 0) == 0) {
          std::cerr << "oms: error: " << opt->get_name() << ": got '" << oms::internal::OneLine(value)
                    << "' for its value: the value is missing (see oms --help)\n";
          return 2;
        }
      }
    }
  }

  try {
    json out;
    const auto chosen = std::find_if(external.begin(), external.end(), [](const auto& e) { return bool(*e.first); });
    if (chosen != external.end()) {
      out = chosen->second();
    } else if (*objects_cmd) {
      json list = json::array();
      for (const auto& p : oms::models::BuiltinCatalog()) list.push_back(ObjectJson(p));
      out = {{"objects", list}};
    } else if (*calibrate) {
      oms::exploration::FingerProcedureOptions o;
      o.world = calibrate_world.empty() ? oms::sim::TruthKind::kExact : oms::sim::ParseTruthKind(calibrate_world);
      o.seed = calibrate_seed >= 0 ? static_cast<std::uint64_t>(calibrate_seed) : 1;
      CameraCalibrationChoice c;
      c.method = "touch";
      c.cal = oms::exploration::CalibrateCamera(o, ParsePose(calibrate_at, "--at"));
      if (!c.cal.ok) throw std::runtime_error("the camera calibration by touch failed: " + c.cal.status);
      out = CameraCalibrationJson(c);
      out["world"] = std::string(oms::sim::TruthKindName(o.world));
      out["seed"] = o.seed;
      out["box_pose"] = PoseJson(c.cal.X_WO_box);
    } else if (*demo) {
      out = Demo();
    } else if (*bench) {
      // monitor: every catalog object unless --object names one; 3 perturbations per perturbed push
      const bool object_given = bench->get_option("--object")->count() > 0;
      out = bench_what == "monitor"
                ? oms::cli::BenchMonitor(object_given ? bench_object : "", bench_trials,
                                         bench_seed >= 0 ? bench_seed : 1, bench_threads, bench_mismatch, 3,
                                         bench_model_error, bench_false_alarm)
          : bench_what == "fusion" ? BenchFusion(bench_object, bench_trials, bench_world, bench_seed, bench_mismatch,
                                                 bench_threads, bench_plot)
          : bench_what == "faults" ? BenchFaults(object_given ? bench_object : "", bench_trials, bench_world,
                                                 bench_seed, bench_mismatch, bench_threads, bench_faults, bench_list)
          : bench_what == "control" ? BenchControl(bench_object, bench_trials, bench_world, bench_seed, bench_mismatch,
                                                   bench_threads, bench_list, bench_pokes, bench_arm, bench_impedance,
                                                   bench_estimator, bench_belief, bench_exact_checks,
                                                   bench_saturation_weight, bench_camera_calibration,
                                                   bench_poke_at, bench_turn_model, bench_mismatch_params,
                                                   bench_turn_gain, bench_point, bench_exact_rescues,
                                                   bench_excursion_weight, bench_noise_checks)
                                    : BenchTruths();
    } else if (*slide_cmd) {
      out = ToppleSlide(object, oms::mechanics::PushMode::kSlide, slide_distance, ts_world, ts_seed, ts_log);
    } else if (*topple_cmd) {
      out = ToppleSlide(object, oms::mechanics::PushMode::kTopple, 0.0, ts_world, ts_seed, ts_log);
    } else if (*reach) {
      out = Reach(reach_target, reach_obstacles, reach_urdf);
    } else if (*simulate) {
      out = Simulate(scenario_path, world, seed, log_path, simulate_html);
    } else if ((*describe || *plan) && !oms::models::FindCatalogObject(object) &&
               oms::models::ResolveObjectModel(object)->box() == nullptr) {
      // a shape other than the box, through the association map (docs/action_language.md, "Object Models")
      const auto m = oms::models::ResolveObjectModel(object);
      out = *describe ? ShapeObjectJson(*m) : ShapePlanHeight(*m, mode, Finite(finger_diameter, "--finger-diameter"));
    } else {
      const BoxModel model(oms::models::ResolveObject(object));
      if (*describe) {
        out = ObjectJson(model.params());
      } else if (*predict) {
        out = PredictStatic(model, oms::models::ParseFace(face), Finite(height, "--height"), Finite(force, "--force"),
                            Finite(offset, "--offset"));
      } else if (*plan) {
        out = PlanHeight(model, mode, Finite(finger_diameter, "--finger-diameter"), oms::models::ParseFace(face));
      } else if (*ls) {
        out = LimitSurfaceReport(model, grid, samples);
      } else if (*push && (!push_from.empty() || !push_to.empty())) {
        if (push_from.empty() || push_to.empty()) throw std::invalid_argument("push: --from and --to go together");
        out = ControlledPush(object, push_from, push_to, push_world, push_seed, push_mismatch, push_force, push_log,
                             push_arm, push_impedance, push_estimator, push_belief, push_html, push_exact_checks,
                             push_saturation_weight, push_camera_calibration, push_workspace, push_turn_model,
                             push_turn_gain, push_point, push_exact_rescues, push_excursion_weight,
                             push_noise_checks);
      } else if (*push) {
        out = Push(model, Finite(offset, "--offset"), Finite(speed, "--speed"), Finite(duration, "--duration"));
      }
    }
    if (out.is_object() && out.contains("text_lines")) {  // a report with a plain-text form (oms do)
      const json lines = out["text_lines"];
      out.erase("text_lines");
      if (!as_json) {
        for (const auto& line : lines) std::cout << line.get<std::string>() << "\n";
        return 0;
      }
    }
    if (*demo && !as_json) {
      PrintDemoText(out);
    } else {
      Print(out, as_json);
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "oms: error: " << oms::internal::OneLine(e.what()) << "\n";
    return 1;
  }
}
