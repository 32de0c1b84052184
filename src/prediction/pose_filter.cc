#include "oms/prediction/pose_filter.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "internal/format.h"

namespace oms::prediction {
namespace {

using Mat3 = Eigen::Matrix3d;
using Vec3 = Eigen::Vector3d;

void RequirePositive(double v, const char* name) {
  if (!(std::isfinite(v) && v > 0.0)) {
    throw std::invalid_argument(std::string("PoseFilterParams.") + name + " must be finite and > 0, got " +
                                internal::Str(v));
  }
}
void RequireNonNegative(double v, const char* name) {
  if (!(std::isfinite(v) && v >= 0.0)) {
    throw std::invalid_argument(std::string("PoseFilterParams.") + name + " must be finite and >= 0, got " +
                                internal::Str(v));
  }
}

void RequireShare(double v, const char* name) {
  if (!(v >= 0.0 && v < 1.0)) {
    throw std::invalid_argument(std::string("PoseFilterParams.") + name + " must be in [0, 1), got " +
                                internal::Str(v));
  }
}

// ẑ × a
Eigen::Vector2d Perp(const Eigen::Vector2d& a) { return {-a.y(), a.x()}; }

Eigen::Matrix2d Rot(double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  Eigen::Matrix2d R;
  R << c, -s, s, c;
  return R;
}

// the pose (x, y, θ) moved along the body twist V for dt
Vec3 Moved(const Vec3& pose, const Vec3& V, double dt) {
  return geometry::Pose2(pose.x(), pose.y(), pose.z()).Integrate(geometry::Twist2(V), dt).vector();
}

// the finger's contact with the believed outline of an object at `pose`
struct Touch {
  geometry::BoundaryPoint bp;
  double signed_distance = 0.0;  // of the finger centre from the outline, > 0 outside [m]
};
// (on face `edge` if known, >= 0)
Touch FindTouch(const geometry::Polygon& outline_O, const Vec3& pose, const Eigen::Vector2d& p_WF, int edge) {
  const geometry::Pose2 X(pose.x(), pose.y(), pose.z());
  const Eigen::Vector2d p_OF = X.TransformToChild(p_WF);
  Touch t;
  t.bp = outline_O.ContactPoint(p_OF, edge);
  t.signed_distance = t.bp.inside ? -t.bp.distance : t.bp.distance;
  return t;
}

}  // namespace

// ∂h/∂x of the touch measurement h = sd(p_F) − r − δ for a face with outward normal n_W at pose `pose`:
// sd = n_W·(p_F − p) − d with n_W = R(θ) n_O, so ∂sd/∂p = −n_W, ∂sd/∂θ = (ẑ × n_W)·(p_F − p) = −n_W·(ẑ × (p_F − p))
Eigen::Matrix<double, 1, PoseFilter::kStateSize> TouchJacobian(const Eigen::Vector2d& n_W, const Eigen::Vector3d& pose,
                                                               const Eigen::Vector2d& p_WF) {
  Eigen::Matrix<double, 1, PoseFilter::kStateSize> H = Eigen::Matrix<double, 1, PoseFilter::kStateSize>::Zero();
  H(0) = -n_W.x();
  H(1) = -n_W.y();
  H(2) = -n_W.dot(Perp(p_WF - pose.head<2>()));
  H(6) = -1.0;
  return H;
}

void PoseFilterParams::Validate() const {
  RequirePositive(camera_xy_std_m, "camera_xy_std_m");
  RequirePositive(camera_yaw_std_rad, "camera_yaw_std_rad");
  RequirePositive(touch_std_m, "touch_std_m");
  RequireShare(parameter_uncertainty, "parameter_uncertainty");
  RequireNonNegative(model_error, "model_error");
  RequireNonNegative(parameter_walk, "parameter_walk");
  RequirePositive(model_correlation_s, "model_correlation_s");
  RequireNonNegative(rest_walk_m, "rest_walk_m");
  RequireNonNegative(rest_walk_rad, "rest_walk_rad");
  RequirePositive(bias_prior_std_m, "bias_prior_std_m");
  RequirePositive(yaw_bias_prior_std_rad, "yaw_bias_prior_std_rad");
  RequireNonNegative(bias_walk_std_m, "bias_walk_std_m");
  RequirePositive(face_offset_prior_std_m, "face_offset_prior_std_m");
  RequirePositive(touch_window_m, "touch_window_m");
  RequireShare(pushing_force_share, "pushing_force_share");
  RequirePositive(gate_nis, "gate_nis");
  if (frames_to_reseed < 1) {
    throw std::invalid_argument("PoseFilterParams.frames_to_reseed must be >= 1, got " +
                                std::to_string(frames_to_reseed));
  }
}

PoseFilter::PoseFilter(const models::BoxModel& believed, const PoseFilterParams& params)
    : model_(believed), params_(params) {
  params_.Validate();
}

bool PoseFilter::PredictTwist(const mechanics::PlanarSlidingModel& sliding, double mu, const Vec3& pose,
                              const FingerInput& in, Vec3& V) const {
  PushingTest test = params_.pushing_test();
  test.touch_window_m = touch_window_m_;
  return PredictPushTwist(model_.support_O(), sliding, mu, params_.input, test,
                          geometry::Pose2(pose.x(), pose.y(), pose.z()), x_(6), in, V);
}

double PoseFilter::TouchWindow(const FingerInput& in) const {
  // the force sensor says the finger touches the object: which face is the question, not whether. The finger's gap
  // to the believed face may be off by what the estimate does not know (pose, the face's offset δ): accept it within
  // three of its standard deviations, and never less than touch_window_m
  if (!in.touching) return params_.touch_window_m;
  const Touch touch = FindTouch(model_.support_O(), x_.head<3>(), in.p_WF, in.face_edge);
  const auto H = TouchJacobian(Rot(x_(2)) * touch.bp.normal, x_.head<3>(), in.p_WF);
  double S = H * P_ * H.transpose() + params_.touch_std_m * params_.touch_std_m;
  if (touch.bp.edge != touched_edge_) {
    // another face than the one δ̂ belongs to: its offset is unknown (the prior), uncorrelated with the rest
    const Eigen::Matrix<double, 1, 3> Hp = H.head<3>();
    S = Hp * P_.topLeftCorner<3, 3>() * Hp.transpose() + params_.touch_std_m * params_.touch_std_m +
        params_.face_offset_prior_std_m * params_.face_offset_prior_std_m;
  }
  // (a long box believed 20 % short has its end face 24 mm off: a fixed window would never let the touch find it)
  return std::max(params_.touch_window_m, 3.0 * std::sqrt(std::max(S, 0.0)));
}

PoseFilter::Covariance PoseFilter::Advance(const FingerInput& in) {
  const double dt = in.t_s - t_;
  t_ = in.t_s;
  Covariance M = Covariance::Identity();
  if (!(dt > 0.0)) return M;
  const Vec3 pose = x_.head<3>();
  const double u = params_.parameter_uncertainty;
  // the model at the estimated parameters: c = ĉ (1 + ε_c) through m_max, μ = μ̂ (1 + ε_μ) (kept within ×[0.5, 2])
  const double scale_c = params_.estimate_parameters ? std::clamp(1.0 + x_(7), 0.5, 2.0) : 1.0;
  const double scale_mu = params_.estimate_parameters ? std::clamp(1.0 + x_(8), 0.5, 2.0) : 1.0;
  const mechanics::PlanarSlidingModel sliding(model_.sliding().f_max(), model_.sliding().m_max() * scale_c);
  const double mu = model_.params().mu_finger.mu_kinetic * scale_mu;
  Vec3 V;
  touch_window_m_ = TouchWindow(in);
  pushing_ = PredictTwist(sliding, mu, pose, in, V);
  Covariance Q = Covariance::Zero();
  if (pushing_) {
    const Vec3 moved = Moved(pose, V, dt);
    // Jacobian of the step by forward differences: the contact point, its normal and the slip all depend on the pose
    Mat3 F;
    constexpr double kH = 1e-5;
    for (int i = 0; i < 3; ++i) {
      Vec3 p = pose;
      p(i) += kH;
      Vec3 Vi;
      if (!PredictTwist(sliding, mu, p, in, Vi)) Vi = V;
      Vec3 d = Moved(p, Vi, dt) - moved;
      d(2) = geometry::WrapAngle(d(2));
      F.col(i) = d / kH;
    }
    x_.head<3>() = moved;
    x_(2) = geometry::WrapAngle(x_(2));
    // the twist's sensitivity to c and μ_finger: secants over ±u (a friction change can switch stick and slip, so a
    // derivative would say nothing about the next few per cent)
    const mechanics::PlanarSlidingModel sliding_c(model_.sliding().f_max(),
                                                  model_.sliding().m_max() * (scale_c + u));
    Vec3 V_c = V, V_mu = V;
    if (!PredictTwist(sliding_c, mu, pose, in, V_c)) V_c = V;
    if (!PredictTwist(sliding, model_.params().mu_finger.mu_kinetic * (scale_mu + u), pose, in, V_mu)) V_mu = V;
    const Vec3 dV_c = V_c - V, dV_mu = V_mu - V;
    const double speed = V.head<2>().norm();
    const double e = params_.model_error;
    const Vec3 model_std(e * speed, e * speed, e * (std::abs(V(2)) + 0.5 * speed / sliding.c()));
    Mat3 G = Mat3::Identity();
    G.topLeftCorner<2, 2>() = Rot(pose.z());
    Mat3 Q_V = Mat3::Zero();
    Q_V.diagonal() = model_std.cwiseAbs2();
    // ∂(pose step)/∂(ε_c, ε_μ) to first order in dt; zero when the parameters are not estimated
    Eigen::Matrix<double, 3, 2> E = Eigen::Matrix<double, 3, 2>::Zero();
    if (params_.estimate_parameters && u > 0.0) {
      E.col(0) = G * dV_c * (dt / u);
      E.col(1) = G * dV_mu * (dt / u);
      const double walk = params_.parameter_walk * params_.parameter_walk * dt;
      Q(7, 7) = walk;
      Q(8, 8) = walk;
    } else {
      // the model's uncertainty as noise: the sensitivity to the believed c and μ_finger (uniform ±u: variance u²/3)
      Q_V += (dV_c * dV_c.transpose() + dV_mu * dV_mu.transpose()) / 3.0;
    }
    // unmodelled motion: an error that persists over model_correlation_s, as white noise of that intensity
    Q.topLeftCorner<3, 3>() = G * Q_V * G.transpose() * (params_.model_correlation_s * dt);
    // P ← Φ P Φᵀ + Q with Φ = [F 0 E; 0 I 0; 0 0 I] (pose rows: F over the pose, E over ε; the rest does not move)
    const Eigen::Matrix<double, 3, kStateSize> top = F * P_.topRows<3>() + E * P_.bottomRows<2>();
    P_.topRows<3>() = top;
    const Eigen::Matrix<double, kStateSize, 3> left = P_.leftCols<3>() * F.transpose() + P_.rightCols<2>() * E.transpose();
    P_.leftCols<3>() = left;
    M.topLeftCorner<3, 3>() = F;
    M.topRightCorner<3, 2>() = E;
  } else {
    Q(0, 0) = Q(1, 1) = params_.rest_walk_m * params_.rest_walk_m * dt;
    Q(2, 2) = params_.rest_walk_rad * params_.rest_walk_rad * dt;
  }
  P_ += Q;

  // touch: the finger's centre lies radius + δ off the real face, along the face's normal
  if (in.touching) {
    const Touch touch = FindTouch(model_.support_O(), x_.head<3>(), in.p_WF, in.face_edge);
    // on a face, at least a finger radius from its corners: near a corner the finger may touch the other face
    const double edge_length =
        (model_.support_O().vertex(touch.bp.edge + 1) - model_.support_O().vertex(touch.bp.edge)).norm();
    const double from_corner = std::min(touch.bp.edge_param, 1.0 - touch.bp.edge_param) * edge_length;
    const bool on_face = from_corner > in.radius_m;
    const bool new_face = touch.bp.edge != touched_edge_;
    const double gap = touch.signed_distance - in.radius_m - (new_face ? 0.0 : x_(6));
    if (on_face && std::abs(gap) < touch_window_m_) {
      if (new_face) {
        // another face: its offset is unknown again
        touched_edge_ = touch.bp.edge;
        x_(6) = 0.0;
        P_.row(6).setZero();
        P_.col(6).setZero();
        P_(6, 6) = params_.face_offset_prior_std_m * params_.face_offset_prior_std_m;
      }
      const double walk = params_.bias_walk_std_m * params_.bias_walk_std_m;
      P_(3, 3) += walk;
      P_(4, 4) += walk;
      P_(5, 5) += walk / (0.5 * 0.5);  // a rotation error that moves a point 0.5 m away by the walk
      const auto H = TouchJacobian(Rot(x_(2)) * touch.bp.normal, x_.head<3>(), in.p_WF);
      const State PH = P_ * H.transpose();
      const double S = H.dot(PH) + params_.touch_std_m * params_.touch_std_m;
      const State K = PH / S;
      x_ += K * (-gap);
      x_(2) = geometry::WrapAngle(x_(2));
      P_ -= K * PH.transpose();
      // (I − K H) M as a rank-one update
      M -= K * (H * M);
    }
  }
  P_ = 0.5 * (P_ + P_.transpose());
  return M;
}

void PoseFilter::Record(const FingerInput& in, const Covariance& M) {
  head_ = (head_ + 1) % kHistory;
  history_[head_] = Step{t_, in, x_, P_, M};
  size_ = std::min(size_ + 1, kHistory);
}

void PoseFilter::Propagate(const FingerInput& in) {
  if (!std::isfinite(in.t_s) || !in.p_WF.allFinite() || !in.v_WF.allFinite() || !in.f_W.allFinite() ||
      !(std::isfinite(in.radius_m) && in.radius_m >= 0.0)) {
    throw std::invalid_argument("PoseFilter::Propagate: the finger reading at t = " + internal::Str(in.t_s) +
                                " s is not finite");
  }
  if (!(in.t_s > t_)) return;
  if (!initialized_) {
    t_ = in.t_s;
    return;
  }
  const Covariance M = Advance(in);
  Record(in, M);
}

CameraInnovation PoseFilter::OnCamera(const sim::CameraReading& frame) {
  CameraInnovation out;
  out.stamp_s = frame.stamp_s;
  out.sequence = frame.sequence;
  if (!frame.X_WO.vector().allFinite() || !std::isfinite(frame.stamp_s)) return out;
  const double sxy2 = params_.camera_xy_std_m * params_.camera_xy_std_m;
  const double syaw2 = params_.camera_yaw_std_rad * params_.camera_yaw_std_rad;
  const Mat3 R = Eigen::Vector3d(sxy2, sxy2, syaw2).asDiagonal();
  const Vec3 z = frame.X_WO.vector();

  // the pose a frame reads, corrected by the calibration estimate, and its covariance with the calibration states
  const auto seed_from = [&](const Vec3& zz) {
    const Eigen::Vector2d p = Rot(-x_(5)) * (zz.head<2>() - x_.segment<2>(3));
    x_.head<2>() = p;
    x_(2) = geometry::WrapAngle(zz(2) - x_(5));
    // pose = h⁻¹(z, b): ∂pose/∂b = −J_b with J_b = [I₂ ẑ×p; 0 0 1] over (t_x, t_y, φ)
    Eigen::Matrix3d Jb = Eigen::Matrix3d::Identity();
    Jb.block<2, 1>(0, 2) = Perp(p);
    constexpr int kRest = kStateSize - 3;  // calibration, face offset, parameter errors
    const Mat3 Pb = P_.block<3, 3>(3, 3);
    const Eigen::Matrix<double, 3, kRest> Pb_rest = P_.block<3, kRest>(3, 3);
    P_.topRows<3>().setZero();
    P_.leftCols<3>().setZero();
    P_.topLeftCorner<3, 3>() = R + Jb * Pb * Jb.transpose();
    P_.block<3, kRest>(0, 3) = -Jb * Pb_rest;
    P_.block<kRest, 3>(3, 0) = P_.block<3, kRest>(0, 3).transpose();
  };

  if (!initialized_) {
    x_.setZero();
    P_.setZero();
    const double b2 = params_.bias_prior_std_m * params_.bias_prior_std_m;
    P_(3, 3) = P_(4, 4) = b2;
    P_(5, 5) = params_.yaw_bias_prior_std_rad * params_.yaw_bias_prior_std_rad;
    P_(6, 6) = params_.face_offset_prior_std_m * params_.face_offset_prior_std_m;
    if (params_.estimate_parameters) {
      P_(7, 7) = P_(8, 8) = params_.parameter_uncertainty * params_.parameter_uncertainty / 3.0;
    }
    seed_from(z);
    initialized_ = true;
    t_ = std::max(t_, frame.stamp_s);
    head_ = -1;
    size_ = 0;
    Record(FingerInput{t_}, Covariance::Identity());
    last_frame_stamp_ = frame.stamp_s;
    return out;
  }

  // the step the frame describes: the newest one not after its stamp
  int back = -1;
  for (int i = 0; i < size_; ++i) {
    if (history_[(head_ - i + kHistory) % kHistory].t <= frame.stamp_s + 1e-9) {
      back = i;
      break;
    }
  }
  if (back < 0) {
    ++stale_;
    return out;
  }
  const int j = (head_ - back + kHistory) % kHistory;
  // the pose error's transfer from the previous frame's stamp to this one
  Covariance transfer = Covariance::Identity();
  for (int i = size_ - 1; i >= back; --i) {
    const Step& s = history_[(head_ - i + kHistory) % kHistory];
    if (s.t > last_frame_stamp_ + 1e-9 && s.t <= frame.stamp_s + 1e-9) transfer = s.M * transfer;
  }
  last_frame_stamp_ = std::max(last_frame_stamp_, frame.stamp_s);
  const double now = t_;
  x_ = history_[j].x;
  P_ = history_[j].P;

  const Eigen::Matrix2d Rphi = Rot(x_(5));
  const Eigen::Vector2d p = x_.head<2>();
  Vec3 h;
  h.head<2>() = Rphi * p + x_.segment<2>(3);
  h(2) = x_(2) + x_(5);
  Eigen::Matrix<double, 3, kStateSize> H = Eigen::Matrix<double, 3, kStateSize>::Zero();
  H.block<2, 2>(0, 0) = Rphi;
  H(2, 2) = 1.0;
  H.block<2, 2>(0, 3) = Eigen::Matrix2d::Identity();
  H.block<2, 1>(0, 5) = Rphi * Perp(p);
  H(2, 5) = 1.0;
  Vec3 nu = z - h;
  nu(2) = geometry::WrapAngle(nu(2));
  const Eigen::Matrix<double, kStateSize, 3> PHt = P_ * H.transpose();
  const Mat3 S = H * PHt + R;
  const Eigen::LDLT<Mat3> S_ldlt(S);
  const double nis = nu.dot(S_ldlt.solve(nu));

  out.valid = true;
  out.nu = nu;
  out.S = S;
  out.H = H.leftCols<3>();
  out.transfer = transfer.topLeftCorner<3, 3>();
  out.full_state = true;
  out.H_full = H;
  out.transfer_full = transfer;
  out.nis = nis;
  if (nis > params_.gate_nis) {
    // an outlier, or the first frame after the object jumped: hold it back; frames that agree in a row re-seed
    const bool agrees =
        consecutive_gated_ > 0 && (nu - last_gated_nu_).dot(S_ldlt.solve(nu - last_gated_nu_)) < 2.0 * params_.gate_nis;
    consecutive_gated_ = agrees ? consecutive_gated_ + 1 : 1;
    last_gated_nu_ = nu;
    ++gated_;
    if (consecutive_gated_ < params_.frames_to_reseed) {
      x_ = history_[head_].x;
      P_ = history_[head_].P;
      t_ = now;
      return out;
    }
    consecutive_gated_ = 0;
    ++reseeds_;
    out.reseeded = true;
    seed_from(z);
  } else {
    consecutive_gated_ = 0;
    const Eigen::Matrix<double, kStateSize, 3> K = PHt * S_ldlt.solve(Mat3::Identity());
    P_ -= K * PHt.transpose();
    x_ += K * nu;
    x_(2) = geometry::WrapAngle(x_(2));
    P_ = 0.5 * (P_ + P_.transpose());
    out.applied = true;
    out.A = Mat3::Identity() - K.topRows<3>() * out.H;
    out.A_full = Covariance::Identity() - K * H;
    ++applied_;
  }
  history_[j].x = x_;
  history_[j].P = P_;
  // the steps since the stamp again, from the corrected state, with their recorded inputs
  t_ = history_[j].t;
  for (int i = back - 1; i >= 0; --i) {
    Step& s = history_[(head_ - i + kHistory) % kHistory];
    s.M = Advance(s.input);
    s.x = x_;
    s.P = P_;
  }
  t_ = now;
  return out;
}

void PoseFilter::ApplyJump(const Vec3& jump, const Mat3& covariance) {
  if (!initialized_ || !jump.allFinite() || !covariance.allFinite()) return;
  x_.head<3>() += jump;
  x_(2) = geometry::WrapAngle(x_(2));
  P_.topLeftCorner<3, 3>() += covariance;
  head_ = -1;
  size_ = 0;
  FingerInput present;
  present.t_s = t_;
  Record(present, Covariance::Identity());
  last_frame_stamp_ = t_;
  consecutive_gated_ = 0;
}

}  // namespace oms::prediction
