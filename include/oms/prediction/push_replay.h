#pragma once

#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "oms/geometry/polygon.h"
#include "oms/geometry/pose2.h"
#include "oms/mechanics/planar_sliding.h"
#include "oms/mechanics/pressure_distribution.h"
#include "oms/prediction/mit_push_file.h"

namespace oms::prediction {

/// A recorded push in oms terms: the path of the pusher's centre P and the measured poses of the object frame O,
/// both in the table frame W, each stream on its own clock (the streams need not be sample-aligned).
struct PushRecording {
  std::vector<double> t_pusher_s;       ///< sample times of p_WP, strictly increasing [s]
  std::vector<Eigen::Vector2d> p_WP;    ///< pusher (rod) centre in W [m]
  std::vector<double> t_object_s;       ///< sample times of X_WO, strictly increasing [s]
  std::vector<geometry::Pose2> X_WO;    ///< measured object poses in W [m, rad]
  int dropped_samples = 0;              ///< rows of the source left out as unusable (see CleanStream)
};

/// The recording held by one MIT push file (tip_pose → p_WP, object_pose → X_WO; ft_wrench is ignored: a kinematic
/// replay must not depend on forces, which are frozen or offset in some files).
/// Both pose streams pass CleanStream (non-finite and out-of-order rows dropped, at most 5 % of either).
/// @throws std::invalid_argument as CleanStream, naming the dataset.
PushRecording RecordingFromMitFile(const MitPushFile& file);

/// Which limit surface turns the pusher's force into the object's twist.
enum class LimitSurfaceKind {
  kExact,      ///< integrated point by point over a uniform pressure grid (sim::ExactSlidingPhysics, eq. 4.2)
  kEllipsoid,  ///< the ellipsoid through the same support's f_max and m_max (mechanics::PlanarSlidingModel, eq. 4.5)
};

/// "exact" or "ellipsoid".
const char* ToString(LimitSurfaceKind kind);
/// Parses "exact" or "ellipsoid". @throws std::invalid_argument otherwise, naming the value.
LimitSurfaceKind ParseLimitSurfaceKind(const std::string& name);

/// The pusher–object coefficient chosen for each limit surface on the MIT push sample (ABS, 21 files) by the grid
/// search of CalibrateMuFinger (docs/replay.md): 0.225 for kExact, 0.275 for kEllipsoid.
double CalibratedMuFinger(LimitSurfaceKind kind);

/// Parameters of the replay model. The table's friction coefficient does not appear: with a uniform table μ it
/// scales every load alike and cancels out of the quasi-static kinematics.
struct PushReplayParams {
  /// Pusher–object Coulomb coefficient (static = kinetic). The default is the value chosen on the MIT sample by
  /// the grid search of docs/replay.md (one global value, no per-file fitting).
  double mu_finger = 0.225;
  /// Static pusher–object coefficient, ≥ mu_finger: the rod stays stuck while the force is inside the μ_s cone,
  /// slips on the μ_finger edge, re-sticks inside the μ_finger cone (the rule of sim::ExactSlidingPhysics). Equal
  /// to mu_finger by default (one coefficient).
  double mu_finger_static = 0.225;
  LimitSurfaceKind limit_surface = LimitSurfaceKind::kExact;
  double pusher_radius_m = 0.00475;  ///< rod radius [m] (MIT dataset: 9.5 mm diameter)
  /// The pusher path is replayed in steps no longer than this [m]: recorded segments are subdivided ...
  double max_step_m = 0.5e-3;
  /// ... and recorded samples closer than this to the last replayed one are merged into the next step [m]
  /// (the 250 Hz stream moves 0.08–0.4 mm per sample; merging costs nothing in accuracy and saves solves).
  double min_step_m = 0.2e-3;
  /// Cells per axis of the uniform pressure grid over the outline's bounding box (exact limit surface; the
  /// ellipsoid's f_max, m_max are integrated in closed form from the polygon).
  int grid_cells = 32;
  /// If the recorded pusher starts inside the outline (by at most max_initial_penetration_m), the overlap is
  /// taken as a measurement offset: the rod radius is reduced by it for this replay, so the first step does not
  /// kick the object. A deeper start is an error.
  bool absorb_initial_penetration = true;
  double max_initial_penetration_m = 3e-3;
  /// Keep the predicted pose at the start and after every pusher sample (PushReplayResult::path_*), for plots.
  bool record_path = false;
  /// kEllipsoid only: c = m_max/f_max of the ellipsoid [m]; NaN: the uniform support's, integrated from the outline.
  /// Set it to an identified c (oms identify) to replay with it.
  double ellipsoid_c_m = std::numeric_limits<double>::quiet_NaN();

  /// @throws std::invalid_argument naming the field unless 0 ≤ mu_finger ≤ mu_finger_static, radius ≥ 0, 0 < min_step ≤ max_step,
  ///         grid_cells ≥ 4, max_initial_penetration_m ≥ 0, all finite.
  void Validate() const;
};

/// Outcome of replaying one recording. Poses in W; the errors compare predicted and measured poses at t_end.
struct PushReplayResult {
  double t_start_s = 0.0;                    ///< first instant both streams cover [s]
  double t_end_s = 0.0;                      ///< last instant both streams cover [s]
  geometry::Pose2 X_WO_start;                ///< measured (interpolated) object pose at t_start: the initial state
  geometry::Pose2 X_WO_predicted;            ///< predicted object pose at t_end
  geometry::Pose2 X_WO_measured;             ///< measured (interpolated) object pose at t_end
  double final_error_m = 0.0;                ///< |p_predicted − p_measured| [m]
  double final_error_rad = 0.0;              ///< |wrap(θ_predicted − θ_measured)| [rad]
  double measured_displacement_m = 0.0;      ///< |p_measured − p_start| [m]
  double measured_rotation_rad = 0.0;        ///< |θ_measured − θ_start|, unwrapped along the recording [rad]
  double predicted_displacement_m = 0.0;     ///< |p_predicted − p_start| [m]
  double predicted_rotation_rad = 0.0;       ///< |θ_predicted − θ_start| [rad]
  double initial_gap_m = 0.0;                ///< rod surface to outline at t_start (< 0: overlap) [m]
  double pusher_path_m = 0.0;                ///< length of the replayed pusher path [m]
  int steps = 0;                             ///< replay steps
  int pushing_steps = 0;                     ///< steps in which the rod moved the object
  int slipping_steps = 0;                    ///< pushing steps with the rod sliding along the outline
  int unconverged_steps = 0;                 ///< steps whose exact solve reported no convergence
  /// with PushReplayParams::record_path: the predicted pose X_WO at t_start_s and after each pusher sample [s]
  std::vector<double> path_t_s;
  std::vector<geometry::Pose2> path_X_WO;
};

/// The quasi-static replay of a round pusher on a flat object: given the first measured object pose and the recorded
/// pusher path, predict the object's path.
///
/// Contact (all in O, at the object's current pose): the rod centre c, the outline's nearest boundary point C and
/// its outward normal; signed distance d (negative inside). The rod touches when d ≤ r; the depth δ = r − d after
/// a step of the rod is what the object must give way. Each step the rod moves from c₀ to c₁; with δ > 0 at c₁
/// the finger velocity handed to the quasi-static solver (per step, dt = 1) is
///   v_F = (Δ − (Δ·n) n) + δ n,   Δ = c₁ − c₀,  n the inward normal at C,
/// i.e. the recorded tangential motion and exactly the normal motion that ends the step with the rod touching:
/// a projection that neither lets the object drift into the rod nor away from it (docs/replay.md). The solver
/// (sticking or sliding finger, friction μ_finger) returns the twist V_WO_O, integrated exactly on SE(2).
///
/// Immutable after construction; Replay is const and thread-safe (each call owns its solver state) and allocates
/// only its small per-call state, nothing per step.
class PushReplayModel {
 public:
  /// @param outline_O the object's outline in O [m] (also its support: uniform pressure over it)
  /// @throws std::invalid_argument as PushReplayParams::Validate, or from the pressure grid.
  PushReplayModel(geometry::Polygon outline_O, const PushReplayParams& params);

  /// Replays over [t_start, t_end], the interval both streams cover.
  /// @throws std::invalid_argument if the streams are shorter than 2 samples, of mismatched lengths, not finite,
  ///         not increasing in time, do not overlap in time, or the rod starts deeper inside the outline than
  ///         max_initial_penetration_m.
  PushReplayResult Replay(const PushRecording& recording) const;

  const geometry::Polygon& outline_O() const { return outline_O_; }
  const PushReplayParams& params() const { return params_; }

 private:
  geometry::Polygon outline_O_;
  PushReplayParams params_;
  Eigen::Vector2d p_OCentroid_;                 // area centroid of the outline = centre of uniform pressure [m]
  mechanics::PressureDistribution pressure_O_;  // uniform grid over the outline, 1 N total
  mechanics::PlanarSlidingModel ellipsoid_;     // about the centroid
};

/// Aggregates of final errors over a set of replays (units in the names). Medians of an even count are the mean of
/// the two middle values. All zero when count = 0.
struct ReplaySummary {
  int count = 0;
  double mean_final_error_mm = 0.0;
  double median_final_error_mm = 0.0;
  double mean_final_error_deg = 0.0;
  double median_final_error_deg = 0.0;
  double mean_measured_displacement_mm = 0.0;
  double mean_measured_rotation_deg = 0.0;
};

/// The summary of `results`.
ReplaySummary Summarize(const std::vector<PushReplayResult>& results);

/// The shape name in an MIT push file name: the text between `shape=` and the next `_` of the file's base name.
/// @throws std::invalid_argument if the base name has no `shape=<name>_`.
std::string ShapeFromFileName(const std::string& path);

/// One file of a batch replay: either a result or an error message (never both).
struct FileReplay {
  std::string path;
  std::string shape;                      ///< empty if it could not be read from the name
  std::optional<PushReplayResult> result;
  int dropped_samples = 0;                ///< source rows left out as unusable (PushRecording::dropped_samples)
  std::string error;                      ///< one line; empty when result is set
};

/// Replays one MIT push file with the outline named by its file name in `outlines_O` (the model is built per call:
/// a 32 × 32 grid costs well under a millisecond). Never throws for bad input: a file that cannot be read, has
/// no known shape or invalid streams gives an entry with `error` set (one line, naming the file).
FileReplay ReplayMitFile(const std::string& path, const std::map<std::string, geometry::Polygon>& outlines_O,
                         const PushReplayParams& params);

/// ReplayMitFile for every path in order: a failed file does not stop the others.
std::vector<FileReplay> ReplayMitFiles(const std::vector<std::string>& paths,
                                       const std::map<std::string, geometry::Polygon>& outlines_O,
                                       const PushReplayParams& params);

/// One recording with its outline, for calibration.
struct ReplayCase {
  std::string name;
  std::string shape;
  const geometry::Polygon* outline_O = nullptr;  ///< not owned; must outlive the call
  const PushRecording* recording = nullptr;      ///< not owned; must outlive the call
};

/// Calibration of μ_finger by grid search with leave-one-out cross-validation (docs/replay.md). The objective of a
/// candidate μ over a set of cases is J(μ) = mean over the cases of (e_pos/1 mm + e_ang/1°): one millimetre of
/// final position error weighs as much as one degree of final angle error.
struct MuCalibration {
  std::vector<double> mu_grid;
  std::vector<double> objective;                 ///< J(μ) over all cases, one per grid value
  double mu_best = 0.0;                          ///< argmin of J over all cases (ties: the smaller μ)
  std::vector<double> loo_mu;                    ///< per case: argmin of J over the other cases
  std::vector<PushReplayResult> loo_results;     ///< per case: its replay at loo_mu[i]
  std::vector<PushReplayResult> best_results;    ///< per case: its replay at mu_best
};

/// Replays every case at every grid value of μ_finger (other parameters from `params`) and picks the best.
/// @throws std::invalid_argument for an empty grid, fewer than 2 cases, or as PushReplayModel::Replay.
MuCalibration CalibrateMuFinger(const std::vector<ReplayCase>& cases, const std::vector<double>& mu_grid,
                                const PushReplayParams& params);

}  // namespace oms::prediction
