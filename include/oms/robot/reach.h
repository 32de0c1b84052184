#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "oms/robot/vfclik.h"

namespace oms::robot {

/// A spherical obstacle for RunReach: centre and radius in W [m].
struct ReachObstacle {
  Eigen::Vector3d p_WO = Eigen::Vector3d::Zero();
  double radius_m = 0.05;
};

/// The `oms reach` job: bring the fingertip T of the simulated arm from its home pose to p_WT_goal, with the
/// finger pointing down (R_WG, the tool z along −W z), around the obstacles.
struct ReachRequest {
  Eigen::Vector3d p_WT_goal = Eigen::Vector3d(0.75, -0.2, 0.95);  ///< target of the fingertip in W [m]
  std::vector<ReachObstacle> obstacles;                            ///< spheres to avoid (safety margin added)
  double safety_margin_m = 0.03;       ///< safety radius of each obstacle = its radius + this
  double time_limit_s = 5.0;           ///< simulated time limit
  double dt_s = 0.002;                 ///< control cycle
  double position_tolerance_m = 1e-3;  ///< reached: position error ≤ this …
  double orientation_tolerance_rad = M_PI / 180.0;  ///< … and orientation error ≤ this
  std::string urdf_path;               ///< empty: DefaultRobotUrdfPath()
  std::optional<Eigen::Matrix3d> R_WG;  ///< goal orientation of the tool; empty: FingerDownOrientation()
};

/// Outcome of RunReach.
enum class ReachStatus {
  kReached,      ///< within both tolerances before the time limit
  kNotReached,   ///< time limit hit (e.g. target outside the workspace, or stuck behind an obstacle)
  kOutOfReach,   ///< rejected before moving: the target is farther from the shoulder than the arm is long
};

/// Result of RunReach. JSON names for `oms reach --json` in brackets.
struct ReachResult {
  ReachStatus status = ReachStatus::kNotReached;
  bool reached = false;                   ///< [reached]
  std::string_view message;               ///< one line for the status (static storage)
  double position_error_mm = 0.0;         ///< final |p_WT − p_WT_goal| [position_error_mm]
  double orientation_error_deg = 0.0;     ///< final angle of R_WG R_WTᵀ [orientation_error_deg]
  double min_obstacle_clearance_m = 0.0;  ///< min over the run of the tip's distance to the obstacle surfaces
                                          ///< (+inf without obstacles: print null) [min_obstacle_clearance_m]
  double min_safety_clearance_m = 0.0;    ///< the same to the safety spheres (< 0: entered one)
  double min_joint_limit_margin_deg = 0.0;  ///< min over the run and joints of the distance to a limit
                                            ///< [min_joint_limit_margin_deg]
  double duration_s = 0.0;                ///< simulated time until reached (or the limit)
  double min_sigma = 0.0;                 ///< smallest σ_min of the weighted Jacobian seen
  int steps = 0;                          ///< control cycles run
  Eigen::VectorXd q_final;                ///< final joint angles [rad]
  Eigen::Vector3d p_WT_final = Eigen::Vector3d::Zero();
};

const char* ToString(ReachStatus status);

/// The arm's home configuration: finger pointing down above the middle of the table region (p_WT ≈ (0.75, −0.2,
/// 1.0)), elbow up.
Eigen::VectorXd HomeJointAngles();

/// The finger-down goal orientation R_WG: tool z along −W z, tool x along W x.
Eigen::Matrix3d FingerDownOrientation();

/// Runs the reach in simulation (kinematic arm: q ← q + q̇ dt), from HomeJointAngles().
/// @throws std::invalid_argument for a non-finite goal or obstacle, radius ≤ 0, an obstacle centre or radius beyond
///         100 m, a goal or a start fingertip inside an obstacle's safety sphere, dt ≤ 0, time limit ≤ 0;
///         std::runtime_error for a missing/malformed URDF.
ReachResult RunReach(const ReachRequest& request);

/// The same from given start joint angles on a given arm (the arm's mount and tool as loaded).
ReachResult RunReachFrom(const ReachRequest& request, const KinematicChain& arm, const Eigen::VectorXd& q_start);

}  // namespace oms::robot
