// The pushing law's geometry and its derivation from the planar sliding model (docs/control.md).
#include "oms/control/push_controller.h"

#include <cmath>
#include <numbers>

#include <Eigen/LU>
#include <gtest/gtest.h>

#include "oms/mechanics/exact_limit_surface.h"
#include "oms/mechanics/limit_surface_comparison.h"
#include "oms/mechanics/motion_cone.h"
#include "oms/mechanics/pressure_distribution.h"
#include "oms/models/object_catalog.h"
#include "oms/sim/quasi_static_truth.h"
#include "oms/sim/random.h"

namespace oms::control {
namespace {

using geometry::Pose2;
constexpr double kPi = std::numbers::pi;

models::BoxModel Catalog(const char* name) { return models::BoxModel(*models::FindCatalogObject(name)); }

models::BoxModel Elongated() {
  models::BoxParams p = *models::FindCatalogObject("cereal");
  p.name = "bar";
  p.dimensions_m = {0.24, 0.06, 0.1};
  return models::BoxModel(p);
}

Eigen::Vector2d Perp(const Eigen::Vector2d& v) { return {-v.y(), v.x()}; }

// eq. 5.6b as printed (with f_max, m_max): the local model's l1 and l2 are rows of eq. 4.22's M in the frame whose
// x axis runs from the contact through O. Checked for random contacts of every catalog object against CalcM.
TEST(PushLawDerivation, Eq56MatchesTheSlidingModelInTheContactFrame) {
  sim::Rng rng(7);
  for (const char* name : {"ice-tea", "coffee", "cereal"}) {
    const models::BoxModel model = Catalog(name);
    const auto& sliding = model.sliding();
    const double f = sliding.f_max(), m = sliding.m_max();
    for (int i = 0; i < 50; ++i) {
      const Eigen::Vector2d p(0.2 * (rng.Uniform01() - 0.5), 0.2 * (rng.Uniform01() - 0.5));
      const double r = p.norm();
      const Eigen::Vector2d h = -p / r;
      const double l1 = 1.0 / (1.0 + f * f * r * r / (m * m));
      const double l2 = r / (m * m / (f * f) + r * r);
      const double v_f = rng.Uniform01(), v_l = rng.Uniform01() - 0.5;
      const Eigen::Vector3d V = sliding.CalcM(p) * (v_f * h + v_l * Perp(h));
      // v_O = v_f h + l1 v_l h⊥, ω = −l2 v_l (the sign: the contact is behind O, h points from it to O)
      EXPECT_NEAR(V.head<2>().dot(h), v_f, 1e-12);
      EXPECT_NEAR(V.head<2>().dot(Perp(h)), l1 * v_l, 1e-12);
      EXPECT_NEAR(V.z(), -l2 * v_l, 1e-12);
    }
  }
}

// The material point P = O + (c²/r) h moves along h only (the pushed object is a unicycle at P): checked by moving
// the object with the model's twist for a short time and differencing P's position (finite difference).
TEST(PushLawDerivation, NonholonomicPointMovesOnlyAlongThePushLine) {
  const models::BoxModel model = Catalog("coffee");
  const auto& sliding = model.sliding();
  const double c2 = sliding.c() * sliding.c();
  const Eigen::Vector2d p(-0.031, 0.012);  // on the −x face of the coffee box
  const double r = p.norm();
  const Eigen::Vector2d h = -p / r;
  const Eigen::Vector2d p_OP = (c2 / r) * h;
  const Pose2 X0(0.5, -0.2, 0.3);
  for (double v_l : {-0.01, 0.0, 0.004, 0.012}) {
    const geometry::Twist2 V(Eigen::Vector3d(sliding.CalcM(p) * (0.02 * h + v_l * Perp(h))));
    const double dt = 1e-4;
    const Eigen::Vector2d v_P_W = ((X0.Integrate(V, dt) * p_OP) - (X0 * p_OP)) / dt;
    const Eigen::Vector2d h_W = X0.RotateToParent(h);
    EXPECT_NEAR(v_P_W.dot(h_W), 0.02, 1e-5);
    EXPECT_NEAR(v_P_W.dot(Perp(h_W)), 0.0, 1e-5) << "v_l " << v_l;
  }
}

// the feed-forward's closed form against a central difference of φ_a along the path
TEST(PushLawDerivation, AuxiliaryDirectionRateIsItsDerivativeAlongThePath) {
  sim::Rng rng(11);
  for (int i = 0; i < 200; ++i) {
    const double x = -0.4 * rng.Uniform01() - 0.01, y = 0.4 * (rng.Uniform01() - 0.5);
    const double phi = 2.0 * (rng.Uniform01() - 0.5), k = 1.5 + 2.0 * rng.Uniform01();
    const double h = 1e-6;
    const double numeric = (AuxiliaryDirection(x + h * std::cos(phi), y + h * std::sin(phi), k) -
                            AuxiliaryDirection(x - h * std::cos(phi), y - h * std::sin(phi), k)) / (2.0 * h);
    EXPECT_NEAR(AuxiliaryDirectionRate(x, y, phi, k), numeric, 1e-5 * (1.0 + std::abs(numeric)));
  }
  // small angles: the seed's φ_a = k η with η = atan(y/|x|) towards the goal
  EXPECT_NEAR(AuxiliaryDirection(-0.3, 0.003, 2.5), 2.5 * std::atan2(-0.003, 0.3), 5e-6);  // (k³ − k) η³/3 apart
}

// the cone's coefficient: the margin off μ_k + share (μ_s − μ_k), a stuck finger holding up to μ_s
TEST(PushController, TheConeUsesTheKineticAndStaticFriction) {
  const models::BoxModel m = Catalog("ice-tea");  // μ_s 0.693, μ_k 0.567
  PushControllerParams p;
  EXPECT_EQ(p.cone_margin, 0.1);
  EXPECT_EQ(p.cone_static_share, 0.5);
  EXPECT_NEAR(PushController(m, p).ConeHalfAngle(), std::atan(0.9 * (0.567 + 0.5 * (0.693 - 0.567))), 1e-12);
  p.cone_static_share = 0.0;
  EXPECT_NEAR(PushController(m, p).ConeHalfAngle(), std::atan(0.9 * 0.567), 1e-12);
  p.cone_static_share = 1.0;
  p.cone_margin = 0.3;
  EXPECT_NEAR(PushController(m, p).ConeHalfAngle(), std::atan(0.7 * 0.693), 1e-12);
  p.cone_static_share = 1.5;
  EXPECT_THROW(p.Validate(), std::invalid_argument);
}

TEST(InitialPushingPoint, TheLineFromTheGoalThroughOHitsTheFarFace) {
  const models::BoxModel model = Catalog("ice-tea");
  // goal straight ahead in +x: push the −x face at its centre
  PushingPoint pp = CalcInitialPushingPoint(model.support_O(), Pose2(0.5, 0.0, 0.0), {0.8, 0.0}, 0.012);
  EXPECT_NEAR(pp.p_OC.x(), -0.045, 1e-12);
  EXPECT_NEAR(pp.p_OC.y(), 0.0, 1e-12);
  EXPECT_NEAR(pp.n_in_O.x(), 1.0, 1e-12);
  // the same with the object turned by 90°: the goal is along −y of O, so the +y face is pushed
  pp = CalcInitialPushingPoint(model.support_O(), Pose2(0.5, 0.0, kPi / 2), {0.8, 0.0}, 0.012);
  EXPECT_NEAR(pp.p_OC.y(), 0.045, 1e-12);
  EXPECT_NEAR(pp.n_in_O.y(), -1.0, 1e-12);
  // oblique goal: the exit point of the ray from O away from the goal (here along (−1, −0.5) from O: x = −0.045,
  // y = −0.0225)
  pp = CalcInitialPushingPoint(model.support_O(), Pose2(0.5, 0.0, 0.0), {0.7, 0.1}, 0.012);
  EXPECT_NEAR(pp.p_OC.x(), -0.045, 1e-12);
  EXPECT_NEAR(pp.p_OC.y(), -0.0225, 1e-12);
  EXPECT_NEAR(pp.corner_shift_m, 0.0, 1e-12);
}

TEST(InitialPushingPoint, MovedAwayFromCornersAndIntoTheFrictionCone) {
  const models::BoxModel model = Catalog("ice-tea");
  // the ray leaves near the corner (−0.045, −0.044): kept 12 mm from it
  PushingPoint pp = CalcInitialPushingPoint(model.support_O(), Pose2(), {0.2, 0.196}, 0.012);
  EXPECT_NEAR(pp.p_OC.x(), -0.045, 1e-12);
  EXPECT_NEAR(pp.p_OC.y(), -0.045 + 0.012, 1e-12);
  EXPECT_GT(pp.corner_shift_m, 0.0);
  // with a cone limit of 10°, the line through O leans at most 10° from the normal: |y| ≤ 0.045 tan 10°
  pp = CalcInitialPushingPoint(model.support_O(), Pose2(), {0.2, 0.1}, 0.012, 10.0 * kPi / 180.0);
  EXPECT_NEAR(pp.p_OC.y(), -0.045 * std::tan(10.0 * kPi / 180.0), 1e-12);
}

TEST(InitialPushingPoint, ElongatedFaceGeometryIsUsedNotASquare) {
  const models::BoxModel bar = Elongated();  // 0.24 × 0.06 base
  // goal along +y of O: the −y face (0.24 long, 0.03 from O) is pushed; a ray at 30° off the normal exits at
  // x = −0.03 tan 30° (well inside the long face, which a square footprint would have put at a corner)
  const double a = 30.0 * kPi / 180.0;
  const PushingPoint pp =
      CalcInitialPushingPoint(bar.support_O(), Pose2(), {std::sin(a), std::cos(a)}, 0.012);
  EXPECT_NEAR(pp.p_OC.y(), -0.03, 1e-12);
  EXPECT_NEAR(pp.p_OC.x(), -0.03 * std::tan(a), 1e-12);
  // and on a chosen face with a chosen push angle
  const PushingPoint on_face = CalcPushingPointOnFace(bar.support_O(), pp.edge, 0.2, 0.012);
  const Eigen::Vector2d h = -on_face.p_OC.normalized();
  EXPECT_NEAR(std::acos(h.dot(on_face.n_in_O)), 0.2, 1e-12);
}

TEST(InitialPushingPoint, BadInputIsRejected) {
  const models::BoxModel model = Catalog("ice-tea");
  EXPECT_THROW(CalcInitialPushingPoint(model.support_O(), Pose2(), {std::nan(""), 0.0}, 0.01), std::invalid_argument);
  EXPECT_THROW(CalcInitialPushingPoint(model.support_O(), Pose2(), {1.0, 0.0}, -0.01), std::invalid_argument);
  EXPECT_THROW(CalcPushingPointOnFace(model.support_O(), 4, 0.0, 0.01), std::invalid_argument);
  EXPECT_THROW(CalcPushingPointOnFace(model.support_O(), 0, 2.0, 0.01), std::invalid_argument);
}

class PushControllerTest : public ::testing::Test {
 protected:
  models::BoxModel model_ = Catalog("ice-tea");
  PushController controller_{model_};
  static constexpr double kRadius = 0.01;
  // the finger centre touching the −x face at offset y (in O) of an object at X
  static Eigen::Vector2d FingerOnMinusX(const Pose2& X, double y) { return X * Eigen::Vector2d(-0.045 - kRadius, y); }
};

TEST_F(PushControllerTest, OnTheGoalLinePushesStraightThroughO) {
  const Pose2 X(0.5, 0.0, 0.0), goal(0.8, 0.0, 0.0);
  const PushCommand c = controller_.Compute(X, FingerOnMinusX(X, 0.0), kRadius, goal);
  ASSERT_EQ(c.status, PushStatus::kPushing);
  EXPECT_NEAR(c.v_WF.x(), controller_.params().speed_mps, 1e-12);
  EXPECT_NEAR(c.v_WF.y(), 0.0, 1e-12);
  EXPECT_NEAR(c.xi_rad, 0.0, 1e-12);
}

TEST_F(PushControllerTest, TurnsTowardsTheAuxiliaryDirectionAndStaysInTheCone) {
  // the goal is to the left (+y) with the same heading: φ_a > 0, so the object must turn left (ω > 0)
  const Pose2 X(0.5, 0.0, 0.0), goal(0.8, 0.05, 0.0);
  const Eigen::Vector2d p_WF = FingerOnMinusX(X, 0.0);
  const PushCommand c = controller_.Compute(X, p_WF, kRadius, goal);
  ASSERT_EQ(c.status, PushStatus::kPushing);
  EXPECT_GT(c.phi_a_rad, 0.0);
  const Eigen::Vector2d p_OC(-0.045, 0.0), n_in(1.0, 0.0);
  const Eigen::Vector2d v_O = X.RotateToChild(c.v_WF);
  const Eigen::Vector3d V = model_.sliding().CalcM(p_OC) * v_O;
  EXPECT_GT(V.z(), 0.0);
  // the command sticks with the believed static friction, which holds a stuck finger (the law's cone lies inside)
  const mechanics::MotionCone cone =
      model_.sliding().CalcMotionCone(p_OC, n_in, model_.params().mu_finger.mu_static);
  EXPECT_EQ(cone.Classify(v_O), mechanics::ContactMode::kSticking);
  // a goal far to the side asks for more than the cone: the command is cut to the cone's edge (with the margin)
  const PushCommand hard = controller_.Compute(X, p_WF, kRadius, Pose2(0.6, 0.3, 0.0));
  EXPECT_TRUE(hard.cone_limited);
  // on the reduced cone's edge: its force direction leans atan((1 − margin)(μ_k + share (μ_s − μ_k))) from the normal
  const Eigen::Vector2d v_hard = X.RotateToChild(hard.v_WF);
  EXPECT_EQ(cone.Classify(v_hard), mechanics::ContactMode::kSticking);
  const Eigen::Vector2d F = model_.sliding().CalcB(p_OC).inverse() * v_hard;
  const auto& mu = model_.params().mu_finger;
  EXPECT_NEAR(std::abs(F.y() / F.x()),
              (1.0 - controller_.params().cone_margin) *
                  (mu.mu_kinetic + controller_.params().cone_static_share * (mu.mu_static - mu.mu_kinetic)),
              1e-9);
}

TEST_F(PushControllerTest, StopsOnPositionAndOrientation) {
  const Pose2 goal(0.8, 0.0, 0.0);
  // at the goal but turned by 5°: not reached (the original stopped on position only)
  Pose2 X(0.8, 0.0, 5.0 * kPi / 180.0);
  EXPECT_NE(controller_.Compute(X, FingerOnMinusX(X, 0.0), kRadius, goal).status, PushStatus::kReached);
  // within both tolerances: reached
  X = Pose2(0.8 - 0.0003, 0.0, 0.001);
  EXPECT_EQ(controller_.Compute(X, FingerOnMinusX(X, 0.0), kRadius, goal).status, PushStatus::kReached);
  // beyond the goal line with an error: passed (pushing on would only make it worse)
  X = Pose2(0.805, 0.004, 0.0);
  EXPECT_EQ(controller_.Compute(X, FingerOnMinusX(X, 0.0), kRadius, goal).status, PushStatus::kPassed);
  // the finger 2 cm off the face: no contact, no command
  X = Pose2(0.5, 0.0, 0.0);
  const PushCommand off = controller_.Compute(X, X * Eigen::Vector2d(-0.075, 0.0), kRadius, goal);
  EXPECT_EQ(off.status, PushStatus::kNoContact);
  EXPECT_EQ(off.v_WF.norm(), 0.0);
}

TEST_F(PushControllerTest, SlowsDownNearTheGoal) {
  const Pose2 goal(0.8, 0.0, 0.0);
  const Pose2 far(0.5, 0.0, 0.0), near(0.79, 0.0, 0.0);
  const double v_far = controller_.Compute(far, FingerOnMinusX(far, 0.0), kRadius, goal).v_forward_mps;
  const double v_near = controller_.Compute(near, FingerOnMinusX(near, 0.0), kRadius, goal).v_forward_mps;
  EXPECT_NEAR(v_far, controller_.params().speed_mps, 1e-12);
  EXPECT_LT(v_near, 0.5 * v_far);
  EXPECT_GE(v_near, controller_.params().min_speed_mps - 1e-12);
}

TEST(PushControllerParams, InvalidFieldsAreNamed) {
  PushControllerParams p;
  p.cone_margin = 1.0;
  try {
    p.Validate();
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cone_margin"), std::string::npos);
  }
}

// TurnModel::kConeEdgeFit: at a face's foot of O the largest turn the law's cone allows is the exact surface's at
// that cone's edge (the ellipsoid's is 1.55 times smaller on the cereal box's long face at μ_eff = 0.72), and the nonholonomic point
// moves to O + (c_fit²/r) h. The default law keeps the model's one c.
TEST(PushController, TheConeEdgeFitTurnsAsFastAsTheExactSurfaceAtTheConeEdge) {
  const models::BoxModel cereal = Catalog("cereal");
  PushControllerParams params;
  const PushController ellipsoid(cereal, params);
  EXPECT_TRUE(ellipsoid.face_c2().empty());
  params.turn_model = TurnModel::kConeEdgeFit;
  const PushController fitted(cereal, params);
  ASSERT_EQ(fitted.face_c2().size(), 4u);
  const double mu = ConeFriction(cereal, params);
  EXPECT_NEAR(mu, std::tan(fitted.ConeHalfAngle()), 1e-12);
  const auto pressure = mechanics::PressureDistribution::Uniform(cereal.support_O(), cereal.params().weight_N(), 32);
  const mechanics::ExactLimitSurface exact(pressure, cereal.params().mu_table.mu_kinetic);
  const double hx = 0.5 * cereal.params().dimensions_m.x(), hy = 0.5 * cereal.params().dimensions_m.y();
  for (const Eigen::Vector2d& p_OC : {Eigen::Vector2d(-hx, 0.0), Eigen::Vector2d(0.0, -hy)}) {
    const Eigen::Vector2d n = -p_OC.normalized(), t(-n.y(), n.x());
    const mechanics::ContactTurning edge =
        mechanics::CompareTurningAtContact(exact, cereal.limit_surface(), p_OC, n, n + mu * t);
    ASSERT_TRUE(edge.converged);
    for (int turn : {1, -1}) {
      EXPECT_NEAR(fitted.CurvatureCapacity(p_OC, turn), std::abs(edge.turn_exact_per_m),
                  0.01 * std::abs(edge.turn_exact_per_m));
      EXPECT_NEAR(ellipsoid.CurvatureCapacity(p_OC, turn), std::abs(edge.turn_ellipsoid_per_m),
                  0.01 * std::abs(edge.turn_ellipsoid_per_m));
    }
  }
  EXPECT_GT(fitted.CurvatureCapacity(Eigen::Vector2d(-hx, 0.0), 1),
            1.5 * ellipsoid.CurvatureCapacity(Eigen::Vector2d(-hx, 0.0), 1));
  // the plan starts at the nonholonomic point of the fitted c
  const Pose2 X_WO(0.6, -0.2, 0.0), X_WG(0.9, -0.2, 0.0);
  const PushPlan plan = fitted.PlanPath(X_WO, Eigen::Vector2d(-hx, 0.0), X_WG);
  ASSERT_TRUE(plan.valid);
  EXPECT_NEAR(plan.p_OP0.x(), fitted.face_c2()[3] / hx, 1e-9);  // edge 3: the −x face (x = −hx)
}

// TurnModel::kExactLocal (docs/control.md, "Session 18"). Near a translation along h the exact (integrated Coulomb)
// surface turns the box as the ellipsoid of c² = hᵀ J h does, J the pressure's second moment: checked against the
// integration for a force 0.01 off the line through O, at the bar's long-face foot (where J gives c = 17 mm and the
// model's ellipsoid 64 mm), off the foot and on a short face. The table then gives the law the exact surface's turn
// for random contacts and contact velocities across the cone (interpolated: within 10 %, where the ellipsoid is off
// by up to 4 times), its capacities at the cone's edges, and the own-model world (EllipsoidSlidingPhysics with the
// table) turns the box as the law believes.
TEST(PushController, TheExactLocalModelTurnsTheBoxAsTheExactSurfaceDoes) {
  const models::BoxModel bar = Elongated();
  const auto pressure = mechanics::PressureDistribution::Uniform(bar.support_O(), bar.params().weight_N(), 48);
  const mechanics::ExactLimitSurface exact(pressure, bar.params().mu_table.mu_kinetic);
  const double hx = 0.12, hy = 0.03;
  const Eigen::Matrix2d J = bar.CalcPressureSecondMoment();
  EXPECT_NEAR(J(1, 1), 0.06 * 0.06 / 12.0, 1e-15);
  for (const Eigen::Vector2d& p_OC :
       {Eigen::Vector2d(0.0, -hy), Eigen::Vector2d(0.05, -hy), Eigen::Vector2d(-hx, 0.01)}) {
    const double r = p_OC.norm();
    const Eigen::Vector2d h = -p_OC / r, n = std::abs(p_OC.y()) == hy ? Eigen::Vector2d(0, 1) : Eigen::Vector2d(1, 0);
    const mechanics::ContactTurning t =
        mechanics::CompareTurningAtContact(exact, bar.limit_surface(), p_OC, n, h + 0.01 * Perp(h));
    ASSERT_TRUE(t.converged);
    const Eigen::Vector2d v_C = n + t.lateral_exact * Perp(n);
    const double s = v_C.dot(Perp(h)) / v_C.dot(h), kappa = t.turn_exact_per_m / v_C.dot(h);
    EXPECT_NEAR(-r * s / kappa - r * r, h.dot(J * h), 0.03 * h.dot(J * h)) << p_OC.transpose();
  }
  EXPECT_NEAR(std::sqrt(J(1, 1)), 0.0173, 1e-4);
  EXPECT_NEAR(bar.limit_surface().c(), 0.0636, 1e-3);

  PushControllerParams params;
  params.turn_model = TurnModel::kExactLocal;
  const PushController local(bar, params), ellipsoid(bar, PushControllerParams{});
  const double mu = ConeFriction(bar, params);
  const ExactTurningTable table(bar, mu);
  EXPECT_EQ(table.rows(), 4 * ExactTurningTable::kOffsets);
  sim::Rng rng(18);
  const auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * rng.Uniform01(); };
  double worst = 0.0, worst_ellipsoid = 0.0;
  for (int i = 0; i < 60; ++i) {
    const bool long_face = i % 2 == 0;
    const Eigen::Vector2d p_OC = long_face ? Eigen::Vector2d(uniform(-0.9 * hx, 0.9 * hx), -hy)
                                           : Eigen::Vector2d(-hx, uniform(-0.8 * hy, 0.8 * hy));
    const Eigen::Vector2d n = long_face ? Eigen::Vector2d(0, 1) : Eigen::Vector2d(1, 0), t_slip = Perp(n);
    const Eigen::Vector2d F = n + uniform(-0.9, 0.9) * mu * t_slip;
    mechanics::ContactTurning t;
    try {
      t = mechanics::CompareTurningAtContact(exact, bar.limit_surface(), p_OC, n, F);
    } catch (const std::invalid_argument&) {
      continue;
    }
    if (!t.converged) continue;
    const Eigen::Vector2d v_O = 0.02 * (n + t.lateral_exact * t_slip);  // the finger's velocity: it sticks
    const double omega = 0.02 * t.turn_exact_per_m;
    if (std::abs(omega) < 0.01) continue;  // near a translation: a ratio of small numbers
    worst = std::max(worst, std::abs(local.ModelTurnRate(p_OC, v_O) / omega - 1.0));
    worst_ellipsoid = std::max(worst_ellipsoid, std::abs(ellipsoid.ModelTurnRate(p_OC, v_O) / omega - 1.0));
  }
  EXPECT_LT(worst, 0.1);
  EXPECT_GT(worst_ellipsoid, 0.6);
  // the capacities at the long-face foot (a table offset): the exact surface's turn at the cone's edges
  const Eigen::Vector2d foot(0.0, -hy), n(0.0, 1.0);
  for (int turn : {1, -1}) {
    const mechanics::ContactTurning edge =
        mechanics::CompareTurningAtContact(exact, bar.limit_surface(), foot, n, n - turn * mu * Perp(n));
    ASSERT_TRUE(edge.converged);
    const Eigen::Vector2d v_C = n + edge.lateral_exact * Perp(n);
    const double kappa = edge.turn_exact_per_m / v_C.dot(-foot / foot.norm());
    EXPECT_NEAR(local.CurvatureCapacity(foot, turn), std::abs(kappa), 0.03 * std::abs(kappa)) << turn;
    EXPECT_GT(local.CurvatureCapacity(foot, turn), 1.4 * ellipsoid.CurvatureCapacity(foot, turn)) << turn;
  }
  // near a translation at the foot: the point that moves along h is J's c²/r ahead of O, not the ellipsoid's
  EXPECT_NEAR(local.ModelPointDistance(foot), J(1, 1) / hy, 1e-3 * J(1, 1) / hy);
  // the own-model world with the same table turns the box as the law believes
  sim::EllipsoidSlidingPhysics own(bar, {}, std::make_shared<const ExactTurningTable>(bar, mu));
  for (const Eigen::Vector2d& v_O : {Eigen::Vector2d(-0.004, 0.02), Eigen::Vector2d(0.006, 0.02)}) {
    const sim::ContactSolution sol = own.Solve(Pose2(), foot, n, v_O);
    ASSERT_EQ(sol.mode, mechanics::ContactMode::kSticking);
    EXPECT_NEAR(sol.V_WO_O.w, local.ModelTurnRate(foot, v_O), 1e-9);
  }
  EXPECT_THROW(ExactTurningTable(bar, 0.0), std::invalid_argument);
  EXPECT_TRUE(std::isnan(table.C2(7, foot, 0.0)));
  double s_minus = 0.0, s_plus = 0.0;
  table.ConeRatios(-1, foot, s_minus, s_plus);
  EXPECT_TRUE(std::isnan(s_minus) && std::isnan(s_plus));
  table.ConeRatios(0, foot, s_minus, s_plus);  // edge 0: the −y face, its foot of O a row
  EXPECT_LT(s_minus, 0.0);
  EXPECT_GT(s_plus, 0.0);
}

// The turn rate the learnt gain is measured against is the sliding model's for a sticking push (eq. 4.22), and the
// gain scales every curvature the law believes it has.
TEST_F(PushControllerTest, TheTurnGainScalesTheBelievedTurnAndModelTurnRateIsTheSlidingModels) {
  const Eigen::Vector2d n_in(1.0, 0.0);
  for (const Eigen::Vector2d& p_OC : {Eigen::Vector2d(-0.045, 0.0), Eigen::Vector2d(-0.045, 0.012)}) {
    for (const Eigen::Vector2d& v_O : {Eigen::Vector2d(0.03, 0.004), Eigen::Vector2d(0.02, -0.006)}) {
      const mechanics::PushResult push = model_.sliding().CalcPush(p_OC, n_in, v_O, 10.0);  // μ = 10: it sticks
      ASSERT_EQ(push.mode, mechanics::ContactMode::kSticking);
      EXPECT_NEAR(controller_.ModelTurnRate(p_OC, v_O), push.V_WO_O.w, 1e-12);
    }
  }
  PushController fast(model_);
  fast.set_turn_gain(1.7);
  EXPECT_EQ(fast.turn_gain(), 1.7);
  const Eigen::Vector2d p_OC(-0.045, 0.008);
  EXPECT_NEAR(fast.MaxCurvature(p_OC), 1.7 * controller_.MaxCurvature(p_OC), 1e-12);
  EXPECT_NEAR(fast.CurvatureCapacity(p_OC, +1), 1.7 * controller_.CurvatureCapacity(p_OC, +1), 1e-12);
  EXPECT_NEAR(fast.CurvatureCapacity(p_OC, -1), 1.7 * controller_.CurvatureCapacity(p_OC, -1), 1e-12);
  // ModelTurnRate stays the model's: it is what the gain is learnt against
  EXPECT_EQ(fast.ModelTurnRate(p_OC, Eigen::Vector2d(0.03, 0.004)),
            controller_.ModelTurnRate(p_OC, Eigen::Vector2d(0.03, 0.004)));
  // a push needing a turn: the law that believes the box turns faster asks for less lateral speed
  const Pose2 X(0.5, 0.0, 0.0), goal(0.8, 0.004, 0.0);
  const PushCommand slow_cmd = controller_.Compute(X, FingerOnMinusX(X, 0.0), kRadius, goal);
  const PushCommand fast_cmd = fast.Compute(X, FingerOnMinusX(X, 0.0), kRadius, goal);
  ASSERT_EQ(slow_cmd.status, PushStatus::kPushing);
  ASSERT_FALSE(slow_cmd.cone_limited);
  EXPECT_LT(std::abs(fast_cmd.v_lateral_mps), std::abs(slow_cmd.v_lateral_mps));
  EXPECT_GT(fast_cmd.v_lateral_mps * slow_cmd.v_lateral_mps, 0.0);  // the same way
  EXPECT_THROW(fast.set_turn_gain(0.0), std::invalid_argument);
  EXPECT_THROW(fast.set_turn_gain(std::nan("")), std::invalid_argument);
  EXPECT_EQ(fast.turn_gain(), 1.7);
}

// A believed outline 12 mm larger per side than the real box (δ̂ = −12 mm) puts the finger pushing the −x face 12 mm
// inside it; near the +y corner the +y face is then the nearest edge (11 mm), and the law took the contact there
// (a push direction 13° off). Told the face it pushes, the contact is on it: the −x face's point level with the
// finger, and the turn rate and the nonholonomic point follow it.
TEST_F(PushControllerTest, TheContactIsOnThePushedFaceWhereTheBeliefIsLargerThanTheBox) {
  const Pose2 X(0.5, 0.0, 0.0), goal(0.8, 0.0, 0.0);
  // the finger centre 12 mm inside the −x face (edge 3) and 11 mm inside the +y face (edge 2)
  const Eigen::Vector2d p_WF = X * Eigen::Vector2d(-0.045 + 0.012, 0.045 - 0.011);
  const double delta = -0.012 - kRadius;  // δ̂: the centre touches ρ + δ̂ = −12 mm off the believed −x face
  const Eigen::Vector2d p_O = X.TransformToChild(p_WF);
  ASSERT_EQ(model_.support_O().NearestBoundaryPoint(p_O).edge, 2);
  const PushCommand nearest = controller_.Compute(X, p_WF, kRadius, goal, delta);
  EXPECT_EQ(nearest.edge, 2);
  const PushCommand on_face = controller_.Compute(X, p_WF, kRadius, goal, delta, nullptr, nullptr, 3);
  ASSERT_EQ(on_face.status, PushStatus::kPushing);
  EXPECT_EQ(on_face.edge, 3);
  EXPECT_NEAR(on_face.p_OC.x(), -0.045, 1e-12);
  EXPECT_NEAR(on_face.p_OC.y(), p_O.y(), 1e-12);
  const Eigen::Vector2d v_O(0.03, 0.01);
  const Eigen::Vector2d on_minus_x(-0.045, p_O.y());
  EXPECT_NEAR(controller_.ModelTurnRate(p_O, v_O, 3), controller_.ModelTurnRate(on_minus_x, v_O), 1e-12);
  EXPECT_NE(controller_.ModelTurnRate(p_O, v_O), controller_.ModelTurnRate(on_minus_x, v_O));
  double h_face = 0.0, h_edge = 0.0;
  EXPECT_NEAR(controller_.ModelPointDistance(p_O, &h_edge, 3), controller_.ModelPointDistance(on_minus_x, &h_face),
              1e-12);
  EXPECT_NEAR(h_edge, h_face, 1e-12);
}

TEST_F(PushControllerTest, ThePointGainMovesTheSteeredPointAlongThePushLine) {
  // ModelPointDistance is the model's c²/r: the point that far ahead of O along h moves along h only (CalcPush)
  const Eigen::Vector2d n_in(1.0, 0.0);
  for (const Eigen::Vector2d& p_OC : {Eigen::Vector2d(-0.045, 0.0), Eigen::Vector2d(-0.045, 0.012)}) {
    double h_angle = 0.0;
    const double d = controller_.ModelPointDistance(p_OC, &h_angle);
    const Eigen::Vector2d h = -p_OC.normalized();
    EXPECT_NEAR(h_angle, std::atan2(h.y(), h.x()), 1e-12);
    const double c = model_.sliding().c();
    EXPECT_NEAR(d, c * c / p_OC.norm(), 1e-12);
    const mechanics::PushResult push = model_.sliding().CalcPush(p_OC, n_in, Eigen::Vector2d(0.03, 0.005), 10.0);
    ASSERT_EQ(push.mode, mechanics::ContactMode::kSticking);
    ASSERT_GT(std::abs(push.V_WO_O.w), 1e-3);
    const Eigen::Vector2d v_P = push.V_WO_O.v + push.V_WO_O.w * Eigen::Vector2d(-d * h.y(), d * h.x());
    EXPECT_NEAR(v_P.dot(Eigen::Vector2d(-h.y(), h.x())), 0.0, 1e-12);
  }
  // the law steers the point q c²/r ahead: its offset from its goal (a goal turned by 0.2 rad) says where it is
  const Pose2 X(0.5, 0.0, 0.0), goal(0.8, 0.004, 0.2);
  for (double q : {1.0, 0.5, 1.6}) {
    PushController law(model_);
    law.set_point_gain(q);
    EXPECT_EQ(law.point_gain(), q);
    const PushCommand cmd = law.Compute(X, FingerOnMinusX(X, 0.0), kRadius, goal);
    ASSERT_EQ(cmd.status, PushStatus::kPushing);
    const Eigen::Vector2d p_OC = cmd.p_OC;
    const double r = p_OC.norm();
    const Eigen::Vector2d p_OP = q * law.ModelPointDistance(p_OC) * (-p_OC / r);
    const Eigen::Vector2d dP = X * p_OP - goal * p_OP;
    const double psi_g = goal.theta() + std::atan2(-p_OC.y(), -p_OC.x());
    EXPECT_NEAR(cmd.x_m, std::cos(psi_g) * dP.x() + std::sin(psi_g) * dP.y(), 1e-12);
    EXPECT_NEAR(cmd.y_m, -std::sin(psi_g) * dP.x() + std::cos(psi_g) * dP.y(), 1e-12);
    // the plan starts from that point too
    const PushPlan plan = law.PlanPath(X, p_OC, goal, kRadius);
    ASSERT_TRUE(plan.valid);
    EXPECT_NEAR((plan.path.At(0.0).p - X * p_OP).norm(), 0.0, 1e-9);
  }
  PushController law(model_);
  EXPECT_THROW(law.set_point_gain(-1.0), std::invalid_argument);
  EXPECT_THROW(law.set_point_gain(std::nan("")), std::invalid_argument);
  EXPECT_EQ(law.point_gain(), 1.0);
}

}  // namespace
}  // namespace oms::control
