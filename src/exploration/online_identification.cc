#include "oms/exploration/online_identification.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include <ceres/ceres.h>

#include "oms/mechanics/ellipsoidal_limit_surface.h"
#include "oms/mechanics/planar_sliding.h"

namespace oms::exploration {

namespace {

constexpr int kNumParams = 4;  // c, μ, p_GO.x, p_GO.y

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.6g", v);
  return buf;
}

// fingertip centre at time t, linear between samples, held at the ends
Eigen::Vector2d FingerAt(const std::vector<double>& t_s, const std::vector<Eigen::Vector2d>& p, double t) {
  if (t <= t_s.front()) return p.front();
  if (t >= t_s.back()) return p.back();
  const auto it = std::upper_bound(t_s.begin(), t_s.end(), t);
  const std::size_t j = static_cast<std::size_t>(it - t_s.begin());
  const double a = (t - t_s[j - 1]) / (t_s[j] - t_s[j - 1]);
  return (1.0 - a) * p[j - 1] + a * p[j];
}

void CheckIncreasing(const std::vector<double>& t, const std::string& what) {
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (!std::isfinite(t[i])) throw std::invalid_argument(what + " time " + std::to_string(i) + " is not finite");
    if (i > 0 && !(t[i] > t[i - 1])) {
      throw std::invalid_argument(what + " times must increase, got " + Num(t[i - 1]) + " then " + Num(t[i]) +
                                  " s at sample " + std::to_string(i));
    }
  }
}

// the finger path of a push after the centred moving average (noise of a 100 Hz position reading would otherwise
// ratchet the object forward: the kinematic push follows the furthest the finger ever reached)
std::vector<Eigen::Vector2d> SmoothPath(const std::vector<Eigen::Vector2d>& p, int half_width) {
  const int n = static_cast<int>(p.size());
  std::vector<Eigen::Vector2d> out(p.size());
  for (int i = 0; i < n; ++i) {
    const int w = std::min({half_width, i, n - 1 - i});  // symmetric at the ends: no lag
    Eigen::Vector2d s = Eigen::Vector2d::Zero();
    for (int j = i - w; j <= i + w; ++j) s += p[static_cast<std::size_t>(j)];
    out[static_cast<std::size_t>(i)] = s / (2 * w + 1);
  }
  return out;
}

// the finger path from positions and velocities: a complementary filter, velocity for the motion and positions for
// the drift (a 0.2 mm position noise differenced at 100 Hz is a 28 mm/s velocity noise; the velocity reading's is
// 1 mm/s), run forward and backward and averaged so that neither direction lags
std::vector<Eigen::Vector2d> FusePath(const std::vector<double>& t, const std::vector<Eigen::Vector2d>& p,
                                      const std::vector<Eigen::Vector2d>& v, double beta) {
  const std::size_t n = p.size();
  std::vector<Eigen::Vector2d> fwd(n), bwd(n), out(n);
  fwd[0] = p[0];
  for (std::size_t k = 1; k < n; ++k) {
    const double dt = t[k] - t[k - 1];
    fwd[k] = beta * (fwd[k - 1] + 0.5 * (v[k] + v[k - 1]) * dt) + (1.0 - beta) * p[k];
  }
  bwd[n - 1] = p[n - 1];
  for (std::size_t k = n - 1; k-- > 0;) {
    const double dt = t[k + 1] - t[k];
    bwd[k] = beta * (bwd[k + 1] - 0.5 * (v[k] + v[k + 1]) * dt) + (1.0 - beta) * p[k];
  }
  for (std::size_t k = 0; k < n; ++k) out[k] = 0.5 * (fwd[k] + bwd[k]);
  return out;
}

// the path the replay follows: fused with the velocities when they were measured, else smoothed positions
std::vector<Eigen::Vector2d> FingerPath(const PushObservations& push, const IdentificationOptions& o) {
  if (!push.v_WF.empty()) return FusePath(push.t_finger_s, push.p_WF, push.v_WF, o.finger_velocity_blend);
  return SmoothPath(push.p_WF, o.finger_smoothing_half_width);
}

// one push prepared for the fit: the smoothed finger path and the windows of camera frames with contact
struct PreparedPush {
  const PushObservations* push = nullptr;
  std::vector<Eigen::Vector2d> p_WF_smooth;
  double base_radius_m = 0.0;  // largest distance of a vertex from the centroid
};

// the kinematic push replayed from frame `first` (pose X_WG) through frame `last`; calls out(k, X_WG) per frame
template <typename Out>
void Replay(const PushObservations& push, const std::vector<Eigen::Vector2d>& path, const SlidingParams& params,
            double max_step_m, int first, int last, geometry::Pose2 X_WG, Out&& out) {
  const mechanics::PlanarSlidingModel model(1.0, params.c_m);  // only c = m/f enters the kinematics
  const geometry::Pose2 X_GO(params.p_GO_m, 0.0), X_OG(-params.p_GO_m, 0.0);
  const double r = push.finger_radius_m;
  const std::vector<double>& tf = push.t_finger_s;
  out(first, X_WG);
  Eigen::Vector2d c0 = FingerAt(tf, path, push.t_camera_s[static_cast<std::size_t>(first)]);
  std::size_t j = static_cast<std::size_t>(
      std::upper_bound(tf.begin(), tf.end(), push.t_camera_s[static_cast<std::size_t>(first)]) - tf.begin());
  // one step of the finger from c0 to c1 (W): the object gives way by the depth it would otherwise be penetrated
  auto step = [&](const Eigen::Vector2d& c1) {
    const Eigen::Vector2d q_G = X_WG.TransformToChild(c1);
    const geometry::BoundaryPoint bp = push.outline_G.NearestBoundaryPoint(q_G);
    const double d = bp.inside ? -bp.distance : bp.distance;
    const double depth = r - d;
    if (depth > 0.0) {
      const Eigen::Vector2d n = -bp.normal;  // inward normal
      const Eigen::Vector2d delta = X_WG.RotateToChild(c1 - c0);
      const Eigen::Vector2d v_F = delta - delta.dot(n) * n + depth * n;
      const Eigen::Vector2d p_OC = bp.point - params.p_GO_m;
      const mechanics::PushResult res = model.CalcPush(p_OC, n, v_F, params.mu_finger);
      X_WG = (X_WG * X_GO).Integrate(res.V_WO_O, 1.0) * X_OG;
    }
    c0 = c1;
  };
  auto move_to = [&](const Eigen::Vector2d& target) {
    const double len = (target - c0).norm();
    const int n = std::max(1, static_cast<int>(std::ceil(len / max_step_m)));
    const Eigen::Vector2d start = c0;
    for (int s = 1; s <= n; ++s) step(start + (target - start) * (static_cast<double>(s) / n));
  };
  for (int k = first + 1; k <= last; ++k) {
    const double t_k = push.t_camera_s[static_cast<std::size_t>(k)];
    while (j < tf.size() && tf[j] < t_k) move_to(path[j++]);
    move_to(FingerAt(tf, path, t_k));
    out(k, X_WG);
  }
}

// whitened residual of a predicted pose against frame k
Eigen::Vector3d Residual(const PushObservations& push, const IdentificationOptions& o, int k,
                         const geometry::Pose2& X_pred) {
  const geometry::Pose2& X_meas = push.X_WG[static_cast<std::size_t>(k)];
  return {(X_pred.x() - X_meas.x()) / o.camera_xy_std_m, (X_pred.y() - X_meas.y()) / o.camera_xy_std_m,
          geometry::WrapAngle(X_pred.theta() - X_meas.theta()) / o.camera_yaw_std_rad};
}

struct Bounds {
  std::array<double, kNumParams> lo, hi;
};

// the replayed poses of one window at the parameter points Ceres asked for last: the frames of a window share one
// replay per point (the base point and each central-difference probe), so a window costs one replay per probe, not
// one per frame. Ceres evaluates single-threaded here (num_threads = 1); the cache is per window.
struct WindowCache {
  using Key = std::array<double, kNumParams + 3>;
  std::vector<std::pair<Key, std::vector<geometry::Pose2>>> entries;
};

// residual of frame `frame` of a window starting at `first`, with central differences by hand: Ceres' own numeric
// differentiation scales its step with |x|, which is zero for a centred offset, and the replay has kinks (contact
// on/off, stick/slip) that a 1e-8 step would resolve into noise
class FrameCost final : public ceres::SizedCostFunction<3, kNumParams, 3> {
 public:
  FrameCost(const PreparedPush* push, const IdentificationOptions* options, const Bounds* bounds, int first,
            int last, int frame, WindowCache* cache)
      : push_(push), options_(options), bounds_(bounds), first_(first), last_(last), frame_(frame), cache_(cache) {}

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    std::array<double, kNumParams> th;
    std::array<double, 3> x0;
    std::copy(parameters[0], parameters[0] + kNumParams, th.begin());
    std::copy(parameters[1], parameters[1] + 3, x0.begin());
    Eigen::Map<Eigen::Vector3d> r(residuals);
    r = Eval(th, x0);
    if (jacobians == nullptr) return true;
    static constexpr std::array<double, kNumParams> kStepTheta = {2e-4, 5e-3, 2e-4, 2e-4};
    static constexpr std::array<double, 3> kStepPose = {2e-4, 2e-4, 2e-3};
    if (jacobians[0] != nullptr) {
      for (int j = 0; j < kNumParams; ++j) {
        const auto uj = static_cast<std::size_t>(j);
        const double lo = std::max(th[uj] - kStepTheta[uj], bounds_->lo[uj]);
        const double hi = std::min(th[uj] + kStepTheta[uj], bounds_->hi[uj]);
        auto a = th, b = th;
        a[uj] = lo;
        b[uj] = hi;
        const Eigen::Vector3d d = (Eval(b, x0) - Eval(a, x0)) / (hi - lo);
        for (int i = 0; i < 3; ++i) jacobians[0][i * kNumParams + j] = d[i];
      }
    }
    if (jacobians[1] != nullptr) {
      for (int j = 0; j < 3; ++j) {
        const auto uj = static_cast<std::size_t>(j);
        auto a = x0, b = x0;
        a[uj] -= kStepPose[uj];
        b[uj] += kStepPose[uj];
        const Eigen::Vector3d d = (Eval(th, b) - Eval(th, a)) / (2.0 * kStepPose[uj]);
        for (int i = 0; i < 3; ++i) jacobians[1][i * 3 + j] = d[i];
      }
    }
    return true;
  }

  Eigen::Vector3d Eval(const std::array<double, kNumParams>& th, const std::array<double, 3>& x0) const {
    WindowCache::Key key;
    std::copy(th.begin(), th.end(), key.begin());
    std::copy(x0.begin(), x0.end(), key.begin() + kNumParams);
    const std::vector<geometry::Pose2>* poses = nullptr;
    for (const auto& [k, v] : cache_->entries) {
      if (k == key) poses = &v;
    }
    if (poses == nullptr) {
      // replay the whole window once at this point
      if (cache_->entries.size() >= 32) cache_->entries.clear();
      SlidingParams p;
      p.c_m = std::max(th[0], bounds_->lo[0]);
      p.mu_finger = std::max(th[1], 0.0);
      p.p_GO_m = Eigen::Vector2d(th[2], th[3]);
      std::vector<geometry::Pose2> out;
      out.reserve(static_cast<std::size_t>(last_ - first_ + 1));
      Replay(*push_->push, push_->p_WF_smooth, p, options_->max_step_m, first_, last_,
             geometry::Pose2(x0[0], x0[1], x0[2]), [&](int, const geometry::Pose2& X) { out.push_back(X); });
      cache_->entries.emplace_back(key, std::move(out));
      poses = &cache_->entries.back().second;
    }
    return Residual(*push_->push, *options_, frame_, (*poses)[static_cast<std::size_t>(frame_ - first_)]);
  }

 private:
  const PreparedPush* push_;
  const IdentificationOptions* options_;
  const Bounds* bounds_;
  int first_, last_, frame_;
  WindowCache* cache_;
};

// per camera interval [t_k, t_k+1]: whether the finger pushes during it (force readings, else geometry)
std::vector<bool> ContactPerInterval(const PushObservations& push, const std::vector<Eigen::Vector2d>& path,
                                     double touch_margin_m) {
  const std::size_t n = push.t_camera_s.size();
  std::vector<bool> contact(n > 0 ? n - 1 : 0, false);
  const std::vector<double>& tf = push.t_finger_s;
  for (std::size_t k = 0; k + 1 < n; ++k) {
    const double t0 = push.t_camera_s[k], t1 = push.t_camera_s[k + 1];
    if (!push.touching.empty()) {
      auto it = std::lower_bound(tf.begin(), tf.end(), t0);
      for (; it != tf.end() && *it <= t1; ++it) {
        if (push.touching[static_cast<std::size_t>(it - tf.begin())]) contact[k] = true;
      }
    } else {
      // within radius + margin of the outline at either end of the interval, at the measured poses
      for (const auto& [t, X] : {std::pair{t0, push.X_WG[k]}, std::pair{t1, push.X_WG[k + 1]}}) {
        const Eigen::Vector2d p_GF = X.TransformToChild(FingerAt(tf, path, t));
        const geometry::BoundaryPoint bp = push.outline_G.NearestBoundaryPoint(p_GF);
        const double d = bp.inside ? -bp.distance : bp.distance;
        if (d <= push.finger_radius_m + touch_margin_m) contact[k] = true;
      }
    }
  }
  return contact;
}

struct Window {
  std::size_t push = 0;
  int first = 0, last = 0;
};

// runs of contact intervals, cut at breaks and at window_s; runs with too few frames are counted as skipped
std::vector<Window> MakeWindows(std::size_t index, const PushObservations& push, const std::vector<bool>& contact,
                                const IdentificationOptions& o, int& skipped) {
  std::vector<Window> out;
  const int n_int = static_cast<int>(contact.size());
  auto breaks_between = [&](double t0, double t1) {
    for (double tb : push.t_break_s) {
      if (tb > t0 && tb <= t1) return true;
    }
    return false;
  };
  int k = 0;
  while (k < n_int) {
    if (!contact[static_cast<std::size_t>(k)]) {
      // a run of intervals without contact: no information
      while (k < n_int && !contact[static_cast<std::size_t>(k)]) ++k;
      ++skipped;
      continue;
    }
    const int first = k;
    int last = k;
    const double t_first = push.t_camera_s[static_cast<std::size_t>(first)];
    while (last < n_int && contact[static_cast<std::size_t>(last)] &&
           push.t_camera_s[static_cast<std::size_t>(last + 1)] - t_first <= o.window_s &&
           !breaks_between(push.t_camera_s[static_cast<std::size_t>(last)],
                           push.t_camera_s[static_cast<std::size_t>(last + 1)])) {
      ++last;
    }
    // frames first..last (last is one past the last interval taken)
    if (last - first + 1 >= o.min_frames_per_window) {
      out.push_back({index, first, last});
    } else {
      ++skipped;
    }
    // the next window starts at this one's last frame (shared), or after a break
    k = (last > first) ? last : first + 1;
    const auto uk = static_cast<std::size_t>(k);
    if (last > first && k < n_int && breaks_between(push.t_camera_s[uk], push.t_camera_s[uk + 1])) {
      ++k;
    }
  }
  return out;
}

}  // namespace

void IdentificationOptions::Validate() const {
  auto positive = [](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      throw std::invalid_argument(std::string("identification option ") + name + " must be > 0, got " + Num(v));
    }
  };
  positive(window_s, "window_s");
  positive(camera_xy_std_m, "camera_xy_std_m");
  positive(camera_yaw_std_rad, "camera_yaw_std_rad");
  positive(robust_scale, "robust_scale");
  positive(contact_force_N, "contact_force_N");
  positive(max_step_m, "max_step_m");
  if (!(finger_velocity_blend >= 0.0 && finger_velocity_blend < 1.0)) {
    throw std::invalid_argument("identification option finger_velocity_blend must be in [0, 1), got " +
                                Num(finger_velocity_blend));
  }
  if (!(touch_margin_m >= 0.0) || !std::isfinite(touch_margin_m)) {
    throw std::invalid_argument("identification option touch_margin_m must be >= 0, got " + Num(touch_margin_m));
  }
  if (min_frames_per_window < 2) {
    throw std::invalid_argument("identification option min_frames_per_window must be >= 2, got " +
                                std::to_string(min_frames_per_window));
  }
  if (finger_smoothing_half_width < 0) {
    throw std::invalid_argument("identification option finger_smoothing_half_width must be >= 0, got " +
                                std::to_string(finger_smoothing_half_width));
  }
  if (max_iterations < 1) {
    throw std::invalid_argument("identification option max_iterations must be >= 1, got " +
                                std::to_string(max_iterations));
  }
  if (!(mu_initial >= 0.0 && mu_initial <= 2.0)) {
    throw std::invalid_argument("identification option mu_initial must be in [0, 2], got " + Num(mu_initial));
  }
  if (!std::isnan(c_initial_m) && !(c_initial_m > 0.0 && std::isfinite(c_initial_m))) {
    throw std::invalid_argument("identification option c_initial_m must be > 0 (or NaN), got " + Num(c_initial_m));
  }
}

PushObservations ObservationsFromSimLog(const sim::SimLog& log, const geometry::Polygon& outline_G,
                                        const IdentificationOptions& options) {
  if (log.finger.size() < 2 || log.camera.size() < 2) {
    throw std::invalid_argument(log.source + ": needs at least 2 finger readings and 2 camera frames, got " +
                                std::to_string(log.finger.size()) + " and " + std::to_string(log.camera.size()));
  }
  PushObservations o;
  o.name = log.source;
  o.outline_G = outline_G;
  o.finger_radius_m = log.header.Number("finger_radius_m");
  for (const sim::FingerReading& f : log.finger) {
    o.t_finger_s.push_back(f.stamp_s);
    o.p_WF.push_back(f.p_WF.head<2>());
    o.v_WF.push_back(f.v_WF.head<2>());
  }
  // camera frames in capture order (they arrive in order; sorted defensively)
  std::vector<sim::CameraReading> frames = log.camera;
  std::sort(frames.begin(), frames.end(), [](const auto& a, const auto& b) { return a.stamp_s < b.stamp_s; });
  for (const sim::CameraReading& c : frames) {
    if (!o.t_camera_s.empty() && !(c.stamp_s > o.t_camera_s.back())) continue;
    o.t_camera_s.push_back(c.stamp_s);
    o.X_WG.push_back(c.X_WO);
  }
  // touch from the force readings: tare from the first readings, then the nearest reading to each finger sample
  if (!log.force.empty()) {
    std::vector<double> fx, fy;
    for (std::size_t i = 0; i < std::min<std::size_t>(10, log.force.size()); ++i) {
      fx.push_back(log.force[i].f_W.x());
      fy.push_back(log.force[i].f_W.y());
    }
    auto median = [](std::vector<double> v) {
      std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
      return v[v.size() / 2];
    };
    const Eigen::Vector2d tare(median(fx), median(fy));
    std::vector<double> tforce;
    for (const auto& f : log.force) tforce.push_back(f.stamp_s);
    for (double t : o.t_finger_s) {
      auto it = std::lower_bound(tforce.begin(), tforce.end(), t);
      std::size_t i = static_cast<std::size_t>(it - tforce.begin());
      if (i == tforce.size() || (i > 0 && t - tforce[i - 1] < tforce[i] - t)) i = i == 0 ? 0 : i - 1;
      o.touching.push_back((log.force[i].f_W.head<2>() - tare).norm() > options.contact_force_N);
    }
  }
  for (const sim::LogEvent& e : log.events) {
    if (e.kind == "displace" || e.kind == "force_on" || e.kind == "force_off") o.t_break_s.push_back(e.t_s);
  }
  return o;
}

PushObservations ObservationsFromRecording(const prediction::PushRecording& rec, const geometry::Polygon& outline_G,
                                           double rod_radius_m, double frame_period_s, const std::string& name) {
  if (rec.t_pusher_s.size() < 2 || rec.t_object_s.size() < 2) {
    throw std::invalid_argument(name + ": needs at least 2 pusher and 2 object samples");
  }
  if (!(frame_period_s > 0.0)) throw std::invalid_argument("frame_period_s must be > 0, got " + Num(frame_period_s));
  PushObservations o;
  o.name = name;
  o.outline_G = outline_G;
  o.finger_radius_m = rod_radius_m;
  o.t_finger_s = rec.t_pusher_s;
  o.p_WF = rec.p_WP;
  // object poses taken as camera frames, one per frame period
  double next = rec.t_object_s.front();
  for (std::size_t i = 0; i < rec.t_object_s.size(); ++i) {
    if (rec.t_object_s[i] + 1e-9 < next) continue;
    o.t_camera_s.push_back(rec.t_object_s[i]);
    o.X_WG.push_back(rec.X_WO[i]);
    next = rec.t_object_s[i] + frame_period_s;
  }
  return o;
}

std::vector<geometry::Pose2> PredictFramePoses(const PushObservations& push, const SlidingParams& params,
                                               const IdentificationOptions& options, int first, int last,
                                               const geometry::Pose2& X_WG_first) {
  options.Validate();
  const int n = static_cast<int>(push.t_camera_s.size());
  if (first < 0 || last < first || last >= n) {
    throw std::invalid_argument("frames " + std::to_string(first) + ".." + std::to_string(last) +
                                " are not within the push's " + std::to_string(n) + " frames");
  }
  if (!(params.c_m > 0.0) || !(params.mu_finger >= 0.0)) {
    throw std::invalid_argument("sliding params need c > 0 and mu >= 0, got c = " + Num(params.c_m) +
                                ", mu = " + Num(params.mu_finger));
  }
  CheckIncreasing(push.t_finger_s, "finger");
  if (!push.v_WF.empty() && push.v_WF.size() != push.p_WF.size()) {
    throw std::invalid_argument(push.name + ": finger velocities do not match the positions");
  }
  const std::vector<Eigen::Vector2d> path = FingerPath(push, options);
  std::vector<geometry::Pose2> out;
  Replay(push, path, params, options.max_step_m, first, last, X_WG_first,
         [&](int, const geometry::Pose2& X) { out.push_back(X); });
  return out;
}

IdentificationResult Identify(const std::vector<PushObservations>& pushes, const IdentificationOptions& o) {
  o.Validate();
  if (pushes.empty()) throw std::invalid_argument("identification needs at least one push");
  IdentificationResult result;
  result.c.name = "c_m";
  result.mu_finger.name = "mu_finger";
  result.offset_x.name = "offset_x_m";
  result.offset_y.name = "offset_y_m";

  // prepare every push: checked streams, smoothed path, contact windows
  std::vector<PreparedPush> prepared(pushes.size());
  std::vector<Window> windows;
  for (std::size_t i = 0; i < pushes.size(); ++i) {
    const PushObservations& p = pushes[i];
    if (p.t_finger_s.size() != p.p_WF.size() || p.t_camera_s.size() != p.X_WG.size() ||
        (!p.touching.empty() && p.touching.size() != p.t_finger_s.size()) ||
        (!p.v_WF.empty() && p.v_WF.size() != p.t_finger_s.size())) {
      throw std::invalid_argument(p.name + ": stream lengths do not match their times");
    }
    if (p.t_finger_s.size() < 2 || p.t_camera_s.size() < 2) {
      throw std::invalid_argument(p.name + ": needs at least 2 finger samples and 2 camera frames");
    }
    CheckIncreasing(p.t_finger_s, p.name + ": finger");
    CheckIncreasing(p.t_camera_s, p.name + ": camera");
    prepared[i].push = &p;
    prepared[i].p_WF_smooth = FingerPath(p, o);
    const std::vector<bool> contact = ContactPerInterval(p, prepared[i].p_WF_smooth, o.touch_margin_m);
    for (const Window& w : MakeWindows(i, p, contact, o, result.windows_skipped)) windows.push_back(w);
  }

  // bounds: c in (0, largest vertex radius], 0 ≤ μ ≤ 2, p_GO inside the base's bounding box (5 % margin)
  const geometry::Polygon& outline = pushes.front().outline_G;
  const Eigen::Vector2d centroid = outline.Centroid();
  double r_max = 0.0;
  for (const auto& v : outline.vertices()) r_max = std::max(r_max, (v - centroid).norm());
  const auto [bmin, bmax] = outline.Bounds();
  const Eigen::Vector2d margin = 0.05 * (bmax - bmin);
  Bounds bounds;
  bounds.lo = {1e-4, 0.0, bmin.x() + margin.x(), bmin.y() + margin.y()};
  bounds.hi = {r_max, 2.0, bmax.x() - margin.x(), bmax.y() - margin.y()};
  const double c0 = std::isnan(o.c_initial_m)
                        ? mechanics::EllipsoidalLimitSurface::ForPolygon(outline, centroid, 1.0, 1.0).c()
                        : std::clamp(o.c_initial_m, bounds.lo[0], bounds.hi[0]);
  std::array<double, kNumParams> theta = {c0, o.mu_initial, centroid.x(), centroid.y()};
  result.params = {theta[0], theta[1], centroid};

  auto no_fit = [&](const std::string& why) {
    for (ParameterEstimate* e : {&result.c, &result.mu_finger, &result.offset_x, &result.offset_y}) {
      e->status = "not identifiable: " + why;
    }
    result.message = why;
    return result;
  };
  if (windows.empty()) return no_fit("no camera window with the finger pushing");

  // the problem: θ shared, one start pose per window, one robust residual block per frame
  ceres::Problem::Options problem_options;
  problem_options.cost_function_ownership = ceres::TAKE_OWNERSHIP;
  problem_options.loss_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(problem_options);
  std::vector<std::array<double, 3>> starts(windows.size());
  std::vector<WindowCache> caches(windows.size());
  problem.AddParameterBlock(theta.data(), kNumParams);
  for (std::size_t w = 0; w < windows.size(); ++w) {
    const Window& win = windows[w];
    const geometry::Pose2& X0 = pushes[win.push].X_WG[static_cast<std::size_t>(win.first)];
    starts[w] = {X0.x(), X0.y(), X0.theta()};
    for (int k = win.first; k <= win.last; ++k) {
      problem.AddResidualBlock(new FrameCost(&prepared[win.push], &o, &bounds, win.first, win.last, k, &caches[w]),
                               new ceres::CauchyLoss(o.robust_scale), theta.data(), starts[w].data());
      ++result.frames_used;
    }
  }
  result.windows_used = static_cast<int>(windows.size());
  for (int j = 0; j < kNumParams; ++j) {
    problem.SetParameterLowerBound(theta.data(), j, bounds.lo[static_cast<std::size_t>(j)]);
    problem.SetParameterUpperBound(theta.data(), j, bounds.hi[static_cast<std::size_t>(j)]);
  }
  if (!o.fit_offset) problem.SetManifold(theta.data(), new ceres::SubsetManifold(kNumParams, {2, 3}));

  ceres::Solver::Options solver_options;
  solver_options.linear_solver_type = ceres::DENSE_SCHUR;
  solver_options.max_num_iterations = o.max_iterations;
  solver_options.num_threads = 1;
  solver_options.function_tolerance = 1e-8;
  solver_options.parameter_tolerance = 1e-8;
  solver_options.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(solver_options, &problem, &summary);
  result.iterations = static_cast<int>(summary.iterations.size()) - 1;
  result.initial_cost = summary.initial_cost;
  result.final_cost = summary.final_cost;
  result.converged = summary.termination_type == ceres::CONVERGENCE;
  result.message = summary.message;
  result.params = {theta[0], theta[1], Eigen::Vector2d(theta[2], theta[3])};

  // residual statistics at the solution
  double sum_p2 = 0.0, sum_y2 = 0.0;
  for (std::size_t w = 0; w < windows.size(); ++w) {
    const Window& win = windows[w];
    const PushObservations& p = pushes[win.push];
    Replay(p, prepared[win.push].p_WF_smooth, result.params, o.max_step_m, win.first, win.last,
           geometry::Pose2(starts[w][0], starts[w][1], starts[w][2]), [&](int k, const geometry::Pose2& X) {
             const Eigen::Vector3d r = Residual(p, o, k, X);
             if (r.norm() > o.robust_scale) {
               ++result.outlier_frames;
               return;
             }
             sum_p2 += r.head<2>().squaredNorm() * o.camera_xy_std_m * o.camera_xy_std_m;
             sum_y2 += r.z() * r.z() * o.camera_yaw_std_rad * o.camera_yaw_std_rad;
           });
  }
  const int inliers = std::max(1, result.frames_used - result.outlier_frames);
  result.rms_position_m = std::sqrt(sum_p2 / inliers);
  result.rms_yaw_rad = std::sqrt(sum_y2 / inliers);
  const int n_free = (o.fit_offset ? 4 : 2) + 3 * static_cast<int>(windows.size());
  const int dof = 3 * result.frames_used - n_free;
  result.residual_variance = dof > 0 ? 2.0 * result.final_cost / dof : NAN;

  // uncertainty: the θ block of the covariance, pseudo-inverse (rank-deficient directions dropped), scaled by the
  // residual variance
  Eigen::Matrix4d cov = Eigen::Matrix4d::Constant(NAN);
  ceres::Covariance::Options cov_options;
  cov_options.algorithm_type = ceres::DENSE_SVD;
  cov_options.null_space_rank = -1;
  cov_options.min_reciprocal_condition_number = 1e-14;
  cov_options.num_threads = 1;
  ceres::Covariance covariance(cov_options);
  const std::vector<std::pair<const double*, const double*>> blocks = {{theta.data(), theta.data()}};
  bool have_cov = dof > 0 && covariance.Compute(blocks, &problem);
  if (have_cov) {
    Eigen::Matrix<double, 4, 4, Eigen::RowMajor> c;
    have_cov = covariance.GetCovarianceBlock(theta.data(), theta.data(), c.data());
    cov = c * result.residual_variance;
  }

  // sensitivity of the whitened residuals to each parameter: |∂r/∂θ_j| (a zero column is not seen at all)
  ceres::Problem::EvaluateOptions eval_options;
  eval_options.parameter_blocks = {theta.data()};
  eval_options.apply_loss_function = true;
  ceres::CRSMatrix jac;
  std::array<double, kNumParams> col2 = {0, 0, 0, 0};
  if (problem.Evaluate(eval_options, nullptr, nullptr, nullptr, &jac)) {
    for (int row = 0; row < jac.num_rows; ++row) {
      for (int i = jac.rows[static_cast<std::size_t>(row)]; i < jac.rows[static_cast<std::size_t>(row) + 1]; ++i) {
        const double v = jac.values[static_cast<std::size_t>(i)];
        col2[static_cast<std::size_t>(jac.cols[static_cast<std::size_t>(i)])] += v * v;
      }
    }
  }

  // each estimate: value, std, and a status when the data do not determine it. Scales: what counts as "not
  // determined" (a std above it) — half the initial c, 0.5 for μ, a quarter of the base for the offsets
  const std::array<double, kNumParams> scale = {0.5 * c0, 0.5, 0.25 * (bmax - bmin).x(), 0.25 * (bmax - bmin).y()};
  const std::array<ParameterEstimate*, kNumParams> est = {&result.c, &result.mu_finger, &result.offset_x,
                                                          &result.offset_y};
  for (int j = 0; j < kNumParams; ++j) {
    const auto uj = static_cast<std::size_t>(j);
    ParameterEstimate& e = *est[uj];
    e.value = theta[uj];
    e.std = have_cov ? std::sqrt(std::max(0.0, cov(j, j))) : NAN;
    if (!o.fit_offset && j >= 2) {
      e.status = "fixed: held at the outline's centroid";
      e.std = NAN;
      continue;
    }
    const double sensitivity = std::sqrt(col2[uj]) * scale[uj];  // residual change over the whole scale [stds]
    if (sensitivity < 1.0) {
      e.status = j == 1 ? "not identifiable: the poses do not depend on it (the finger never slipped: μ has only "
                          "a lower bound)"
                        : "not identifiable: the poses do not depend on it";
    } else if (!have_cov) {
      e.status = "not identifiable: the covariance could not be computed";
    } else if (!(e.std < scale[uj]) || (j == 0 && !(e.std < 0.5 * e.value))) {
      e.status = "not identifiable: std " + Num(e.std) + " exceeds " + Num(scale[uj]) +
                 (j >= 2 ? " (pushes that do not turn the object do not see the offset)" : "");
    } else if (theta[uj] <= bounds.lo[uj] + 1e-9 * scale[uj] || theta[uj] >= bounds.hi[uj] - 1e-9 * scale[uj]) {
      e.status = "at bound: " + Num(theta[uj]) + " in [" + Num(bounds.lo[uj]) + ", " + Num(bounds.hi[uj]) + "]";
    }
  }
  return result;
}

}  // namespace oms::exploration
