#include "oms/mechanics/planar_sliding.h"

#include <cmath>
#include <limits>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

#include <Eigen/LU>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "test_util.h"

#include "oms/geometry/pose2.h"
#include "oms/geometry/wrench2.h"
#include "oms/mechanics/ellipsoidal_limit_surface.h"

namespace oms::mechanics {
namespace {

using ::testing::HasSubstr;

double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

using oms::testing::ContactOnFace;
using oms::testing::FaceContact;

// random rectangle, friction, weight; the model from the rectangle's closed-form limit surface (eq. 4.6)
struct RandomCase {
  double lx, ly;
  EllipsoidalLimitSurface ls;
  FaceContact contact;
};

RandomCase MakeRandomCase(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> side(0.03, 0.4), mu(0.1, 0.9), weight(0.5, 20.0), u(-1.0, 1.0);
  std::uniform_int_distribution<int> face(0, 3);
  const double lx = side(rng), ly = side(rng);
  return {lx, ly, EllipsoidalLimitSurface::ForRectangle(lx, ly, mu(rng), weight(rng)),
          ContactOnFace(lx, ly, face(rng), u(rng))};
}

Eigen::Vector2d RandomVelocity(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> ang(-std::numbers::pi, std::numbers::pi), speed(0.001, 0.5);
  const double a = ang(rng), s = speed(rng);
  return {s * std::cos(a), s * std::sin(a)};
}

std::string CtorMessage(double f, double m) {
  try {
    PlanarSlidingModel model(f, m);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no throw";
}

TEST(PlanarSlidingModelTest, RejectsBadParametersWithTheOffendingValues) {
  EXPECT_THAT(CtorMessage(-1.2, 0.1), HasSubstr("f_max must be finite and > 0, got -1.2"));
  EXPECT_THAT(CtorMessage(0.0, 0.1), HasSubstr("f_max must be finite and > 0, got 0"));
  EXPECT_THAT(CtorMessage(std::numeric_limits<double>::infinity(), 0.1), HasSubstr("f_max must be finite"));
  EXPECT_THAT(CtorMessage(1.0, -0.5), HasSubstr("m_max must be finite and > 0, got -0.5"));
  EXPECT_THAT(CtorMessage(1.0, std::nan("")), HasSubstr("m_max must be finite and > 0, got nan"));
  EXPECT_EQ(CtorMessage(1.0, 0.1), "no throw");
}

TEST(PlanarSlidingModelTest, RejectsBadPushInputs) {
  const PlanarSlidingModel model(2.0, 0.1);
  const Eigen::Vector2d r(0.1, 0.0), n(-1, 0), v(-0.1, 0);
  EXPECT_THROW(model.CalcPush(r, Eigen::Vector2d::Zero(), v, 0.5), std::invalid_argument);
  EXPECT_THROW(model.CalcPush(r, n, v, -0.5), std::invalid_argument);
  EXPECT_THROW(model.CalcPush(r, n, Eigen::Vector2d(std::nan(""), 0), 0.5), std::invalid_argument);
  EXPECT_THROW(model.CalcPush(Eigen::Vector2d(0, std::numeric_limits<double>::infinity()), n, v, 0.5),
               std::invalid_argument);
  try {
    model.CalcPushFromForce(r, Eigen::Vector2d::Zero(), v, v);
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("n_C_O must be finite and nonzero, got (0, 0)"));
  }
  try {
    model.CalcPushFromForce(r, n, Eigen::Vector2d(1, std::nan("")), v);
    ADD_FAILURE() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("F_C_O must be finite"));
  }
}

TEST(PlanarSlidingModelTest, ConstructsFromAnEllipsoid) {
  const EllipsoidalLimitSurface ls(3.0, 0.2);
  const PlanarSlidingModel model(ls);
  EXPECT_EQ(model.f_max(), 3.0);
  EXPECT_EQ(model.m_max(), 0.2);
  EXPECT_DOUBLE_EQ(model.c(), 0.2 / 3.0);
}

// f = 2 N, m = 1 N·m (c² = 1/4 m²), r = (0.3, −0.2) m, by hand
TEST(PlanarSlidingModelTest, HandComputedMatrices) {
  const PlanarSlidingModel model(2.0, 1.0);
  const Eigen::Vector2d r(0.3, -0.2);
  Eigen::Matrix<double, 3, 2> C_expected;
  C_expected << 1, 0, 0, 1, 0.2, 0.3;
  EXPECT_TRUE(PlanarSlidingModel::CalcC(r).isApprox(C_expected, 1e-15));
  EXPECT_TRUE(PlanarSlidingModel::CalcD(r).isApprox(C_expected.transpose(), 1e-15));
  EXPECT_TRUE(model.CalcA().isApprox(Eigen::Vector3d(0.5, 0.5, 2.0).asDiagonal().toDenseMatrix(), 1e-15));
  // B = 2[[c² + ry², −rx ry], [−rx ry, c² + rx²]] = 2[[0.29, 0.06], [0.06, 0.34]]
  Eigen::Matrix2d B_expected;
  B_expected << 0.58, 0.12, 0.12, 0.68;
  EXPECT_TRUE(model.CalcB(r).isApprox(B_expected, 1e-14));
  // M = [I − r⊥r⊥ᵀ/k; r⊥ᵀ/k], r⊥ = (0.2, 0.3), k = 0.25 + 0.13 = 0.38
  Eigen::Matrix<double, 3, 2> M_expected;
  M_expected << 1 - 0.04 / 0.38, -0.06 / 0.38, -0.06 / 0.38, 1 - 0.09 / 0.38, 0.2 / 0.38, 0.3 / 0.38;
  EXPECT_TRUE(model.CalcM(r).isApprox(M_expected, 1e-14));
  // eq. 4.14 printed term by term for F = (1, 2): (c²+ry²)fx² + (c²+rx²)fy² − 2 rx ry fx fy over m²
  const Eigen::Vector2d F(1.0, 2.0);
  EXPECT_NEAR(model.CalcContactLimitFunction(r, F), 0.29 * 1 + 0.34 * 4 - 2 * 0.3 * -0.2 * 2, 1e-14);
}

// the matrix identities of sec. 4.2.2, over random contacts on random boxes
TEST(PlanarSlidingModelTest, MatrixIdentitiesOnRandomContacts) {
  std::mt19937_64 rng(0xb0c5);
  for (int i = 0; i < 2000; ++i) {
    const RandomCase rc = MakeRandomCase(rng);
    const PlanarSlidingModel model(rc.ls);
    const Eigen::Vector2d& r = rc.contact.p_OC;
    const double m2 = model.m_max() * model.m_max();
    const Eigen::Matrix<double, 3, 2> C = PlanarSlidingModel::CalcC(r);
    const Eigen::Matrix3d A = model.CalcA();
    const Eigen::Matrix2d B = model.CalcB(r);
    // B = m² Cᵀ A C, D = Cᵀ
    EXPECT_TRUE(B.isApprox(m2 * C.transpose() * A * C, 1e-13));
    EXPECT_EQ(PlanarSlidingModel::CalcD(r), C.transpose());
    // M in closed form equals eq. 4.22's m² A C B⁻¹, and D M = I (eq. 4.21)
    const Eigen::Matrix<double, 3, 2> M = model.CalcM(r);
    EXPECT_TRUE(M.isApprox(m2 * A * C * B.inverse(), 1e-12));
    EXPECT_TRUE((PlanarSlidingModel::CalcD(r) * M).isApprox(Eigen::Matrix2d::Identity(), 1e-14));
    // eq. 4.20e's norm ratio is 1/m² for every v_C
    const Eigen::Vector2d v_C = RandomVelocity(rng);
    EXPECT_NEAR((PlanarSlidingModel::CalcD(r) * A * C * B.inverse() * v_C).norm() / v_C.norm(), 1.0 / m2,
                1e-12 / m2);
  }
}

// V = M v_C is the ellipsoid's normal at a pure-force load C F_C with F_C ∥ B⁻¹ v_C
TEST(PlanarSlidingModelTest, TwistIsTheEllipsoidNormalAtAPureContactForce) {
  std::mt19937_64 rng(0xb0c6);
  for (int i = 0; i < 2000; ++i) {
    const RandomCase rc = MakeRandomCase(rng);
    const PlanarSlidingModel model(rc.ls);
    const Eigen::Vector2d& r = rc.contact.p_OC;
    const Eigen::Vector2d v_C = RandomVelocity(rng);
    const Eigen::Vector3d V = model.CalcM(r) * v_C;
    // the load A⁻¹ V, scaled onto the ellipsoid
    Eigen::Vector3d load = model.CalcA().inverse() * V;
    load /= std::sqrt(rc.ls.Evaluate(geometry::Wrench2(load)));
    const geometry::Wrench2 F_O(load);
    EXPECT_NEAR(rc.ls.Evaluate(F_O), 1.0, 1e-13);
    // it is a pure force at C (no torque about C) ...
    EXPECT_NEAR(F_O.tau - Cross(r, F_O.f), 0.0, 1e-13 * model.m_max());
    // ... parallel (same sense) to B⁻¹ v_C
    const Eigen::Vector2d F_expected = model.CalcB(r).inverse() * v_C;
    EXPECT_NEAR(Cross(F_O.f, F_expected) / (F_O.f.norm() * F_expected.norm()), 0.0, 1e-12);
    EXPECT_GT(F_O.f.dot(F_expected), 0.0);
    // eq. 4.14: G(F_C) = m² on the surface, and the ellipsoid's own twist direction is V
    EXPECT_NEAR(model.CalcContactLimitFunction(r, F_O.f), 1.0, 1e-12);
    const Eigen::Vector3d dir = rc.ls.CalcTwistDirection(F_O).vector();
    EXPECT_NEAR(dir.normalized().dot(V.normalized()), 1.0, 1e-13);
  }
}

// eq. 4.14/m² is H of the translated load for any force, inside or outside the surface
TEST(PlanarSlidingModelTest, ContactLimitFunctionIsTheEllipsoidAtTheContact) {
  std::mt19937_64 rng(0xb0c7);
  std::normal_distribution<double> f(0.0, 3.0);
  for (int i = 0; i < 1000; ++i) {
    const RandomCase rc = MakeRandomCase(rng);
    const PlanarSlidingModel model(rc.ls);
    const Eigen::Vector2d F(f(rng), f(rng));
    const double H = rc.ls.Evaluate(geometry::Wrench2::FromForceAt(rc.contact.p_OC, F));
    EXPECT_NEAR(model.CalcContactLimitFunction(rc.contact.p_OC, F), H, 1e-12 * H);
    // G/m² = ½ Fᵀ B F / m² (B is the Hessian of G)
    EXPECT_NEAR(0.5 * F.dot(model.CalcB(rc.contact.p_OC) * F) / (model.m_max() * model.m_max()), H, 1e-12 * H);
  }
  // pushing through O with f_max along the normal is exactly at the threshold
  const PlanarSlidingModel model(2.0, 0.1);
  EXPECT_DOUBLE_EQ(model.CalcContactLimitFunction(Eigen::Vector2d(0.2, 0.0), Eigen::Vector2d(-2.0, 0.0)), 1.0);
  EXPECT_DOUBLE_EQ(model.CalcContactLimitFunction(Eigen::Vector2d(0.2, 0.0), Eigen::Vector2d(-1.0, 0.0)), 0.25);
}

// a push through the centre of pressure along the normal translates the part
TEST(PlanarSlidingModelTest, PushThroughTheCentreTranslates) {
  std::mt19937_64 rng(0xb0c8);
  std::uniform_real_distribution<double> ang(-std::numbers::pi, std::numbers::pi), d(0.01, 0.3), speed(0.01, 1.0);
  for (int i = 0; i < 500; ++i) {
    const PlanarSlidingModel model(1.0 + d(rng), 0.05 * d(rng));
    const double a = ang(rng);
    const Eigen::Vector2d n(std::cos(a), std::sin(a));
    const Eigen::Vector2d r = -d(rng) * n;  // the face point whose normal line passes through O
    const Eigen::Vector2d v_F = speed(rng) * n;
    const PushResult push = model.CalcPush(r, n, v_F, 0.3);
    EXPECT_EQ(push.mode, ContactMode::kSticking);
    EXPECT_NEAR(push.V_WO_O.w, 0.0, 1e-13 * v_F.norm() / model.c());
    EXPECT_TRUE(push.V_WO_O.v.isApprox(v_F, 1e-14));
    EXPECT_TRUE(push.force_dir_C_O.isApprox(n, 1e-14));
    EXPECT_TRUE(push.v_slip_O.isZero(1e-16));
  }
}

// a contact far off-centre pushed perpendicular to r: the part turns about a point at −c²/|r| r̂ (pole–polar),
// almost about O, and ω → v/|r|
TEST(PlanarSlidingModelTest, FarOffCentreContactNearlyRotatesAboutTheCentre) {
  const double f = 4.0, m = 0.04;  // c = 1 cm
  const PlanarSlidingModel model(f, m);
  const double R = 0.5, v = 0.2, c2 = model.c() * model.c();
  const Eigen::Vector2d r(R, 0.0);
  const Eigen::Vector3d V = model.CalcM(r) * Eigen::Vector2d(0.0, v);
  EXPECT_NEAR(V.z(), R * v / (c2 + R * R), 1e-15);
  EXPECT_NEAR(V.x(), 0.0, 1e-17);
  EXPECT_NEAR(V.y(), v * c2 / (c2 + R * R), 1e-15);
  const Eigen::Vector2d p_cor = Eigen::Vector2d(-V.y(), V.x()) / V.z();
  EXPECT_NEAR(p_cor.x(), -c2 / R, 1e-15);
  EXPECT_NEAR(p_cor.y(), 0.0, 1e-15);
  EXPECT_NEAR(V.z(), v / R, 1e-3 * v / R);
}

// at a corner the same point belongs to two faces: M depends only on r, the cone on the face's normal
TEST(PlanarSlidingModelTest, CornerContact) {
  const EllipsoidalLimitSurface ls = EllipsoidalLimitSurface::ForRectangle(0.09, 0.09, 0.269, 0.419 * 9.81);
  const PlanarSlidingModel model(ls);
  const Eigen::Vector2d corner(0.045, 0.045);
  const Eigen::Vector2d v_F(-0.1, 0.0);  // push the +x face at its +y corner along −x
  const PushResult on_x = model.CalcPush(corner, Eigen::Vector2d(-1, 0), v_F, 0.8);
  // sticking at the corner: the push at the top of the +x face turns the part counter-clockwise,
  // ω = r⊥·v_C/(c² + |r|²) with r⊥ = (−0.045, 0.045)
  ASSERT_EQ(on_x.mode, ContactMode::kSticking);
  const Eigen::Vector3d V = model.CalcM(corner) * v_F;
  EXPECT_TRUE(on_x.V_WO_O.vector().isApprox(V, 1e-15));
  EXPECT_NEAR(V.z(), 0.1 * 0.045 / (model.c() * model.c() + 2 * 0.045 * 0.045), 1e-15);
  EXPECT_GT(V.z(), 0.0);
  EXPECT_LT(V.x(), 0.0);
  // sticking needs B⁻¹ v_F ∝ v − r⊥(r⊥·v)/k: |f_t|/f_n = q/(1 − q), q = 0.045²/k = 0.3868, i.e. 0.631, so with
  // μ = 0.6 the finger slips along
  // +t = ẑ × (−1, 0) = (0, −1), toward the face's centre, while the face turns under it
  const Eigen::Vector2d F_stick = model.CalcB(corner).inverse() * v_F;
  EXPECT_NEAR(std::abs(F_stick.y() / F_stick.x()), 0.631, 1e-3);
  const PushResult slippery = model.CalcPush(corner, Eigen::Vector2d(-1, 0), v_F, 0.6);
  ASSERT_EQ(slippery.mode, ContactMode::kSlidingPositive);
  EXPECT_LT(slippery.v_slip_O.y(), 0.0);
  EXPECT_NEAR(slippery.v_slip_O.x(), 0.0, 1e-17);
  EXPECT_NEAR(slippery.v_C_O.x(), -0.1, 1e-16);
  EXPECT_NEAR(slippery.force_dir_C_O.y() / slippery.force_dir_C_O.x(), 0.6, 1e-15);
  // the same corner pushed through the +y face along −y is the mirror image
  const PushResult on_y = model.CalcPush(corner, Eigen::Vector2d(0, -1), Eigen::Vector2d(0.0, -0.1), 0.8);
  ASSERT_EQ(on_y.mode, ContactMode::kSticking);
  EXPECT_NEAR(on_y.V_WO_O.w, -V.z(), 1e-15);
  EXPECT_NEAR(on_y.V_WO_O.vy(), V.x(), 1e-15);
  EXPECT_NEAR(on_y.V_WO_O.vx(), V.y(), 1e-15);
}

// finger moving away or along the face: no push
TEST(PlanarSlidingModelTest, SeparatingFingerDoesNotMoveThePart) {
  const PlanarSlidingModel model(2.0, 0.05);
  const Eigen::Vector2d r(0.1, 0.02), n(-1, 0);
  for (const Eigen::Vector2d& v_F : {Eigen::Vector2d(0.1, 0.0), Eigen::Vector2d(0.0, 0.1),
                                     Eigen::Vector2d(0.05, -0.3), Eigen::Vector2d(0.0, 0.0)}) {
    const PushResult push = model.CalcPush(r, n, v_F, 0.5);
    EXPECT_EQ(push.mode, ContactMode::kSeparating);
    EXPECT_TRUE(push.V_WO_O.vector().isZero(0.0));
    EXPECT_TRUE(push.v_C_O.isZero(0.0));
    EXPECT_TRUE(push.v_slip_O.isZero(0.0));
    EXPECT_TRUE(push.force_dir_C_O.isZero(0.0));
    EXPECT_EQ(model.CalcPushFromForce(r, n, Eigen::Vector2d(-1.0, 0.0), v_F).mode, ContactMode::kSeparating);
  }
  // a pulling force never pushes
  EXPECT_EQ(model.CalcPushFromForce(r, n, Eigen::Vector2d(1.0, 0.0), Eigen::Vector2d(-0.1, 0.0)).mode,
            ContactMode::kSeparating);
}

// kinematic pushes over random contacts: sticking follows the finger, sliding saturates on the cone
TEST(PlanarSlidingModelTest, RandomPushesObeyTheSlipRule) {
  std::mt19937_64 rng(0xb0c9);
  std::uniform_real_distribution<double> mu_dist(0.0, 1.5);
  int sticking = 0, sliding = 0;
  for (int i = 0; i < 3000; ++i) {
    const RandomCase rc = MakeRandomCase(rng);
    const PlanarSlidingModel model(rc.ls);
    const auto& [r, n] = rc.contact;
    const Eigen::Vector2d v_F = RandomVelocity(rng);
    const double mu = mu_dist(rng);
    const PushResult push = model.CalcPush(r, n, v_F, mu);
    if (push.mode == ContactMode::kSeparating) {
      EXPECT_LE(v_F.dot(n), 0.0);
      continue;
    }
    // the object's contact point moves with v_C, never into or out of the finger
    const Eigen::Vector3d V = push.V_WO_O.vector();
    EXPECT_TRUE(push.V_WO_O.VelocityAt(r).isApprox(push.v_C_O, 1e-12));
    EXPECT_TRUE(V.isApprox(model.CalcM(r) * push.v_C_O, 1e-15));
    EXPECT_NEAR(push.v_C_O.dot(n), v_F.dot(n), 1e-15);
    EXPECT_NEAR(push.v_slip_O.dot(n), 0.0, 1e-15);
    EXPECT_TRUE((push.v_C_O + push.v_slip_O).isApprox(v_F, 1e-15));
    // the force is in the friction cone and drives the contact along v_C (eq. 4.16)
    const Eigen::Vector2d t(-n.y(), n.x());
    const Eigen::Vector2d& f = push.force_dir_C_O;
    EXPECT_LE(std::abs(f.dot(t)), mu * f.dot(n) + 1e-12);
    const Eigen::Vector2d Bf = model.CalcB(r) * f;
    EXPECT_NEAR(Cross(Bf, push.v_C_O) / (Bf.norm() * push.v_C_O.norm()), 0.0, 1e-12);
    if (push.mode == ContactMode::kSticking) {
      ++sticking;
      EXPECT_EQ(push.v_C_O, v_F);
      EXPECT_TRUE(push.v_slip_O.isZero(0.0));
    } else {
      ++sliding;
      // on the friction cone's edge, slipping the way the mode says
      EXPECT_NEAR(std::abs(f.dot(t)), mu * f.dot(n), 1e-12);
      EXPECT_GT(push.mode == ContactMode::kSlidingPositive ? push.v_slip_O.dot(t) : -push.v_slip_O.dot(t), 0.0);
    }
  }
  EXPECT_GT(sticking, 300);
  EXPECT_GT(sliding, 300);
}

// eq. 4.28: the force-driven prediction reproduces the kinematic push whose load was that force
TEST(PlanarSlidingModelTest, PushFromForceRecoversTheKinematicPush) {
  std::mt19937_64 rng(0xb0ca);
  std::uniform_real_distribution<double> mu_dist(0.1, 1.0), frac(-0.95, 0.95), scale(0.01, 3.0);
  for (int i = 0; i < 2000; ++i) {
    const RandomCase rc = MakeRandomCase(rng);
    const PlanarSlidingModel model(rc.ls);
    const auto& [r, n] = rc.contact;
    const Eigen::Vector2d t(-n.y(), n.x());
    const double mu = mu_dist(rng);
    // a force strictly inside the friction cone, and the finger velocity it produces (scaled B F)
    const Eigen::Vector2d F = scale(rng) * (n + frac(rng) * mu * t);
    const Eigen::Vector2d v_F = scale(rng) * (model.CalcB(r) * F);
    if (v_F.dot(n) <= 0.0) continue;  // B F can point out of the face far from the centre
    const PushResult kinematic = model.CalcPush(r, n, v_F, mu);
    const PushResult from_force = model.CalcPushFromForce(r, n, F, v_F);
    ASSERT_EQ(kinematic.mode, ContactMode::kSticking);
    EXPECT_EQ(from_force.mode, ContactMode::kSticking);
    EXPECT_TRUE(from_force.v_C_O.isApprox(v_F, 1e-13));
    EXPECT_TRUE(from_force.V_WO_O.vector().isApprox(kinematic.V_WO_O.vector(), 1e-13));
    EXPECT_TRUE(from_force.force_dir_C_O.isApprox(kinematic.force_dir_C_O, 1e-12));
    EXPECT_LT(from_force.v_slip_O.norm(), 1e-13 * v_F.norm());

    // a sliding push: its saturated load fed back as the measured force gives the same motion and slip
    const Eigen::Vector2d v_slide = v_F + 5.0 * v_F.norm() * (frac(rng) > 0 ? t : Eigen::Vector2d(-t));
    const PushResult slide = model.CalcPush(r, n, v_slide, mu);
    if (slide.mode == ContactMode::kSeparating || slide.mode == ContactMode::kSticking) continue;
    const PushResult predicted = model.CalcPushFromForce(r, n, 7.0 * slide.force_dir_C_O, v_slide);
    EXPECT_EQ(predicted.mode, slide.mode);
    EXPECT_TRUE(predicted.v_C_O.isApprox(slide.v_C_O, 1e-12));
    EXPECT_TRUE(predicted.v_slip_O.isApprox(slide.v_slip_O, 1e-12));
    EXPECT_TRUE(predicted.V_WO_O.vector().isApprox(slide.V_WO_O.vector(), 1e-12));
  }
}

// eq. 4.23: the table-frame twist is R(θ) M v_C
TEST(PlanarSlidingModelTest, TableFrameTwistRotatesTheLinearPart) {
  const PlanarSlidingModel model(1.5, 0.04);
  const geometry::Pose2 X_WO(0.7, -0.2, 0.9);
  const Eigen::Vector2d r(0.05, 0.03), n(-1, 0), v_F(-0.1, 0.01);
  const PushResult push = model.CalcPush(r, n, v_F, 0.8);
  ASSERT_EQ(push.mode, ContactMode::kSticking);
  const geometry::Twist2 V_WO_W = X_WO.TwistToParent(push.V_WO_O);
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  R.topLeftCorner<2, 2>() = X_WO.rotation();
  EXPECT_TRUE(V_WO_W.vector().isApprox(R * model.CalcM(r) * v_F, 1e-15));
}

}  // namespace
}  // namespace oms::mechanics
