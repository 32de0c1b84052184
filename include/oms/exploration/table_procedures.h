#pragma once

#include <cstdint>
#include <limits>

#include "oms/exploration/estimate.h"
#include "oms/geometry/pose2.h"
#include "oms/models/box_params.h"
#include "oms/sim/mujoco_truth.h"
#include "oms/sim/scenario.h"

namespace oms::exploration {

/// Settings of the table exploration procedures (seed sec. 4.4.2–4.4.4). Every repetition runs in a fresh simulated
/// world whose sensors are at the simulator's defaults (noise, bias, +2 % force gain error, latency) and whose seed is
/// sim::StreamSeed(seed, repetition index). Derivations and measured figures: docs/exploration_table.md.
struct TableProcedureOptions {
  sim::TruthKind world = sim::TruthKind::kMujoco;  ///< physics of the simulated world
  int repetitions = 10;                            ///< fresh worlds per estimate, ≥ 1
  std::uint64_t seed = 1;                          ///< base seed of the repetitions' worlds
  /// Where the box stands, as perception reports it: pose of its geometric frame G in W (docs/notation.md).
  geometry::Pose2 X_WG = geometry::Pose2(0.6, 0.0, 0.0);

  // --- weight by tilting ---
  double tilt_angle_rad = 2.0 * 0.017453292519943295;  ///< tilt to reach and hold [rad] (thesis: ≈ 5°)
  /// The tilt is capped at this share of the believed toppling angle atan((l/2)/z_Cm), so the box never falls.
  double max_tilt_share_of_topple = 0.4;
  double tilt_speed_mps = 0.005;                   ///< finger speed from the approach to the tilt [m/s]
  double hold_time_s = 2.5;                        ///< force averaging time while the tilt is held [s]
  /// Where the box pivots when it tilts: this share of its length inside the base outline. 0 for a real box (it
  /// tips about its base edge). The `mujoco` truth stands on an n×n grid of spheres at the centres of equal cells,
  /// so it tips about the outer row, 1/(2n) of the length inside (1/14 with the default n = 7):
  /// docs/exploration_table.md.
  double support_inset_share = 0.0;

  // --- object–table friction ---
  double slide_speed_mps = 0.003;                  ///< constant finger speed of the sliding push [m/s]
  double breakaway_window_s = 0.4;                 ///< after contact: the static peak is searched here [s]
  double slide_settle_s = 0.6;                     ///< then the friction is left to stabilize [s]
  double slide_average_s = 1.5;                    ///< then the kinetic force is averaged [s]
  /// Height of the sliding push above the table [m]; NaN: the lowest height the push-height planner admits
  /// (h_finger/2 · 1.2, eq. 5.5).
  double slide_height_m = std::numeric_limits<double>::quiet_NaN();

  // --- shared ---
  double approach_gap_m = 0.004;                   ///< the creep towards a face starts this far from it [m]
  double contact_threshold_N = 0.08;               ///< tared force along the push that means contact [N]
  double tare_time_s = 1.5;                        ///< force-sensor tare (finger still, out of contact) [s]
  double settle_time_s = 0.3;                      ///< wait after stopping before averaging [s]
  double transit_speed_mps = 0.1;                  ///< free-space finger moves [m/s]
  sim::MujocoOptions mujoco;                       ///< options of the `mujoco` world

  /// @throws std::invalid_argument naming the first bad field and its value.
  void Validate() const;
};

/// Result of the weight-by-tilting procedure: the mass and, as a by-product of tilting both ways, the centre of
/// mass offset along the box's x axis.
struct TiltEstimates {
  Estimate mass;           ///< "mass_kg", method "tilt"
  Estimate com_offset_x;   ///< "com_offset_x_m": centre of mass relative to the geometric centre, along x_G [m]
};

/// Weight by tilting (seed sec. 4.4.2, eq. 4.26 with the tilt angle, sec. 4.4.4). Per repetition the finger pushes
/// face −x of the box horizontally, high, until the box has tilted by tilt_angle_rad about its far base edge, holds,
/// averages the tared 3-D force; then the same from face +x. With the tipping moment about the pivot edge
/// M_s = z_C f_ξ − (ξ_C − ξ_P) f_z of each side s = ±1 (ξ along the push) and the tilt φ_s read from the finger's
/// advance after contact (the finger stays on the face):
///   m = (M₊/cos φ₊ + M₋/cos φ₋) / (g (l_x − 2e − z_Cm (tan φ₊ + tan φ₋))),
///   c_x = l_x/2 − e − z_Cm tan φ₊ − M₊/(m g cos φ₊),
/// with e = support_inset_share · l_x and z_Cm the believed centre-of-mass height (SI units: kg, m, N·m, rad). This
/// removes the unknown horizontal centre-of-mass offset c_x (one side alone gives m g (l_x/2 − e ∓ c_x)).
/// Unmeasurable (with the reason) when the believed box would slide before it tilts (push-height planner, topple
/// mode) or when the camera shows that it slid in more than half of the repetitions; repetitions that slid are
/// dropped and counted in `method`. `truth` only builds the simulated world; the procedure never reads it.
/// @throws std::invalid_argument for invalid params or options.
TiltEstimates MeasureMassAndComByTilting(const models::BoxParams& believed, const models::BoxParams& truth,
                                         const TableProcedureOptions& options);

/// The mass part of MeasureMassAndComByTilting [kg].
Estimate MeasureMassByTilting(const models::BoxParams& believed, const models::BoxParams& truth,
                              const TableProcedureOptions& options);

/// The calibration reference of the weighing: a certified 1.000 kg steel block, 0.08 × 0.08 × 0.20 m, its centre of
/// mass at its geometric centre, on rubber feet (μ_table 0.6 static, 0.5 kinetic) so it tilts before it slides.
/// Its parameters are known, not believed: that is what makes it a reference.
models::BoxParams ForceCalibrationReference();

/// The force sensor's gain by weighing the reference (a lab's calibration with a known weight; seed sec. 4.4.2 uses
/// the same sensor and cannot tell a gain error from a heavier object). The reference is weighed by tilting
/// (MeasureMassAndComByTilting, its repetitions in worlds of their own seed stream) and each repetition gives
/// gain = m_measured / m_reference (dimensionless; 1 + ForceSensorParams::scale_error in the simulator, plus the
/// procedure's own error, which the same procedure on the object then largely cancels). Estimate "force_gain",
/// method "tilt reference"; Unmeasurable when the reference could not be weighed.
/// @throws std::invalid_argument for invalid options.
Estimate CalibrateForceGain(const TableProcedureOptions& options);

/// A mass weighed with a sensor of gain `gain` (value and std), corrected: m / gain, its std combining both
/// (the mass's per-repetition spread and the uncertainty of the gain's mean, first order). Unmeasurable stays so; an unmeasurable gain leaves the mass as it is.
Estimate CorrectForGain(const Estimate& mass, const Estimate& gain);

/// Object–table friction coefficients from one sliding push.
struct TableFrictionEstimates {
  Estimate mu_static;   ///< "mu_table_static": break-away peak
  Estimate mu_kinetic;  ///< "mu_table_kinetic": steady sliding
};

/// Object–table friction (seed sec. 4.4.3–4.4.4, eq. 4.27). Per repetition the finger pushes face −y of the box low,
/// along +y_G, on the line x_G = believed.com_offset_m.x (the centre of pressure: pass the offset measured by
/// MeasureMassAndComByTilting so the box does not turn), at constant speed. The peak of the tared force along the
/// push within breakaway_window_s of contact gives μ_s = F_peak/(m g − f_z), the mean over slide_average_s after
/// slide_settle_s gives μ_k = F̄/(m g − f̄_z), f_z the finger's vertical force on the box. The camera must show the
/// box moving along the push, else the repetition fails.
/// @param mass_kg  the mass measured by tilting (its force-sensor gain error cancels in μ); NaN: believed.mass_kg.
///                 The choice is named in Estimate::method.
/// In the `mujoco` world with MujocoFriction::kKinetic (default) the table has one coefficient, μ_k: the break-away
/// peak then measures μ_k too and μ_s cannot be distinguished there.
/// @throws std::invalid_argument for invalid params or options, or a mass that is not NaN and not > 0.
TableFrictionEstimates MeasureTableFriction(const models::BoxParams& believed, const models::BoxParams& truth,
                                            double mass_kg, const TableProcedureOptions& options);

}  // namespace oms::exploration
