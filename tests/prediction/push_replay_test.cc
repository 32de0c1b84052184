// The replay of recorded pushes: synthetic pushes with known answers, independent checks of the twist against the
// contact solver and a hand-derived ratio, per-file errors for broken files, and one real MIT push file.
#include "oms/prediction/push_replay.h"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <numbers>
#include <string>
#include <vector>

#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "oms/mechanics/contact_kinematics_solver.h"
#include "oms/mechanics/ellipsoidal_limit_surface.h"
#include "oms/mechanics/exact_limit_surface.h"
#include "oms/prediction/mit_push_file.h"
#include "test_util.h"

namespace oms::prediction {
namespace {

using ::testing::HasSubstr;
using geometry::Polygon;
using geometry::Pose2;

constexpr double kSide = 0.09;     // rect1 of the MIT dataset [m]
constexpr double kRadius = 0.00475;  // the dataset's rod [m]

// a straight push: the rod from `from_W` to `to_W` at 50 mm/s sampled at 250 Hz; the object stream holds the start
// pose and, at the end, `X_WO_end` (only the endpoints enter the final error)
PushRecording StraightPush(const Eigen::Vector2d& from_W, const Eigen::Vector2d& to_W, const Pose2& X_WO_start,
                           const Pose2& X_WO_end) {
  PushRecording r;
  const double length = (to_W - from_W).norm();
  const int n = std::max(2, static_cast<int>(std::ceil(length / 0.05 * 250.0)) + 1);
  for (int i = 0; i < n; ++i) {
    const double a = static_cast<double>(i) / (n - 1);
    r.t_pusher_s.push_back(100.0 + a * length / 0.05);
    r.p_WP.push_back(from_W + a * (to_W - from_W));
  }
  r.t_object_s = {r.t_pusher_s.front(), r.t_pusher_s.back()};
  r.X_WO = {X_WO_start, X_WO_end};
  return r;
}

PushReplayParams Params(LimitSurfaceKind kind, double mu) {
  PushReplayParams p;
  p.limit_surface = kind;
  p.mu_finger = mu;
  p.mu_finger_static = mu;
  return p;
}

class BothSurfaces : public ::testing::TestWithParam<LimitSurfaceKind> {};

TEST_P(BothSurfaces, PushThroughTheCentreOfASquareTranslatesByThePushedDistance) {
  // the rod touches the −x face at its centre and moves 30 mm along +x: by symmetry a pure translation of 30 mm,
  // with the rod still touching at the end (no drift into or away from it)
  const Pose2 X_WO0(0.3, 0.1, 0.0);
  const Eigen::Vector2d from(0.3 - kSide / 2 - kRadius, 0.1);
  const PushRecording rec = StraightPush(from, from + Eigen::Vector2d(0.03, 0), X_WO0, Pose2(0.33, 0.1, 0.0));
  const PushReplayModel model(Polygon::Rectangle(kSide, kSide), Params(GetParam(), 0.25));
  const PushReplayResult r = model.Replay(rec);
  EXPECT_NEAR(r.X_WO_predicted.x(), 0.33, 1e-9);
  EXPECT_NEAR(r.X_WO_predicted.y(), 0.1, 1e-9);
  EXPECT_NEAR(r.X_WO_predicted.theta(), 0.0, 1e-9);
  EXPECT_LT(r.final_error_m, 1e-9);
  EXPECT_LT(r.final_error_rad, 1e-9);
  EXPECT_NEAR(r.measured_displacement_m, 0.03, 1e-12);
  EXPECT_NEAR(r.initial_gap_m, 0.0, 1e-12);
  EXPECT_EQ(r.slipping_steps, 0);
  EXPECT_GT(r.pushing_steps, 50);
}

TEST_P(BothSurfaces, RodMovingAwayOrBesideNeverMovesTheObject) {
  const Pose2 X_WO0(0.3, 0.0, 0.3);
  const PushReplayModel model(Polygon::Rectangle(kSide, kSide), Params(GetParam(), 0.25));
  // away from the −x face, along O's −x
  const Eigen::Vector2d from = X_WO0 * Eigen::Vector2d(-kSide / 2 - kRadius, 0.0);
  const Eigen::Vector2d away = from + X_WO0.RotateToParent(Eigen::Vector2d(-0.02, 0.0));
  const PushReplayResult r = model.Replay(StraightPush(from, away, X_WO0, X_WO0));
  EXPECT_EQ(r.pushing_steps, 0);
  EXPECT_DOUBLE_EQ(r.X_WO_predicted.x(), X_WO0.x());
  EXPECT_DOUBLE_EQ(r.X_WO_predicted.theta(), X_WO0.theta());
}

TEST_P(BothSurfaces, ShortOffsetPushMatchesTheStickingContactSolver) {
  // sticking (μ large) push along +x into the −x face at y = 2 cm: for a short push the object's rotation per
  // metre pushed is ω/v_x of the sticking twist, which SolveStickingTwist finds independently (Brent on the
  // limit surface's load, not the replay's solver)
  const double y_c = 0.02, push = 1e-3;
  const Polygon square = Polygon::Rectangle(kSide, kSide);
  const PushReplayParams params = Params(GetParam(), 5.0);
  const PushReplayModel model(square, params);
  const Pose2 X_WO0(0.0, 0.0, 0.0);
  const Eigen::Vector2d from(-kSide / 2 - kRadius, y_c);
  const PushReplayResult r = model.Replay(StraightPush(from, from + Eigen::Vector2d(push, 0), X_WO0, X_WO0));
  const mechanics::PressureDistribution pressure = mechanics::PressureDistribution::Uniform(square, 1.0, params.grid_cells);
  const mechanics::ExactLimitSurface exact(pressure, 1.0);
  const mechanics::EllipsoidalLimitSurface ellipsoid =
      mechanics::EllipsoidalLimitSurface::ForPolygon(square, Eigen::Vector2d::Zero(), 1.0, 1.0);
  const mechanics::LimitSurface& ls =
      GetParam() == LimitSurfaceKind::kExact ? static_cast<const mechanics::LimitSurface&>(exact) : ellipsoid;
  const mechanics::StickingTwistResult s = mechanics::SolveStickingTwist(ls, {-kSide / 2, y_c}, {1.0, 0.0});
  ASSERT_EQ(s.status, mechanics::ContactSolveStatus::kConverged);
  const double expected = s.V_WO_O.w * push;  // the contact point moves 1 mm along +x
  EXPECT_LT(expected, -0.005);                // pushing above the centre turns it clockwise, visibly
  // rotation to 1 % over the 1 mm push (the contact point moves by 20 µm along the face meanwhile)
  EXPECT_NEAR(r.X_WO_predicted.theta(), expected, 0.01 * std::abs(expected));
  EXPECT_EQ(r.slipping_steps, 0);
}

INSTANTIATE_TEST_SUITE_P(push_replay, BothSurfaces,
                         ::testing::Values(LimitSurfaceKind::kExact, LimitSurfaceKind::kEllipsoid),
                         [](const auto& p) { return std::string(ToString(p.param)); });

TEST(push_replay, FrictionlessOffsetPushTurnsAtTheHandDerivedRate) {
  // μ = 0: the force is the face normal (f, 0) at (−l/2, y_c), load (f, 0, −y_c f) about O; on the ellipsoid
  // V ∥ (f/f_max², 0, −y_c f/m_max²), so ω/v_x = −y_c/c², c = m_max/f_max. For the square
  // c = (l/6)(√2 + asinh 1) (eq. 4.6 with l₁ = l₂ = l) ≈ 0.3826 l
  const double y_c = 0.015, push = 1e-3;
  const double c = kSide / 6.0 * (std::sqrt(2.0) + std::asinh(1.0));
  const PushReplayModel model(Polygon::Rectangle(kSide, kSide), Params(LimitSurfaceKind::kEllipsoid, 0.0));
  const Eigen::Vector2d from(-kSide / 2 - kRadius, y_c);
  const Pose2 X_WO0;
  const PushReplayResult r = model.Replay(StraightPush(from, from + Eigen::Vector2d(push, 0), X_WO0, X_WO0));
  const double omega_per_vx = -y_c / (c * c);
  // the contact point's normal motion equals the push: v_x − ω y_c = push/dt
  const double expected_theta = omega_per_vx * push / (1.0 - omega_per_vx * y_c);
  EXPECT_NEAR(r.X_WO_predicted.theta(), expected_theta, 0.01 * std::abs(expected_theta));
  EXPECT_EQ(r.slipping_steps, r.pushing_steps);  // frictionless: the rod slides all along
}

// the ellipsoid's c can be set (an identified value): the outline's own c changes nothing, a smaller c turns the
// object more readily (less torque to turn it per unit force), as the sticking solver says for that ellipsoid
TEST(push_replay, TheEllipsoidsCCanBeSet) {
  const Polygon square = Polygon::Rectangle(kSide, kSide);
  const double c_outline =
      mechanics::EllipsoidalLimitSurface::ForPolygon(square, Eigen::Vector2d::Zero(), 1.0, 1.0).c();
  const double y_c = 0.02, push = 1e-3;
  const Eigen::Vector2d from(-kSide / 2 - kRadius, y_c);
  const PushRecording rec = StraightPush(from, from + Eigen::Vector2d(push, 0), Pose2(), Pose2());
  PushReplayParams p = Params(LimitSurfaceKind::kEllipsoid, 5.0);
  const double theta_default = PushReplayModel(square, p).Replay(rec).X_WO_predicted.theta();
  p.ellipsoid_c_m = c_outline;
  EXPECT_NEAR(PushReplayModel(square, p).Replay(rec).X_WO_predicted.theta(), theta_default, 1e-15);
  p.ellipsoid_c_m = 0.7 * c_outline;
  const double theta_small = PushReplayModel(square, p).Replay(rec).X_WO_predicted.theta();
  const mechanics::StickingTwistResult s = mechanics::SolveStickingTwist(
      mechanics::EllipsoidalLimitSurface(1.0, 0.7 * c_outline), {-kSide / 2, y_c}, {1.0, 0.0});
  ASSERT_EQ(s.status, mechanics::ContactSolveStatus::kConverged);
  EXPECT_NEAR(theta_small, s.V_WO_O.w * push, 0.01 * std::abs(s.V_WO_O.w * push));
  EXPECT_LT(theta_small, theta_default);  // clockwise, and more of it
  p.ellipsoid_c_m = -0.01;
  EXPECT_THROW(p.Validate(), std::invalid_argument);
}

TEST(push_replay, InitialOverlapIsAbsorbedNotPushed) {
  // the recorded rod starts 1 mm inside the outline (a tracking offset): with absorption the first step does not
  // kick the object, and pushing 10 mm through the centre moves it 10 mm; without, it moves 11 mm
  const Pose2 X_WO0(0.3, 0.0, 0.0);
  const Eigen::Vector2d from(0.3 - kSide / 2 - kRadius + 1e-3, 0.0);
  const PushRecording rec = StraightPush(from, from + Eigen::Vector2d(0.01, 0), X_WO0, Pose2(0.31, 0.0, 0.0));
  PushReplayParams p = Params(LimitSurfaceKind::kExact, 0.25);
  const PushReplayResult absorbed = PushReplayModel(Polygon::Rectangle(kSide, kSide), p).Replay(rec);
  EXPECT_NEAR(absorbed.initial_gap_m, -1e-3, 1e-12);
  EXPECT_NEAR(absorbed.X_WO_predicted.x(), 0.31, 1e-9);
  p.absorb_initial_penetration = false;
  const PushReplayResult pushed = PushReplayModel(Polygon::Rectangle(kSide, kSide), p).Replay(rec);
  EXPECT_NEAR(pushed.X_WO_predicted.x(), 0.311, 1e-9);
  // deeper than max_initial_penetration_m: wrong shape or misaligned streams, an error
  p.max_initial_penetration_m = 0.5e-3;
  EXPECT_THAT(testing::ThrownMessage([&] { PushReplayModel(Polygon::Rectangle(kSide, kSide), p).Replay(rec); }),
              HasSubstr("starts 1 mm inside the object"));
}

TEST(push_replay, NonConvexOutlineReplaysWithoutDrift) {
  // an L-shaped support pushed into its inner corner's long face: the rod must stay on the outline (touching, never
  // inside) all along, whatever the object does
  const Polygon ell({{0, 0}, {0.08, 0}, {0.08, 0.03}, {0.03, 0.03}, {0.03, 0.08}, {0, 0.08}});
  const PushReplayModel model(ell, Params(LimitSurfaceKind::kExact, 0.3));
  const Pose2 X_WO0(0.2, 0.1, 0.1);
  const Eigen::Vector2d from = X_WO0 * Eigen::Vector2d(0.06, -kRadius);
  const Eigen::Vector2d to = from + X_WO0.RotateToParent(Eigen::Vector2d(0.005, 0.03));
  const PushReplayResult r = model.Replay(StraightPush(from, to, X_WO0, X_WO0));
  EXPECT_GT(r.pushing_steps, 0);
  EXPECT_GT(r.predicted_displacement_m, 0.005);
  const geometry::BoundaryPoint end = ell.NearestBoundaryPoint(r.X_WO_predicted.TransformToChild(to));
  EXPECT_FALSE(end.inside);
  EXPECT_NEAR(end.distance, kRadius, 2e-5);  // second order in the 0.5 mm step
}

TEST(push_replay, CalibrationRecoversTheCoefficientThatMadeTheData) {
  // recordings made by the model itself at μ = 0.3: the grid search must pick 0.3, and so must every leave-one-out
  // fold; the errors there are zero
  const Polygon square = Polygon::Rectangle(kSide, kSide);
  const PushReplayModel truth(square, Params(LimitSurfaceKind::kExact, 0.3));
  std::vector<PushRecording> recordings;
  for (const double angle : {-0.6, -0.3, 0.4, 0.7}) {
    for (const double y_c : {-0.025, 0.03}) {
      const Eigen::Vector2d from(-kSide / 2 - kRadius, y_c);
      PushRecording rec = StraightPush(from, from + 0.03 * Eigen::Vector2d(std::cos(angle), std::sin(angle)), Pose2(),
                                       Pose2());
      rec.X_WO.back() = truth.Replay(rec).X_WO_predicted;
      recordings.push_back(rec);
    }
  }
  std::vector<ReplayCase> cases;
  for (std::size_t i = 0; i < recordings.size(); ++i) {
    cases.push_back({"case" + std::to_string(i), "square", &square, &recordings[i]});
  }
  const MuCalibration cal = CalibrateMuFinger(cases, {0.1, 0.2, 0.3, 0.4, 0.5}, Params(LimitSurfaceKind::kExact, 0.2));
  EXPECT_DOUBLE_EQ(cal.mu_best, 0.3);
  ASSERT_EQ(cal.loo_mu.size(), recordings.size());
  for (double mu : cal.loo_mu) EXPECT_DOUBLE_EQ(mu, 0.3);
  EXPECT_LT(Summarize(cal.loo_results).mean_final_error_mm, 1e-6);
  // a different μ does make a difference on this data (the test can fail)
  EXPECT_GT(cal.objective[0], 0.5);
}

TEST(push_replay, SummaryMeansAndMedians) {
  std::vector<PushReplayResult> results(4);
  const double mm[] = {1.0, 4.0, 2.0, 10.0};
  for (int i = 0; i < 4; ++i) {
    results[i].final_error_m = mm[i] * 1e-3;
    results[i].final_error_rad = mm[i] * std::numbers::pi / 180.0;
    results[i].measured_displacement_m = 0.02;
    results[i].measured_rotation_rad = 0.1;
  }
  const ReplaySummary s = Summarize(results);
  EXPECT_EQ(s.count, 4);
  EXPECT_NEAR(s.mean_final_error_mm, 4.25, 1e-12);
  EXPECT_NEAR(s.median_final_error_mm, 3.0, 1e-12);
  EXPECT_NEAR(s.median_final_error_deg, 3.0, 1e-12);
  EXPECT_NEAR(s.mean_measured_displacement_mm, 20.0, 1e-12);
  EXPECT_NEAR(s.mean_measured_rotation_deg, 0.1 * 180.0 / std::numbers::pi, 1e-12);
}

TEST(push_replay, ParamsAndNamesAreValidated) {
  PushReplayParams p;
  p.mu_finger = -0.1;
  EXPECT_THAT(testing::ThrownMessage([&] { p.Validate(); }), HasSubstr("mu_finger must be finite and >= 0, got -0.1"));
  p = PushReplayParams{};
  p.mu_finger_static = 0.1;
  EXPECT_THAT(testing::ThrownMessage([&] { p.Validate(); }), HasSubstr("mu_finger_static"));
  EXPECT_EQ(ShapeFromFileName("/a/b/motion_surface=abs_shape=rect1_a=0_v=75.h5"), "rect1");
  EXPECT_THAT(testing::ThrownMessage([] { ShapeFromFileName("/a/push.h5"); }), HasSubstr("shape=<name>_"));
  EXPECT_THAT(testing::ThrownMessage([] { ParseLimitSurfaceKind("cube"); }), HasSubstr("'cube'"));
}

TEST(push_replay_clean_stream, DropsOutOfOrderAndNonFiniteRowsUpToALimit) {
  RecordedStream s(40, 4);
  for (int i = 0; i < 40; ++i) s.row(i) << 0.01 * i, 0.1, 0.2, 0.3;
  s(10, 0) = 0.085;                  // stamped before row 9
  s(20, 2) = std::nan("");           // a NaN row
  const CleanedStream c = CleanStream(s, "object_pose");
  EXPECT_EQ(c.rows.rows(), 38);
  EXPECT_EQ(c.dropped_out_of_order, 1);
  EXPECT_EQ(c.dropped_nonfinite, 1);
  EXPECT_DOUBLE_EQ(c.rows(10, 0), 0.11);
  EXPECT_THAT(testing::ThrownMessage([&] { CleanStream(s, "object_pose", 0.02); }),
              HasSubstr("object_pose: 2 of 40 rows unusable (1 non-finite, 1 out of time order, first at row 10)"));
}

// ---- files: a batch with broken members, and a real recording ----

std::string Scratch(const std::string& name) {
  const std::filesystem::path dir =
      std::filesystem::path(::testing::TempDir()) / ("oms_replay_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  return (dir / name).string();
}

MitPushFile AsMitFile(const PushRecording& r) {
  MitPushFile f;
  f.tip_pose.resize(static_cast<Eigen::Index>(r.p_WP.size()), 4);
  for (std::size_t i = 0; i < r.p_WP.size(); ++i) {
    f.tip_pose.row(static_cast<Eigen::Index>(i)) << r.t_pusher_s[i], r.p_WP[i].x(), r.p_WP[i].y(), 0.0;
  }
  f.object_pose.resize(static_cast<Eigen::Index>(r.X_WO.size()), 4);
  for (std::size_t i = 0; i < r.X_WO.size(); ++i) {
    f.object_pose.row(static_cast<Eigen::Index>(i)) << r.t_object_s[i], r.X_WO[i].x(), r.X_WO[i].y(),
        r.X_WO[i].theta();
  }
  return f;
}

TEST(push_replay_files, BrokenFilesGetAnErrorAndTheOthersStillRun) {
  const Pose2 X_WO0(0.3, 0.0, 0.0);
  const Eigen::Vector2d from(0.3 - kSide / 2 - kRadius, 0.0);
  const MitPushFile good = AsMitFile(StraightPush(from, from + Eigen::Vector2d(0.02, 0), X_WO0, Pose2(0.32, 0, 0)));
  const std::string good_path = Scratch("shape=square_good.h5");
  WriteMitPushFile(good_path, good);
  // truncated: the first half of the good file's bytes
  const std::string truncated = Scratch("shape=square_truncated.h5");
  {
    std::ifstream in(good_path, std::ios::binary);
    const std::string bytes((std::istreambuf_iterator<char>(in)), {});
    std::ofstream(truncated, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  }
  const std::string garbage = Scratch("shape=square_garbage.h5");
  std::ofstream(garbage) << "not an hdf5 file\n";
  const std::string unknown = Scratch("shape=cube_good.h5");
  WriteMitPushFile(unknown, good);
  MitPushFile backwards = good;
  for (Eigen::Index i = 0; i < backwards.tip_pose.rows(); ++i) backwards.tip_pose(i, 0) = 100.0 - 0.01 * i;
  const std::string reversed = Scratch("shape=square_reversed.h5");
  WriteMitPushFile(reversed, backwards);
  MitPushFile no_object = good;
  no_object.object_pose.resize(0, 4);
  const std::string empty_object = Scratch("shape=square_empty.h5");
  WriteMitPushFile(empty_object, no_object);
  const std::string missing = Scratch("shape=square_missing.h5");

  const std::map<std::string, Polygon> outlines = {{"square", Polygon::Rectangle(kSide, kSide)}};
  const std::vector<std::string> paths = {truncated, garbage, good_path, unknown, reversed, empty_object, missing};
  const std::vector<FileReplay> out = ReplayMitFiles(paths, outlines, PushReplayParams{});
  ASSERT_EQ(out.size(), paths.size());
  EXPECT_THAT(out[0].error, HasSubstr("truncated or corrupt"));
  EXPECT_THAT(out[1].error, HasSubstr("not an HDF5 file"));
  ASSERT_TRUE(out[2].result) << out[2].error;
  EXPECT_EQ(out[2].error, "");
  EXPECT_LT(out[2].result->final_error_m, 1e-9);
  EXPECT_THAT(out[3].error, HasSubstr("unknown shape 'cube'"));
  EXPECT_THAT(out[4].error, HasSubstr("tip_pose"));
  EXPECT_THAT(out[5].error, HasSubstr("object_pose: 0 of 0 rows"));
  EXPECT_THAT(out[6].error, HasSubstr("missing or unreadable"));
  for (std::size_t i = 0; i < out.size(); ++i) {
    EXPECT_EQ(out[i].result.has_value(), i == 2) << paths[i];
    EXPECT_EQ(out[i].error.find('\n'), std::string::npos) << "one line: " << out[i].error;
    if (i != 2) {
      EXPECT_EQ(out[i].error.rfind(paths[i], 0), 0u) << "names the file: " << out[i].error;
    }
  }
  std::filesystem::remove_all(std::filesystem::path(good_path).parent_path());
}

// a write goes to PATH.partial and is renamed: the file is replaced whole, and a write that fails leaves the old file
// byte for byte and no side file
TEST(push_replay_files, AWriteReplacesTheFileWholeOrLeavesItAsItWas) {
  const Pose2 X_WO0(0.3, 0.0, 0.0);
  const Eigen::Vector2d from(0.3 - kSide / 2 - kRadius, 0.0);
  MitPushFile a = AsMitFile(StraightPush(from, from + Eigen::Vector2d(0.02, 0), X_WO0, Pose2(0.32, 0, 0)));
  const std::string path = Scratch("atomic.h5");
  WriteMitPushFile(path, a);
  MitPushFile b = a;
  b.object_pose(0, 1) += 0.5;
  WriteMitPushFile(path, b);  // over the first
  EXPECT_EQ(ReadMitPushFile(path).object_pose, b.object_pose);
  EXPECT_FALSE(std::filesystem::exists(path + ".partial"));
  const auto bytes = [](const std::string& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string((std::istreambuf_iterator<char>(in)), {});
  };
  const std::string before = bytes(path);
  // the side file cannot be created (a directory is in its place): the write fails and the file stays as it was
  std::filesystem::create_directory(path + ".partial");
  EXPECT_THAT([&] { WriteMitPushFile(path, a); },
              ::testing::ThrowsMessage<std::runtime_error>(HasSubstr(path + ": cannot create the file")));
  EXPECT_EQ(bytes(path), before);
  std::filesystem::remove(path + ".partial");
  // nowhere to write: one error naming the file, nothing left behind
  const std::string nowhere = Scratch("no_such_dir/x.h5");
  EXPECT_THROW(WriteMitPushFile(nowhere, a), std::runtime_error);
  EXPECT_FALSE(std::filesystem::exists(nowhere + ".partial"));
  std::filesystem::remove_all(std::filesystem::path(path).parent_path());
}

// a damaged header that claims more rows than the file holds (the fuzzer's find: HDF5 took seconds to fill millions
// of missing rows with zeros) is refused before anything is read. Made here by rewriting the stored dimensions of
// `object_pose`, 10 × 4, as 1 000 000 × 4
TEST(push_replay_files, ADatasetClaimingMoreRowsThanTheFileHoldsIsRefused) {
  MitPushFile f;
  f.tip_pose.resize(12, 4);
  f.object_pose.resize(10, 4);
  for (Eigen::Index i = 0; i < 12; ++i) f.tip_pose.row(i) << 0.004 * i, 0.1, 0.02, 0.0;
  for (Eigen::Index i = 0; i < 10; ++i) f.object_pose.row(i) << 0.005 * i, 0.15, 0.0, 0.0;
  const std::string path = Scratch("claims_rows.h5");
  WriteMitPushFile(path, f);
  std::string bytes;
  {
    std::ifstream in(path, std::ios::binary);
    bytes.assign(std::istreambuf_iterator<char>(in), {});
  }
  // the dataspace message stores the dimensions as little-endian 64-bit integers, one after the other
  const auto dims = [](std::uint64_t rows) {
    std::string d(16, '\0');
    for (int b = 0; b < 8; ++b) d[static_cast<std::size_t>(b)] = static_cast<char>((rows >> (8 * b)) & 0xff);
    d[8] = 4;
    return d;
  };
  // (the maximum dimensions, when stored, follow in the same form)
  int replaced = 0;
  for (std::size_t at = bytes.find(dims(10)); at != std::string::npos; at = bytes.find(dims(10), at + 16)) {
    bytes.replace(at, 16, dims(1'000'000));
    ++replaced;
  }
  ASSERT_GE(replaced, 1);
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  EXPECT_THAT([&] { ReadMitPushFile(path); },
              ::testing::ThrowsMessage<std::runtime_error>(
                  HasSubstr(path + ": dataset 'object_pose' claims 1000000 rows, more than the file holds")));
  std::filesystem::remove(path);
}

// libhdf5 1.10.8 dereferences a null pointer on this damaged file (the fuzzer's find): the reader's child process
// dies, and the caller gets one error line (under AddressSanitizer the child reports and exits instead)
TEST(push_replay_files, AFileThatCrashesTheHdf5LibraryIsAnErrorLine) {
  const std::string path = std::string(OMS_SOURCE_DIR) + "/fuzz/library_crashes/hdf5_segv_in_H5F__accum_read.h5";
  try {
    ReadMitPushFile(path);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    const std::string m = e.what();
    EXPECT_EQ(m.rfind(path + ": the HDF5 library ", 0), 0u) << m;
    EXPECT_THAT(m, HasSubstr("file damaged?"));
    EXPECT_EQ(m.find('\n'), std::string::npos) << m;
  }
  // a good file still reads, through the same child
  MitPushFile f;
  f.tip_pose.resize(3, 4);
  f.tip_pose << 0, 1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11;
  f.object_pose = f.tip_pose;
  f.ft_wrench = f.tip_pose * 0.5;
  const std::string good = Scratch("child_reads.h5");
  WriteMitPushFile(good, f);
  const MitPushFile back = ReadMitPushFile(good);
  EXPECT_EQ(back.tip_pose, f.tip_pose);
  EXPECT_EQ(back.object_pose, f.object_pose);
  EXPECT_EQ(back.ft_wrench, f.ft_wrench);
  std::filesystem::remove(good);
}

TEST(push_replay_files, RealRect1PushIsPredictedWithinTheStatedBound) {
  // a recorded push of rect1 on ABS (75 mm/s, push angle 0.698 rad): the object moves 40.7 mm and turns 7.3°;
  // with the calibrated exact model the final error is 0.5 mm / 5.1° (docs/replay.md)
  const std::string dir = "/work/shared/data/mit-push";
  const std::string path = dir + "/abs/motion_surface=abs_shape=rect1_a=0_v=75_i=2.000_s=0.800_t=0.698.h5";
  if (!std::filesystem::exists(path)) GTEST_SKIP() << "MIT push sample not found at " << dir;
  const std::map<std::string, Polygon> outlines = {{"rect1", Polygon::Rectangle(kSide, kSide)}};
  PushReplayParams p;
  p.mu_finger = p.mu_finger_static = CalibratedMuFinger(LimitSurfaceKind::kExact);
  const FileReplay f = ReplayMitFile(path, outlines, p);
  ASSERT_TRUE(f.result) << f.error;
  std::printf("[figure] rect1 t=0.698: final error %.2f mm %.2f deg, measured %.1f mm %.1f deg\n",
              f.result->final_error_m * 1e3, f.result->final_error_rad * 180 / std::numbers::pi,
              f.result->measured_displacement_m * 1e3, f.result->measured_rotation_rad * 180 / std::numbers::pi);
  EXPECT_EQ(f.shape, "rect1");
  EXPECT_NEAR(f.result->measured_displacement_m, 0.0407, 0.5e-3);
  EXPECT_LT(f.result->final_error_m, 2e-3);
  EXPECT_LT(f.result->final_error_rad, 6.0 * std::numbers::pi / 180.0);
  // the prediction beats standing still by far
  EXPECT_LT(f.result->final_error_m, 0.1 * f.result->measured_displacement_m);
}

}  // namespace
}  // namespace oms::prediction
