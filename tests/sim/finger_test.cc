#include "oms/sim/finger.h"

#include <cmath>
#include <stdexcept>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace oms::sim {
namespace {

TEST(Finger, FirstOrderLagMatchesTheAnalyticStepResponse) {
  FingerParams p;
  p.time_constant_s = 0.05;
  Finger f(p, Eigen::Vector3d(0.1, 0.2, 0.03));
  const Eigen::Vector3d v_cmd(0.02, -0.01, 0.0);
  const double dt = 0.001;
  for (int k = 0; k < 200; ++k) f.Step(v_cmd, dt);
  const double t = 0.2, tau = 0.05;
  // v(t) = v_cmd (1 − e^(−t/τ)); x(t) = x0 + v_cmd (t − τ (1 − e^(−t/τ)))
  const double a = 1.0 - std::exp(-t / tau);
  EXPECT_NEAR((f.state().v_WF - v_cmd * a).norm(), 0.0, 1e-12);
  const Eigen::Vector3d x = Eigen::Vector3d(0.1, 0.2, 0.03) + v_cmd * (t - tau * a);
  EXPECT_NEAR((f.state().p_WF - x).norm(), 0.0, 1e-12);
  // the step size does not change the exact discretization
  Finger g(p, Eigen::Vector3d(0.1, 0.2, 0.03));
  for (int k = 0; k < 20; ++k) g.Step(v_cmd, 0.01);
  EXPECT_NEAR((g.state().p_WF - f.state().p_WF).norm(), 0.0, 1e-12);
}

TEST(Finger, ZeroLagFollowsAtOnceAndSpeedIsClipped) {
  FingerParams p;
  p.time_constant_s = 0.0;
  p.max_speed_mps = 0.1;
  Finger f(p, Eigen::Vector3d::Zero());
  const FingerState moving = f.Step(Eigen::Vector3d(0.3, 0.4, 0.0), 0.5);  // 0.5 m/s asked, 0.1 m/s allowed
  EXPECT_NEAR(moving.v_WF.norm(), 0.1, 1e-15);
  EXPECT_NEAR(f.state().p_WF.x(), 0.03, 1e-15);
  EXPECT_NEAR(f.state().p_WF.y(), 0.04, 1e-15);
  EXPECT_EQ(moving.p_WF, Eigen::Vector3d::Zero()) << "the step reports where it started";
}

TEST(Finger, RejectsBadParamsAndCommands) {
  FingerParams p;
  p.radius_m = -0.01;
  try {
    Finger f(p, Eigen::Vector3d::Zero());
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("finger.radius_m must be > 0, got -0.01"));
  }
  Finger f(FingerParams{}, Eigen::Vector3d::Zero());
  EXPECT_THROW(f.Step(Eigen::Vector3d(NAN, 0, 0), 0.001), std::invalid_argument);
}

}  // namespace
}  // namespace oms::sim
