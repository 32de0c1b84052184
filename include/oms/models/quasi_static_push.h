#pragma once

#include <Eigen/Core>

#include "oms/geometry/pose2.h"
#include "oms/models/box_model.h"

namespace oms::models {

struct PushRolloutOptions {
  double dt_s = 1e-3;        ///< integration step [s]
  double duration_s = 2.0;   ///< how long the finger moves [s]
};

/// Result of a quasi-static straight push predicted by the planar sliding model.
struct PushRollout {
  geometry::Pose2 X_WO_final;   ///< object pose at the end [m, rad]
  double duration_s = 0.0;      ///< time simulated (shorter if contact was lost)
  double finger_travel_m = 0.0; ///< distance the finger moved
  double slip_distance_m = 0.0; ///< integral of |v_slip| (finger sliding along the face)
  bool contact_lost = false;    ///< the finger slid off the face or stopped pushing
  int steps = 0;
};

/// Predicts a push by a point finger moving at a constant velocity v_WF_W [m/s] in W, starting in contact with
/// `face` at `offset_m` from the face centre, at mid-height: at each step the finger's position on the face gives the
/// contact point, the planar sliding model (with the kinetic finger–object coefficient) gives the object twist and the
/// finger slip (eq. 4.22–4.25), and the pose moves by the exact SE(2) exponential. The forward model only: no
/// inertia, no stick–slip; the simulator adds the truths this ignores. Allocation-free.
/// @throws std::invalid_argument for a bad step, duration or offset.
PushRollout RollOutStraightPush(const BoxModel& model, const geometry::Pose2& X_WO0, Face face, double offset_m,
                                const Eigen::Vector2d& v_WF_W, const PushRolloutOptions& options = {});

}  // namespace oms::models
