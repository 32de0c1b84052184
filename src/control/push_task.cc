#include "oms/control/push_task.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <stdexcept>
#include <string>

#include "internal/format.h"

namespace oms::control {

// ---- tracker ----

namespace {
// the camera's calibration error at a point p of W: b(p) = t + φ ẑ × p (small angle), so a frame's pose is
// corrected by −b(p) and its yaw by −φ
Eigen::Vector2d CameraBiasAt(const Eigen::Vector4d& state, const Eigen::Vector2d& p_W) {
  return state.head<2>() + state(2) * Eigen::Vector2d(-p_W.y(), p_W.x());
}

// a plan the finger can follow: it stays on the face as it rolls and asks for at most 0.9 of the cone
bool Followable(const PushPlan& plan) { return plan.fits_face && plan.capacity_share <= 0.9; }
}  // namespace

geometry::Pose2 PoseTracker::Recorrected(const geometry::Pose2& X, const Eigen::Vector4d& from,
                                         const Eigen::Vector4d& to) {
  const Eigen::Vector2d dp = CameraBiasAt(from, X.translation()) - CameraBiasAt(to, X.translation());
  return geometry::Pose2(X.translation() + dp, X.theta() - (to(2) - from(2)));
}

PoseTracker::PoseTracker(const models::BoxModel& model, const Params& params) : model_(model), params_(params) {
  const double b2 = params_.bias_prior_std_m * params_.bias_prior_std_m;
  const double y2 = params_.yaw_bias_prior_std_rad * params_.yaw_bias_prior_std_rad;
  cov_ = Eigen::Vector4d(b2, b2, y2, params_.face_offset_prior_std_m * params_.face_offset_prior_std_m).asDiagonal();
}

void PoseTracker::Propagate(double t_s, const Eigen::Vector2d& p_WF, const Eigen::Vector2d& v_WF, double radius_m,
                            bool touching, int face_edge) {
  const double dt = t_s - t_;
  if (!(dt > 0.0)) return;
  t_ = t_s;
  if (!initialized_) return;
  if (touching && p_WF.allFinite() && v_WF.allFinite()) {
    const Eigen::Vector2d p_OF = X_.TransformToChild(p_WF);
    const geometry::BoundaryPoint bp = model_.support_O().ContactPoint(p_OF, face_edge);
    // the finger centre's signed distance from the believed outline; inside it is possible when the real box is
    // smaller than believed
    const double sd = bp.inside ? -bp.distance : bp.distance;
    const bool on_edge = bp.edge_param > 0.0 && bp.edge_param < 1.0;
    if (on_edge && std::abs(sd - radius_m - state_(3)) < 0.5 * radius_m + 0.01) {
      if (bp.edge != face_edge_) {
        // a new face: its size error is unknown again
        face_edge_ = bp.edge;
        state_(3) = 0.0;
        cov_.row(3).setZero();
        cov_.col(3).setZero();
        cov_(3, 3) = params_.face_offset_prior_std_m * params_.face_offset_prior_std_m;
      }
      const Eigen::Vector2d n_in = -bp.normal;
      const Eigen::Vector2d v_F_O = X_.RotateToChild(v_WF);
      if (v_F_O.dot(n_in) > 0.0) {
        const mechanics::PushResult push =
            model_.sliding().CalcPush(bp.point, n_in, v_F_O, model_.params().mu_finger.mu_kinetic);
        X_ = X_.Integrate(push.V_WO_O, dt);
      }
      // the force sensor says the finger touches: its (proprioceptive, precise) centre is one radius from the real
      // face, so z = sd − r − δ̂ = (δ − δ̂) − (b(p) − b̂(p))·n with the camera error b(p) = t + φ ẑ × p at the
      // object's position p. Kalman update of (t̂, φ̂, δ̂); the estimate (and its history, predicted in the same
      // frame) moves by the change of the correction
      const Eigen::Vector2d n_W = X_.RotateToParent(bp.normal);
      const Eigen::Vector2d p_W = X_.translation();
      const Eigen::Vector4d H(-n_W.x(), -n_W.y(), -n_W.dot(Eigen::Vector2d(-p_W.y(), p_W.x())), 1.0);
      const double walk = params_.bias_walk_std_m * params_.bias_walk_std_m;
      cov_ += Eigen::Vector4d(walk, walk, walk / (0.5 * 0.5), walk).asDiagonal().toDenseMatrix();
      const Eigen::Vector4d PH = cov_ * H;
      const double S = H.dot(PH) + params_.bias_touch_std_m * params_.bias_touch_std_m;
      const Eigen::Vector4d K = PH / S;
      const double z = sd - radius_m - state_(3);
      const Eigen::Vector4d delta = K * z;
      const Eigen::Vector4d before = state_;
      state_ += delta;
      cov_ -= K * PH.transpose();
      cov_ = 0.5 * (cov_ + cov_.transpose());
      // the stored estimates keep the correction they were made with and are moved to the present one when a
      // frame is compared with them (Corrected): O(1) per touch
      X_ = Recorrected(X_, before, state_);
    }
  }
  head_ = (head_ + 1) % kHistory;
  history_[head_] = Entry{t_, X_, state_};
  size_ = std::min(size_ + 1, kHistory);
}

void PoseTracker::OnCamera(const sim::CameraReading& raw) {
  if (!raw.X_WO.vector().allFinite()) return;
  sim::CameraReading frame = raw;
  frame.X_WO = geometry::Pose2(raw.X_WO.translation() - CameraBiasAt(state_, raw.X_WO.translation()),
                               raw.X_WO.theta() - state_(2));
  if (!initialized_) {
    initialized_ = true;
    X_ = frame.X_WO;
    t_ = std::max(t_, frame.stamp_s);
    head_ = 0;
    size_ = 1;
    history_[0] = Entry{t_, X_, state_};
    return;
  }
  // the estimate at the frame's stamp: the newest history entry not after it
  int idx = head_;
  for (int i = 0; i < size_; ++i) {
    const int j = (head_ - i + kHistory) % kHistory;
    idx = j;
    if (history_[j].t <= frame.stamp_s) break;
  }
  const geometry::Pose2 X_then = Recorrected(history_[idx].X, history_[idx].state, state_);
  const Eigen::Vector2d e_p = frame.X_WO.translation() - X_then.translation();
  const double e_yaw = geometry::WrapAngle(frame.X_WO.theta() - X_then.theta());
  if (e_p.norm() > params_.gate_position_m || std::abs(e_yaw) > params_.gate_yaw_rad) {
    if (++consecutive_outliers_ < params_.outliers_to_reset) {
      ++rejected_;
      return;
    }
    // several in a row: the object moved unexpectedly. Re-seed with the frame plus the motion predicted since it
    consecutive_outliers_ = 0;
    ++resets_;
    const geometry::Pose2 since = X_then.Inverse() * X_;
    X_ = frame.X_WO * since;
    for (int i = 0; i < size_; ++i) history_[(head_ - i + kHistory) % kHistory] = Entry{t_, X_, state_};
    return;
  }
  consecutive_outliers_ = 0;
  const Eigen::Vector2d dp = params_.position_gain * e_p;
  const double dyaw = params_.yaw_gain * e_yaw;
  // the same correction for the present and for every entry after the stamp (they were predicted from that past)
  for (int i = 0; i < size_; ++i) {
    Entry& e = history_[(head_ - i + kHistory) % kHistory];
    if (e.t < frame.stamp_s) break;
    e.X = geometry::Pose2(e.X.translation() + dp, e.X.theta() + dyaw);
  }
  X_ = geometry::Pose2(X_.translation() + dp, X_.theta() + dyaw);
}

// ---- task ----

const char* ToString(PoseEstimator estimator) {
  switch (estimator) {
    case PoseEstimator::kTracker: return "tracker";
    case PoseEstimator::kFilter: return "filter";
    case PoseEstimator::kCamera: return "camera";
  }
  return "?";
}

PoseEstimator ParsePoseEstimator(const std::string& name) {
  for (PoseEstimator e : {PoseEstimator::kTracker, PoseEstimator::kFilter, PoseEstimator::kCamera}) {
    if (name == ToString(e)) return e;
  }
  throw std::invalid_argument("unknown pose estimator '" + name + "' (tracker, filter or camera)");
}

const char* ToString(TaskPhase phase) {
  switch (phase) {
    case TaskPhase::kWaitForCamera: return "wait_for_camera";
    case TaskPhase::kToPreContact: return "to_pre_contact";
    case TaskPhase::kApproach: return "approach";
    case TaskPhase::kPush: return "push";
    case TaskPhase::kBackOff: return "back_off";
    case TaskPhase::kRetreat: return "retreat";
    case TaskPhase::kDone: return "done";
  }
  return "?";
}

TurnGainEstimator::TurnGainEstimator(const Params& params) : params_(params) {
  const auto positive = [](double v) { return std::isfinite(v) && v > 0.0; };
  if (!(positive(params.prior_gain_std) && positive(params.yaw_noise_std_rad) && positive(params.memory_s) &&
        positive(params.gate_rad) && positive(params.min_gain) && params.min_gain <= 1.0 && params.max_gain >= 1.0 &&
        std::isfinite(params.max_gain) && positive(params.prior_point_std) && positive(params.lateral_noise_std_m) &&
        positive(params.point_memory_s) && positive(params.point_lag_s) && positive(params.point_gate_m) &&
        positive(params.min_point_gain) && params.min_point_gain <= 1.0 && params.max_point_gain >= 1.0 &&
        std::isfinite(params.max_point_gain))) {
    throw std::invalid_argument(
        "TurnGainEstimator: prior_gain_std, yaw_noise_std_rad, memory_s, gate_rad, prior_point_std, "
        "lateral_noise_std_m, point_memory_s, point_lag_s and point_gate_m must be finite and > 0, "
        "0 < min_gain <= 1 <= max_gain and 0 < min_point_gain <= 1 <= max_point_gain finite");
  }
}

ContactSmoother::ContactSmoother(const Params& params) : params_(params) {
  if (!(std::isfinite(params.time_constant_s) && params.time_constant_s >= 0.0 && std::isfinite(params.snap_m) &&
        params.snap_m > 0.0)) {
    throw std::invalid_argument("ContactSmoother: time_constant_s must be finite and >= 0 and snap_m finite and > 0, "
                                "got " + internal::Str(params.time_constant_s) + " and " +
                                internal::Str(params.snap_m));
  }
}

Eigen::Vector2d ContactSmoother::Update(double t_s, const geometry::Pose2& X_WO, const Eigen::Vector2d& p_WF,
                                        bool touching, const geometry::Polygon& outline, double finger_radius_m,
                                        int edge) {
  const bool finite = std::isfinite(t_s) && X_WO.translation().allFinite() && std::isfinite(X_WO.theta()) &&
                      p_WF.allFinite() && std::isfinite(finger_radius_m);
  if (!touching || !finite || params_.time_constant_s <= 0.0) {
    valid_ = false;
    return p_WF;
  }
  const Eigen::Vector2d p_OF = X_WO.TransformToChild(p_WF);
  const geometry::BoundaryPoint bp = outline.ContactPoint(p_OF, edge);
  const Eigen::Vector2d t_O(-bp.normal.y(), bp.normal.x());  // ẑ × n, n the outward normal
  if (valid_ && bp.edge == edge_) {
    // the roll: a sphere at rest in W, seen from an object that turned by Δθ, moves by −ρ Δθ along t
    p_OF_ -= finger_radius_m * geometry::WrapAngle(X_WO.theta() - theta_) * t_O;
    const double along = t_O.dot(p_OF - p_OF_);
    if (std::abs(along) > params_.snap_m) {
      valid_ = false;
      ++restarts_;
    } else {
      const double a = 1.0 - std::exp(-std::max(0.0, t_s - t_) / params_.time_constant_s);
      p_OF_ += a * along * t_O + bp.normal.dot(p_OF - p_OF_) * bp.normal;
    }
  } else {
    valid_ = false;
  }
  if (!valid_) {
    valid_ = true;
    edge_ = bp.edge;
    p_OF_ = p_OF;
  }
  t_ = t_s;
  theta_ = X_WO.theta();
  return X_WO * p_OF_;
}

void TurnGainEstimator::Propagate(double t_s, double omega_model_radps, bool pushing, double point_distance_m,
                                  double h_angle_rad) {
  const double dt = size_ > 0 ? std::max(0.0, t_s - t_) : 0.0;
  t_ = t_s;
  if (!std::isfinite(omega_model_radps) || !std::isfinite(point_distance_m) || !std::isfinite(h_angle_rad)) {
    pushing = false;
  }
  if (pushing && !pushing_) ++stretch_;  // a new stretch of pushing begins at this step
  if (pushing && pushing_) integral_ += omega_model_radps * dt;
  pushing_ = pushing;
  history_[static_cast<std::size_t>(head_)] =
      Entry{t_s, integral_, pushing ? stretch_ : -1, point_distance_m, h_angle_rad};
  head_ = (head_ + 1) % kHistory;
  size_ = std::min(size_ + 1, kHistory);
}

bool TurnGainEstimator::Lookup(double t, double& integral, int& stretch, const Entry** entry) const {
  // newest first: the two entries around t
  for (int k = 0; k + 1 < size_; ++k) {
    const Entry& later = history_[static_cast<std::size_t>((head_ - 1 - k + 2 * kHistory) % kHistory)];
    const Entry& earlier = history_[static_cast<std::size_t>((head_ - 2 - k + 2 * kHistory) % kHistory)];
    if (earlier.t <= t && t <= later.t) {
      if (earlier.stretch < 0 || earlier.stretch != later.stretch) return false;
      const double span = later.t - earlier.t;
      const double w = span > 0.0 ? (t - earlier.t) / span : 1.0;
      integral = earlier.integral + w * (later.integral - earlier.integral);
      stretch = later.stretch;
      if (entry != nullptr) *entry = &later;
      return true;
    }
    if (earlier.t < t) return false;
  }
  return false;
}

void TurnGainEstimator::OnCamera(double stamp_s, double yaw_rad) {
  double integral = 0.0;
  int stretch = -1;
  if (!std::isfinite(stamp_s) || !std::isfinite(yaw_rad) || !Lookup(stamp_s, integral, stretch)) {
    anchor_valid_ = false;
    return;
  }
  if (anchor_valid_ && anchor_stretch_ == stretch && stamp_s > anchor_t_) {
    const double d_pred = integral - anchor_integral_;
    const double d_meas = geometry::WrapAngle(yaw_rad - anchor_yaw_);
    if (std::abs(d_meas - gain_ * d_pred) > params_.gate_rad) {
      // an outlier, or the object was moved: this frame neither counts nor anchors (the next one does)
      ++rejected_;
      anchor_valid_ = false;
      return;
    }
    const double lambda = std::exp(-(stamp_s - anchor_t_) / params_.memory_s);
    s_pp_ = lambda * s_pp_ + d_pred * d_pred;
    s_mp_ = lambda * s_mp_ + d_meas * d_pred;
    const double w0 = 2.0 * params_.yaw_noise_std_rad * params_.yaw_noise_std_rad /
                      (params_.prior_gain_std * params_.prior_gain_std);
    gain_ = std::clamp((w0 + s_mp_) / (w0 + s_pp_), params_.min_gain, params_.max_gain);
    ++pairs_;
  }
  anchor_valid_ = true;
  anchor_t_ = stamp_s;
  anchor_yaw_ = yaw_rad;
  anchor_integral_ = integral;
  anchor_stretch_ = stretch;
}

void TurnGainEstimator::OnCamera(double stamp_s, const geometry::Pose2& X_WO) {
  const int rejected_before = rejected_;
  OnCamera(stamp_s, X_WO.theta());
  if (rejected_ > rejected_before) {
    // the yaw jumped (a poke, a camera outlier): no pair may span this frame; the pairing starts again after it
    point_frames_ = 0;
    return;
  }
  double integral = 0.0;
  int stretch = -1;
  const Entry* entry = nullptr;
  if (!std::isfinite(stamp_s) || !X_WO.vector().allFinite() || !Lookup(stamp_s, integral, stretch, &entry) ||
      !(stamp_s > point_t_)) {
    return;
  }
  // the running lateral travel of O across the push direction at the mean yaw of each frame interval (Y), the
  // model's for the measured turn (X) and for the model's own turn (Z, free of the camera's noise: the instrument),
  // continued along a stretch
  const bool same_stretch = point_frames_ > 0 && stretch == point_stretch_;
  PointFrame f{stamp_s, 0.0, 0.0, 0.0, stretch};
  if (same_stretch) {
    const PointFrame& last = point_ring_[static_cast<std::size_t>((point_head_ - 1 + kPointFrames) % kPointFrames)];
    const double dtheta = geometry::WrapAngle(X_WO.theta() - point_yaw_);
    const double psi = point_yaw_ + 0.5 * dtheta + entry->h_angle;
    const Eigen::Vector2d h_perp_W(-std::sin(psi), std::cos(psi));
    f.y = last.y + (X_WO.translation() - point_p_).dot(h_perp_W);
    f.x = last.x - entry->point_distance * dtheta;
    f.z = last.z - entry->point_distance * (integral - point_integral_);
  } else {
    point_frames_ = 0;
  }
  point_ring_[static_cast<std::size_t>(point_head_)] = f;
  point_head_ = (point_head_ + 1) % kPointFrames;
  point_frames_ = std::min(point_frames_ + 1, kPointFrames);
  point_stretch_ = stretch;
  point_t_ = stamp_s;
  point_yaw_ = X_WO.theta();
  point_p_ = X_WO.translation();
  point_integral_ = integral;
  // pair with the newest frame at least point_lag_s older of the same stretch: ΔY = q ΔX over the lag, by
  // instrumental variables (X carries the camera's yaw noise, which would shrink a least-squares q towards 0 when
  // the object turns little), with the prior q = 1 ± prior_point_std: q̂ = (Σ λ ΔZ ΔY + w₀)/(Σ λ ΔZ ΔX + w₀)
  const PointFrame* old = nullptr;
  for (int k = 1; k < point_frames_; ++k) {
    const int i = (point_head_ - 1 - k + 2 * kPointFrames) % kPointFrames;
    const PointFrame& g = point_ring_[static_cast<std::size_t>(i)];
    if (stamp_s - g.t >= params_.point_lag_s) {
      old = &g;
      break;
    }
  }
  if (old == nullptr) return;
  const double dy = f.y - old->y, dx = f.x - old->x, dz = f.z - old->z;
  if (std::abs(dy - point_gain_ * dx) > params_.point_gate_m) {
    ++point_rejected_;  // a poke, an outlier, a slipping finger within the lag: this pair does not count
    return;
  }
  const double w0 = params_.lateral_noise_std_m * params_.lateral_noise_std_m /
                    (params_.prior_point_std * params_.prior_point_std);
  const double lambda = std::exp(-(stamp_s - point_pair_t_) / params_.point_memory_s);
  point_pair_t_ = stamp_s;
  szx_ = lambda * szx_ + dz * dx;
  szy_ = lambda * szy_ + dz * dy;
  point_gain_ = szx_ + w0 > 0.1 * w0
                    ? std::clamp((szy_ + w0) / (szx_ + w0), params_.min_point_gain, params_.max_point_gain)
                    : point_gain_;
  ++point_pairs_;
}

PushTask::PushTask(const models::BoxModel& believed, const geometry::Pose2& X_WG, const PushTaskParams& params)
    : model_(believed),
      X_WG_(X_WG),
      params_(params),
      controller_(believed, params.controller),
      tracker_(believed, params.tracker),
      filter_(believed, params.filter),
      camera_(believed),
      turn_gain_(params.turn_gain),
      X_WWhat_(params.camera_calibration.Inverse()),
      contact_(params.contact_smoothing) {}

void UseCameraCalibration(PushTaskParams& params, const geometry::Pose2& X_hatW_W, double residual_std_m,
                          double residual_std_rad) {
  if (!X_hatW_W.vector().allFinite()) throw std::invalid_argument("the camera calibration must be finite");
  if (!(std::isfinite(residual_std_m) && residual_std_m > 0.0) ||
      !(std::isfinite(residual_std_rad) && residual_std_rad > 0.0)) {
    throw std::invalid_argument("the camera calibration's residual stds must be finite and > 0, got " +
                                std::to_string(residual_std_m) + " m, " + std::to_string(residual_std_rad) + " rad");
  }
  params.camera_calibration = X_hatW_W;
  params.tracker.bias_prior_std_m = residual_std_m;
  params.tracker.yaw_bias_prior_std_rad = residual_std_rad;
  params.filter.bias_prior_std_m = residual_std_m;
  params.filter.yaw_bias_prior_std_rad = residual_std_rad;
}

int PushTask::faces_touched() const { return std::popcount(faces_mask_); }

void PushTask::Replace(int edge, double t_s, bool disturbed) {
  turn_gain_.Interrupt();
  // after a disturbance: how to push on this face from the new pose, if a planner was given
  if (disturbed && params_.choose_on_face) {
    if (const std::optional<FaceChoice> choice = params_.choose_on_face(estimate(), edge)) {
      params_.face_edge = edge;
      params_.push_angle_rad = choice->push_angle_rad;
      params_.controller.homing_gain = choice->homing_gain;
      params_.controller.guidance = choice->guidance;
      controller_ = PushController(model_, params_.controller);
      ++face_choices_;
      last_face_choice_ = choice;
    }
  }
  // a new point on the same face (one face per push), with the planned lean of the push line
  if (params_.controller.guidance == Guidance::kPlannedPath) {
    point_ = controller_.ChoosePushingPoint(estimate(), X_WG_, params_.finger_radius_m, nullptr, edge);
  } else {
    point_ = CalcPushingPointOnFace(model_.support_O(), edge, params_.face_edge == edge ? params_.push_angle_rad : 0.0,
                                    params_.controller.corner_margin_m);
  }
  phase_ = TaskPhase::kBackOff;
  phase_start_s_ = t_s;
  back_off_from_W_ = p_WF_.head<2>();
  back_off_dir_W_ = -estimate().RotateToParent(point_->n_in_O);
}

void PushTask::Plan(double t_s, bool keep_unless_no_longer) {
  plan_time_s_ = t_s;
  if (params_.controller.guidance != Guidance::kPlannedPath) {
    plan_ = PushPlan{};
    return;
  }
  const geometry::Pose2& X = estimate();
  const geometry::BoundaryPoint bp = model_.support_O().NearestBoundaryPoint(X.TransformToChild(p_WF_.head<2>()));
  // a periodic re-plan keeps the plan's share of the cone and lead-in (a tighter path would be shorter, and would
  // eat the margin the feedback needs); a first plan or one after a disturbance takes the best
  PushPlan plan = keep_unless_no_longer && plan_.valid
                      ? controller_.PlanPath(X, bp.point, X_WG_, params_.finger_radius_m, plan_.curvature_share,
                                             plan_.lead_in_m)
                      : controller_.PlanBestPath(X, bp.point, X_WG_, params_.finger_radius_m);
  // a periodic re-plan follows the contact and the estimate; it must not add a detour the old plan did not have
  // (a loop chosen on noise near the goal): then the old plan is tracked on
  if (keep_unless_no_longer && plan_.valid && plan.valid &&
      (plan.path.length_m() > plan_.path.length_m() - path_s_ + kReplanSlack_m || !Followable(plan))) {
    return;
  }
  plan_ = plan;
  path_s_ = 0.0;
}

void PushTask::Finish(const std::string& reason, double t_s) {
  end_reason_ = reason;
  phase_ = TaskPhase::kRetreat;
  phase_start_s_ = t_s;
  retreat_from_W_ = p_WF_.head<2>();
  // back off against the pushing direction (the face's inward normal in W), or straight back if unknown
  Eigen::Vector2d dir = -command_.head<2>();
  if (point_) {
    const Eigen::Vector2d p_OF = estimate().TransformToChild(p_WF_.head<2>());
    const geometry::BoundaryPoint bp = model_.support_O().NearestBoundaryPoint(p_OF);
    dir = estimate().RotateToParent(bp.normal);
  }
  retreat_dir_W_ = dir.norm() > 0.0 ? Eigen::Vector2d(dir.normalized()) : Eigen::Vector2d::Zero();
}

bool PushTask::TransitIsClear(const geometry::Pose2& X, const Eigen::Vector2d& from_W,
                              const Eigen::Vector2d& to_W) const {
  // the finger's centre along the straight line, every 5 mm: it must keep half the standoff off the believed outline
  const double min_gap = params_.finger_radius_m + 0.5 * params_.standoff_m;
  const double length = (to_W - from_W).norm();
  const int n = std::clamp(static_cast<int>(std::ceil(length / 0.005)), 1, 400);
  for (int i = 0; i <= n; ++i) {
    const Eigen::Vector2d p_O = X.TransformToChild(from_W + (to_W - from_W) * (static_cast<double>(i) / n));
    const geometry::BoundaryPoint bp = model_.support_O().NearestBoundaryPoint(p_O);
    if (bp.inside || bp.distance < min_gap) return false;
  }
  return true;
}

Eigen::Vector2d PushTask::DetourVelocity(const geometry::Pose2& X, const Eigen::Vector2d& p_WF,
                                         const Eigen::Vector2d& target_W) {
  // around the believed outline at the pre-contact point's distance: along the outline (the shorter way round,
  // chosen once per transit), with a radial term that holds the distance; a finger inside it (a bump) moves out
  const Eigen::Vector2d p_OF = X.TransformToChild(p_WF);
  const geometry::BoundaryPoint bp = model_.support_O().NearestBoundaryPoint(p_OF);
  Eigen::Vector2d n_O = bp.inside || bp.distance < 1e-9 ? bp.normal : Eigen::Vector2d((p_OF - bp.point).normalized());
  const double gap = bp.inside ? -bp.distance : bp.distance;
  const double wanted = params_.finger_radius_m + params_.standoff_m;
  if (detour_sign_ == 0) {
    const Eigen::Vector2d to_target_O = X.TransformToChild(target_W);
    const double turn = geometry::WrapAngle(std::atan2(to_target_O.y(), to_target_O.x()) -
                                            std::atan2(p_OF.y(), p_OF.x()));
    detour_sign_ = turn >= 0.0 ? 1 : -1;
  }
  const Eigen::Vector2d tangent_O = static_cast<double>(detour_sign_) * Eigen::Vector2d(-n_O.y(), n_O.x());
  const Eigen::Vector2d v_O = gap < params_.finger_radius_m
                                  ? n_O
                                  : Eigen::Vector2d(tangent_O + 2.0 * (wanted - gap) / wanted * n_O);
  return X.RotateToParent(v_O.normalized());
}

Eigen::Vector3d PushTask::Update(double t_s, const std::optional<sim::ForceReading>& force,
                                 const std::optional<sim::FingerReading>& finger_in,
                                 const std::optional<sim::CameraReading>& camera) {
  const double dt = std::max(0.0, t_s - last_t_);
  last_t_ = t_s;
  // a finger reading is used when it is finite and its sequence advances (a frozen sensor repeats it); a reading
  // not used is as if none had come
  std::optional<sim::FingerReading> finger;
  if (finger_in) {
    const bool finite = finger_in->p_WF.allFinite() && finger_in->v_WF.allFinite();
    const bool advances = !have_finger_sequence_ || finger_in->sequence > last_finger_sequence_;
    if (finite && advances) {
      finger = finger_in;
      last_finger_sequence_ = finger_in->sequence;
      have_finger_sequence_ = true;
      last_finger_fresh_s_ = t_s;
    } else {
      ++readings_rejected_;
    }
  }
  if (finger) {
    p_WF_ = finger->p_WF;
    v_WF_ = finger->v_WF;
    have_finger_ = true;
  }
  // the boundary: a force reading is used when it is finite and fresh (its sequence advances, and it does not
  // repeat the last value exactly for frozen_force_readings readings: a noisy sensor never does)
  bool force_fresh = false;
  if (force) {
    if (!force->f_W.allFinite() || !std::isfinite(force->stamp_s)) {
      ++readings_rejected_;
    } else {
      const bool advances = !have_force_sequence_ || force->sequence > last_force_sequence_;
      force_repeats_ = force->f_W == last_force_raw_ ? force_repeats_ + 1 : 0;
      last_force_raw_ = force->f_W;
      const bool frozen = params_.frozen_force_readings > 0 && force_repeats_ >= params_.frozen_force_readings;
      if (advances) {
        last_force_sequence_ = force->sequence;
        have_force_sequence_ = true;
      }
      force_fresh = advances && !frozen;
      if (force_fresh) {
        last_force_fresh_s_ = t_s;
      } else {
        ++readings_rejected_;
      }
    }
  }
  if (force_fresh) {
    // tare while the finger is surely free (before the approach), then touch = a force above the threshold
    // … and only with readings near the tare so far: a bump into the object on the way to the pre-contact point
    // must not be averaged in (a tare off by the bump's force reads touch when there is none)
    const bool free_phase = phase_ == TaskPhase::kWaitForCamera || phase_ == TaskPhase::kToPreContact;
    const bool near_tare = tare_samples_ < kTareSettleSamples ||
                           (force->f_W - tare_N_).head<2>().norm() < params_.touch_force_N;
    if (free_phase && near_tare) {
      ++tare_samples_;
      tare_N_ += (force->f_W - tare_N_) / static_cast<double>(tare_samples_);
    }
    force_N_ = force->f_W - tare_N_;
    touching_ = force_N_.head<2>().norm() > params_.touch_force_N;
    if (touching_) last_touch_s_ = t_s;
  }
  // a camera frame is used when its pose and stamp are finite, it is newer than the last one used (a frozen
  // camera repeats its stamp, a clock that jumped back gives older ones) and not from the future (a clock that
  // jumped ahead)
  const bool camera_ok = camera && std::isfinite(camera->stamp_s) && camera->X_WO.vector().allFinite() &&
                         camera->stamp_s > last_camera_stamp_s_ && camera->stamp_s <= t_s + params_.max_camera_lead_s;
  if (camera && !camera_ok) ++readings_rejected_;
  if (camera_ok) {
    last_camera_stamp_s_ = camera->stamp_s;
    last_camera_accept_s_ = t_s;
    sim::CameraReading frame = *camera;
    frame.X_WO = X_WWhat_ * frame.X_WO;  // the measured calibration removed (identity without one)
    tracker_.OnCamera(frame);
    filter_.OnCamera(frame);
    camera_.OnCamera(frame);
    if (params_.adapt_turn_gain && params_.adapt_point) {
      turn_gain_.OnCamera(frame.stamp_s, frame.X_WO);
    } else if (params_.adapt_turn_gain) {
      turn_gain_.OnCamera(frame.stamp_s, frame.X_WO.theta());
    }
  }
  if (finger) {
    // the face the finger pushes, once it approaches it: the contact is there even where the believed outline (a
    // size error) puts another face nearer the finger
    const int pushed_face =
        point_ && (phase_ == TaskPhase::kApproach || phase_ == TaskPhase::kPush) ? point_->edge : -1;
    tracker_.Propagate(t_s, p_WF_.head<2>(), v_WF_.head<2>(), params_.finger_radius_m,
                       touching_ && phase_ == TaskPhase::kPush, pushed_face);
    if (have_finger_) {
      prediction::FingerInput in;
      in.t_s = t_s;
      in.p_WF = p_WF_.head<2>();
      in.v_WF = v_WF_.head<2>();
      in.f_W = force_N_.head<2>();
      in.radius_m = params_.finger_radius_m;
      in.touching = touching_ && phase_ != TaskPhase::kWaitForCamera && phase_ != TaskPhase::kToPreContact;
      in.face_edge = pushed_face;
      filter_.Propagate(in);
      camera_.Propagate(in);
    }
  }
  if (phase_ == TaskPhase::kPush) push_time_s_ += dt;
  if (finger && params_.adapt_turn_gain && EstimatorReady()) {
    // the turn the law's model predicts for the finger's measured motion at the estimated contact, while it pushes
    const geometry::Pose2& X_now = estimate();
    const bool pushing = phase_ == TaskPhase::kPush && touching_ && last_.status == PushStatus::kPushing;
    const Eigen::Vector2d p_OF = X_now.TransformToChild(p_WF_.head<2>());
    const int edge = point_ ? point_->edge : -1;
    const double omega =
        pushing ? controller_.ModelTurnRate(p_OF, X_now.RotateToChild(v_WF_.head<2>()), edge) : 0.0;
    double h_angle = 0.0;
    const double point_distance = pushing ? controller_.ModelPointDistance(p_OF, &h_angle, edge) : 0.0;
    turn_gain_.Propagate(t_s, omega, pushing, point_distance, h_angle);
    controller_.set_turn_gain(turn_gain_.gain());
    if (params_.adapt_point) controller_.set_point_gain(turn_gain_.point_gain());
  }
  if (phase_ != TaskPhase::kDone && phase_ != TaskPhase::kRetreat && t_s >= params_.time_limit_s) {
    Finish("time_limit", t_s);
  }
  // the watchdogs and the force limit, once the finger moves toward the object: stop, then retreat
  const bool near_object =
      phase_ == TaskPhase::kApproach || phase_ == TaskPhase::kPush || phase_ == TaskPhase::kBackOff;
  if (near_object) {
    if (t_s - last_finger_fresh_s_ > params_.finger_watchdog_s) {
      // no retreat: it would be a move blind to where the finger is
      Finish("finger_stale", t_s);
      phase_ = TaskPhase::kDone;
      command_.setZero();
      return command_;
    }
    if (t_s - last_camera_accept_s_ > params_.camera_watchdog_s) {
      Finish("camera_stale", t_s);
    } else if (t_s - last_force_fresh_s_ > params_.force_watchdog_s) {
      Finish("force_stale", t_s);
    } else if (force_N_.head<2>().norm() > params_.max_force_N) {
      Finish("force_limit", t_s);
    }
  }
  // the law runs when a finger reading arrives (the robot's state rate); the command is held in between
  if (!finger && phase_ != TaskPhase::kDone) return command_;

  const geometry::Pose2& X = estimate();
  const double r = params_.finger_radius_m;
  command_.setZero();
  switch (phase_) {
    case TaskPhase::kWaitForCamera:
      if (EstimatorReady() && have_finger_) {
        if (params_.face_edge >= 0) {
          point_ = CalcPushingPointOnFace(model_.support_O(), params_.face_edge, params_.push_angle_rad,
                                          params_.controller.corner_margin_m);
        } else if (params_.controller.guidance == Guidance::kPlannedPath || params_.choose_point_by_plan) {
          point_ = controller_.ChoosePushingPoint(X, X_WG_, params_.finger_radius_m);
        } else {
          point_ = controller_.InitialPushingPoint(X, X_WG_.translation());
        }
        phase_ = TaskPhase::kToPreContact;
        phase_start_s_ = t_s;
        detour_sign_ = 0;
      }
      break;
    case TaskPhase::kToPreContact: {
      const Eigen::Vector2d target = X * (point_->p_OC - point_->n_in_O * (r + params_.standoff_m));
      const Eigen::Vector2d to_go = target - p_WF_.head<2>();
      const double dist = to_go.norm();
      if (dist < 1e-3) {
        phase_ = TaskPhase::kApproach;
        phase_start_s_ = t_s;
        break;
      }
      const double speed = std::min(params_.travel_speed_mps, 4.0 * dist);
      if (TransitIsClear(X, p_WF_.head<2>(), target)) {
        command_.head<2>() = to_go / dist * speed;
        break;
      }
      command_.head<2>() = DetourVelocity(X, p_WF_.head<2>(), target) * params_.travel_speed_mps;
      break;
    }
    case TaskPhase::kApproach: {
      if (touching_) {
        phase_ = TaskPhase::kPush;
        phase_start_s_ = t_s;
        last_touch_s_ = t_s;
        Plan(t_s);  // from where the object is at the touch, with the contact the finger really has
        break;
      }
      // straight along the face normal, holding the line through the contact point
      const Eigen::Vector2d n_W = X.RotateToParent(point_->n_in_O);
      const Eigen::Vector2d target = X * (point_->p_OC - point_->n_in_O * r);
      const Eigen::Vector2d off = target - p_WF_.head<2>();
      const Eigen::Vector2d lateral = off - off.dot(n_W) * n_W;
      command_.head<2>() = n_W * params_.approach_speed_mps + 4.0 * lateral;
      break;
    }
    case TaskPhase::kPush: {
      if (!touching_ && t_s - last_touch_s_ > params_.lost_contact_s) {
        if (++reapproaches_ > params_.max_reapproaches) {
          Finish("lost_contact", t_s);
          break;
        }
        const Eigen::Vector2d p_OF = X.TransformToChild(p_WF_.head<2>());
        const geometry::BoundaryPoint bp = model_.support_O().NearestBoundaryPoint(p_OF);
        // shoved away from the face (or the object pushed from it): the point it would come back to is wherever the
        // shove left it, maybe by a corner; choose the point and the push again, as after a poke
        if ((p_OF - bp.point).norm() - r > params_.replace_after_loss_gap_m &&
            replacements_ < params_.max_replacements) {
          ++replacements_;
          Replace(point_->edge, t_s, /*disturbed=*/true);
          break;
        }
        // approach again where the finger is now on the same face
        if (bp.edge == point_->edge) point_->p_OC = bp.point;
        phase_ = TaskPhase::kApproach;
        phase_start_s_ = t_s;
        break;
      }
      // a poke (the tracker re-seeded) or a contact that drifted out of the cone's usable part: re-place the finger
      if (EstimatorResets() != tracker_resets_seen_ && replacements_ < params_.max_replacements) {
        tracker_resets_seen_ = EstimatorResets();
        ++replacements_;
        Replace(point_->edge, t_s, /*disturbed=*/true);
        break;
      }
      if (plan_.valid && t_s - plan_time_s_ >= params_.replan_period_s &&
          plan_.path.length_m() - path_s_ > plan_.lead_in_m + params_.controller.near_distance_m) {
        Plan(t_s, /*keep_unless_no_longer=*/true);
      }
      // the contact on the face being pushed, the finger's roll smoothing the estimate's error along it
      const Eigen::Vector2d p_WF_law =
          contact_.Update(t_s, X, p_WF_.head<2>(), touching_, model_.support_O(), r, point_->edge);
      last_ = controller_.Compute(X, p_WF_law, r, X_WG_, FaceOffset(), &plan_, &path_s_, point_->edge);
      if (last_.on_path && replans_ < params_.max_replans &&
          (std::abs(last_.path_lateral_m) > params_.replan_lateral_m ||
           std::abs(last_.path_heading_rad) > params_.replan_heading_rad)) {
        ++replans_;
        Plan(t_s);
        // the box left its path: a new one that would roll the finger off the face or ask for more than the cone
        // (a loop of a whole turn, seen) is worse than none — the auxiliary direction steers from here
        if (plan_.valid && !Followable(plan_)) plan_ = PushPlan{};
        last_ = controller_.Compute(X, p_WF_law, r, X_WG_, FaceOffset(), &plan_, &path_s_, point_->edge);
      }
      if (last_.status == PushStatus::kPushing && touching_ && replacements_ < params_.max_replacements) {
        const double lean = PushLineLean(last_.p_OC, point_->n_in_O);  // the contact the law just found
        if (last_.edge == point_->edge &&
            lean > params_.replace_push_angle_share * controller_.ConeHalfAngle()) {
          ++replacements_;
          Replace(point_->edge, t_s);
          break;
        }
      }
      if (last_.status == PushStatus::kReached || last_.status == PushStatus::kPassed) {
        Finish(ToString(last_.status), t_s);
        break;
      }
      // the object is leaving: lost control (a box turned past what the law can bring back) — stop rather than push
      // it across the table
      {
        const double d = last_.position_error_m;
        min_goal_distance_m_ = std::min(min_goal_distance_m_, d);
        // the plan still to go counts only while the box is still near it: a box driven off its plan is not on a
        // loop that leads back
        const bool near_plan =
            plan_.valid && last_.on_path && std::abs(last_.path_lateral_m) < params_.leaving_margin_m;
        const double still_planned = near_plan ? plan_.path.length_m() - path_s_ : 0.0;
        if (d > min_goal_distance_m_ + params_.leaving_margin_m && d > still_planned + params_.leaving_margin_m) {
          Finish("leaving", t_s);
          break;
        }
      }
      if (last_.status == PushStatus::kNoContact) {
        // the estimate lost the finger: press on along the face normal at the slowest speed until the touch is
        // confirmed or lost
        command_.head<2>() = X.RotateToParent(point_->n_in_O) * params_.controller.min_speed_mps;
        break;
      }
      if (touching_ && last_.edge >= 0) faces_mask_ |= 1u << static_cast<unsigned>(last_.edge % 32);
      command_.head<2>() = last_.v_WF;
      break;
    }
    case TaskPhase::kBackOff: {
      if ((p_WF_.head<2>() - back_off_from_W_).norm() >= params_.standoff_m || t_s - phase_start_s_ > 3.0) {
        phase_ = TaskPhase::kToPreContact;
        phase_start_s_ = t_s;
        detour_sign_ = 0;
        break;
      }
      command_.head<2>() = back_off_dir_W_ * params_.approach_speed_mps * 2.0;
      break;
    }
    case TaskPhase::kRetreat: {
      if ((p_WF_.head<2>() - retreat_from_W_).norm() >= params_.retreat_m || t_s - phase_start_s_ > 3.0) {
        phase_ = TaskPhase::kDone;
        break;
      }
      // off an object pressed too hard at once: the finger's lag would keep pressing while a slow retreat builds up
      command_.head<2>() = retreat_dir_W_ * (end_reason_ == "force_limit" ? params_.force_limit_retreat_speed_mps
                                                                          : params_.approach_speed_mps * 2.0);
      break;
    }
    case TaskPhase::kDone:
      break;
  }
  // the workspace: a command that would carry the finger out of it soon stops the finger where it is
  if (phase_ != TaskPhase::kDone && have_finger_) {
    const Eigen::Vector2d next = p_WF_.head<2>() + params_.workspace_lookahead_s * command_.head<2>();
    if ((next.array() < params_.workspace_min_W_m.array()).any() ||
        (next.array() > params_.workspace_max_W_m.array()).any()) {
      if (phase_ != TaskPhase::kRetreat) Finish("workspace_limit", t_s);
      phase_ = TaskPhase::kDone;
      command_.setZero();
    }
  }
  return command_;
}

}  // namespace oms::control
