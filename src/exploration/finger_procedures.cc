#include "oms/exploration/finger_procedures.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "internal/format.h"
#include "oms/geometry/pose2.h"
#include "oms/sim/random.h"

namespace oms::exploration {
namespace {

constexpr double kDeg = 0.017453292519943295;

// a step of the procedure that cannot go on (no contact where a face should be, a move that never arrives)
struct ProcedureFailure : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct ForceSample {
  double t_s;
  Eigen::Vector2d f_W;  // tared, horizontal
};

struct CameraFrame {
  double t_s;  // capture stamp
  geometry::Pose2 X_WO;
  double yaw_unwrapped;
};

double Median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  const std::size_t m = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(m), v.end());
  if (v.size() % 2 == 1) return v[m];
  const double hi = v[m];
  return 0.5 * (hi + *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(m)));
}

Eigen::Vector2d Rot(double theta, const Eigen::Vector2d& v) {
  const double c = std::cos(theta), s = std::sin(theta);
  return {c * v.x() - s * v.y(), s * v.x() + c * v.y()};
}

// The procedure's side of the world: it sees only the readings World::Step returns (tared force, fingertip position,
// camera frames) and commands the fingertip velocity. The finger radius and height are the robot's own.
class Robot {
 public:
  Robot(sim::World& world, const FingerProcedureOptions& options)
      : world_(world), options_(options), radius_m_(world.scenario().finger.radius_m) {
    Step(Eigen::Vector2d::Zero());
    if (!have_finger_) Wait(0.05);
  }

  double t() const { return world_.time(); }
  double dt_s() const { return world_.scenario().dt_s; }  ///< the robot's own control period [s]
  double radius_m() const { return radius_m_; }
  const Eigen::Vector2d& p_WF() const { return p_WF_; }
  const std::vector<CameraFrame>& frames() const { return frames_; }
  const std::vector<ForceSample>& forces() const { return forces_; }

  // the latest camera pose that passed the outlier gate
  const geometry::Pose2& pose() const {
    if (!have_pose_) throw ProcedureFailure("no camera frame of the object");
    return pose_;
  }

  // one world step with the horizontal fingertip velocity v_W [m/s]; the height is held
  void Step(const Eigen::Vector2d& v_W) {
    const sim::Readings& r = world_.Step(Eigen::Vector3d(v_W.x(), v_W.y(), height_gain_ * height_error_m_));
    if (r.force) {
      const Eigen::Vector2d f = r.force->f_W.head<2>() - tare_W_;
      last_force_W_ = f;
      new_force_ = true;
      raw_force_sum_ += r.force->f_W.head<2>();
      ++raw_force_count_;
      forces_.push_back({r.force->stamp_s, f});
    }
    if (r.finger) {
      p_WF_ = r.finger->p_WF.head<2>();
      height_error_m_ = options_.finger_height_m - r.finger->p_WF.z();
      have_finger_ = true;
    }
    if (r.camera) AddFrame(r.camera->stamp_s, r.camera->X_WO);
  }

  void Wait(double duration_s) {
    const double end = t() + duration_s;
    while (t() < end - 1e-9) Step(Eigen::Vector2d::Zero());
  }

  // zero of the force sensor: the mean reading while nothing touches the finger
  void Tare(double duration_s) {
    raw_force_sum_.setZero();
    raw_force_count_ = 0;
    Wait(duration_s);
    if (raw_force_count_ == 0) throw ProcedureFailure("no force reading to tare the sensor");
    tare_W_ = raw_force_sum_ / static_cast<double>(raw_force_count_);
  }

  // a new force reading arrived in the last step
  bool TakeNewForce(Eigen::Vector2d* f_W) {
    if (!new_force_) return false;
    new_force_ = false;
    *f_W = last_force_W_;
    return true;
  }

  // free-space move of the fingertip to p_W: proportional on the fingertip reading, capped at `speed`
  void MoveTo(const Eigen::Vector2d& p_W, double speed_mps) {
    const double gain = 5.0;  // [1/s]: well below the 1/τ of the finger's velocity loop
    const double end = t() + 30.0 + 3.0 * (p_W - p_WF_).norm() / speed_mps;
    while (true) {
      const Eigen::Vector2d e = p_W - p_WF_;
      if (e.norm() < 4e-4) break;
      if (t() > end) throw ProcedureFailure("the fingertip did not reach its waypoint");
      Eigen::Vector2d v = gain * e;
      if (v.norm() > speed_mps) v *= speed_mps / v.norm();
      Step(v);
    }
    Wait(0.1);
  }

  // moves along n_W at `speed` until two force readings in a row exceed the contact threshold; false if the finger
  // travels `max_travel_m` without touching
  bool ApproachUntilContact(const Eigen::Vector2d& n_W, double speed_mps, double max_travel_m) {
    const Eigen::Vector2d start = p_WF_;
    new_force_ = false;
    int above = 0;
    while ((p_WF_ - start).norm() < max_travel_m) {
      Step(speed_mps * n_W);
      Eigen::Vector2d f;
      if (TakeNewForce(&f)) {
        above = f.norm() > options_.contact_force_N ? above + 1 : 0;
        if (above >= 2) return true;
      }
    }
    return false;
  }

  // holds still until time end_s and returns the mean of the fingertip readings that arrived meanwhile (the last
  // one if none did)
  Eigen::Vector2d HoldAndAverageFingertipUntil(double end_s) {
    Eigen::Vector2d sum = Eigen::Vector2d::Zero();
    int n = 0;
    Eigen::Vector2d last = p_WF_;
    while (t() < end_s) {
      Step(Eigen::Vector2d::Zero());
      if (p_WF_ != last) {
        last = p_WF_;
        sum += last;
        ++n;
      }
    }
    return n > 0 ? Eigen::Vector2d(sum / n) : p_WF_;
  }

  // object pose at rest: the median of the accepted frames captured in [t0, t1]
  geometry::Pose2 RestPose(double t0, double t1) const {
    std::vector<double> x, y, th;
    for (std::size_t i = 0; i < frames_.size(); ++i) {
      if (frames_[i].t_s < t0 || frames_[i].t_s > t1 || !accepted_[i]) continue;
      x.push_back(frames_[i].X_WO.x());
      y.push_back(frames_[i].X_WO.y());
      th.push_back(frames_[i].yaw_unwrapped);
    }
    if (x.size() < 3) throw ProcedureFailure("fewer than 3 camera frames in a rest window");
    // the mean of the frames near the median (an outlier jumps 5 cm and 10°): more efficient than the median
    const double mx = Median(x), my = Median(y), mt = Median(th);
    double sx = 0, sy = 0, st = 0;
    int n = 0;
    for (std::size_t i = 0; i < x.size(); ++i) {
      if (std::hypot(x[i] - mx, y[i] - my) > 0.005 || std::abs(th[i] - mt) > 2.0 * kDeg) continue;
      sx += x[i];
      sy += y[i];
      st += th[i];
      ++n;
    }
    return geometry::Pose2(sx / n, sy / n, st / n);
  }

  // the object's yaw at time t from the accepted frames within ±half_window_s: a local straight-line fit
  // Only frames captured in [t_min, t_max] count (the object's motion has a kink where the finger breaks loose).
  double YawAt(double t_s, double half_window_s, double t_min = -std::numeric_limits<double>::infinity(),
               double t_max = std::numeric_limits<double>::infinity()) const {
    double s0 = 0, s1 = 0, s2 = 0, sy = 0, sty = 0;
    for (std::size_t i = 0; i < frames_.size(); ++i) {
      const double dt = frames_[i].t_s - t_s;
      if (std::abs(dt) > half_window_s || !accepted_[i] || frames_[i].t_s < t_min || frames_[i].t_s > t_max) continue;
      s0 += 1;
      s1 += dt;
      s2 += dt * dt;
      sy += frames_[i].yaw_unwrapped;
      sty += dt * frames_[i].yaw_unwrapped;
    }
    if (s0 < 1) throw ProcedureFailure("no camera frame near a force reading");
    const double det = s0 * s2 - s1 * s1;
    if (s0 < 3 || det <= 1e-12) return sy / s0;
    return (s2 * sy - s1 * sty) / det;  // intercept at dt = 0
  }

 private:
  void AddFrame(double stamp_s, const geometry::Pose2& X) {
    const double yaw = frames_.empty() ? X.theta()
                                       : frames_.back().yaw_unwrapped + geometry::WrapAngle(
                                                                            X.theta() - frames_.back().yaw_unwrapped);
    frames_.push_back({stamp_s, X, yaw});
    // outlier gate: a jump of more than 1 cm or 3° from the last accepted frame is held back; three in a row mean
    // the object really moved
    bool accept = !have_pose_;
    if (have_pose_) {
      const bool close = (X.translation() - pose_.translation()).norm() < 0.01 &&
                         std::abs(geometry::WrapAngle(X.theta() - pose_.theta())) < 3.0 * kDeg;
      accept = close || ++rejected_in_row_ >= 3;
    }
    accepted_.push_back(accept);
    if (accept) {
      pose_ = X;
      have_pose_ = true;
      rejected_in_row_ = 0;
    }
  }

  sim::World& world_;
  const FingerProcedureOptions& options_;
  double radius_m_;
  double height_gain_ = 5.0;  // [1/s]: holds the fingertip at options.finger_height_m
  double height_error_m_ = 0.0;
  Eigen::Vector2d p_WF_ = Eigen::Vector2d::Zero();
  bool have_finger_ = false;
  Eigen::Vector2d tare_W_ = Eigen::Vector2d::Zero();
  Eigen::Vector2d raw_force_sum_ = Eigen::Vector2d::Zero();
  int raw_force_count_ = 0;
  Eigen::Vector2d last_force_W_ = Eigen::Vector2d::Zero();
  bool new_force_ = false;
  std::vector<ForceSample> forces_;
  std::vector<CameraFrame> frames_;
  std::vector<bool> accepted_;
  geometry::Pose2 pose_;
  bool have_pose_ = false;
  int rejected_in_row_ = 0;
};

// A lateral face of the believed box in O (= G: the procedure believes the centre of pressure is the geometric
// centre): inward normal, tangent, distance of the face from the centre, its half width.
struct FaceFrame {
  Eigen::Vector2d n_in_O;
  Eigen::Vector2d t_O;
  double half_depth_m;  // centre to face along −n_in
  double half_width_m;  // centre to edge along t
};

FaceFrame FaceNegX(const models::BoxParams& b) {
  return {{1.0, 0.0}, {0.0, 1.0}, 0.5 * b.dimensions_m.x(), 0.5 * b.dimensions_m.y()};
}
FaceFrame FaceNegY(const models::BoxParams& b) {
  return {{0.0, 1.0}, {1.0, 0.0}, 0.5 * b.dimensions_m.y(), 0.5 * b.dimensions_m.x()};
}

// point of the face frame (distance `gap` outside the face plus the finger radius, at tangential u) in W
Eigen::Vector2d StandoffPoint_W(const geometry::Pose2& X_WO, const FaceFrame& face, double u, double clearance_m) {
  const Eigen::Vector2d p_O = -(face.half_depth_m + clearance_m) * face.n_in_O + u * face.t_O;
  return X_WO * p_O;
}

// from in front of face −x around the corner to in front of face −y, 3 cm clear of the believed box: back off,
// sideways past the corner, in front of the face
void GoRoundToFaceNegY(Robot& robot, const FaceFrame& fx, const FaceFrame& fy, double speed_mps) {
  const double r = robot.radius_m(), clear = 0.03;
  const geometry::Pose2 X = robot.pose();
  const Eigen::Vector2d p_O = X.TransformToChild(robot.p_WF());
  robot.MoveTo(X * Eigen::Vector2d(-fx.half_depth_m - r - clear, p_O.y()), speed_mps);
  robot.MoveTo(X * Eigen::Vector2d(-fx.half_depth_m - r - clear, -fy.half_depth_m - r - clear), speed_mps);
  robot.MoveTo(X * Eigen::Vector2d(0.0, -fy.half_depth_m - r - clear), speed_mps);
}

// ---------------------------------------------------------------------------------------------------------------
// friction
// ---------------------------------------------------------------------------------------------------------------

struct SideResult {
  double mu_static;
  double mu_kinetic;
  double t_break_s;  // when the finger broke loose
};

// one force reading of a push in the face frame: normal and tangential (towards the slip side) components [N]
struct FaceForce {
  double t_s;
  double f_n;
  double f_t;
};

// The break of r(t) = f_t/f_n, where the finger starts to slip: while it sticks r rises slowly (γ is steered for
// that), when it slips r falls at once from μ_s to μ_k and stays. The break t_k is where the mean of r over the
// `jump_window_s` before it exceeds the mean over the same time after it the most (means weighted by f_n²: the
// residual of f_t − r f_n has the same noise whatever the pressing force). μ_s is a straight line through r over
// the `line_window_s` before t_k, evaluated at t_k; μ_k is Σf_t / Σf_n after t_k (a ratio of sums: noise on f_n
// biases neither sum, unlike a mean of ratios or a least-squares slope). Without a jump (μ_s = μ_k) the largest step lands on the slip plateau and gives μ_s ≈ μ_k.
std::optional<SideResult> FitStickSlip(const std::vector<FaceForce>& s, double jump_window_s, double line_window_s,
                                       double guard_s) {
  const std::size_t n = s.size();
  constexpr std::size_t kMin = 20;
  if (n < 3 * kMin) return std::nullopt;
  std::vector<double> r(n), w(n), cw(n + 1, 0.0), cwr(n + 1, 0.0);
  for (std::size_t i = 0; i < n; ++i) {
    r[i] = s[i].f_t / s[i].f_n;
    w[i] = s[i].f_n * s[i].f_n;
    cw[i + 1] = cw[i] + w[i];
    cwr[i + 1] = cwr[i] + w[i] * r[i];
  }
  const auto mean = [&](std::size_t i0, std::size_t i1) { return (cwr[i1] - cwr[i0]) / (cw[i1] - cw[i0]); };
  double best = -std::numeric_limits<double>::infinity();
  std::size_t best_k = 0, lo = 0, hi = 0;
  for (std::size_t k = 0; k < n; ++k) {
    while (s[lo].t_s < s[k].t_s - jump_window_s) ++lo;
    while (hi < n && s[hi].t_s < s[k].t_s + jump_window_s) ++hi;
    if (s[k].t_s - s[0].t_s < line_window_s || k - lo < kMin || hi - k < kMin || hi == n) continue;
    const double drop = mean(lo, k) - mean(k, hi);
    if (drop > best) {
      best = drop;
      best_k = k;
    }
  }
  if (!std::isfinite(best)) return std::nullopt;
  // μ_s: the sticking trend at the break, fitted up to `guard_s` before it and extended to it. The break found can
  // be a few readings late; slipping readings at the end of the line would pull its end down (an end point is the
  // most leveraged value of a line), while a few sticking ones left out cost nothing
  double s0 = 0, s1 = 0, s2 = 0, sy = 0, sty = 0;
  for (std::size_t i = 0; i < best_k; ++i) {
    const double dt = s[i].t_s - s[best_k].t_s;
    if (dt < -line_window_s || dt > -guard_s) continue;
    s0 += w[i];
    s1 += w[i] * dt;
    s2 += w[i] * dt * dt;
    sy += w[i] * r[i];
    sty += w[i] * dt * r[i];
  }
  const double det = s0 * s2 - s1 * s1;
  if (!(det > 0)) return std::nullopt;
  const double mu_static = (s2 * sy - s1 * sty) / det;
  // μ_k over the slip, its first 50 ms left out
  double sn = 0, st = 0;
  for (std::size_t i = best_k; i < n; ++i) {
    if (s[i].t_s < s[best_k].t_s + 0.05) continue;
    sn += s[i].f_n;
    st += s[i].f_t;
  }
  if (!(sn > 0)) return std::nullopt;
  return SideResult{mu_static, st / sn, s[best_k].t_s};
}

SideResult AngledPush(Robot& robot, const models::BoxParams& believed, const FingerProcedureOptions& o, double side) {
  const FaceFrame face = FaceNegX(believed);
  const double r = robot.radius_m();
  // to the standoff point in front of the face centre, then touch the face
  robot.Wait(0.2);
  robot.MoveTo(StandoffPoint_W(robot.pose(), face, 0.0, r + o.standoff_m), o.move_speed_mps);
  const Eigen::Vector2d n0_W = robot.pose().RotateToParent(face.n_in_O);
  if (!robot.ApproachUntilContact(n0_W, o.push_speed_mps, o.standoff_m + 0.02)) {
    throw ProcedureFailure("no contact with face -x where the camera puts it");
  }
  // push in the direction ψ (in W), turned from the face normal towards `side` · t and steered so that the filtered
  // ratio r = f_t/f_n follows a slow ramp: while the finger sticks r follows, once it slips r stays at μ_k and ψ runs
  // to its limit. ψ is integrated, never set from a camera frame: a frame's yaw noise would make r jump, and the
  // finger would break loose at the top of a jump instead of on the trend (docs).
  const double t0 = robot.t();
  const std::size_t first_force = robot.forces().size();
  const double gain = 0.7;  // [rad/s per unit of ratio]
  double yaw_f = robot.pose().theta();  // low-passed face yaw for the ratio the controller sees
  std::size_t frames_seen = robot.frames().size();
  double psi = yaw_f, r_filt = 0.0;
  bool have_r = false;
  int below = 0;
  const double dt = robot.dt_s();
  while (robot.t() - t0 < o.max_push_time_s) {
    const geometry::Pose2& X = robot.pose();
    if (robot.frames().size() != frames_seen) {
      frames_seen = robot.frames().size();
      yaw_f += 0.3 * geometry::WrapAngle(X.theta() - yaw_f);
    }
    const Eigen::Vector2d n_W = Rot(yaw_f, face.n_in_O), t_W = Rot(yaw_f, face.t_O);
    robot.Step(o.push_speed_mps * Rot(psi, face.n_in_O));
    Eigen::Vector2d f;
    if (robot.TakeNewForce(&f)) {
      below = f.norm() < o.contact_force_N ? below + 1 : 0;
      const double fn = f.dot(n_W);
      if (fn > o.contact_force_N) {
        const double ratio = side * f.dot(t_W) / fn;
        r_filt = have_r ? r_filt + 0.05 * (ratio - r_filt) : ratio;
        have_r = true;
      }
    }
    if (below > 20) break;
    const double r_ref = o.ratio_rate_per_s * (robot.t() - t0);
    const double rate = std::clamp(gain * (r_ref - r_filt), -o.angle_rate_radps, o.angle_rate_radps);
    // γ = side·(ψ − face yaw) stays in [0, γ_max]: the finger never pulls away from the face
    psi += side * rate * dt;
    const double gamma = side * geometry::WrapAngle(psi - yaw_f);
    if (gamma < 0.0) psi = yaw_f;
    if (gamma > o.max_angle_rad) psi = yaw_f + side * o.max_angle_rad;
    // stop before the fingertip reaches the end of the face
    const Eigen::Vector2d p_OF = X.TransformToChild(robot.p_WF());
    if (side * p_OF.dot(face.t_O) > face.half_width_m - r - 0.004) break;
  }
  const double t1 = robot.t();
  // let go: stop, back off along the normal
  robot.Wait(0.1);
  const Eigen::Vector2d n_W = robot.pose().RotateToParent(face.n_in_O);
  robot.MoveTo(robot.p_WF() - 0.02 * n_W, o.move_speed_mps);
  robot.Wait(0.1);  // the camera frames of the push's last instants arrive

  // each force reading in the face frame, the face's yaw from the camera frames around it; a second pass takes the
  // yaw from frames on the reading's own side of the break only
  const auto project = [&](double t_break) {
    std::vector<FaceForce> samples;
    const auto& forces = robot.forces();
    for (std::size_t i = first_force; i < forces.size(); ++i) {
      const ForceSample& s = forces[i];
      if (s.t_s < t0 + 0.2 || s.t_s > t1) continue;
      const bool before = s.t_s < t_break;
      const double inf = std::numeric_limits<double>::infinity();
      const double yaw = robot.YawAt(s.t_s, 0.2, before ? -inf : t_break, before ? t_break : inf);
      const double fn = s.f_W.dot(Rot(yaw, face.n_in_O));
      if (fn < o.contact_force_N) continue;
      samples.push_back({s.t_s, fn, side * s.f_W.dot(Rot(yaw, face.t_O))});
    }
    return FitStickSlip(samples, 0.3, 0.5, 0.05);
  };
  const auto first = project(std::numeric_limits<double>::infinity());
  if (!first) throw ProcedureFailure("too few force readings in contact to find the stick-slip break");
  const auto fit = project(first->t_break_s);
  return fit ? *fit : *first;
}

// ---------------------------------------------------------------------------------------------------------------
// centre of pressure
// ---------------------------------------------------------------------------------------------------------------

struct Poke {
  double u_m;        // tangential coordinate of the contact in the camera's O (camera error not yet removed)
  double dyaw_rad;   // yaw change over the poke
  double theta_rad;  // yaw at rest after the poke
  double normal_m;   // n_in·q + half_depth + r: the camera's error along the face normal (R n_in)·c
};

Poke DoPoke(Robot& robot, const FaceFrame& face, double u, double depth_m, const FingerProcedureOptions& o) {
  const double r = robot.radius_m();
  // to the standoff point (straight, parallel to the face when already in front of it), then rest
  robot.MoveTo(StandoffPoint_W(robot.pose(), face, u, r + o.standoff_m), o.move_speed_mps);
  double ta = robot.t();
  robot.Wait(o.rest_window_s + 0.12);
  const geometry::Pose2 before = robot.RestPose(ta, ta + o.rest_window_s);
  // touch, then push `depth_m` along the normal
  const Eigen::Vector2d n_W = Rot(before.theta(), face.n_in_O);
  if (!robot.ApproachUntilContact(n_W, o.poke_speed_mps, o.standoff_m + 0.012)) {
    throw ProcedureFailure("no contact with the face during a poke");
  }
  const Eigen::Vector2d p_touch = robot.p_WF();
  const double t_end = robot.t() + 3.0 * depth_m / o.poke_speed_mps + 1.0;
  while ((robot.p_WF() - p_touch).dot(n_W) < depth_m) {
    if (robot.t() > t_end) throw ProcedureFailure("a poke did not advance");
    robot.Step(o.poke_speed_mps * n_W);
  }
  robot.Wait(0.2);
  // at rest, finger still touching: pose and fingertip
  ta = robot.t();
  const Eigen::Vector2d p_WF = robot.HoldAndAverageFingertipUntil(ta + o.rest_window_s + 0.12);
  const geometry::Pose2 after = robot.RestPose(ta, ta + o.rest_window_s);
  // back off along the normal
  robot.MoveTo(p_WF - o.standoff_m * Rot(after.theta(), face.n_in_O), o.move_speed_mps);
  const Eigen::Vector2d q = after.TransformToChild(p_WF);
  return {q.dot(face.t_O), after.theta() - before.theta(), after.theta(), q.dot(face.n_in_O) + face.half_depth_m + r};
}

// zero of the line through two pokes (interpolation between a bracketing pair)
double PairZero(const Poke& a, const Poke& b) {
  if (a.dyaw_rad == b.dyaw_rad) return 0.5 * (a.u_m + b.u_m);
  return a.u_m + (b.u_m - a.u_m) * a.dyaw_rad / (a.dyaw_rad - b.dyaw_rad);
}

// zero of the least-squares line Δθ = a + b u through the pokes with |Δθ| ≤ max_dyaw (nullopt if the slope has not
// the expected sign or fewer than two pokes count)
std::optional<double> LineZero(const std::vector<Poke>& pokes, double max_dyaw, double slope_sign) {
  double s0 = 0, s1 = 0, s2 = 0, sy = 0, sty = 0;
  for (const Poke& p : pokes) {
    if (std::abs(p.dyaw_rad) > max_dyaw) continue;
    s0 += 1;
    s1 += p.u_m;
    s2 += p.u_m * p.u_m;
    sy += p.dyaw_rad;
    sty += p.u_m * p.dyaw_rad;
  }
  const double det = s0 * s2 - s1 * s1;
  if (s0 < 2 || det <= 1e-18) return std::nullopt;
  const double a = (s2 * sy - s1 * sty) / det, b = (s0 * sty - s1 * sy) / det;
  if (!(b * slope_sign > 0)) return std::nullopt;
  return -a / b;
}

// The pokes of one face: two bracketing ones far out (±span), whose interpolated zero u₀ is rough (far from the
// centre of pressure Δθ is not linear in u); a pair at u₀ ± δ, then the zero u₁ of the line through the four; the
// remaining fine pokes at u₁ + (−δ/2, +δ/2, 0, …). Returns the pokes and the zero of the least-squares line through
// all of them that turned the object by less than 8° (the linear range).
std::pair<std::vector<Poke>, double> PokeFace(Robot& robot, const FaceFrame& face, const FingerProcedureOptions& o) {
  const double push_length = 2.0 * face.half_depth_m;
  // Δθ grows like d/l² for a poke d along a box of length l (docs): 2 l² gives ≈ 0.1°/mm of offset
  const double depth = std::clamp(2.0 * push_length * push_length, 0.004, 0.02);
  const double width = 2.0 * face.half_width_m;
  const double span = std::max(o.poke_span_share * width, std::min(0.3 * width, 0.015));
  const double d = o.fine_half_span_m;
  const double max_dyaw = 8.0 * kDeg;
  std::vector<Poke> pokes;
  pokes.push_back(DoPoke(robot, face, -span, depth, o));
  pokes.push_back(DoPoke(robot, face, +span, depth, o));
  if ((pokes[0].dyaw_rad > 0) == (pokes[1].dyaw_rad > 0)) {
    throw ProcedureFailure("the two bracketing pokes turned the object the same way: centre of pressure outside ±" +
                           internal::Str(span) + " m");
  }
  const double slope_sign = (pokes[1].dyaw_rad - pokes[0].dyaw_rad) / (pokes[1].u_m - pokes[0].u_m) > 0 ? 1.0 : -1.0;
  const double u0 = std::clamp(PairZero(pokes[0], pokes[1]), -span, span);
  double u1 = u0;
  if (o.fine_pokes >= 2) {
    pokes.push_back(DoPoke(robot, face, std::clamp(u0 - d, -span, span), depth, o));
    pokes.push_back(DoPoke(robot, face, std::clamp(u0 + d, -span, span), depth, o));
    u1 = std::clamp(LineZero(pokes, max_dyaw, slope_sign).value_or(u0), -span, span);
  }
  for (int i = 2; i < o.fine_pokes; ++i) {
    const double k = (i - 2) % 3 == 0 ? -0.5 : ((i - 2) % 3 == 1 ? 0.5 : 0.0);
    pokes.push_back(DoPoke(robot, face, std::clamp(u1 + k * d, -span, span), depth, o));
  }
  const double zero = std::clamp(LineZero(pokes, max_dyaw, slope_sign).value_or(u1), -span, span);
  return {pokes, zero};
}

void Check(const models::BoxParams& believed, const models::BoxParams& truth, const FingerProcedureOptions& o) {
  believed.Validate();
  truth.Validate();
  o.Validate();
}

}  // namespace

void FingerProcedureOptions::Validate() const {
  const auto positive = [](const char* field, double v) {
    if (!(std::isfinite(v) && v > 0.0)) {
      throw std::invalid_argument(std::string("FingerProcedureOptions.") + field + " must be > 0, got " +
                                  internal::Str(v));
    }
  };
  if (repetitions < 1) {
    throw std::invalid_argument("FingerProcedureOptions.repetitions must be >= 1, got " + std::to_string(repetitions));
  }
  if (fine_pokes < 0) {
    throw std::invalid_argument("FingerProcedureOptions.fine_pokes must be >= 0, got " + std::to_string(fine_pokes));
  }
  positive("fine_half_span_m", fine_half_span_m);
  positive("finger_height_m", finger_height_m);
  positive("standoff_m", standoff_m);
  positive("contact_force_N", contact_force_N);
  positive("move_speed_mps", move_speed_mps);
  positive("push_speed_mps", push_speed_mps);
  positive("ratio_rate_per_s", ratio_rate_per_s);
  positive("angle_rate_radps", angle_rate_radps);
  positive("max_push_time_s", max_push_time_s);
  positive("poke_speed_mps", poke_speed_mps);
  positive("rest_window_s", rest_window_s);
  positive("touch_speed_mps", touch_speed_mps);
  positive("calibration_rest_window_s", calibration_rest_window_s);
  if (!(calibration_touch_span_share > 0.0 && calibration_touch_span_share < 0.5)) {
    throw std::invalid_argument("FingerProcedureOptions.calibration_touch_span_share must be in (0, 0.5), got " +
                                internal::Str(calibration_touch_span_share));
  }
  if (!(max_angle_rad > 0.0 && max_angle_rad < 0.5 * 3.141592653589793)) {
    throw std::invalid_argument("FingerProcedureOptions.max_angle_rad must be in (0, π/2), got " +
                                internal::Str(max_angle_rad));
  }
  if (!(poke_span_share > 0.0 && poke_span_share < 0.5)) {
    throw std::invalid_argument("FingerProcedureOptions.poke_span_share must be in (0, 0.5), got " +
                                internal::Str(poke_span_share));
  }
}

sim::Scenario MakeFingerExplorationScenario(const models::BoxParams& truth, const FingerProcedureOptions& options,
                                            std::uint64_t seed) {
  truth.Validate();
  options.Validate();
  sim::Scenario s;
  s.source = "finger exploration";
  s.object = truth;
  // the camera tracks O = G; the exact truth carries the offset in its pressure (the other truths cannot hide it)
  s.object.com_offset_m.setZero();
  if (options.world == sim::TruthKind::kExact) s.exact.com_offset_m = truth.com_offset_m.head<2>();
  s.truth = options.world;
  s.seed = seed;
  s.duration_s = 1e6;  // the procedure decides when it is done
  s.initial_pose = geometry::Pose2(0.6, 0.0, 0.0);
  s.finger_height_m = options.finger_height_m;
  s.finger_start_W = Eigen::Vector2d(0.6 - 0.5 * truth.dimensions_m.x() - s.finger.radius_m - 0.02, 0.0);
  s.Validate();
  return s;
}

FingerFrictionTrial RunFingerFrictionTrial(sim::World& world, const models::BoxParams& believed,
                                           const FingerProcedureOptions& options) {
  FingerFrictionTrial out;
  try {
    Robot robot(world, options);
    robot.Tare(0.3);
    for (int k = 0; k < 2; ++k) {
      const SideResult s = AngledPush(robot, believed, options, k == 0 ? 1.0 : -1.0);
      out.mu_static_side[k] = s.mu_static;
      out.mu_kinetic_side[k] = s.mu_kinetic;
    }
    out.mu_static = 0.5 * (out.mu_static_side[0] + out.mu_static_side[1]);
    out.mu_kinetic = 0.5 * (out.mu_kinetic_side[0] + out.mu_kinetic_side[1]);
    out.ok = std::isfinite(out.mu_static) && std::isfinite(out.mu_kinetic);
    if (!out.ok) out.status = "non-finite friction ratio";
  } catch (const ProcedureFailure& e) {
    out.status = e.what();
  }
  return out;
}

CopOffsetTrial RunCopOffsetTrial(sim::World& world, const models::BoxParams& believed,
                                 const FingerProcedureOptions& options) {
  CopOffsetTrial out;
  try {
    Robot robot(world, options);
    robot.Tare(0.3);
    robot.Wait(0.2);
    const FaceFrame fx = FaceNegX(believed), fy = FaceNegY(believed);
    const auto [px, zero_x] = PokeFace(robot, fx, options);
    GoRoundToFaceNegY(robot, fx, fy, options.move_speed_mps);
    const auto [py, zero_y] = PokeFace(robot, fy, options);
    // the camera's translation error c (true = camera + c): each poke at rest gives (R n_in)·c
    Eigen::Matrix2d A = Eigen::Matrix2d::Zero();
    Eigen::Vector2d b = Eigen::Vector2d::Zero();
    const auto add = [&](const std::vector<Poke>& pokes, const FaceFrame& f) {
      for (const Poke& p : pokes) {
        const Eigen::Vector2d a = Rot(p.theta_rad, f.n_in_O);
        A += a * a.transpose();
        b += a * p.normal_m;
      }
    };
    add(px, fx);
    add(py, fy);
    const Eigen::Vector2d c = A.ldlt().solve(b);
    // the zero crossing on each face, moved by the camera's error along the face
    const auto corrected = [&](const std::vector<Poke>& pokes, double zero, const FaceFrame& f) {
      double theta = 0;
      for (const Poke& p : pokes) theta += p.theta_rad;
      theta /= static_cast<double>(pokes.size());
      return zero - Rot(theta, f.t_O).dot(c);
    };
    out.p_GP = Eigen::Vector2d(corrected(py, zero_y, fy), corrected(px, zero_x, fx));
    out.camera_offset_W = c;
    out.pokes = static_cast<int>(px.size() + py.size());
    out.ok = out.p_GP.allFinite();
    if (!out.ok) out.status = "non-finite centre of pressure";
  } catch (const ProcedureFailure& e) {
    out.status = e.what();
  }
  return out;
}

sim::Scenario MakeCameraCalibrationScenario(const models::BoxParams& box, const geometry::Pose2& X_WO,
                                            const FingerProcedureOptions& options, std::uint64_t seed) {
  box.Validate();
  options.Validate();
  if (!X_WO.vector().allFinite()) throw std::invalid_argument("the calibration box's pose must be finite");
  sim::Scenario s;
  s.source = "camera calibration";
  s.object = box;
  s.object.com_offset_m.setZero();  // a calibration box: the camera and the touches see the same centre
  s.truth = options.world;
  s.seed = seed;
  s.duration_s = 1e6;  // the procedure decides when it is done
  s.initial_pose = X_WO;
  s.finger_height_m = options.finger_height_m;
  s.finger_start_W = X_WO * Eigen::Vector2d(-0.5 * box.dimensions_m.x() - s.finger.radius_m - 0.02, 0.0);
  s.Validate();
  return s;
}

namespace {

// one calibration touch: the camera's rest pose while the finger touched, the fingertip centre then (true W), and
// the touched face
struct Touch {
  geometry::Pose2 Z_hatW;  // camera pose (reads X_ŴW · X_WO)
  Eigen::Vector2d p_WF;
  FaceFrame face;
};

Touch DoTouch(Robot& robot, const FaceFrame& face, double u, const FingerProcedureOptions& o) {
  const double r = robot.radius_m();
  robot.MoveTo(StandoffPoint_W(robot.pose(), face, u, r + o.standoff_m), o.move_speed_mps);
  robot.Wait(0.2);
  const Eigen::Vector2d n_W = Rot(robot.pose().theta(), face.n_in_O);
  if (!robot.ApproachUntilContact(n_W, o.touch_speed_mps, o.standoff_m + 0.012)) {
    throw ProcedureFailure("no contact with the calibration box where the camera puts its face");
  }
  // hold still, finger touching: average the fingertip readings and the camera frames
  robot.Wait(0.1);
  const double ta = robot.t();
  const Eigen::Vector2d p_WF = robot.HoldAndAverageFingertipUntil(ta + o.calibration_rest_window_s + 0.12);
  Touch out{robot.RestPose(ta, ta + o.calibration_rest_window_s), p_WF, face};
  robot.MoveTo(out.p_WF - o.standoff_m * n_W, o.move_speed_mps);
  return out;
}

// gap of a touch under the calibration estimate C = X_ŴW: the fingertip centre's distance outside the face of the
// box at C⁻¹ · Ẑ, minus the finger radius (zero for the true C)
double TouchGap(const Touch& k, const geometry::Pose2& C, double radius_m) {
  const Eigen::Vector2d q = (C.Inverse() * k.Z_hatW).TransformToChild(k.p_WF);
  return -q.dot(k.face.n_in_O) - k.face.half_depth_m - radius_m;
}

}  // namespace

CameraCalibration RunCameraCalibration(sim::World& world, const models::BoxParams& box,
                                       const FingerProcedureOptions& options) {
  box.Validate();
  options.Validate();
  CameraCalibration out;
  const double t0 = world.time();
  try {
    Robot robot(world, options);
    robot.Tare(0.3);
    robot.Wait(0.2);
    const double r = robot.radius_m();
    const FaceFrame fx = FaceNegX(box), fy = FaceNegY(box);
    std::vector<Touch> touches;
    // A gentle touch moves the box by the approach speed times the detection delay (≈ 0.05 mm): the box stays put
    // while one face is touched, so one camera pose averaged from the first touch to the last serves all three. Per
    // touch, the camera's position noise over the lever of the touches would dominate the yaw (docs).
    const auto touch_face = [&](const FaceFrame& f) {
      const double s = options.calibration_touch_span_share * 2.0 * f.half_width_m;
      const double t_first = robot.t();
      for (const double u : {-s, 0.0, s}) touches.push_back(DoTouch(robot, f, u, options));
      const geometry::Pose2 Z = robot.RestPose(t_first, robot.t());
      for (std::size_t k = touches.size() - 3; k < touches.size(); ++k) touches[k].Z_hatW = Z;
    };
    touch_face(fx);
    GoRoundToFaceNegY(robot, fx, fy, options.move_speed_mps);
    touch_face(fy);
    // Gauss–Newton on (t_x, t_y, φ), from C = I; the gaps are nearly linear in the small C
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    const auto pose = [](const Eigen::Vector3d& v) { return geometry::Pose2(v.x(), v.y(), v.z()); };
    const int n = static_cast<int>(touches.size());
    Eigen::VectorXd g(n);
    for (int it = 0; it < 8; ++it) {
      Eigen::MatrixXd J(n, 3);
      for (int k = 0; k < n; ++k) {
        g(k) = TouchGap(touches[static_cast<std::size_t>(k)], pose(c), r);
        for (int j = 0; j < 3; ++j) {
          const double h = 1e-6;  // [m] or [rad]
          Eigen::Vector3d cp = c, cm = c;
          cp(j) += h;
          cm(j) -= h;
          J(k, j) = (TouchGap(touches[static_cast<std::size_t>(k)], pose(cp), r) -
                     TouchGap(touches[static_cast<std::size_t>(k)], pose(cm), r)) /
                    (2.0 * h);
        }
      }
      const Eigen::Vector3d step = J.colPivHouseholderQr().solve(-g);
      c += step;
      if (step.norm() < 1e-12) break;
    }
    for (int k = 0; k < n; ++k) g(k) = TouchGap(touches[static_cast<std::size_t>(k)], pose(c), r);
    out.X_hatW_W = pose(c);
    out.X_WO_box = out.X_hatW_W.Inverse() * touches.back().Z_hatW;
    out.touches = n;
    out.rms_residual_m = std::sqrt(g.squaredNorm() / n);
    out.ok = c.allFinite();
    if (!out.ok) out.status = "non-finite calibration";
  } catch (const ProcedureFailure& e) {
    out.status = e.what();
  }
  out.duration_s = world.time() - t0;
  return out;
}

models::BoxParams CameraCalibrationBox() {
  models::BoxParams b;
  b.name = "calibration-box";
  b.dimensions_m = {0.10, 0.10, 0.10};
  b.mass_kg = 0.5;
  b.mu_table = {0.298, 0.269};
  b.mu_finger = {0.693, 0.567};
  b.Validate();
  return b;
}

CameraCalibration CalibrateCamera(const FingerProcedureOptions& options, const geometry::Pose2& X_WO) {
  const models::BoxParams box = CameraCalibrationBox();
  sim::World world(MakeCameraCalibrationScenario(box, X_WO, options, options.seed));
  return RunCameraCalibration(world, box, options);
}

FingerFrictionEstimates MeasureFingerFriction(const models::BoxParams& believed, const models::BoxParams& truth,
                                              const FingerProcedureOptions& options) {
  Check(believed, truth, options);
  std::vector<double> mus, muk;
  for (int i = 0; i < options.repetitions; ++i) {
    // the truth only builds the world; the procedure sees the world
    sim::World world(MakeFingerExplorationScenario(truth, options, sim::StreamSeed(options.seed, i)));
    const FingerFrictionTrial trial = RunFingerFrictionTrial(world, believed, options);
    if (!trial.ok) continue;
    mus.push_back(trial.mu_static);
    muk.push_back(trial.mu_kinetic);
  }
  return {Summarize("mu_finger_static", "press-slide", std::move(mus)),
          Summarize("mu_finger_kinetic", "press-slide", std::move(muk))};
}

CopOffsetEstimates MeasureCopOffset(const models::BoxParams& believed, const models::BoxParams& truth,
                                    const FingerProcedureOptions& options) {
  Check(believed, truth, options);
  if (options.world != sim::TruthKind::kExact) {
    const std::string why = "the " + std::string(sim::TruthKindName(options.world)) +
                            " truth puts the camera's frame at the centre of mass: it cannot hide an offset";
    return {Unmeasurable("cop_offset_x_m", "poke", why), Unmeasurable("cop_offset_y_m", "poke", why)};
  }
  std::vector<double> xs, ys;
  for (int i = 0; i < options.repetitions; ++i) {
    sim::World world(MakeFingerExplorationScenario(truth, options, sim::StreamSeed(options.seed, i)));
    const CopOffsetTrial trial = RunCopOffsetTrial(world, believed, options);
    if (!trial.ok) continue;
    xs.push_back(trial.p_GP.x());
    ys.push_back(trial.p_GP.y());
  }
  return {Summarize("cop_offset_x_m", "poke", std::move(xs)), Summarize("cop_offset_y_m", "poke", std::move(ys))};
}

}  // namespace oms::exploration
