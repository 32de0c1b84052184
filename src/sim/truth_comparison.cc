#include "oms/sim/truth_comparison.h"

#include <stdexcept>

#include "oms/mechanics/push_height_planner.h"
#include "oms/models/box_model.h"
#include "oms/models/object_catalog.h"
#include "oms/sim/world.h"

namespace oms::sim {

Scenario MakePushScenario(const PushCase& c, TruthKind truth, std::uint64_t seed) {
  const auto params = models::FindCatalogObject(c.object);
  if (!params) throw std::invalid_argument("unknown catalog object '" + c.object + "'");
  const models::BoxModel model(*params);
  Scenario s;
  s.source = "push-case:" + c.object;
  s.object = *params;
  s.truth = truth;
  s.seed = seed;
  s.initial_pose = geometry::Pose2(0.6, 0.0, 0.0);
  // push low enough to slide without tipping (sec. 5.1)
  const auto plan = mechanics::PlanPushHeight(model.topple_slide(), params->dimensions_m.z(), Eigen::Vector2d::UnitX(),
                                              mechanics::PushMode::kSlide);
  s.finger_height_m = plan.feasible ? plan.height_m : 0.5 * params->dimensions_m.z();
  const double face_x = 0.6 - 0.5 * params->dimensions_m.x();
  const double offset = c.offset_fraction * params->dimensions_m.y();
  s.finger_start_W = {face_x - s.finger.radius_m - c.gap_m, offset};
  s.waypoints = {{Eigen::Vector2d(face_x - s.finger.radius_m + c.push_m, offset), c.speed_mps}};
  s.duration_s = (c.push_m + c.gap_m) / c.speed_mps + 0.5;
  s.Validate();
  return s;
}

PushOutcome RunPushCase(const PushCase& c, TruthKind truth) {
  const Scenario s = MakePushScenario(c, truth);
  const RunSummary r = RunScripted(s);
  PushOutcome o;
  o.push = c;
  o.truth = truth;
  o.final_pose = r.final_pose;
  o.yaw_change_rad = r.yaw_change_rad;
  o.max_tilt_rad = r.max_tilt_rad;
  return o;
}

std::vector<PushCase> StandardPushCases() {
  std::vector<PushCase> cases;
  for (const auto& object : models::BuiltinCatalog()) {
    cases.push_back({object.name, 0.0, 0.20, 0.02, 0.005});
    for (double offset : {0.1, 0.25}) {
      for (double length : {0.05, 0.15}) cases.push_back({object.name, offset, length, 0.02, 0.005});
    }
  }
  return cases;
}

}  // namespace oms::sim
