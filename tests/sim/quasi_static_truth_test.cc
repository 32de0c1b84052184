#include "oms/sim/quasi_static_truth.h"

#include <cmath>
#include <memory>
#include <stdexcept>
#include <vector>

#include <gtest/gtest.h>

#include "oms/models/object_catalog.h"
#include "oms/models/quasi_static_push.h"
#include "oms/sim/finger.h"

namespace oms::sim {
namespace {

using models::BoxModel;
using models::FindCatalogObject;

std::unique_ptr<QuasiStaticTruth> EllipsoidTruth(const BoxModel& m, QuasiStaticOptions opt = {}) {
  return std::make_unique<QuasiStaticTruth>("ellipsoid", m, std::make_unique<EllipsoidSlidingPhysics>(m), opt);
}

// signed distance from the finger centre to the object's outline in W (negative inside)
double SignedDistance(const BoxModel& m, const geometry::Pose2& X_WO, const Eigen::Vector3d& p_WF) {
  const auto bp = m.support_O().NearestBoundaryPoint(X_WO.Inverse() * Eigen::Vector2d(p_WF.head<2>()));
  return bp.inside ? -bp.distance : bp.distance;
}

struct PushRun {
  TruthState final;
  double min_clearance = 1e9;  // min over steps of (signed distance − radius)
  double contact_time = 0;
  double max_force = 0;
  double first_force = 0;
};

PushRun Push(const BoxModel& m, TruthBackend& truth, const geometry::Pose2& X_WO0, const Eigen::Vector3d& p_WF0,
         const Eigen::Vector3d& v_WF, double duration, double radius = 0.01, double dt = 0.001) {
  FingerParams fp;
  fp.radius_m = radius;
  fp.time_constant_s = 0.0;
  Finger finger(fp, p_WF0);
  truth.Reset(X_WO0);
  PushRun r;
  const int steps = static_cast<int>(std::lround(duration / dt));
  for (int k = 0; k < steps; ++k) {
    const FingerState s = finger.Step(v_WF, dt);
    truth.Step(s, dt);
    r.min_clearance = std::min(r.min_clearance, SignedDistance(m, truth.state().X_WO, finger.state().p_WF) - radius);
    if (truth.state().in_contact) r.contact_time += dt;
    const double f = truth.state().f_W.norm();
    if (f > 0 && r.first_force == 0) r.first_force = f;
    r.max_force = std::max(r.max_force, f);
  }
  r.final = truth.state();
  return r;
}

TEST(QuasiStaticTruth, StraightPushThroughTheCentreOfPressure) {
  const BoxModel m(*FindCatalogObject("ice-tea"));
  auto truth = EllipsoidTruth(m);
  // finger 5 mm from the −x face, 2 cm/s for 10.25 s: 20 cm of pushing after touching
  const Eigen::Vector3d p0(0.6 - 0.045 - 0.01 - 0.005, 0.0, 0.05);
  const PushRun r = Push(m, *truth, geometry::Pose2(0.6, 0.0, 0.0), p0, {0.02, 0, 0}, 10.25);
  EXPECT_NEAR(r.final.X_WO.x(), 0.8, 1e-6);
  EXPECT_NEAR(r.final.X_WO.y(), 0.0, 1e-12);
  EXPECT_NEAR(r.final.X_WO.theta(), 0.0, 1e-12);
  EXPECT_NEAR(r.contact_time, 10.0, 0.002);
  EXPECT_GT(r.min_clearance, -1e-9) << "the finger never ends a step inside the box";
  // sliding force: f_max (kinetic) in pure translation; the first contact shows the break-away peak μs/μk higher
  EXPECT_NEAR(r.final.f_W.x(), m.limit_surface().f_max(), 1e-9);
  EXPECT_NEAR(r.first_force, m.limit_surface().f_max() * 0.298 / 0.269, 0.02 * r.first_force);
  EXPECT_NEAR(r.max_force, r.first_force, 1e-12);
}

TEST(QuasiStaticTruth, EllipsoidTruthReproducesTheModelRollout) {
  // with a vanishing finger radius the truth and the model's own open-loop prediction are the same computation
  const BoxModel m(*FindCatalogObject("coffee"));
  QuasiStaticOptions opt;
  opt.breakaway_length_m = 0.0;
  auto truth = EllipsoidTruth(m, opt);
  const double r_f = 1e-6;
  const Eigen::Vector3d p0(-0.031 - r_f, 0.01, 0.05);
  const PushRun r = Push(m, *truth, geometry::Pose2(), p0, {0.05, 0, 0}, 1.0, r_f);
  // compare after the same 1 s of finger motion
  models::PushRolloutOptions o;
  o.duration_s = 1.0;
  const models::PushRollout model1 = models::RollOutStraightPush(m, geometry::Pose2(), models::Face::kNegX, 0.01, {0.05, 0.0}, o);
  EXPECT_NEAR(r.final.X_WO.x(), model1.X_WO_final.x(), 1e-4);
  EXPECT_NEAR(r.final.X_WO.y(), model1.X_WO_final.y(), 1e-4);
  EXPECT_NEAR(r.final.X_WO.theta(), model1.X_WO_final.theta(), 2e-3);
  EXPECT_LT(r.final.X_WO.theta(), -0.1);  // contact at +y pushing +x: clockwise
}

// the own model's finger friction has the exact truth's rule: stuck under μ_s, slipping on μ_k, re-stuck under μ_k
TEST(QuasiStaticTruth, EllipsoidFingerSticksUnderStaticAndReSticksUnderKinetic) {
  const BoxModel m(*FindCatalogObject("ice-tea"));  // finger μ_s 0.693, μ_k 0.567
  const Eigen::Vector2d p_OC(-0.045, 0.0), n(1.0, 0.0);
  const auto mode = [&](double mu, double t) { return m.sliding().CalcPush(p_OC, n, Eigen::Vector2d(1.0, t), mu).mode; };
  // a finger velocity the static cone holds and the kinetic one does not, and one neither holds
  double t_between = -1.0, t_beyond = -1.0;
  for (double t = 0.0; t < 5.0; t += 0.01) {
    if (t_between < 0 && mode(0.567, t) != mechanics::ContactMode::kSticking) t_between = t;
    if (t_beyond < 0 && mode(0.693, t) != mechanics::ContactMode::kSticking) t_beyond = t + 0.05;
  }
  ASSERT_GT(t_between, 0.0);
  ASSERT_GT(t_beyond, t_between);
  ASSERT_EQ(mode(0.693, t_between), mechanics::ContactMode::kSticking);
  EllipsoidSlidingPhysics physics(m);
  const auto step = [&](double t) { return physics.Solve(geometry::Pose2(), p_OC, n, Eigen::Vector2d(1.0, t)).mode; };
  EXPECT_EQ(step(t_between), mechanics::ContactMode::kSticking);   // stuck: μ_s holds it
  EXPECT_NE(step(t_beyond), mechanics::ContactMode::kSticking);    // beyond μ_s: it slips …
  EXPECT_NE(step(t_between), mechanics::ContactMode::kSticking);   // … and keeps slipping above μ_k
  EXPECT_EQ(step(0.0), mechanics::ContactMode::kSticking);         // inside μ_k: stuck again
  EXPECT_EQ(step(t_between), mechanics::ContactMode::kSticking);
  EXPECT_NE(step(t_beyond), mechanics::ContactMode::kSticking);
  EXPECT_EQ(physics.Solve(geometry::Pose2(), p_OC, n, Eigen::Vector2d(-1.0, 0.0)).mode,
            mechanics::ContactMode::kSeparating);                   // leaving the face clears the slip
  EXPECT_EQ(step(t_between), mechanics::ContactMode::kSticking);
}

TEST(QuasiStaticTruth, CornerContactPushesWithoutPenetration) {
  const BoxModel m(*FindCatalogObject("ice-tea"));
  auto truth = EllipsoidTruth(m);
  // aim the finger centre at the −x,−y corner along +x, 5 mm below the corner's y
  const Eigen::Vector3d p0(-0.08, -0.045 - 0.005, 0.05);
  const PushRun r = Push(m, *truth, geometry::Pose2(), p0, {0.02, 0, 0}, 3.0);
  EXPECT_GT(r.contact_time, 0.1);
  EXPECT_GT(r.min_clearance, -1e-9);
  EXPECT_GT(r.final.X_WO.translation().norm(), 0.005);
  EXPECT_GT(r.final.X_WO.theta(), 0.0) << "a push below the centre line turns the box counter-clockwise";
}

TEST(QuasiStaticTruth, FingerAboveTheBoxDoesNotTouchIt) {
  const BoxModel m(*FindCatalogObject("coffee"));  // 0.18 m tall
  auto truth = EllipsoidTruth(m);
  const PushRun r = Push(m, *truth, geometry::Pose2(), {-0.1, 0.0, 0.25}, {0.05, 0, 0}, 4.0);
  EXPECT_EQ(r.contact_time, 0.0);
  EXPECT_EQ(r.final.X_WO.translation(), Eigen::Vector2d::Zero());
}

TEST(QuasiStaticTruth, DisplacedOntoTheFingerIsPushedOffIt) {
  const BoxModel m(*FindCatalogObject("ice-tea"));
  auto truth = EllipsoidTruth(m);
  truth->Reset(geometry::Pose2());
  FingerState still;
  still.p_WF = {-0.05, 0.0, 0.05};  // 5 mm outside the −x face
  still.radius_m = 0.01;
  truth->Displace(geometry::Pose2(-0.003, 0.0, 0.0));  // the face moves to x = −0.048: 8 mm of the radius overlaps
  truth->Step(still, 0.001);
  EXPECT_NEAR(SignedDistance(m, truth->state().X_WO, still.p_WF), 0.01, 1e-12);
  EXPECT_NEAR(truth->state().X_WO.x(), -0.05 + 0.01 + 0.045, 1e-12);
}

// A knock that would carry the box through the finger touching its −y face, 10 mm from the +x corner, leaves the
// box against the finger on that face. Resolved along the nearest face instead, the finger (then 5 mm outside the
// +x face, 2 mm inside the −y face's line) would end on the +x face: a second face the finger never went round to.
TEST(QuasiStaticTruth, AKnockDoesNotCarryTheBoxThroughTheFinger) {
  const BoxModel m(*FindCatalogObject("ice-tea"));  // 0.09 × 0.09 m
  auto truth = EllipsoidTruth(m);
  truth->Reset(geometry::Pose2());
  FingerState still;
  still.p_WF = {0.035, -0.055, 0.05};  // touching the −y face (y = −0.045)
  still.radius_m = 0.01;
  truth->Step(still, 0.001);
  ASSERT_TRUE(truth->state().in_contact);
  truth->Displace(geometry::Pose2(-0.015, -0.012, 0.0));
  EXPECT_NEAR(truth->state().X_WO.x(), -0.015, 1e-12);
  EXPECT_NEAR(truth->state().X_WO.y(), 0.0, 1e-12);  // 12 mm back along the −y face's normal
  const Eigen::Vector2d p_OF = truth->state().X_WO.TransformToChild(still.p_WF.head<2>());
  EXPECT_NEAR(p_OF.y(), -0.055, 1e-12);  // the radius outside the −y face's line, past the corner
  EXPECT_GE(SignedDistance(m, truth->state().X_WO, still.p_WF), 0.01);
  truth->Step(still, 0.001);
  EXPECT_NEAR(truth->state().X_WO.x(), -0.015, 1e-12);  // nothing left to push off along the +x face
  // without a contact before it, a jump is a jump (the next step removes what overlaps)
  auto away = EllipsoidTruth(m);
  away->Reset(geometry::Pose2());
  away->Displace(geometry::Pose2(-0.015, -0.012, 0.0));
  EXPECT_EQ(away->state().X_WO.y(), -0.012);
}

TEST(QuasiStaticTruth, ExternalForceMovesTheObjectOnlyBeyondFriction) {
  const BoxModel m(*FindCatalogObject("ice-tea"));
  auto truth = EllipsoidTruth(m);
  truth->Reset(geometry::Pose2());
  FingerState away;
  away.p_WF = {-1.0, 0.0, 0.05};
  const double f_static = m.limit_surface().f_max() * 0.298 / 0.269;
  truth->SetExternalForce({0.0, 0.9 * f_static});
  for (int k = 0; k < 100; ++k) truth->Step(away, 0.001);
  EXPECT_EQ(truth->state().X_WO.y(), 0.0);
  truth->SetExternalForce({0.0, f_static + 1.0});  // 1 N beyond: 1/20 m/s at the default damping
  truth->Step(away, 0.001);
  EXPECT_NEAR(truth->state().X_WO.y(), 0.05 * 0.001, 1e-12);
  EXPECT_TRUE(truth->state().object_moving);
}

TEST(QuasiStaticTruth, RejectsBadOptions) {
  const BoxModel m(*FindCatalogObject("ice-tea"));
  QuasiStaticOptions opt;
  opt.external_force_damping_Nspm = 0.0;
  EXPECT_THROW(EllipsoidTruth(m, opt), std::invalid_argument);
}

// With one c² per face (the controller's own model under TurnModel::kConeEdgeFit) the face the finger is on sets the
// ellipse: a push on the −x face moves as the planar sliding model of that face's c, one on the −y face as its own;
// a list of the wrong length or a non-positive c² is refused
TEST(EllipsoidSlidingPhysics, EachFaceTurnsByItsOwnC) {
  const BoxModel m(*FindCatalogObject("cereal"));
  const std::vector<double> c2 = {0.03 * 0.03, 0.04 * 0.04, 0.035 * 0.035, 0.045 * 0.045};
  EllipsoidSlidingPhysics physics(m, c2);
  const double hx = 0.5 * m.params().dimensions_m.x(), hy = 0.5 * m.params().dimensions_m.y();
  const double f = m.limit_surface().f_max();
  struct Case {
    Eigen::Vector2d p_OC, n;
    int edge;
  };
  for (const Case& k : {Case{{-hx, 0.01}, {1.0, 0.0}, 3}, Case{{0.02, -hy}, {0.0, 1.0}, 0}}) {
    const Eigen::Vector2d v_F = 0.02 * k.n + 0.003 * Eigen::Vector2d(-k.n.y(), k.n.x());
    const ContactSolution sol = physics.Solve(geometry::Pose2(), k.p_OC, k.n, v_F);
    ASSERT_EQ(sol.mode, mechanics::ContactMode::kSticking);
    const mechanics::PlanarSlidingModel face(f, std::sqrt(c2[static_cast<std::size_t>(k.edge)]) * f);
    const mechanics::PushResult expected = face.CalcPush(k.p_OC, k.n, v_F, m.params().mu_finger.mu_static);
    EXPECT_NEAR((sol.V_WO_O.vector() - expected.V_WO_O.vector()).norm(), 0.0, 1e-12) << k.edge;
    const mechanics::PushResult one_c = m.sliding().CalcPush(k.p_OC, k.n, v_F, m.params().mu_finger.mu_static);
    EXPECT_GT(std::abs(sol.V_WO_O.w - one_c.V_WO_O.w), 0.05 * std::abs(one_c.V_WO_O.w)) << k.edge;
  }
  EXPECT_THROW(EllipsoidSlidingPhysics(m, std::vector<double>{1e-3, 1e-3}), std::invalid_argument);
  EXPECT_THROW(EllipsoidSlidingPhysics(m, std::vector<double>{1e-3, 1e-3, -1.0, 1e-3}), std::invalid_argument);
}

}  // namespace
}  // namespace oms::sim
