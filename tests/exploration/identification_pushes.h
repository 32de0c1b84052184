// Pushes the identification tests share (quick and slow): scripted pushes of ice tea, run, logged and read back.
#pragma once

#include <cmath>
#include <cstdio>
#include <sstream>
#include <vector>

#include "oms/exploration/online_identification.h"
#include "oms/geometry/polygon.h"
#include "oms/models/object_catalog.h"
#include "oms/sim/jsonl_log.h"
#include "oms/sim/log_reader.h"
#include "oms/sim/scenario.h"
#include "oms/sim/world.h"

namespace oms::exploration::identification_pushes {

// a scripted push of ice tea (9 × 9 cm base) on its −x face, `offset_share` of the half-width off centre towards +y,
// along `direction_deg` from +x, over `length_m` at 2 cm/s; the camera has no calibration offset (see
// docs/identification.md: a constant extrinsic error biases the contact geometry and is not identified here)
inline sim::Scenario PushScenario(sim::TruthKind truth, const models::BoxParams& object, double offset_share,
                           double length_m, double direction_deg, std::uint64_t seed, double yaw_deg = 0.0) {
  sim::Scenario s;
  s.source = "identification-test";
  s.object = object;
  s.truth = truth;
  s.seed = seed;
  s.initial_pose = geometry::Pose2(0.6, 0.0, yaw_deg * M_PI / 180.0);
  s.finger.radius_m = 0.01;
  s.finger_height_m = 0.05;
  // the face the finger meets: −x at yaw 0, −y at yaw 90°
  const bool turned = std::abs(yaw_deg - 90.0) < 1e-9;
  const double lx = turned ? object.dimensions_m.y() : object.dimensions_m.x();
  const double ly = turned ? object.dimensions_m.x() : object.dimensions_m.y();
  const Eigen::Vector2d start(0.6 - lx / 2 - s.finger.radius_m - 0.004, offset_share * ly / 2);
  s.finger_start_W = start;
  const double a = direction_deg * M_PI / 180.0;
  s.waypoints.push_back({start + length_m * Eigen::Vector2d(std::cos(a), std::sin(a)), 0.02});
  s.duration_s = (length_m + 0.004) / 0.02 + 0.5;
  s.camera.calibration_offset = geometry::Pose2();
  return s;
}

// runs the scenario, logs it and reads the log back (readings only, as the CLI does)
inline sim::SimLog RunAndRead(const sim::Scenario& s, bool include_truth = false) {
  std::stringstream buffer;
  sim::JsonlLog log(buffer);
  sim::RunScripted(s, &log);
  return sim::ReadSimLog(buffer, "test.jsonl", include_truth);
}

inline models::BoxParams IceTea() { return *models::FindCatalogObject("ice-tea"); }

inline geometry::Polygon Outline(const models::BoxParams& p) {
  return geometry::Polygon::Rectangle(p.dimensions_m.x(), p.dimensions_m.y());
}

inline void Print(const char* what, const IdentificationResult& r) {
  std::printf("%s: c %.5f ± %.5f [%s], mu %.4f ± %.4f [%s], offset (%.5f ± %.5f, %.5f ± %.5f) [%s|%s], it %d, "
              "cost %.2f → %.2f, frames %d, windows %d (skipped %d), outliers %d, rms %.3f mm %.3f°\n",
              what, r.c.value, r.c.std, r.c.status.c_str(), r.mu_finger.value, r.mu_finger.std,
              r.mu_finger.status.c_str(), r.offset_x.value, r.offset_x.std, r.offset_y.value, r.offset_y.std,
              r.offset_x.status.c_str(), r.offset_y.status.c_str(), r.iterations, r.initial_cost, r.final_cost,
              r.frames_used, r.windows_used, r.windows_skipped, r.outlier_frames, r.rms_position_m * 1e3,
              r.rms_yaw_rad * 180 / M_PI);
}

// six pushes on the −x and −y faces, off centre and oblique, so that every parameter is seen (seeded)
struct PushSpec {
  double share, direction_deg, yaw_deg;
};
inline constexpr PushSpec kPushes[] = {{0.5, 0.0, 0.0},   {-0.3, 25.0, 0.0}, {0.4, 0.0, 90.0},
                                {-0.5, 0.0, 90.0}, {0.2, -20.0, 0.0}, {-0.4, 15.0, 90.0}};

// the six pushes in `truth` with the hidden centre-of-pressure offset p_GO and finger friction mu, seeds from `seed`
inline std::vector<PushObservations> Pushes(sim::TruthKind truth, const models::BoxParams& object,
                                            const Eigen::Vector2d& p_GO, const mechanics::FrictionCoefficients& mu,
                                            std::uint64_t seed = 11) {
  std::vector<PushObservations> out;
  for (const PushSpec& p : kPushes) {
    sim::Scenario s = PushScenario(truth, object, p.share, 0.06, p.direction_deg, seed++, p.yaw_deg);
    s.exact.com_offset_m = p_GO;
    s.exact.has_mu_finger = true;
    s.exact.mu_finger = mu;
    out.push_back(ObservationsFromSimLog(RunAndRead(s), Outline(object)));
  }
  return out;
}

}  // namespace oms::exploration::identification_pushes
