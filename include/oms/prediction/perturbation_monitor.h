#pragma once

#include <array>
#include <cstdint>
#include <optional>

#include <Eigen/Core>

#include "oms/prediction/pose_filter.h"

namespace oms::prediction {

/// Upper-tail probability of the χ² distribution with `dof` degrees of freedom: P(X > x) = Q(dof/2, x/2), the
/// regularized upper incomplete gamma function (series below a + 1, Lentz continued fraction above).
/// @throws std::invalid_argument unless dof > 0 and x is finite.
double ChiSquareTail(double x, double dof);
/// Its inverse: the x with P(X > x) = tail (bisection on ChiSquareTail to 1e-10 relative).
/// @throws std::invalid_argument unless dof > 0 and 0 < tail < 1.
double ChiSquareQuantileUpper(double tail, double dof);

/// What the monitor reports.
enum class AlertKind {
  kPerturbation,     ///< the pose jumped: something other than the finger moved the object (seed sec. 5.3.1)
  kWrongParameters,  ///< the innovations stay too large for too long without a step explaining them
  kLostContact,      ///< the finger does not touch although the task expects it to
};
/// "perturbation", "wrong_parameters", "lost_contact".
const char* AlertKindName(AlertKind kind);

/// One alert. For kPerturbation `jump` is the estimated pose step (x [m], y [m], yaw [rad] in W) carried to the newest
/// frame's stamp: what PoseFilter::ApplyJump(jump, jump_covariance) should add, unless `filter_reseeded` (the filter
/// already re-seeded on the frame and holds the new pose). Other kinds leave jump zero.
struct Alert {
  double t_s = 0.0;            ///< time of detection (the caller's clock when the frame was processed) [s]
  double onset_stamp_s = 0.0;  ///< stamp of the first frame that saw the change [s]
  AlertKind kind = AlertKind::kPerturbation;
  double size_m = 0.0;         ///< |jump translation| [m] (kWrongParameters: RMS innovation translation)
  double size_rad = 0.0;       ///< |jump yaw| [rad]  (kWrongParameters: RMS innovation yaw)
  Eigen::Vector3d jump = Eigen::Vector3d::Zero();
  Eigen::Matrix3d jump_covariance = Eigen::Matrix3d::Zero();
  /// 1 − the χ² tail probability of the test statistic under "nothing happened" (kLostContact: 1)
  double confidence = 0.0;
  int frames = 0;              ///< camera frames the decision used (kLostContact: 0)
  bool filter_reseeded = false;
};

/// The monitor's false-alarm budget and windows. The thresholds follow from χ² quantiles of these probabilities,
/// so nothing here depends on the object: the innovation covariance S the filter reports carries the model's
/// uncertainty and the sensor noise.
struct PerturbationMonitorParams {
  /// false perturbation alerts per camera frame, shared by the onsets tested on each frame (Bonferroni)
  double false_alarm_per_frame = 5e-4;
  /// frames after the onset a step is tested on, onset frame included: each frame tests the onsets
  /// min_frames … max_frames ago (a single frame cannot tell a step from an outlier)
  int min_frames = 2;
  int max_frames = 3;
  /// the step hypothesis is rejected when its fit residual Σ νᵀS⁻¹ν − T (χ² with 3n − 3 dof) is this unlikely:
  /// an outlier followed by normal frames is not a step
  double residual_tail = 1e-3;
  /// wrong parameters: Σ NIS over the last `consistency_frames` applied frames beyond its χ²_{3n} quantile at
  /// this tail probability
  int consistency_frames = 30;
  double consistency_tail = 1e-4;
  /// lost contact: the finger has not touched for this long while the task expects it to [s]; longer than the
  /// force sensor's dropouts over a short slip, shorter than a pushing stroke
  double lost_contact_after_s = 0.25;

  /// @throws std::invalid_argument naming the field unless the probabilities lie in (0, 1),
  /// 1 ≤ min_frames ≤ max_frames ≤ kMaxFrames, 2 ≤ consistency_frames ≤ kMaxConsistencyFrames and the time > 0.
  void Validate() const;
};

/// Watches the PoseFilter's camera innovations for what the model did not predict (seed sec. 5.3.1: the thesis
/// compared the last prediction with the next camera pose against a fixed 2.5 mm).
///
/// A step b of the pose error at frame a (the object was moved between frames a−1 and a) shows in the innovations
/// as E[ν_i] = G_{a,i} b with G_{a,a} = H_a, G_{a,i} = H_i·T_i·A_{i−1}·…·T_{a+1}·A_a (T: `transfer`, A = I − K H:
/// what the filter's updates absorbed). The Willsky–Jones generalized likelihood ratio over the frames a…k,
///   d = Σ Gᵢᵀ Sᵢ⁻¹ νᵢ,  C = Σ Gᵢᵀ Sᵢ⁻¹ Gᵢ,  b̂ = C⁻¹ d,  T = dᵀ C⁻¹ d ~ χ²₃ without a step,
/// alerts when T exceeds the χ²₃ quantile at false_alarm_per_frame / (onsets tested) and the residual
/// Σ νᵢᵀSᵢ⁻¹νᵢ − T is plausible as χ²_{3n−3}. A frame on which the filter re-seeded (gated frames that agreed) is
/// an alert by itself. After any alert the window restarts (the caller may ApplyJump the filter).
/// Fixed-size ring buffers: allocation-free after construction. Not thread-safe.
class PerturbationMonitor {
 public:
  static constexpr int kMaxFrames = 8;
  static constexpr int kMaxConsistencyFrames = 64;

  /// @throws std::invalid_argument if params.Validate() does.
  explicit PerturbationMonitor(const PerturbationMonitorParams& params = {});

  const PerturbationMonitorParams& params() const { return params_; }
  /// χ²₃ threshold on T for a window of n frames (the same for every n: the budget is split evenly).
  double step_threshold() const { return step_threshold_; }
  /// Residual threshold for a window of n frames (χ²_{3n−3} quantile), n in [2, kMaxFrames].
  double residual_threshold(int n) const { return residual_threshold_[static_cast<std::size_t>(n)]; }
  double consistency_threshold() const { return consistency_threshold_; }

  /// Takes one camera innovation (frames that are not `valid` are skipped), `now_s` the caller's clock.
  /// Returns an alert of kind kPerturbation or kWrongParameters, or nothing.
  std::optional<Alert> OnCamera(const CameraInnovation& innovation, double now_s);
  /// The finger's touch (force sensor) vs. what the task expects at time t_s; returns kLostContact once per episode
  /// when expected touch has been missing for lost_contact_after_s.
  std::optional<Alert> OnContact(double t_s, bool touching, bool expected_touching);
  /// Forgets the step window (after the caller corrected the filter; the monitor does it on its own alerts). The
  /// consistency window stays: wrong parameters outlive a jump.
  void Restart();

  std::int64_t frames() const { return frames_; }  ///< valid frames seen

 private:
  struct Frame {
    double stamp_s = 0.0;
    Eigen::Vector3d nu = Eigen::Vector3d::Zero();
    Eigen::Matrix3d S_inv = Eigen::Matrix3d::Identity();
    // over the filter's whole state (CameraInnovation::*_full; pose blocks embedded when only those are given)
    CameraInnovation::FullH H = CameraInnovation::FullH::Zero();
    CameraInnovation::FullMatrix A = CameraInnovation::FullMatrix::Identity();
    CameraInnovation::FullMatrix transfer = CameraInnovation::FullMatrix::Identity();
    double nis = 0.0;
    bool applied = false;
  };
  // the i-th newest frame of the step window (0: newest)
  const Frame& Recent(int i) const;
  std::optional<Alert> TestStep(double now_s);
  std::optional<Alert> TestConsistency(double now_s);
  // drops the newest `count` entries of the consistency window
  void ForgetNewestConsistency(int count);

  PerturbationMonitorParams params_;
  double step_threshold_ = 0.0;
  std::array<double, kMaxFrames + 1> residual_threshold_{};
  double consistency_threshold_ = 0.0;
  std::array<Frame, kMaxFrames> window_{};
  int head_ = -1, size_ = 0;
  // applied frames' NIS and innovations for the consistency test (ring)
  std::array<double, kMaxConsistencyFrames> nis_{};
  std::array<Eigen::Vector3d, kMaxConsistencyFrames> nu_consistency_{};
  std::array<double, kMaxConsistencyFrames> stamp_consistency_{};
  int nis_head_ = -1, nis_size_ = 0;
  double nis_sum_ = 0.0;
  std::int64_t frames_ = 0;
  // lost contact
  double missing_since_s_ = -1.0;
  bool lost_reported_ = false;
  // the first gated frame of a run of gated frames (the onset when the filter re-seeds)
  double gated_run_start_s_ = -1.0;
};

}  // namespace oms::prediction
