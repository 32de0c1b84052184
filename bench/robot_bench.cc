// Cost of one VFclik cycle on the LWR + finger: forward kinematics and Jacobian (KDL), the vector field
// (pose attractor, two spheres, the table, a shadow), weighted DLS with joint-limit weights and null space.
#include <benchmark/benchmark.h>

#include "oms/robot/finger_kinematics.h"
#include "oms/robot/reach.h"

namespace {

using namespace oms::robot;

void BM_VfClikCycle(benchmark::State& state) {
  const KinematicChain arm = LoadArmWithFinger(DefaultRobotUrdfPath(), NominalFingerTheta(), CalcRosieRightArmMount());
  VectorField field;
  PoseAttractor goal;
  goal.p_WG = Eigen::Vector3d(0.65, -0.35, 0.95);
  goal.R_WG = FingerDownOrientation();
  field.Add(goal);
  SphereRepeller a, b;
  a.p_WO = Eigen::Vector3d(0.7, -0.28, 0.97);
  b.p_WO = Eigen::Vector3d(0.6, -0.1, 0.95);
  field.Add(a);
  field.Add(b);
  PlaneRepeller table;
  table.p_WP = Eigen::Vector3d(0, 0, 0.85);
  field.Add(table);
  ShadowRepeller shadow;
  shadow.p_WO = a.p_WO;
  field.Add(shadow);
  VfClik clik(arm, field);
  Eigen::VectorXd q = HomeJointAngles();
  const double dt = 0.002;
  for (auto _ : state) {
    const Eigen::VectorXd& qdot = clik.Step(q, dt);
    q += qdot * dt;
    benchmark::DoNotOptimize(q.data());
    if ((clik.last_X_WT().translation() - goal.p_WG).norm() < 2e-3) q = HomeJointAngles();  // keep moving
  }
}
BENCHMARK(BM_VfClikCycle);

void BM_FingerForceEstimate(benchmark::State& state) {
  const auto finger = FingerKinematics::FromDefaultUrdf(DefaultRobotUrdfPath());
  const Eigen::Vector3d theta(0.05, 0.6, 0.6);
  const Eigen::VectorXd tau = finger.CalcJointTorques(theta, Eigen::Vector3d(1, -2, 3));
  for (auto _ : state) benchmark::DoNotOptimize(finger.EstimateTipForce(theta, tau));
}
BENCHMARK(BM_FingerForceEstimate);

}  // namespace
