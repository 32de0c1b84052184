#include "oms/mechanics/contact_kinematics_solver.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>

#include <Eigen/Geometry>
#include <Eigen/LU>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_util.h"

#include "oms/geometry/polygon.h"
#include "oms/mechanics/ellipsoidal_limit_surface.h"
#include "oms/mechanics/exact_limit_surface.h"
#include "oms/mechanics/planar_sliding.h"
#include "oms/mechanics/pressure_distribution.h"

namespace oms::mechanics {
namespace {

using ::testing::HasSubstr;

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

// a limit surface the solver has never seen: an ellipsoid with different force limits along x and y,
// F_O = Q⁻¹ V/√(Vᵀ Q⁻¹ V), Q = diag(1/fx², 1/fy², 1/m²); its sticking kinematics is V = Q C (Cᵀ Q C)⁻¹ v_C
class AnisotropicEllipsoid final : public LimitSurface {
 public:
  AnisotropicEllipsoid(double fx, double fy, double m) : fx_(fx), fy_(fy), m_(m) {}
  geometry::Wrench2 CalcWrench(const geometry::Twist2& V_O) const override {
    const Eigen::Vector3d u(fx_ * fx_ * V_O.vx(), fy_ * fy_ * V_O.vy(), m_ * m_ * V_O.w);
    return geometry::Wrench2(Eigen::Vector3d(u / std::sqrt(u.dot(V_O.vector()))));
  }
  double f_max() const override { return std::max(fx_, fy_); }
  double m_max() const override { return m_; }
  Eigen::Vector3d StickingTwist(const Eigen::Vector2d& r, const Eigen::Vector2d& v_C) const {
    const Eigen::Matrix<double, 3, 2> C = PlanarSlidingModel::CalcC(r);
    const Eigen::Matrix3d Q = Eigen::Vector3d(1 / (fx_ * fx_), 1 / (fy_ * fy_), 1 / (m_ * m_)).asDiagonal();
    return Q * C * (C.transpose() * Q * C).inverse() * v_C;
  }

 private:
  double fx_, fy_, m_;
};

using oms::testing::ContactOnFace;
using oms::testing::FaceContact;

Eigen::Vector2d RandomVelocity(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> ang(-std::numbers::pi, std::numbers::pi), speed(0.001, 0.5);
  const double a = ang(rng), s = speed(rng);
  return {s * std::cos(a), s * std::sin(a)};
}

// angle between two twists in the length-scaled metric (vx, vy, c ω) [rad]
double TwistAngle(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double c) {
  const Eigen::Vector3d sa(a.x(), a.y(), c * a.z()), sb(b.x(), b.y(), c * b.z());
  return std::atan2(sa.cross(sb).norm(), sa.dot(sb));
}

TEST(ContactKinematicsSolverTest, RejectsBadInputs) {
  const EllipsoidalLimitSurface ls(2.0, 0.05);
  try {
    SolveStickingTwist(ls, Eigen::Vector2d(std::nan(""), 0.0), Eigen::Vector2d(1, 0));
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("p_OC and v_C_O must be finite, got p_OC = (nan, 0)"));
  }
  ContactSolverOptions options;
  options.max_iterations = 0;
  try {
    SolveStickingTwist(ls, Eigen::Vector2d(0.1, 0.0), Eigen::Vector2d(-1, 0), options);
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("max_iterations = 0"));
  }
  options = ContactSolverOptions();
  options.torque_tolerance = -1.0;
  EXPECT_THROW(SolveStickingTwist(ls, Eigen::Vector2d(0.1, 0.0), Eigen::Vector2d(-1, 0), options),
               std::invalid_argument);
}

TEST(ContactKinematicsSolverTest, ZeroContactVelocityIsStationary) {
  const EllipsoidalLimitSurface ls(2.0, 0.05);
  const StickingTwistResult res = SolveStickingTwist(ls, Eigen::Vector2d(0.1, 0.02), Eigen::Vector2d::Zero());
  EXPECT_EQ(res.status, ContactSolveStatus::kStationary);
  EXPECT_TRUE(res.V_WO_O.vector().isZero(0.0));
  EXPECT_THAT(std::string(res.message), HasSubstr("zero"));
}

// the independent check of eq. 4.22: the numerical twist equals M v_C on random boxes, faces and velocities
TEST(ContactKinematicsSolverTest, MatchesTheClosedFormOnTheEllipsoid) {
  std::mt19937_64 rng(0xc0a1);
  std::uniform_real_distribution<double> side(0.03, 0.4), mu(0.1, 0.9), weight(0.5, 20.0), u(-1.0, 1.0);
  std::uniform_int_distribution<int> face(0, 3);
  int max_evaluations = 0;
  for (int i = 0; i < 1000; ++i) {
    const double lx = side(rng), ly = side(rng);
    const EllipsoidalLimitSurface ls = EllipsoidalLimitSurface::ForRectangle(lx, ly, mu(rng), weight(rng));
    const PlanarSlidingModel model(ls);
    const Eigen::Vector2d r = ContactOnFace(lx, ly, face(rng), u(rng)).p_OC;
    const Eigen::Vector2d v_C = RandomVelocity(rng);
    const StickingTwistResult res = SolveStickingTwist(ls, r, v_C);
    ASSERT_EQ(res.status, ContactSolveStatus::kConverged) << res.message;
    max_evaluations = std::max(max_evaluations, res.iterations);
    const Eigen::Vector3d V = res.V_WO_O.vector();
    const Eigen::Vector3d V_closed = model.CalcM(r) * v_C;
    EXPECT_LT((V - V_closed).norm(), 1e-9 * V_closed.norm()) << "r = " << r.transpose();
    // the contact point moves with the finger, and the load is a pure force at C
    EXPECT_TRUE(res.V_WO_O.VelocityAt(r).isApprox(v_C, 1e-13));
    EXPECT_LT(std::abs(res.torque_about_C_Nm), 1e-12 * ls.m_max());
    EXPECT_NEAR(ls.Evaluate(res.F_O), 1.0, 1e-12);
    EXPECT_EQ(res.F_C_O, res.F_O.f);
    const Eigen::Vector2d F_expected = model.CalcB(r).inverse() * v_C;
    EXPECT_NEAR(Cross(res.F_C_O, F_expected) / (res.F_C_O.norm() * F_expected.norm()), 0.0, 1e-9);
    EXPECT_GT(res.F_C_O.dot(F_expected), 0.0);
  }
  EXPECT_LE(max_evaluations, 40);
}

// any limit surface: an anisotropic ellipsoid has its own closed form to compare against
TEST(ContactKinematicsSolverTest, WorksForAnotherLimitSurface) {
  std::mt19937_64 rng(0xc0a2);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> face(0, 3);
  const AnisotropicEllipsoid ls(3.0, 1.0, 0.06);
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector2d r = ContactOnFace(0.2, 0.12, face(rng), u(rng)).p_OC;
    const Eigen::Vector2d v_C = RandomVelocity(rng);
    const StickingTwistResult res = SolveStickingTwist(ls, r, v_C);
    ASSERT_EQ(res.status, ContactSolveStatus::kConverged);
    const Eigen::Vector3d V_closed = ls.StickingTwist(r, v_C);
    EXPECT_LT((res.V_WO_O.vector() - V_closed).norm(), 1e-9 * V_closed.norm());
  }
}

// hand-checkable: a push through the centre along x translates, a push at the centre itself too
TEST(ContactKinematicsSolverTest, CentralPushTranslates) {
  const EllipsoidalLimitSurface ls(2.0, 0.05);
  StickingTwistResult res = SolveStickingTwist(ls, Eigen::Vector2d(0.1, 0.0), Eigen::Vector2d(-0.3, 0.0));
  ASSERT_EQ(res.status, ContactSolveStatus::kConverged);
  EXPECT_NEAR(res.V_WO_O.vx(), -0.3, 1e-15);
  EXPECT_NEAR(res.V_WO_O.vy(), 0.0, 1e-15);
  EXPECT_NEAR(res.V_WO_O.w, 0.0, 1e-14);
  EXPECT_NEAR(res.F_C_O.x(), -2.0, 1e-14);
  res = SolveStickingTwist(ls, Eigen::Vector2d::Zero(), Eigen::Vector2d(0.0, 0.2));
  ASSERT_EQ(res.status, ContactSolveStatus::kConverged);
  EXPECT_TRUE(res.V_WO_O.vector().isApprox(Eigen::Vector3d(0.0, 0.2, 0.0), 1e-14));
}

TEST(ContactKinematicsSolverTest, ReportsNumericalOutcomes) {
  // all support at the contact: the torque about C is zero at both ends of the bracket
  const ExactLimitSurface point_support(PressureDistribution::Points({Eigen::Vector2d(0.05, 0.0)}, {10.0}), 0.5);
  StickingTwistResult res = SolveStickingTwist(point_support, Eigen::Vector2d(0.05, 0.0), Eigen::Vector2d(-1, 0));
  EXPECT_EQ(res.status, ContactSolveStatus::kNoBracket);
  EXPECT_THAT(std::string(res.message), HasSubstr("does not change sign"));
  // too few iterations for a zero tolerance
  const EllipsoidalLimitSurface ls(2.0, 0.05);
  ContactSolverOptions options;
  options.max_iterations = 1;
  options.torque_tolerance = 0.0;
  options.angle_tolerance = 0.0;
  res = SolveStickingTwist(ls, Eigen::Vector2d(0.1, 0.07), Eigen::Vector2d(-1, 0.4), options);
  EXPECT_EQ(res.status, ContactSolveStatus::kMaxIterations);
  EXPECT_EQ(res.iterations, 3);
}

// the integrated limit surface of the ice-tea box's 9 × 9 cm base: the solver still converges to a pure contact
// force, and its twist differs from the ellipsoid's M v_C by a small angle (the ellipsoid is an approximation)
TEST(ContactKinematicsSolverTest, ExactSurfaceTwistIsCloseToTheEllipsoidModel) {
  const double l = 0.09, mu = 0.269, f_n = 0.419 * 9.81;
  const auto grid = [&](int cells) {
    return ExactLimitSurface(PressureDistribution::Uniform(geometry::Polygon::Rectangle(l, l), f_n, cells), mu);
  };
  const ExactLimitSurface exact = grid(40), fine = grid(80);
  const PlanarSlidingModel model(EllipsoidalLimitSurface::ForRectangle(l, l, mu, f_n));
  std::mt19937_64 rng(0xc0a3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> face(0, 3);
  double max_angle = 0.0, sum_angle = 0.0;
  const int n = 40;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d r = ContactOnFace(l, l, face(rng), u(rng)).p_OC;
    const Eigen::Vector2d v_C = RandomVelocity(rng);
    const StickingTwistResult res = SolveStickingTwist(exact, r, v_C);
    ASSERT_EQ(res.status, ContactSolveStatus::kConverged) << res.message;
    EXPECT_TRUE(res.V_WO_O.VelocityAt(r).isApprox(v_C, 1e-12));
    EXPECT_LT(std::abs(res.torque_about_C_Nm), 1e-12 * exact.m_max());
    const double angle = TwistAngle(res.V_WO_O.vector(), model.CalcM(r) * v_C, model.c());
    // the difference is the ellipsoid's, not the grid's: a 4× finer grid moves the twist by < 0.05°
    const StickingTwistResult res_fine = SolveStickingTwist(fine, r, v_C);
    EXPECT_LT(TwistAngle(res.V_WO_O.vector(), res_fine.V_WO_O.vector(), model.c()), 0.05 * std::numbers::pi / 180);
    max_angle = std::max(max_angle, angle);
    sum_angle += angle;
  }
  std::cout << "exact vs ellipsoid sticking twist, 9x9 cm base (40 random contacts, 40x40 grid): mean "
            << sum_angle / n * 180 / std::numbers::pi << " deg, max " << max_angle * 180 / std::numbers::pi
            << " deg\n";
  EXPECT_GT(max_angle, 1.0 * std::numbers::pi / 180);
  EXPECT_LT(max_angle, 8.0 * std::numbers::pi / 180);
}

}  // namespace
}  // namespace oms::mechanics
