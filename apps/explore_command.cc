// `oms explore OBJECT`: the robot measures the object itself (seed sec. 4.4, issue 6) — weight by tilting, the
// object–table and finger–object friction coefficients, the centre-of-pressure offset — in the simulator, against a
// truth drawn away from the catalog (nothing is read back), and optionally stores the estimates in the knowledge base.
// The procedures live in the library (oms/exploration/*_procedures.h); this file binds options, runs them in order
// (the mass first: the table friction divides by it) and prints one JSON object.
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <initializer_list>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "commands.h"
#include "oms/exploration/estimate.h"
#include "oms/exploration/finger_procedures.h"
#include "oms/exploration/table_procedures.h"
#include "oms/knowledge/estimate_store.h"
#include "oms/models/object_catalog.h"
#include "oms/sim/sensors.h"

namespace {

using nlohmann::json;
using oms::exploration::Estimate;

struct ExploreCli {
  std::string object;
  std::string world = "exact";
  long long seed = 1;
  int repeat = 10;
  bool save = false;
  std::string db;
  bool calibrate_force = false;
};

// the knowledge base's instance of the robot's force sensor (its calibration is the robot's, not an object's)
constexpr const char* kForceSensorInstance = "force-sensor";


// one scalar parameter: value, std, truth and relative error, or the status saying why there is none
json ScalarJson(const Estimate& e, double truth) {
  json j = {{"method", e.method}, {"truth", truth}};
  if (!e.ok()) {
    j["status"] = e.status;
    j["value"] = nullptr;
    j["std"] = nullptr;
    j["relative_error"] = nullptr;
    return j;
  }
  j["value"] = e.value;
  j["std"] = e.std;
  j["repetitions"] = e.samples.size();
  j["relative_error"] = truth != 0.0 ? json((e.value - truth) / truth) : json(nullptr);
  return j;
}

// the default knowledge base: $OMS_DB, else $XDG_DATA_HOME/oms/knowledge.db, else ~/.local/share/oms/knowledge.db
std::string DefaultDb() {
  if (const char* p = std::getenv("OMS_DB"); p != nullptr && *p != '\0') return p;
  std::filesystem::path base;
  if (const char* x = std::getenv("XDG_DATA_HOME"); x != nullptr && *x != '\0') {
    base = x;
  } else if (const char* h = std::getenv("HOME"); h != nullptr && *h != '\0') {
    base = std::filesystem::path(h) / ".local" / "share";
  } else {
    throw std::invalid_argument("--save: no --db given and neither OMS_DB, XDG_DATA_HOME nor HOME is set");
  }
  return (base / "oms" / "knowledge.db").string();
}

json RunExplore(const ExploreCli& o) {
  if (o.repeat < 1 || o.repeat > 1000) throw std::invalid_argument("--repeat must be in [1, 1000], got " + std::to_string(o.repeat));
  const oms::models::BoxParams catalog = oms::models::ResolveObject(o.object);
  const auto seed = static_cast<std::uint64_t>(o.seed);
  // simulation: the truth is the catalog object drawn ±30 % (mass, friction) with a centre-of-mass offset
  const oms::models::BoxParams truth = oms::exploration::DrawExplorationTruth(catalog, seed);
  const oms::sim::TruthKind world = oms::sim::ParseTruthKind(o.world);
  // open the knowledge base before an hour of work, so a bad file fails at once (and is never touched)
  std::unique_ptr<oms::knowledge::EstimateStore> store;
  std::string db_path;
  if (o.save) {
    // the default place is made if missing (a first run); a file the user names goes where they said, or nowhere
    db_path = o.db.empty() ? DefaultDb() : o.db;
    const auto parent = std::filesystem::path(db_path).parent_path();
    if (o.db.empty() && !parent.empty()) std::filesystem::create_directories(parent);
    if (!parent.empty() && !std::filesystem::is_directory(parent)) {
      throw std::invalid_argument("--db: no directory '" + parent.string() + "' for the knowledge base '" + db_path + "'");
    }
    store = std::make_unique<oms::knowledge::EstimateStore>(oms::knowledge::EstimateStore::Open(db_path));
  }

  // weight by tilting needs a truth that tilts: the quasi-static worlds cannot, so it always runs in `mujoco`
  oms::exploration::TableProcedureOptions table;
  table.repetitions = o.repeat;
  table.seed = seed;
  table.world = oms::sim::TruthKind::kMujoco;
  // where the box pivots is geometry the robot knows; the simulated MuJoCo box stands on an n×n grid of spheres at
  // the cell centres and so pivots about its outer row, 1/(2n) of its length inside the edge (a real box: 0)
  table.support_inset_share = 0.5 / static_cast<double>(table.mujoco.support_points_per_axis);
  // the force sensor's gain: weighed now on the reference weight, or the stored calibration of --db, or none (then
  // the mass carries the sensor's gain error: +2 % in the simulator, docs/exploration_table.md)
  Estimate gain = oms::exploration::Unmeasurable(
      "force_gain", "none", "not calibrated: the mass carries the force sensor's gain error (run with --calibrate-force)");
  std::string gain_source = "none";
  if (o.calibrate_force) {
    gain = oms::exploration::CalibrateForceGain(table);
    gain_source = "measured now";
  } else if (!o.db.empty() && std::filesystem::exists(o.db)) {
    std::optional<oms::knowledge::EstimateStore> reader;
    const oms::knowledge::EstimateStore& stored = store ? *store : reader.emplace(oms::knowledge::EstimateStore::Open(o.db));
    for (const auto& row : stored.Latest(kForceSensorInstance)) {
      if (row.parameter != "force_gain" || !(row.value > 0.0)) continue;
      gain = oms::exploration::Summarize("force_gain", row.method, {row.value});
      gain.std = row.std;
      gain_source = "knowledge base " + o.db + " (" + row.time_utc + ")";
    }
  }
  const oms::exploration::TiltEstimates tilt_raw = oms::exploration::MeasureMassAndComByTilting(catalog, truth, table);
  oms::exploration::TiltEstimates tilt = tilt_raw;
  tilt.mass = oms::exploration::CorrectForGain(tilt_raw.mass, gain);
  // the table friction in the chosen world, divided by the mass as the same sensor weighed it, uncorrected (the
  // sensor's gain error then cancels in μ), pushed through the centre of mass the tilts found (so it does not turn)
  table.world = world;
  oms::models::BoxParams believed_after_tilt = catalog;
  if (tilt.com_offset_x.ok()) believed_after_tilt.com_offset_m.x() = tilt.com_offset_x.value;
  const oms::exploration::TableFrictionEstimates tf = oms::exploration::MeasureTableFriction(
      believed_after_tilt, truth, tilt_raw.mass.ok() ? tilt_raw.mass.value : std::nan(""), table);
  oms::exploration::FingerProcedureOptions finger;
  finger.repetitions = o.repeat;
  finger.seed = seed;
  finger.world = world;
  oms::exploration::FingerFrictionEstimates ff;
  if (world == oms::sim::TruthKind::kMujoco) {
    // MuJoCo has one friction coefficient per contact pair and its soft contact creeps before the cone's edge:
    // the angled push misreads both finger coefficients there (docs/exploration_finger.md) — say so, no number
    const char* why = "the mujoco world has one soft-contact friction coefficient: the angled push cannot read the "
                      "finger's static and kinetic friction there (use --world exact)";
    ff.mu_static = oms::exploration::Unmeasurable("mu_finger_static", "press-slide", why);
    ff.mu_kinetic = oms::exploration::Unmeasurable("mu_finger_kinetic", "press-slide", why);
  } else {
    ff = oms::exploration::MeasureFingerFriction(catalog, truth, finger);
  }
  oms::exploration::TableFrictionEstimates table_friction = tf;
  if (world == oms::sim::TruthKind::kMujoco) {
    // one coefficient: the break-away peak is the kinetic one, μ_s cannot be told from μ_k
    table_friction.mu_static = oms::exploration::Unmeasurable(
        "mu_table_static", tf.mu_static.method,
        "the mujoco world has one table friction coefficient (kinetic): no break-away peak to read (use --world exact)");
  }
  const oms::exploration::CopOffsetEstimates cop = oms::exploration::MeasureCopOffset(catalog, truth, finger);

  json out = {{"object", catalog.name},
              {"world", o.world},
              {"seed", o.seed},
              {"repeat", o.repeat},
              {"mass_world", "mujoco"}};
  out["mass_kg"] = ScalarJson(tilt.mass, truth.mass_kg);
  out["mass_uncorrected_kg"] = ScalarJson(tilt_raw.mass, truth.mass_kg);
  json g = ScalarJson(gain, 1.0 + oms::sim::ForceSensorParams{}.scale_error);
  g["source"] = gain_source;
  out["force_gain"] = g;
  out["mu_table_static"] = ScalarJson(table_friction.mu_static, truth.mu_table.mu_static);
  out["mu_table_kinetic"] = ScalarJson(table_friction.mu_kinetic, truth.mu_table.mu_kinetic);
  out["mu_finger_static"] = ScalarJson(ff.mu_static, truth.mu_finger.mu_static);
  out["mu_finger_kinetic"] = ScalarJson(ff.mu_kinetic, truth.mu_finger.mu_kinetic);
  // the centre-of-pressure offset from the geometric centre, in the box frame G [m]: a vector, so its error is a
  // distance, not a relative error (the truth may be 0)
  json c = {{"method", cop.x.method}, {"truth", {truth.com_offset_m.x(), truth.com_offset_m.y()}}};
  if (cop.x.ok() && cop.y.ok()) {
    c["value"] = {cop.x.value, cop.y.value};
    c["std"] = {cop.x.std, cop.y.std};
    c["repetitions"] = std::min(cop.x.samples.size(), cop.y.samples.size());
    c["error_m"] = std::hypot(cop.x.value - truth.com_offset_m.x(), cop.y.value - truth.com_offset_m.y());
    c["relative_error"] = nullptr;
  } else {
    c["status"] = !cop.x.ok() ? cop.x.status : cop.y.status;
    c["value"] = nullptr;
    c["std"] = nullptr;
    c["error_m"] = nullptr;
    c["relative_error"] = nullptr;
  }
  out["cop_offset_m"] = c;
  out["com_offset_x_by_tilt_m"] = ScalarJson(tilt.com_offset_x, truth.com_offset_m.x());

  // the knowledge base: every measured value in one transaction; what could not be measured is not stored
  json saved = nullptr;
  if (store) {
    std::vector<oms::knowledge::StoredEstimate> rows;
    for (const Estimate* e : std::initializer_list<const Estimate*>{&tilt.mass, &table_friction.mu_static, &table_friction.mu_kinetic, &ff.mu_static, &ff.mu_kinetic, &cop.x, &cop.y}) {
      if (!e->ok()) continue;
      oms::knowledge::StoredEstimate r;
      r.instance = catalog.name;
      r.parameter = e->parameter;
      r.value = e->value;
      r.std = e->std;
      r.method = e->method;
      r.seed = seed;
      rows.push_back(r);
    }
    if (o.calibrate_force && gain.ok()) {
      oms::knowledge::StoredEstimate r;
      r.instance = kForceSensorInstance;
      r.parameter = gain.parameter;
      r.value = gain.value;
      r.std = gain.std;
      r.method = gain.method;
      r.seed = seed;
      rows.push_back(r);
    }
    store->Save(rows);
    saved = {{"db", db_path}, {"rows", rows.size()}};
  }
  out["saved"] = saved;
  return out;
}

const bool registered = oms::cli::RegisterCommand([](CLI::App& app, bool& as_json) {
  auto o = std::make_shared<ExploreCli>();
  auto* cmd = app.add_subcommand("explore", "the robot measures the object itself in the simulator (weight by tilting, "
                                            "table and finger friction, centre-of-pressure offset) against a truth "
                                            "drawn ±30 % from the catalog");
  cmd->add_option("OBJECT", o->object, "catalog name or YAML file")->required();
  cmd->add_option("--world", o->world, "truth for the friction and offset procedures (weight by tilting always runs "
                                       "in mujoco, the truth that tilts; default exact)")
      ->check(CLI::IsMember({"exact", "mujoco"}));
  cmd->add_option("--seed", o->seed, "seed of the drawn truth and of every repetition's world (default 1)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--repeat", o->repeat, "repetitions per procedure (default 10)");
  cmd->add_flag("--save", o->save, "store the estimates in the knowledge base (--db)");
  cmd->add_option("--db", o->db, "knowledge base file (default: $OMS_DB, else ~/.local/share/oms/knowledge.db)");
  cmd->add_flag("--calibrate-force", o->calibrate_force,
                "first weigh the reference weight (1.000 kg) to calibrate the force sensor's gain, and correct the mass "
                "by it (stored with --save; without this flag the gain stored in --db is used, if any)");
  cmd->add_flag("--json", as_json, "print one JSON object");
  return std::pair<CLI::App*, oms::cli::CommandRunner>(cmd, [o] { return RunExplore(*o); });
});

}  // namespace
