#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "oms/exploration/estimate.h"
#include "oms/geometry/pose2.h"
#include "oms/models/box_params.h"
#include "oms/sim/scenario.h"
#include "oms/sim/world.h"

namespace oms::exploration {

/// Options of the finger exploration procedures (seed sec. 4.4; derivations in docs/exploration_finger.md). Every
/// field has a default chosen for the catalog objects, the simulator's default sensors and a 1 kHz world.
struct FingerProcedureOptions {
  sim::TruthKind world = sim::TruthKind::kExact;  ///< which truth the simulated worlds use
  int repetitions = 10;                           ///< fresh worlds per estimate (seed: StreamSeed(seed, index))
  std::uint64_t seed = 1;
  double finger_height_m = 0.02;       ///< fingertip centre above the table while pushing [m]
  double standoff_m = 0.008;           ///< gap left between fingertip and face before an approach [m]
  double contact_force_N = 0.15;       ///< tared |f| above which the finger counts as touching [N]
  double move_speed_mps = 0.03;        ///< free-space moves of the finger [m/s]
  // friction (press and slide)
  double push_speed_mps = 0.01;        ///< fingertip speed during the angled push [m/s]
  double ratio_rate_per_s = 0.05;      ///< the push angle γ is steered so that f_t/f_n grows at this rate [1/s]
  double angle_rate_radps = 0.3;       ///< largest |dγ/dt| [rad/s]
  double max_angle_rad = 1.4;          ///< γ stops growing here [rad]
  double max_push_time_s = 40.0;       ///< an angled push ends after this long in contact [s]
  // centre of pressure (pokes)
  double poke_span_share = 0.15;       ///< the two bracketing pokes at ±poke_span_share × face width (≥ 15 mm
                                       ///< where the face allows) from the centre
  int fine_pokes = 5;                  ///< pokes per face around the bracketing pair's zero, after those two
  double fine_half_span_m = 0.004;     ///< the fine pokes spread over ±this around that zero [m]
  double poke_speed_mps = 0.008;       ///< fingertip speed during a poke [m/s]
  double rest_window_s = 1.0;          ///< camera frames averaged at rest before and after a poke [s]
  // camera calibration (touches of a box of known size)
  double touch_speed_mps = 0.003;      ///< approach speed of a calibration touch: the box moves ≈ this × the
                                       ///< detection delay once touched [m/s]
  double calibration_rest_window_s = 2.0;  ///< camera frames and fingertip readings averaged per touch [s]
  double calibration_touch_span_share = 0.35;  ///< touches at the face centre and ±this × the face width from it

  /// @throws std::invalid_argument naming the first bad field and its value.
  void Validate() const;
};

/// Finger–object friction coefficients measured by angled pushes (method "press-slide").
struct FingerFrictionEstimates {
  Estimate mu_static;   ///< parameter "mu_finger_static"
  Estimate mu_kinetic;  ///< parameter "mu_finger_kinetic"
};

/// Offset of the centre of pressure from the geometric centre, in the geometric frame G (method "poke").
struct CopOffsetEstimates {
  Estimate x;  ///< parameter "cop_offset_x_m" [m]
  Estimate y;  ///< parameter "cop_offset_y_m" [m]
};

/// One repetition of the friction procedure: μ measured on the +t and the −t slip side of face −x.
struct FingerFrictionTrial {
  bool ok = false;
  std::string status;              ///< why the trial failed (empty when ok)
  double mu_static = 0.0;          ///< mean of the two sides
  double mu_kinetic = 0.0;
  double mu_static_side[2] = {0.0, 0.0};   ///< slip along +t, −t
  double mu_kinetic_side[2] = {0.0, 0.0};
};

/// One repetition of the centre-of-pressure procedure.
struct CopOffsetTrial {
  bool ok = false;
  std::string status;
  Eigen::Vector2d p_GP = Eigen::Vector2d::Zero();  ///< centre of pressure in G [m]
  int pokes = 0;                                   ///< pokes made on both faces
  Eigen::Vector2d camera_offset_W = Eigen::Vector2d::Zero();  ///< camera-to-finger translation found by touch [m]
};

/// The camera's extrinsic calibration error measured by touch (method "touch"; docs/exploration_finger.md, "Camera
/// calibration"). A frame reads X_ŴW · X_WO (sim::CameraParams::calibration_offset); correcting every frame by the
/// inverse of the estimate leaves the residual X̂_ŴW⁻¹ · X_ŴW.
struct CameraCalibration {
  bool ok = false;
  std::string status;                 ///< why the procedure failed (empty when ok)
  geometry::Pose2 X_hatW_W;           ///< the estimate of X_ŴW (translation [m, W], rotation [rad] about W's origin)
  geometry::Pose2 X_WO_box;           ///< where the box was, as the corrected camera sees it [m, rad]
  int touches = 0;                    ///< touches fitted
  double rms_residual_m = 0.0;        ///< RMS of the touches' gaps after the fit [m]
  double duration_s = 0.0;            ///< simulated time the procedure took [s]
};

/// The world a camera calibration runs in: `box` (a calibration box of known size: the procedure believes its
/// dimensions exactly; com_offset ignored) at rest at X_WO, the finger 2 cm in front of its −x face at
/// options.finger_height_m, the simulator's default sensors (their calibration error included) and the given seed.
/// @throws std::invalid_argument if box or options are invalid.
sim::Scenario MakeCameraCalibrationScenario(const models::BoxParams& box, const geometry::Pose2& X_WO,
                                            const FingerProcedureOptions& options, std::uint64_t seed);

/// Runs the camera calibration in `world` from its readings only: three gentle touches (approach at
/// touch_speed_mps until the force sensor says contact, then hold) on face −x of the box, at its centre and
/// ±calibration_touch_span_share × its width, then around the corner three on face −y. At each touch the fingertip
/// centre (proprioception, true W) lies one finger radius outside the real face, and the camera's rest pose
/// (averaged over calibration_rest_window_s) says where it believes that face is. The three unknowns of X_ŴW
/// (t_x, t_y, φ) are the least-squares fit of the six gaps (Gauss–Newton). Only the box's dimensions are believed;
/// the world's truth is not read.
CameraCalibration RunCameraCalibration(sim::World& world, const models::BoxParams& box,
                                       const FingerProcedureOptions& options);

/// The robot's calibration box: 0.10 × 0.10 × 0.10 m, 0.5 kg, the ice tea box's frictions; its size is known
/// exactly (it is what the camera calibration believes), unlike the objects it pushes.
models::BoxParams CameraCalibrationBox();

/// Where the simulator's camera is calibrated by default: the centre of the control benchmark's workspace, (0.75,
/// −0.25) m in W, yaw 0 [m, rad].
inline const geometry::Pose2 kCameraCalibrationPose_W{0.75, -0.25, 0.0};

/// The camera calibration as the command line runs it: CameraCalibrationBox() at X_WO in a world of options.world
/// with the simulator's default sensors, seeded with options.seed. @throws std::invalid_argument for invalid options.
CameraCalibration CalibrateCamera(const FingerProcedureOptions& options,
                                  const geometry::Pose2& X_WO = kCameraCalibrationPose_W);

/// The world an exploration runs in: `truth` placed at rest at (0.6, 0, 0) m in W, the finger 2 cm in front of its
/// −x face at options.finger_height_m, the simulator's default (noisy, biased, late) sensors and the given seed.
/// The camera tracks the geometric centre G; with the `exact` truth the drawn centre-of-mass offset
/// truth.com_offset_m is hidden in the pressure under the base (ExactTruthParams::com_offset_m). The `ellipsoid` and
/// `mujoco` truths put O at the centre of mass, so the camera would see the offset: there it is dropped.
/// @throws std::invalid_argument if truth or options are invalid.
sim::Scenario MakeFingerExplorationScenario(const models::BoxParams& truth, const FingerProcedureOptions& options,
                                            std::uint64_t seed);

/// Runs the friction procedure in `world` from its readings only (the finger driven by World::Step): tare the force
/// sensor, then twice (slip side +t, then −t) approach the −x face of the believed box at its centre and push at
/// push_speed_mps in a direction turned from the face normal by an angle steered so that r = f_t / f_n (face frame
/// from the camera's yaw) grows at ratio_rate_per_s. While the finger sticks r rises; at μ_s it breaks loose and r
/// falls to μ_k while the finger slides along the face. The break (largest drop of r), the sticking trend there (μ_s)
/// and Σf_t/Σf_n after it (μ_k) come from the recorded readings. The two sides cancel the camera's yaw bias to first
/// order; the force sensor's gain error cancels in the ratio. Failures are reported in the trial's status.
FingerFrictionTrial RunFingerFrictionTrial(sim::World& world, const models::BoxParams& believed,
                                           const FingerProcedureOptions& options);

/// Runs the centre-of-pressure procedure in `world` from its readings only: short pokes along the inward normal of
/// face −x at points along y, then of face −y at points along x; each poke's yaw change Δθ (camera at rest before
/// and after) changes sign where the line of push passes through the centre of pressure. Two bracketing pokes far
/// out, their interpolated zero, then fine pokes around it and the zero of the least-squares line through them. The camera's translation
/// error is measured by touch (at rest the fingertip centre is r from the face) and removed.
CopOffsetTrial RunCopOffsetTrial(sim::World& world, const models::BoxParams& believed,
                                 const FingerProcedureOptions& options);

/// The friction procedure, options.repetitions times in fresh worlds of `truth` (the truth only builds the worlds).
/// @throws std::invalid_argument for invalid params or options.
FingerFrictionEstimates MeasureFingerFriction(const models::BoxParams& believed, const models::BoxParams& truth,
                                              const FingerProcedureOptions& options);

/// The centre-of-pressure procedure, options.repetitions times in fresh worlds of `truth`. Only the `exact` truth
/// can hide an offset from the camera; with the others both estimates are Unmeasurable.
/// @throws std::invalid_argument for invalid params or options.
CopOffsetEstimates MeasureCopOffset(const models::BoxParams& believed, const models::BoxParams& truth,
                                    const FingerProcedureOptions& options);

}  // namespace oms::exploration
