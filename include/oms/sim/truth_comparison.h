#pragma once

#include <string>
#include <vector>

#include "oms/geometry/pose2.h"
#include "oms/models/box_params.h"
#include "oms/sim/scenario.h"

namespace oms::sim {

/// A scripted push on face −x of a box at rest at (0.6, 0, 0): the fingertip starts `gap_m` from the face at
/// `offset_fraction` × face width off its centre (+y), at the slide-only pushing height of sec. 5.1, and moves
/// `push_m` beyond first touch along +x at `speed_mps`.
struct PushCase {
  std::string object;            ///< catalog name
  double offset_fraction = 0.0;  ///< contact offset as a fraction of the face width
  double push_m = 0.2;
  double speed_mps = 0.02;
  double gap_m = 0.005;
};

/// Builds the scenario of a push case for a truth (sensors at their defaults, no perturbations).
Scenario MakePushScenario(const PushCase& c, TruthKind truth, std::uint64_t seed = 1);

/// The final pose of one push case under one truth.
struct PushOutcome {
  PushCase push;
  TruthKind truth = TruthKind::kEllipsoid;
  geometry::Pose2 final_pose;
  double yaw_change_rad = 0.0;
  double max_tilt_rad = 0.0;
};

PushOutcome RunPushCase(const PushCase& c, TruthKind truth);

/// The issue-3 comparison matrix: for each catalog object, a 20 cm centre push, and pushes 1/10 and 1/4 of the face
/// off centre over 5 cm and 15 cm, all at 2 cm/s, each under the three truths.
std::vector<PushCase> StandardPushCases();

}  // namespace oms::sim
