// The reach figures of docs/robot.md: 500 seeded finger-down targets above the table, obstacles fixed and moving.
#include "oms/robot/reach.h"

#include <cmath>
#include <cstdio>
#include <random>

#include <gtest/gtest.h>

namespace oms::robot {
namespace {

const std::string kUrdf = std::string(OMS_SOURCE_DIR) + "/models/robot/kuka_lwr4_finger.urdf";

TEST(ReachTest, FiveHundredFingerDownTargetsAboveTheTable) {
  const KinematicChain arm = LoadArmWithFinger(kUrdf, NominalFingerTheta(), CalcRosieRightArmMount());
  const Eigen::VectorXd q_home = HomeJointAngles();
  // the finger-down workspace (docs/robot.md): x 0.55–0.9, y −0.5–0.1, 2–20 cm above the table
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> ux(0.55, 0.90), uy(-0.5, 0.1), uz(0.87, 1.05);
  int reached = 0;
  double worst_margin_deg = 1e9, worst_time = 0.0, min_sigma = 1e9, worst_pos_mm = 0.0, worst_deg = 0.0;
  for (int i = 0; i < 500; ++i) {
    ReachRequest request;
    request.p_WT_goal = Eigen::Vector3d(ux(rng), uy(rng), uz(rng));
    const ReachResult r = RunReachFrom(request, arm, q_home);
    // never beyond a limit, whatever the outcome
    EXPECT_GE(r.min_joint_limit_margin_deg, 0.0) << i;
    if (r.reached) {
      ++reached;
      EXPECT_LE(r.position_error_mm, 1.0);
      EXPECT_LE(r.orientation_error_deg, 1.0);
      EXPECT_LE(r.duration_s, 5.0);
      worst_time = std::max(worst_time, r.duration_s);
      worst_pos_mm = std::max(worst_pos_mm, r.position_error_mm);
      worst_deg = std::max(worst_deg, r.orientation_error_deg);
    } else {
      std::printf("not reached: (%.3f, %.3f, %.3f) %.1f mm %.2f deg\n", request.p_WT_goal.x(), request.p_WT_goal.y(),
                  request.p_WT_goal.z(), r.position_error_mm, r.orientation_error_deg);
    }
    worst_margin_deg = std::min(worst_margin_deg, r.min_joint_limit_margin_deg);
    min_sigma = std::min(min_sigma, r.min_sigma);
  }
  std::printf("reach: %d/500 reached (%.1f%%), slowest %.3f s, worst reached error %.3f mm %.3f deg, "
              "worst joint-limit margin %.2f deg, smallest sigma_min %.4f\n",
              reached, reached / 5.0, worst_time, worst_pos_mm, worst_deg, worst_margin_deg, min_sigma);
  EXPECT_GE(reached, 495);
}

// found by the command-line mutation test: an obstacle around the fingertip or the goal, or one of 1e308 m, ran the
// 5 s and reported NaN positions; now one message naming the problem
TEST(ReachTest, AnObstacleAroundTheStartOrTheGoalOrBeyondTheRoomIsRefused) {
  const auto message = [](const ReachObstacle& o, const Eigen::Vector3d& goal) {
    ReachRequest request;
    request.urdf_path = kUrdf;
    request.p_WT_goal = goal;
    request.obstacles.push_back(o);
    try {
      RunReach(request);
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("<accepted>");
  };
  const Eigen::Vector3d goal(0.60, -0.45, 0.95);
  // the goal within radius + margin (3 cm) of the centre
  EXPECT_NE(message({goal + Eigen::Vector3d(0.05, 0, 0), 0.025}, goal).find("goal lies inside"), std::string::npos);
  // the home fingertip, near (0.75, −0.2, 1.0), inside the safety sphere
  EXPECT_NE(message({Eigen::Vector3d(0.75, -0.2, 1.0), 0.05}, goal).find("starts inside"), std::string::npos);
  EXPECT_NE(message({Eigen::Vector3d(0.75, -0.2, 1.0), 1e308}, goal).find("within 100 m"), std::string::npos);
  EXPECT_NE(message({Eigen::Vector3d(1e300, 0, 0), 0.1}, goal).find("within 100 m"), std::string::npos);
  // just outside both safety spheres: accepted (it runs)
  EXPECT_EQ(message({goal + Eigen::Vector3d(0.06, 0, 0), 0.025}, goal), "<accepted>");
}

TEST(ReachTest, ObstacleBetweenStartAndGoalIsAvoided) {
  // the home tip is near (0.75, −0.2, 1.0); the goal is 30 cm away with a sphere on the straight line
  ReachRequest request;
  request.urdf_path = kUrdf;
  request.p_WT_goal = Eigen::Vector3d(0.60, -0.45, 0.95);
  request.obstacles.push_back({Eigen::Vector3d(0.675, -0.325, 0.975), 0.04});
  const ReachResult r = RunReach(request);
  std::printf("obstacle: reached %d in %.2f s, min clearance to the surface %.4f m, to the safety sphere %.4f m, "
              "final (%.3f, %.3f, %.3f)\n",
              r.reached, r.duration_s, r.min_obstacle_clearance_m, r.min_safety_clearance_m, r.p_WT_final.x(),
              r.p_WT_final.y(), r.p_WT_final.z());
  EXPECT_TRUE(r.reached) << r.message;
  EXPECT_GE(r.min_safety_clearance_m, 0.0);
  EXPECT_GE(r.min_obstacle_clearance_m, request.safety_margin_m);

  // without the obstacle the straight path would have gone through it
  ReachRequest free = request;
  free.obstacles.clear();
  const ReachResult straight = RunReach(free);
  EXPECT_TRUE(straight.reached);
  EXPECT_LT(straight.duration_s, r.duration_s);
}

TEST(ReachTest, MovingObstacleIsAvoided) {
  const KinematicChain arm = LoadArmWithFinger(kUrdf, NominalFingerTheta(), CalcRosieRightArmMount());
  VectorField field;
  PoseAttractor goal;
  goal.p_WG = Eigen::Vector3d(0.65, -0.4, 0.95);
  goal.R_WG = FingerDownOrientation();
  field.Add(goal);
  SphereRepeller ball;
  ball.radius_m = 0.04;
  ball.safety_margin_m = 0.03;
  const Eigen::Vector3d start(0.80, -0.5, 0.97), velocity(0.0, 0.12, 0.0);  // sweeps across the path
  ball.p_WO = start;
  ball.velocity_W = velocity;
  const int id = field.Add(ball);
  VfClik clik(arm, field);
  Eigen::VectorXd q = HomeJointAngles();
  const double dt = 0.002;
  double min_clearance = 1e9, min_start_distance = 1e9;
  bool reached = false;
  for (int k = 0; k < 3000; ++k) {
    const Eigen::Vector3d p_WO = start + velocity * (k * dt);
    clik.field().MoveSphere(id, p_WO, velocity);
    const Eigen::Vector3d p = arm.CalcPose(q).translation();
    min_clearance = std::min(min_clearance, clik.field().CalcSafetyClearance(p));
    min_start_distance = std::min(min_start_distance, (p - p_WO).norm());
    if ((p - goal.p_WG).norm() < 1e-3) reached = true;
    q += clik.Step(q, dt) * dt;
  }
  std::printf("moving obstacle: min clearance to its safety sphere %.4f m, reached %d\n", min_clearance, reached);
  EXPECT_GE(min_clearance, 0.0);
  EXPECT_LT(min_start_distance, 0.15);  // the ball did come close: the test exercised the repeller
  EXPECT_TRUE(reached);
}

}  // namespace
}  // namespace oms::robot
