// The main job in the simulator: approach, push to a goal pose, stop, retreat — and declining honestly.
#include "oms/sim/controlled_push.h"

#include <cmath>
#include <cstdint>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "oms/control/push_task.h"
#include "oms/exploration/finger_procedures.h"
#include "oms/models/object_catalog.h"
#include "oms/models/object_yaml.h"
#include "oms/sim/scenario.h"

namespace oms::sim {
namespace {

using geometry::Pose2;
constexpr double kDeg = std::numbers::pi / 180.0;

ControlledPushRequest Request(const char* object, const Pose2& start, const Pose2& goal, TruthKind world) {
  ControlledPushRequest q;
  q.truth = *models::FindCatalogObject(object);
  q.believed = q.truth;
  q.start = start;
  q.goal = goal;
  q.world = world;
  return q;
}

struct Poke {
  double t_s, dx_m, dy_m, dyaw_deg;
};

// the bench's strong pokes, given: the object jumps by (dx, dy) and turns by dyaw at t
void AddPokes(ControlledPushRequest& q, const std::vector<Poke>& pokes) {
  for (const Poke& k : pokes) {
    Perturbation p;
    p.kind = Perturbation::Kind::kDisplace;
    p.t_s = k.t_s;
    p.d_W = Eigen::Vector2d(k.dx_m, k.dy_m);
    p.dyaw_rad = k.dyaw_deg * kDeg;
    q.perturbations.push_back(p);
  }
}

// the bench's camera calibration for seed 1 in `world` (`oms bench control` calibrates once by touch)
void UseBenchCalibration(ControlledPushRequest& q, TruthKind world) {
  exploration::FingerProcedureOptions o;
  o.world = world;
  o.seed = StreamSeed(1, 0x63616c6962ULL);
  const exploration::CameraCalibration c = exploration::CalibrateCamera(o);
  EXPECT_TRUE(c.ok) << c.status;
  control::UseCameraCalibration(q.task, c.X_hatW_W, 5e-4, 0.05 * kDeg);
}

// a trial of `oms bench control --pokes 2` (seed 1, ±20 % mismatch, the camera calibrated by touch as the bench does)
ControlledPushRequest BenchPokeTrial(const Pose2& start, const Pose2& goal, std::uint64_t seed,
                                     const std::vector<Poke>& pokes) {
  const models::BoxParams truth = *models::FindCatalogObject("ice-tea");
  ControlledPushRequest q = Request("ice-tea", start, goal, TruthKind::kExact);
  q.seed = seed;
  q.believed = PerturbParams(truth, 0.2, q.seed);
  q.believed_uncertainty = 0.2;
  AddPokes(q, pokes);
  UseBenchCalibration(q, TruthKind::kExact);
  return q;
}

TEST(PerturbParams, EveryParameterWithinTheBoundAndSeeded) {
  const models::BoxParams truth = *models::FindCatalogObject("coffee");
  const models::BoxParams a = PerturbParams(truth, 0.2, 5), b = PerturbParams(truth, 0.2, 5);
  const models::BoxParams c = PerturbParams(truth, 0.2, 6);
  EXPECT_EQ(a.mass_kg, b.mass_kg);
  EXPECT_NE(a.mass_kg, c.mass_kg);
  for (int i = 0; i < 3; ++i) EXPECT_LE(std::abs(a.dimensions_m[i] / truth.dimensions_m[i] - 1.0), 0.2 + 1e-12);
  EXPECT_LE(std::abs(a.mass_kg / truth.mass_kg - 1.0), 0.2 + 1e-12);
  EXPECT_LE(a.mu_table.mu_kinetic, a.mu_table.mu_static);
  EXPECT_LE(a.mu_finger.mu_kinetic, a.mu_finger.mu_static);
  EXPECT_LE(std::abs(a.mu_finger.mu_static / truth.mu_finger.mu_static - 1.0), 0.2 + 1e-12);
  const models::BoxParams same = PerturbParams(truth, 0.0, 5);
  EXPECT_EQ(same.dimensions_m, truth.dimensions_m);
  EXPECT_EQ(same.mu_table.mu_kinetic, truth.mu_table.mu_kinetic);
  EXPECT_THROW(PerturbParams(truth, 1.0, 1), std::invalid_argument);
  EXPECT_THROW(PerturbParams(truth, std::nan(""), 1), std::invalid_argument);
}

// Perturbing only some groups takes the same draws: each chosen parameter has the value the full perturbation gives
// it, every other one the truth's
TEST(PerturbParams, OnlyTheChosenGroupsWithTheSameDraws) {
  const models::BoxParams truth = *models::FindCatalogObject("cereal");
  const models::BoxParams all = PerturbParams(truth, 0.2, 9);
  const models::BoxParams ly = PerturbParams(truth, 0.2, 9, ParseMismatchGroups("ly"));
  EXPECT_EQ(ly.dimensions_m.y(), all.dimensions_m.y());
  EXPECT_NE(ly.dimensions_m.y(), truth.dimensions_m.y());
  EXPECT_EQ(ly.dimensions_m.x(), truth.dimensions_m.x());
  EXPECT_EQ(ly.dimensions_m.z(), truth.dimensions_m.z());
  EXPECT_EQ(ly.mass_kg, truth.mass_kg);
  const models::BoxParams fr = PerturbParams(truth, 0.2, 9, ParseMismatchGroups("mass,mu-finger"));
  EXPECT_EQ(fr.dimensions_m, truth.dimensions_m);
  EXPECT_EQ(fr.mass_kg, all.mass_kg);
  EXPECT_EQ(fr.mu_finger.mu_static, all.mu_finger.mu_static);
  EXPECT_EQ(fr.mu_finger.mu_kinetic, all.mu_finger.mu_kinetic);
  EXPECT_EQ(fr.mu_table.mu_static, truth.mu_table.mu_static);
  const models::BoxParams every = PerturbParams(truth, 0.2, 9, ParseMismatchGroups("dimensions,mass,mu-table,mu-finger"));
  EXPECT_EQ(every.dimensions_m, all.dimensions_m);
  EXPECT_EQ(every.mu_table.mu_kinetic, all.mu_table.mu_kinetic);
  EXPECT_THROW(ParseMismatchGroups("size"), std::invalid_argument);
  EXPECT_THROW(ParseMismatchGroups(""), std::invalid_argument);
  EXPECT_THROW(ParseMismatchGroups("mass,"), std::invalid_argument);
}

// Ideal sensors, the controller's own model as the world: the law alone, from the start pose of fig. 5.8(b)
// faces_touched: a face's interior counts; its corner counts as the other face only when neither face that meets
// there was touched before (square 0.1 m, CCW from (−,−): edge 0 the −y face, edge 1 the +x face)
TEST(ControlledPush, TheCornerOfThePushedFaceIsNotASecondFace) {
  const geometry::Polygon square = geometry::Polygon::Rectangle(0.1, 0.1);
  const auto at = [&](double x, double y) { return square.NearestBoundaryPoint({x, y}); };
  const std::uint32_t on_minus_y = WithTouchedFace(0u, at(0.02, -0.06), 4);
  EXPECT_EQ(on_minus_y, 1u);
  EXPECT_EQ(WithTouchedFace(on_minus_y, at(0.055, -0.055), 4), 1u);  // the −y face's corner with +x
  EXPECT_EQ(WithTouchedFace(on_minus_y, at(0.06, -0.02), 4), 3u);    // the +x face itself
  EXPECT_EQ(WithTouchedFace(0b0100u, at(0.055, -0.055), 4), 0b0100u | (1u << at(0.055, -0.055).edge));
  EXPECT_EQ(WithTouchedFace(on_minus_y, at(-0.055, -0.055), 4), 1u);  // its other corner
  EXPECT_EQ(WithTouchedFace(on_minus_y, geometry::BoundaryPoint{}, 4), 1u);  // no edge: nothing
}

TEST(ControlledPush, ReachesTheThesisGoalOnItsOwnModel) {
  ControlledPushRequest q = Request("ice-tea", Pose2(0.96, -0.28, 0.0), Pose2(0.7, -0.12, 0.0), TruthKind::kEllipsoid);
  q.sensor_noise = false;
  const ControlledPushResult r = RunControlledPush(q);
  EXPECT_FALSE(r.declined);
  EXPECT_TRUE(r.reached) << r.end_reason;
  EXPECT_LT(r.final_error_m, 0.001);
  EXPECT_LT(r.final_error_rad, 0.5 * kDeg);
  EXPECT_EQ(r.faces_touched, 1);
  EXPECT_LT(r.finger_slip_fraction, 0.05);
  EXPECT_GT(r.feasibility.candidates_tried, 1);
}

// the exact truth (its own friction integral and the simulator's default sensor noise, latency, calibration offset,
// dropped frames and outliers), believed parameters exact: the fig. 5.8(b) start is reached within the success bounds
TEST(ControlledPush, ReachesTheThesisGoalInTheExactWorldWithNoise) {
  ControlledPushRequest q = Request("ice-tea", Pose2(0.96, -0.28, 0.0), Pose2(0.7, -0.12, 0.0), TruthKind::kExact);
  q.seed = 3;
  const ControlledPushResult r = RunControlledPush(q);
  EXPECT_TRUE(r.reached) << r.end_reason << " " << r.final_error_m << " m " << r.final_error_rad / kDeg << " deg";
  EXPECT_LT(r.final_error_m, 0.005);
  EXPECT_LT(r.final_error_rad, 2.0 * kDeg);
}

// The own model alone picks a push that ends within a millimetre there but turns the cereal box 75 degrees in its
// last 6 cm at the edge of the cone; on the exact limit surface that turn lags (7 % less turn at the cone's edge)
// and the box passes the goal 15 mm and 10 degrees off. Re-running the best passing candidates on the exact surface
// of the believed object chooses one that reaches the goal (bench trial 0 of `oms bench control --object cereal
// --mismatch 0`). With the point the law steers fixed at the model's c²/r, as it was found (sessions 8–15): the law
// that learns where the box really turns about (session 16) reaches this goal with the own model's choice too (2.4 mm).
TEST(ControlledPush, ChoosesAmongPassingCandidatesOnTheExactSurfaceOfTheBelievedObject) {
  ControlledPushRequest q = Request("cereal", Pose2(0.6567743493394909, -0.19899642467107173, -45.35236752529966 * kDeg),
                                    Pose2(0.918095658554179, -0.22499789413668103, -37.91974741608639 * kDeg),
                                    TruthKind::kExact);
  q.seed = 1000003;
  q.task.adapt_point = false;
  q.plan_noise_checks = 0;  // the exact check alone, as found (session 21's noise checks run with it)
  q.plan_exact_checks = 0;
  const ControlledPushResult own = RunControlledPush(q);
  EXPECT_FALSE(own.declined);
  EXPECT_FALSE(own.reached);
  EXPECT_GT(own.final_error_m, 0.01);
  EXPECT_LT(own.feasibility.predicted_error_m, 0.002);
  q.plan_exact_checks = 3;
  const ControlledPushResult checked = RunControlledPush(q);
  EXPECT_TRUE(checked.reached) << checked.end_reason << " " << checked.final_error_m << " m "
                               << checked.final_error_rad / kDeg << " deg";
  EXPECT_LT(checked.final_error_m, 0.005);
  EXPECT_LT(checked.final_error_rad, 2.0 * kDeg);
  EXPECT_EQ(checked.feasibility.candidates_tried, own.feasibility.candidates_tried + 3);
}

// Bench trial 56 of `oms bench control --object ice-tea --world exact` (±20 % mismatch). Ranked by the final error
// alone, the planner pushes a candidate that spends a quarter of the push at the edge of the motion cone; it ends
// within a millimetre on both of the planner's models and passes the goal 8 mm and 5 degrees off on the truth. Ranked
// with the share of the push clipped to the cone, it pushes one with curvature in reserve, which reaches the goal.
// With the 4 cm final approach this was found with (sessions 1–14): the 6 cm approach of session 15 brings even the
// saturating candidate within the bounds here (3.7 mm), so the scenario would no longer tell the rankings apart.
// Likewise without the contact smoothing of session 17, with which the error-ranked candidate ends 0.63 mm off.
TEST(ControlledPush, PrefersPassingCandidatesWithCurvatureInReserve) {
  const models::BoxParams truth = *models::FindCatalogObject("ice-tea");
  ControlledPushRequest q = Request("ice-tea", Pose2(0.8288172759571466, -0.2047439889776298, 50.818326905720475 * kDeg),
                                    Pose2(0.8096596423964705, 0.07734374679380762, 36.48454822566911 * kDeg),
                                    TruthKind::kExact);
  q.seed = 1000059;
  q.believed = PerturbParams(truth, 0.2, q.seed);
  q.believed_uncertainty = 0.2;
  q.task.controller.near_distance_m = 0.04;
  q.task.contact_smoothing.time_constant_s = 0.0;
  q.plan_noise_checks = 0;  // as found: with more noise seeds the error-ranked choice is another, reached push
  q.plan_saturation_weight = 0.0;
  const ControlledPushResult by_error = RunControlledPush(q);
  EXPECT_FALSE(by_error.declined);
  EXPECT_FALSE(by_error.reached);
  EXPECT_GT(by_error.final_error_m, 0.006);
  EXPECT_GT(by_error.final_error_rad, 4.0 * kDeg);
  EXPECT_GT(by_error.cone_limited_fraction, 0.2);
  q.plan_saturation_weight = 1.0;
  const ControlledPushResult in_reserve = RunControlledPush(q);
  EXPECT_TRUE(in_reserve.reached) << in_reserve.end_reason << " " << in_reserve.final_error_m << " m "
                                  << in_reserve.final_error_rad / kDeg << " deg";
  EXPECT_LT(in_reserve.final_error_m, 0.002);
  EXPECT_LT(in_reserve.final_error_rad, 0.5 * kDeg);
  EXPECT_LT(in_reserve.cone_limited_fraction, 0.5 * by_error.cone_limited_fraction);
  // the same number of planning runs: only the ranking changed
  EXPECT_EQ(in_reserve.feasibility.candidates_tried, by_error.feasibility.candidates_tried);
  q.plan_saturation_weight = std::nan("");
  EXPECT_THROW(RunControlledPush(q), std::invalid_argument);
}

// Bench trial 175 of `oms bench control --object ice-tea --world exact` (±20 % mismatch). Uncorrected, the camera's
// default calibration error (≈ 4 mm here) is confounded during the push with the pushed face's size error, and the
// law stops with its estimate near the goal and the box 5.3 mm from it. With the camera calibrated by touch first
// (the calibration box, its size known) the box is reached. Without the contact smoothing of session 17, as found:
// with it the uncalibrated push also ends 1.3° off and the calibrated one 1.57 mm off (still reached).
TEST(ControlledPush, ACameraCalibratedByTouchRemovesThePositionBias) {
  const models::BoxParams truth = *models::FindCatalogObject("ice-tea");
  ControlledPushRequest q =
      Request("ice-tea", Pose2(0.7761049956479666, -0.25349116371597447, -114.7782279203106 * kDeg),
              Pose2(0.5655754091749503, -0.20646759954297886, -99.19465422640417 * kDeg), TruthKind::kExact);
  q.seed = 1000178;
  q.believed = PerturbParams(truth, 0.2, q.seed);
  q.believed_uncertainty = 0.2;
  q.task.contact_smoothing.time_constant_s = 0.0;
  const ControlledPushResult uncalibrated = RunControlledPush(q);
  EXPECT_FALSE(uncalibrated.declined);
  EXPECT_FALSE(uncalibrated.reached);
  EXPECT_GT(uncalibrated.final_error_m, 0.005);
  EXPECT_LT(uncalibrated.final_error_rad, 1.0 * kDeg);  // only the position is off
  exploration::FingerProcedureOptions o;
  o.world = TruthKind::kExact;
  const exploration::CameraCalibration c = exploration::CalibrateCamera(o);
  ASSERT_TRUE(c.ok) << c.status;
  control::UseCameraCalibration(q.task, c.X_hatW_W, 5e-4, 0.05 * kDeg);
  const ControlledPushResult calibrated = RunControlledPush(q);
  EXPECT_TRUE(calibrated.reached) << calibrated.end_reason << " " << calibrated.final_error_m << " m";
  EXPECT_LT(calibrated.final_error_m, 0.0015);  // under 1 mm with the 4 cm final approach, 1.09 mm with the 6 cm one
  EXPECT_LT(calibrated.final_error_rad, 0.5 * kDeg);
}

// Two strong pokes (10 mm, 10 degrees) mid-push (bench trial 10 of `oms bench control --object ice-tea --pokes 2`,
// ±20 % mismatch): re-placed on the same face with the push line and gains chosen before the push, the box passes
// the goal 18 mm and 16 degrees off; with the planner's search on that face from the estimate after each poke it is
// reached.
TEST(ControlledPush, AfterAPokeThePlannerChoosesAgainOnTheSameFace) {
  const models::BoxParams truth = *models::FindCatalogObject("ice-tea");
  ControlledPushRequest q = Request("ice-tea", Pose2(0.85973037349535075, -0.31617484690851277, 0.42030827543486837),
                                    Pose2(1.0933911970229986, -0.43465970927688907, 0.31458336778006163),
                                    TruthKind::kExact);
  q.seed = 1000013;
  q.believed = PerturbParams(truth, 0.2, q.seed);
  q.believed_uncertainty = 0.2;
  AddPokes(q, {{6.0, 0.0025281241887772634, -0.0096751531298537759, 10.0},
               {9.0, 0.006482636277214418, -0.007614159631721914, -10.0}});
  // ranked by the final error alone, as when this case was found: the test is about the re-choice after a poke, and
  // the saturation ranking (plan_saturation_weight) changes the first choice on this trial
  q.plan_saturation_weight = 0.0;
  q.replan_after_disturbance = false;
  const ControlledPushResult fixed = RunControlledPush(q);
  EXPECT_FALSE(fixed.reached);
  EXPECT_GT(fixed.final_error_m, 0.01);
  EXPECT_EQ(fixed.face_choices, 0);
  q.replan_after_disturbance = true;
  const ControlledPushResult again = RunControlledPush(q);
  EXPECT_TRUE(again.reached) << again.end_reason << " " << again.final_error_m << " m "
                             << again.final_error_rad / kDeg << " deg";
  EXPECT_EQ(again.faces_touched, 1);
  EXPECT_EQ(again.face_choices, 2);
  EXPECT_FALSE(again.disturbed_beyond_reach);
  EXPECT_EQ(fixed.replan_predicted_error_m, 0.0);  // no re-choice: nothing predicted, nothing flagged
  EXPECT_FALSE(fixed.disturbed_beyond_reach);
}

// Bench trial 48 of `oms bench control --object ice-tea --pokes 2` (±20 % mismatch, the camera calibrated by touch
// as the bench does). Of the planner's passing pushes the one ranked first without the excursion first turns the box
// 2.2° farther from its goal yaw than it starts (its own model; 2.3° on the truth) and then back; after the two pokes
// it passes the goal 10.8 mm and 5.2° off. Ranked with the excursion (plan_excursion_weight), the planner pushes one
// whose yaw error never grows, and it is reached after both pokes.
TEST(ControlledPush, PrefersPassingCandidatesThatKeepTheBoxNearItsGoalYaw) {
  ControlledPushRequest q =
      BenchPokeTrial(Pose2(0.63240597980720703, -0.35303599621891107, 0.50487695437026825),
                     Pose2(0.41163452557162666, -0.3788649774331343, -0.11608372434055159), 1000051,
                     {{6.0, 0.0052461271531674108, 0.008513410003799864, 10.0},
                      {9.0, -0.00027920721923623551, -0.0099961014064847489, 10.0}});
  q.plan_noise_checks = 0;  // as found: with more noise seeds the first choice is another push (6.9 mm off)
  q.plan_excursion_weight = 0.0;
  const ControlledPushResult swinging = RunControlledPush(q);
  q.plan_excursion_weight = 1.0;
  const ControlledPushResult kept = RunControlledPush(q);
  EXPECT_FALSE(swinging.declined);
  EXPECT_FALSE(swinging.reached);
  EXPECT_GT(swinging.final_error_m, 0.008);  // 10.8 mm, 5.2°
  EXPECT_GT(swinging.final_error_rad, 4.0 * kDeg);
  EXPECT_GT(swinging.feasibility.predicted_yaw_excursion_rad, 1.5 * kDeg);  // 2.2° on the own model
  EXPECT_GT(swinging.yaw_excursion_rad, 1.5 * kDeg);  // 2.3° on the truth
  EXPECT_TRUE(kept.reached) << kept.end_reason << " " << kept.final_error_m << " m " << kept.final_error_rad / kDeg
                            << " deg";
  EXPECT_LT(kept.final_error_m, 0.0045);  // 3.8 mm, 1.0°
  EXPECT_LT(kept.feasibility.predicted_yaw_excursion_rad, 0.1 * kDeg);  // never farther from the goal yaw: 0
  EXPECT_LT(kept.yaw_excursion_rad, 0.1 * kDeg);
  EXPECT_FALSE(kept.disturbed_beyond_reach);  // both re-choices found a push that reaches on the own model
  // the same number of planning runs: only the ranking changed
  EXPECT_EQ(kept.feasibility.candidates_tried, swinging.feasibility.candidates_tried);
  q.plan_excursion_weight = -1.0;
  EXPECT_THROW(RunControlledPush(q), std::invalid_argument);
}

// Bench trial 8 of `oms bench control --object ice-tea --pokes 2`: the second poke leaves the box 24 mm from its goal
// with 24° to turn. Re-choosing on the pushed face from the estimate, the planner finds no push its own model brings
// within the bounds, and says so (disturbed_beyond_reach); the push it goes on with swung the box round and passed
// the goal 41 mm off (14 mm since session 21: a re-plan the face cannot roll is dropped). The trial of the test before, reached after both pokes, is not flagged.
TEST(ControlledPush, SaysWhenADisturbanceLeftTheGoalOutOfReach) {
  const ControlledPushRequest q =
      BenchPokeTrial(Pose2(0.6768068195518091, -0.26039277380300779, 2.1237533178939492),
                     Pose2(0.83658454837038754, -0.13466828632205821, 1.5871979010005637), 1000011,
                     {{6.0, 0.0099133933691539344, 0.0013132524161085018, -10.0},
                      {9.0, -0.0067222927353421938, -0.007403430311711293, 10.0}});
  const ControlledPushResult r = RunControlledPush(q);
  EXPECT_FALSE(r.declined);
  EXPECT_FALSE(r.reached);
  EXPECT_GT(r.final_error_m, 0.01);  // 14 mm: no longer swung round by a plan the face cannot roll (session 21)
  EXPECT_EQ(r.face_choices, 2);
  EXPECT_TRUE(r.disturbed_beyond_reach);
  // the own model's best after the second poke: just outside the bounds (5.1 mm, 2.3°), and the truth far worse
  EXPECT_TRUE(r.replan_predicted_error_m > q.success_position_m || r.replan_predicted_error_rad > q.success_yaw_rad);
  EXPECT_LT(r.replan_predicted_error_m, r.final_error_m);
}

// Bench trial 241 of `oms bench control --object ice-tea --pokes 2`: the chosen push swings the box 67° from its goal
// yaw, the second poke comes mid-swing 48 mm from the goal, and the push chosen again drove the box through the goal
// and on: the box fell off its planned path and the plan made afresh from there was one the face could not roll
// through. While the plan still to go counted however far the box had left it, the task stopped ("leaving") only
// 289 mm from the goal; counted only while the box is near its plan (session 19), at 189 mm. Since such a plan is
// dropped (the auxiliary direction steers on, session 21) the box is no longer driven off: it ends 8 mm off.
TEST(ControlledPush, ABoxOffItsPathIsNotDrivenOnByAPlanTheFaceCannotRoll) {
  ControlledPushRequest q =
      BenchPokeTrial(Pose2(0.75354635674699144, -0.25807401379374661, -2.9878533321980996),
                     Pose2(0.67210025740366564, -0.47578184962196357, -2.8482605111558952), 1000244,
                     {{6.0, 0.00097324198304435047, -0.0099525273193515982, -10.0},
                      {9.0, 0.0067075641194398929, 0.007416777169606926, -10.0}});
  q.plan_noise_checks = 0;  // session 19's choice (with more noise seeds another push is chosen, 10 mm off)
  int unfit_steps = 0;
  q.observer = [&](const World&, const Readings&, const control::PushTask& task) {
    const control::PushPlan& plan = task.plan();
    if (task.phase() == control::TaskPhase::kPush && task.replans() > 0 && plan.valid &&
        (!plan.fits_face || plan.capacity_share > 0.9)) {
      ++unfit_steps;
    }
  };
  const ControlledPushResult r = RunControlledPush(q);
  EXPECT_EQ(unfit_steps, 0);
  EXPECT_NE(r.end_reason, "leaving");
  EXPECT_LT(r.final_error_m, 0.015);
}

// Bench trial 176 of `oms bench control --object cereal --world ellipsoid --mismatch 0`: the box fell 14 mm off its
// planned path, and the plan made afresh from there was a loop of a whole turn (6.2 rad) that rolled the finger off
// the face and asked for more than the cone (capacity share 10⁹); tracked, it drove the box 245 mm past its goal. A
// fresh plan like that is now dropped and the auxiliary direction steers on: whatever plan the task tracks after a
// re-plan fits the face and the cone.
TEST(ControlledPush, AFreshPlanAfterTheBoxLeftItsPathFitsTheFaceOrIsDropped) {
  ControlledPushRequest q = Request("cereal", Pose2(0.760060, -0.262079, -39.746244 * kDeg),
                                    Pose2(0.595446, 0.032921, -36.364262 * kDeg), TruthKind::kEllipsoid);
  q.seed = 1000179;
  UseBenchCalibration(q, TruthKind::kEllipsoid);
  int replanned_steps = 0, unfit_steps = 0;
  q.observer = [&](const World&, const Readings&, const control::PushTask& task) {
    if (task.phase() != control::TaskPhase::kPush || task.replans() == 0) return;
    ++replanned_steps;
    const control::PushPlan& plan = task.plan();
    if (plan.valid && (!plan.fits_face || plan.capacity_share > 0.9)) ++unfit_steps;
  };
  const ControlledPushResult r = RunControlledPush(q);
  EXPECT_GT(replanned_steps, 0);  // the box did leave its path
  EXPECT_EQ(unfit_steps, 0);
  EXPECT_NE(r.end_reason, "leaving");
  EXPECT_LT(r.final_error_m, 0.05);
}

// Bar bench trial 127 (`oms bench control --object examples/objects/bar.yaml --world ellipsoid --mismatch 0`): judged
// on one noisy run, the planner pushes its own choice of contact along a planned path, and it ends 8.6 mm / 3.4° off;
// judged also on two more noise seeds, that push does worse there than another (face 3, its push line leaning), which
// is pushed and reached.
TEST(ControlledPush, MoreNoiseSeedsChooseThePushThatSurvivesTheNoise) {
  ControlledPushRequest q;
  q.truth = models::LoadObjectYaml(std::string(OMS_SOURCE_DIR) + "/examples/objects/bar.yaml");
  q.believed = q.truth;
  q.start = Pose2(0.824823, -0.184035, 141.945795 * kDeg);
  q.goal = Pose2(0.938859, 0.045729, 106.192867 * kDeg);
  q.world = TruthKind::kEllipsoid;
  q.seed = 1000130;
  UseBenchCalibration(q, TruthKind::kEllipsoid);
  ControlledPushRequest one = q;
  one.plan_noise_checks = 0;
  const ControlledPushResult lucky = RunControlledPush(one);
  EXPECT_EQ(lucky.feasibility.task.controller.guidance, control::Guidance::kPlannedPath);
  EXPECT_FALSE(lucky.reached);
  EXPECT_GT(lucky.final_error_m, 0.005);
  ASSERT_EQ(q.plan_noise_checks, 2);  // the default
  const ControlledPushResult robust = RunControlledPush(q);
  EXPECT_GT(robust.feasibility.candidates_tried, lucky.feasibility.candidates_tried);
  EXPECT_EQ(robust.feasibility.task.face_edge, 3);
  EXPECT_TRUE(robust.reached);
  EXPECT_LT(robust.final_error_m, 0.002);
  EXPECT_LT(robust.final_error_rad, 0.5 * kDeg);
}

// the observer watches the real push only: never the planner's own-model runs (their world is the ellipsoid, their
// clock starts again at 0), and it sees every step of the real one, in order
TEST(ControlledPush, TheObserverSeesOnlyTheRealPush) {
  ControlledPushRequest q = Request("ice-tea", Pose2(0.96, -0.28, 0.0), Pose2(0.7, -0.12, 0.0), TruthKind::kExact);
  int calls = 0, foreign = 0, backwards = 0;
  double t_last = -1.0;
  q.observer = [&](const World& world, const Readings&, const control::PushTask&) {
    ++calls;
    if (world.truth_name() != "exact") ++foreign;
    if (world.time() <= t_last) ++backwards;
    t_last = world.time();
  };
  const ControlledPushResult r = RunControlledPush(q);
  EXPECT_GT(r.feasibility.candidates_tried, 1);  // the planner did run its own pushes
  EXPECT_EQ(foreign, 0);
  EXPECT_EQ(backwards, 0);
  // one call per step of the push; the 200 settling steps after it are not observed
  EXPECT_NEAR(calls, std::lround(r.duration_s / 1e-3) - 200, 1);
}

// pushed through the arm, the log carries its drawing: joint origins from the base to the fingertip, the last one
// on the world's finger (the arm's table top is at z = 0.85 m, the log's at 0)
TEST(ControlledPush, TheArmIsLoggedAsItsJointOrigins) {
  ControlledPushRequest q = Request("ice-tea", Pose2(0.96, -0.28, 0.0), Pose2(0.7, -0.12, 0.0), TruthKind::kEllipsoid);
  q.arm = true;
  q.check_feasibility = false;
  q.task.time_limit_s = 4.0;
  std::stringstream buffer;
  JsonlLog log(buffer);
  RunControlledPush(q, &log);
  std::string line;
  int arms = 0;
  double worst_m = 0.0;
  Eigen::Vector3d finger = Eigen::Vector3d::Constant(std::nan(""));
  while (std::getline(buffer, line)) {
    const auto r = nlohmann::json::parse(line);
    if (r.value("stream", "") == "truth") {
      finger = Eigen::Vector3d(r["finger_x_m"].get<double>(), r["finger_y_m"].get<double>(), r["finger_z_m"].get<double>());
    } else if (r.value("stream", "") == "arm") {
      ++arms;
      ASSERT_GE(r["points_m"].size(), 8u);
      const auto& tip = r["points_m"].back();
      const Eigen::Vector3d p(tip[0].get<double>(), tip[1].get<double>(), tip[2].get<double>());
      worst_m = std::max(worst_m, (p - finger).norm());
      EXPECT_GT(r["points_m"][0][2].get<double>(), -0.9);  // the base, below the table top
    }
  }
  EXPECT_GT(arms, 30);         // 15 per second over the push
  // the drawn tip is where the finger is, to the world finger's own velocity lag behind the arm (2.4 mm measured)
  EXPECT_LT(worst_m, 0.005);
}

// a pure rotation in place: with ideal sensors a tight planned loop does it (the own model and the world agree);
// with the default sensors the planner's noisy run fails it, so it is declined, with a reason, and forced, it
// really fails
TEST(ControlledPush, DeclinesAPureRotationHonestly) {
  ControlledPushRequest q = Request("ice-tea", Pose2(0.8, -0.2, 0.0), Pose2(0.8, -0.2, 30.0 * kDeg), TruthKind::kEllipsoid);
  q.sensor_noise = false;
  // with ideal sensors a tight planned loop may do it: then it must be reached; declined, forced, it must fail
  const ControlledPushResult ideal = RunControlledPush(q);
  if (!ideal.declined) {
    EXPECT_TRUE(ideal.reached) << ideal.final_error_m << " m " << ideal.final_error_rad / kDeg << " deg";
  } else {
    ControlledPushRequest forced_ideal = q;
    forced_ideal.run_declined = true;
    EXPECT_FALSE(RunControlledPush(forced_ideal).reached) << ideal.feasibility.reason;
  }
  q.sensor_noise = true;
  const ControlledPushResult declined = RunControlledPush(q);
  ASSERT_TRUE(declined.declined);
  EXPECT_FALSE(declined.reached);
  EXPECT_EQ(declined.end_reason, "declined");
  EXPECT_NE(declined.feasibility.reason.find("own model"), std::string::npos) << declined.feasibility.reason;
  q.run_declined = true;
  const ControlledPushResult forced = RunControlledPush(q);
  EXPECT_TRUE(forced.declined);
  EXPECT_FALSE(forced.reached);
  EXPECT_GT(std::max(forced.final_error_m / 0.005, forced.final_error_rad / (2.0 * kDeg)), 1.0);
}

// a goal too close for the turn it needs: declined, and the start that would do is reported farther away
TEST(ControlledPush, SaysHowMuchFartherTheObjectWouldNeedToStart) {
  ControlledPushRequest q =
      Request("cereal", Pose2(0.8, -0.2, 0.0), Pose2(0.86, -0.2, 40.0 * kDeg), TruthKind::kEllipsoid);
  q.sensor_noise = false;
  const ControlledPushResult r = RunControlledPush(q);
  ASSERT_TRUE(r.declined);
  EXPECT_GT(r.feasibility.extra_distance_m, 0.0) << r.feasibility.reason;
  EXPECT_NE(r.feasibility.reason.find("farther"), std::string::npos);
  // and starting that much farther back, the planner accepts it
  ControlledPushRequest farther = q;
  const Eigen::Vector2d away = (q.start.translation() - q.goal.translation()).normalized();
  farther.start = q.start.Translated(away * r.feasibility.extra_distance_m);
  EXPECT_TRUE(CheckFeasibility(farther).feasible);
}

// the shipped controlled scenario: exact truth, default sensors, a poke mid-push, the finger starting behind the box
TEST(ControlledPush, TheControlledExampleScenarioReachesItsGoal) {
  const Scenario s = LoadScenario(std::string(OMS_SOURCE_DIR) + "/examples/scenarios/push_controlled.yaml");
  ASSERT_TRUE(s.controlled);
  const ControlledPushResult r = RunControlledScenario(s);
  EXPECT_FALSE(r.declined);
  EXPECT_TRUE(r.reached) << r.end_reason << " " << r.final_error_m << " m " << r.final_error_rad / kDeg << " deg";
  EXPECT_LT(r.final_error_m, 0.005);
  EXPECT_EQ(r.faces_touched, 1);
  Scenario scripted = s;
  scripted.controlled = false;
  scripted.goal.reset();
  EXPECT_THROW(RunControlledScenario(scripted), std::invalid_argument);
}

TEST(ControlledPush, SameSeedSameLog) {
  ControlledPushRequest q = Request("coffee", Pose2(0.9, -0.25, 0.1), Pose2(0.7, -0.12, 0.0), TruthKind::kEllipsoid);
  std::ostringstream a, b;
  JsonlLog log_a(a), log_b(b);
  const ControlledPushResult ra = RunControlledPush(q, &log_a);
  const ControlledPushResult rb = RunControlledPush(q, &log_b);
  EXPECT_EQ(a.str(), b.str());
  EXPECT_GT(a.str().size(), 1000u);
  EXPECT_EQ(ra.final_pose.x(), rb.final_pose.x());
}

}  // namespace
}  // namespace oms::sim
