#include "oms/prediction/perturbation_monitor.h"

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "internal/format.h"

namespace oms::prediction {
namespace {

using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;

// regularized lower incomplete gamma P(a, x) by its power series; converges fast for x < a + 1
double GammaPSeries(double a, double x) {
  double term = 1.0 / a, sum = term;
  for (int n = 1; n < 1000; ++n) {
    term *= x / (a + n);
    sum += term;
    if (std::abs(term) < std::abs(sum) * 1e-16) break;
  }
  return sum * std::exp(-x + a * std::log(x) - std::lgamma(a));
}

// regularized upper incomplete gamma Q(a, x) by its continued fraction (modified Lentz); for x ≥ a + 1
double GammaQFraction(double a, double x) {
  constexpr double kTiny = 1e-300;
  double b = x + 1.0 - a, c = 1.0 / kTiny, d = 1.0 / b, h = d;
  for (int i = 1; i < 1000; ++i) {
    const double an = -i * (i - a);
    b += 2.0;
    d = an * d + b;
    if (std::abs(d) < kTiny) d = kTiny;
    c = b + an / c;
    if (std::abs(c) < kTiny) c = kTiny;
    d = 1.0 / d;
    const double delta = d * c;
    h *= delta;
    if (std::abs(delta - 1.0) < 1e-16) break;
  }
  return std::exp(-x + a * std::log(x) - std::lgamma(a)) * h;
}

void RequireProbability(double p, const char* name) {
  if (!(p > 0.0 && p < 1.0)) {
    throw std::invalid_argument(std::string("PerturbationMonitorParams.") + name + " must be in (0, 1), got " +
                                internal::Str(p));
  }
}

}  // namespace

double ChiSquareTail(double x, double dof) {
  if (!(dof > 0.0) || !std::isfinite(dof) || !std::isfinite(x)) {
    throw std::invalid_argument("ChiSquareTail: need dof > 0 and finite x, got dof = " + internal::Str(dof) +
                                ", x = " + internal::Str(x));
  }
  if (x <= 0.0) return 1.0;
  const double a = 0.5 * dof, h = 0.5 * x;
  return h < a + 1.0 ? 1.0 - GammaPSeries(a, h) : GammaQFraction(a, h);
}

double ChiSquareQuantileUpper(double tail, double dof) {
  if (!(dof > 0.0) || !std::isfinite(dof) || !(tail > 0.0 && tail < 1.0)) {
    throw std::invalid_argument("ChiSquareQuantileUpper: need dof > 0 and 0 < tail < 1, got dof = " +
                                internal::Str(dof) + ", tail = " + internal::Str(tail));
  }
  // the tail falls monotonically in x: bracket, then bisect
  double lo = 0.0, hi = dof + 10.0;
  while (ChiSquareTail(hi, dof) > tail) hi *= 2.0;
  for (int i = 0; i < 200 && hi - lo > 1e-10 * hi; ++i) {
    const double mid = 0.5 * (lo + hi);
    (ChiSquareTail(mid, dof) > tail ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

const char* AlertKindName(AlertKind kind) {
  switch (kind) {
    case AlertKind::kPerturbation:
      return "perturbation";
    case AlertKind::kWrongParameters:
      return "wrong_parameters";
    case AlertKind::kLostContact:
      return "lost_contact";
  }
  return "unknown";
}

void PerturbationMonitorParams::Validate() const {
  RequireProbability(false_alarm_per_frame, "false_alarm_per_frame");
  RequireProbability(residual_tail, "residual_tail");
  RequireProbability(consistency_tail, "consistency_tail");
  if (!(min_frames >= 1 && min_frames <= max_frames && max_frames <= PerturbationMonitor::kMaxFrames)) {
    throw std::invalid_argument("PerturbationMonitorParams: need 1 <= min_frames <= max_frames <= " +
                                std::to_string(PerturbationMonitor::kMaxFrames) + ", got min_frames = " +
                                std::to_string(min_frames) + ", max_frames = " + std::to_string(max_frames));
  }
  if (!(consistency_frames >= 2 && consistency_frames <= PerturbationMonitor::kMaxConsistencyFrames)) {
    throw std::invalid_argument("PerturbationMonitorParams.consistency_frames must be in [2, " +
                                std::to_string(PerturbationMonitor::kMaxConsistencyFrames) + "], got " +
                                std::to_string(consistency_frames));
  }
  if (!(std::isfinite(lost_contact_after_s) && lost_contact_after_s > 0.0)) {
    throw std::invalid_argument("PerturbationMonitorParams.lost_contact_after_s must be finite and > 0, got " +
                                internal::Str(lost_contact_after_s));
  }
}

PerturbationMonitor::PerturbationMonitor(const PerturbationMonitorParams& params) : params_(params) {
  params_.Validate();
  // every frame tests (max − min + 1) onsets: Bonferroni splits the per-frame budget among them
  const int onsets = params_.max_frames - params_.min_frames + 1;
  step_threshold_ = ChiSquareQuantileUpper(params_.false_alarm_per_frame / onsets, 3.0);
  residual_threshold_.fill(std::numeric_limits<double>::infinity());
  for (int n = 2; n <= kMaxFrames; ++n) {
    residual_threshold_[static_cast<std::size_t>(n)] = ChiSquareQuantileUpper(params_.residual_tail, 3.0 * n - 3.0);
  }
  consistency_threshold_ = ChiSquareQuantileUpper(params_.consistency_tail, 3.0 * params_.consistency_frames);
}

void PerturbationMonitor::Restart() {
  head_ = -1;
  size_ = 0;
  gated_run_start_s_ = -1.0;
}

void PerturbationMonitor::ForgetNewestConsistency(int count) {
  for (int i = 0; i < count && nis_size_ > 0; ++i) {
    nis_sum_ -= nis_[static_cast<std::size_t>(nis_head_)];
    nis_head_ = (nis_head_ - 1 + kMaxConsistencyFrames) % kMaxConsistencyFrames;
    --nis_size_;
  }
}

const PerturbationMonitor::Frame& PerturbationMonitor::Recent(int i) const {
  return window_[static_cast<std::size_t>((head_ - i + kMaxFrames) % kMaxFrames)];
}

std::optional<Alert> PerturbationMonitor::OnCamera(const CameraInnovation& in, double now_s) {
  if (!in.valid || !in.nu.allFinite() || !in.S.allFinite()) return std::nullopt;
  ++frames_;

  // the filter re-seeded: consecutive gated frames agreed on a new pose, the strongest evidence of a jump there is
  if (in.reseeded) {
    Alert a;
    a.t_s = now_s;
    a.onset_stamp_s = gated_run_start_s_ >= 0.0 ? gated_run_start_s_ : in.stamp_s;
    a.kind = AlertKind::kPerturbation;
    // the re-seed moved the pose by about H⁻¹ν, known to the camera's accuracy
    const Mat3 H_inv = in.H.inverse();
    a.jump = H_inv * in.nu;
    a.jump_covariance = H_inv * in.S * H_inv.transpose();
    a.size_m = a.jump.head<2>().norm();
    a.size_rad = std::abs(a.jump(2));
    a.confidence = 1.0 - ChiSquareTail(in.nis, 3.0);
    a.frames = size_ > 0 && !Recent(0).applied ? 2 : 1;
    a.filter_reseeded = true;
    Restart();
    return a;
  }
  gated_run_start_s_ = in.applied ? -1.0 : (gated_run_start_s_ >= 0.0 ? gated_run_start_s_ : in.stamp_s);

  // into the step window
  head_ = (head_ + 1) % kMaxFrames;
  size_ = std::min(size_ + 1, kMaxFrames);
  Frame& f = window_[static_cast<std::size_t>(head_)];
  f.stamp_s = in.stamp_s;
  f.nu = in.nu;
  f.S_inv = in.S.ldlt().solve(Mat3::Identity());
  if (in.full_state) {
    f.H = in.H_full;
    f.A = in.A_full;
    f.transfer = in.transfer_full;
  } else {
    // pose blocks only: the other states neither move nor are seen
    f.H.setZero();
    f.H.leftCols<3>() = in.H;
    f.A.setIdentity();
    f.A.topLeftCorner<3, 3>() = in.A;
    f.transfer.setIdentity();
    f.transfer.topLeftCorner<3, 3>() = in.transfer;
  }
  f.nis = in.nis;
  f.applied = in.applied;

  if (auto alert = TestStep(now_s)) {
    // the step explains the window's frames: they are no evidence against the model's parameters
    int explained = 0;
    for (int i = 1; i < size_ && Recent(i).stamp_s >= alert->onset_stamp_s; ++i) explained += Recent(i).applied ? 1 : 0;
    ForgetNewestConsistency(explained);
    Restart();
    return alert;
  }

  // the consistency window holds applied frames only: a gated outlier says nothing about the model
  if (in.applied) {
    nis_head_ = (nis_head_ + 1) % kMaxConsistencyFrames;
    const auto slot = static_cast<std::size_t>(nis_head_);
    if (nis_size_ == params_.consistency_frames) {
      // drop the oldest of the window
      const auto oldest =
          static_cast<std::size_t>((nis_head_ - params_.consistency_frames + kMaxConsistencyFrames) %
                                   kMaxConsistencyFrames);
      nis_sum_ -= nis_[oldest];
    } else {
      ++nis_size_;
    }
    nis_[slot] = in.nis;
    nu_consistency_[slot] = in.nu;
    stamp_consistency_[slot] = in.stamp_s;
    nis_sum_ += in.nis;
    return TestConsistency(now_s);
  }
  return std::nullopt;
}

std::optional<Alert> PerturbationMonitor::TestStep(double now_s) {
  std::optional<Alert> best;
  double best_T = -1.0;
  const int n_max = std::min(params_.max_frames, size_);
  // the onset n−1 frames back; `skip` (−1: none) leaves out one gated frame after the onset: a camera outlier right
  // after a jump must not hide the jump the frames around it agree on
  const auto evaluate = [&](int n, int skip) {
    Vec3 d = Vec3::Zero();
    Mat3 C = Mat3::Zero();
    double nis_sum = 0.0;
    int used = 0;
    // the step's signature G_i = H_i Φ_i, Φ carrying a pose error at the onset to the state error at frame i (the
    // filter's updates put part of a step into its other states, e.g. the parameter errors, and it comes back)
    Eigen::Matrix<double, kPoseFilterStateSize, 3> Phi = Eigen::Matrix<double, kPoseFilterStateSize, 3>::Zero();
    Phi.topRows<3>().setIdentity();
    for (int i = n - 1; i >= 0; --i) {
      const Frame& f = Recent(i);
      if (i < n - 1) Phi = f.transfer * Phi;
      if (i != skip) {
        const Mat3 G = f.H * Phi;
        const Mat3 GtSinv = G.transpose() * f.S_inv;
        d += GtSinv * f.nu;
        C += GtSinv * G;
        nis_sum += f.nis;
        ++used;
      }
      Phi = f.A * Phi;
    }
    const Eigen::LDLT<Mat3> C_ldlt(C);
    if (C_ldlt.info() != Eigen::Success || used < params_.min_frames) return;
    const Vec3 b = C_ldlt.solve(d);
    const double T = d.dot(b);
    if (!(T > step_threshold_) || T <= best_T) return;
    // a step must explain the frames: an outlier followed by normal ones leaves a large residual
    if (used >= 2 && nis_sum - T > residual_threshold(used)) return;
    best_T = T;
    Alert a;
    a.t_s = now_s;
    a.onset_stamp_s = Recent(n - 1).stamp_s;
    a.kind = AlertKind::kPerturbation;
    // b̂ is the error at the onset; what remains of it in the pose after the newest update is Φ b̂
    const Mat3 Phi_pose = Phi.topRows<3>();
    a.jump = Phi_pose * b;
    a.jump_covariance = Phi_pose * C_ldlt.solve(Mat3::Identity()) * Phi_pose.transpose();
    a.size_m = b.head<2>().norm();
    a.size_rad = std::abs(b(2));
    a.confidence = 1.0 - ChiSquareTail(T, 3.0);
    a.frames = used;
    best = a;
  };
  for (int n = std::max(params_.min_frames, 1); n <= n_max; ++n) {
    evaluate(n, -1);
    for (int skip = 0; skip < n - 1; ++skip) {
      if (!Recent(skip).applied) evaluate(n, skip);
    }
  }
  // every onset explains the same frames, so T orders them by likelihood: when a step at the newest frame alone
  // explains them better (T = its NIS), the onset is that frame, and one frame cannot tell a step from an outlier
  // yet: wait for the next one
  if (best && params_.min_frames > 1 && Recent(0).nis > best_T) return std::nullopt;
  return best;
}

std::optional<Alert> PerturbationMonitor::TestConsistency(double now_s) {
  if (nis_size_ < params_.consistency_frames || !(nis_sum_ > consistency_threshold_)) return std::nullopt;
  Alert a;
  a.t_s = now_s;
  a.kind = AlertKind::kWrongParameters;
  double sq_xy = 0.0, sq_yaw = 0.0;
  for (int i = 0; i < nis_size_; ++i) {
    const auto slot = static_cast<std::size_t>((nis_head_ - i + kMaxConsistencyFrames) % kMaxConsistencyFrames);
    sq_xy += nu_consistency_[slot].head<2>().squaredNorm();
    sq_yaw += nu_consistency_[slot](2) * nu_consistency_[slot](2);
    a.onset_stamp_s = stamp_consistency_[slot];
  }
  a.size_m = std::sqrt(sq_xy / nis_size_);
  a.size_rad = std::sqrt(sq_yaw / nis_size_);
  a.confidence = 1.0 - ChiSquareTail(nis_sum_, 3.0 * nis_size_);
  a.frames = nis_size_;
  // a fresh window: one alert per window of evidence, not one per frame
  nis_head_ = -1;
  nis_size_ = 0;
  nis_sum_ = 0.0;
  return a;
}

std::optional<Alert> PerturbationMonitor::OnContact(double t_s, bool touching, bool expected_touching) {
  if (!expected_touching || touching) {
    missing_since_s_ = -1.0;
    lost_reported_ = false;
    return std::nullopt;
  }
  if (missing_since_s_ < 0.0) missing_since_s_ = t_s;
  if (lost_reported_ || t_s - missing_since_s_ < params_.lost_contact_after_s) return std::nullopt;
  lost_reported_ = true;
  Alert a;
  a.t_s = t_s;
  a.onset_stamp_s = missing_since_s_;
  a.kind = AlertKind::kLostContact;
  a.confidence = 1.0;
  return a;
}

}  // namespace oms::prediction
