#include "oms/control/dubins_path.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

#include "internal/format.h"

namespace oms::control {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

double Mod2Pi(double a) {
  double m = std::fmod(a, kTwoPi);
  if (m < 0.0) m += kTwoPi;
  return m;
}

double WrapPi(double a) { return std::remainder(a, kTwoPi); }

Eigen::Vector2d Left(double psi) { return {-std::sin(psi), std::cos(psi)}; }

double Angle(const Eigen::Vector2d& v) { return std::atan2(v.y(), v.x()); }

// centre of the turning circle of direction `turn` (+1 left, −1 right) at pose p
Eigen::Vector2d Centre(const PathPose& p, int turn, double R) { return p.p + turn * R * Left(p.psi); }

// arc length turning `turn` from heading a to heading b
double ArcLength(int turn, double a, double b, double R) { return R * Mod2Pi(turn * (b - a)); }

struct Word {
  std::array<PathSegment, 3> seg{};
  bool valid = false;
  double Length() const { return seg[0].length_m + seg[1].length_m + seg[2].length_m; }
};

Word CurveStraightCurve(const PathPose& s, const PathPose& g, int t1, int t2, double R) {
  Word w;
  const Eigen::Vector2d c1 = Centre(s, t1, R), c2 = Centre(g, t2, R);
  const Eigen::Vector2d v = c2 - c1;
  const double D = v.norm();
  const double gamma = D > 0.0 ? Angle(v) : s.psi;
  double u = gamma, straight = D;
  if (t1 != t2) {
    // the inner tangent: v·left(u) = −t1·2R, so sin(γ − u) = −t1·2R/D
    if (D < 2.0 * R) return w;
    u = gamma + t1 * std::asin(std::min(1.0, 2.0 * R / D));
    straight = std::sqrt(std::max(0.0, D * D - 4.0 * R * R));
  }
  w.seg = {PathSegment{t1, ArcLength(t1, s.psi, u, R)}, PathSegment{0, straight},
           PathSegment{t2, ArcLength(t2, u, g.psi, R)}};
  w.valid = true;
  return w;
}

Word CurveCurveCurve(const PathPose& s, const PathPose& g, int t, double R, int side) {
  Word w;
  const Eigen::Vector2d c1 = Centre(s, t, R), c2 = Centre(g, t, R);
  const Eigen::Vector2d v = c2 - c1;
  const double D = v.norm();
  if (!(D > 0.0) || D > 4.0 * R) return w;
  const Eigen::Vector2d perp = Eigen::Vector2d(-v.y(), v.x()) / D;
  const Eigen::Vector2d cm = 0.5 * (c1 + c2) + side * std::sqrt(std::max(0.0, 4.0 * R * R - 0.25 * D * D)) * perp;
  const Eigen::Vector2d q1 = 0.5 * (c1 + cm), q2 = 0.5 * (cm + c2);
  const double h1 = Angle(q1 - c1) + t * 0.5 * std::numbers::pi;
  const double h2 = Angle(q2 - c2) + t * 0.5 * std::numbers::pi;
  w.seg = {PathSegment{t, ArcLength(t, s.psi, h1, R)}, PathSegment{-t, ArcLength(-t, h1, h2, R)},
           PathSegment{t, ArcLength(t, h2, g.psi, R)}};
  w.valid = true;
  return w;
}

bool Ends(const Word& w, const PathPose& s, const PathPose& g, double R) {
  PathPose p = s;
  for (const PathSegment& seg : w.seg) p = AdvanceAlong(p, seg.turn, seg.length_m, R);
  const double tol = 1e-7 * std::max(1.0, R);
  return (p.p - g.p).norm() <= tol && std::abs(WrapPi(p.psi - g.psi)) <= 1e-7;
}

}  // namespace

PathPose AdvanceAlong(const PathPose& p, int turn, double length_m, double radius_m) {
  PathPose out;
  if (turn == 0) {
    out.p = p.p + length_m * Eigen::Vector2d(std::cos(p.psi), std::sin(p.psi));
    out.psi = p.psi;
    return out;
  }
  const Eigen::Vector2d c = Centre(p, turn, radius_m);
  out.psi = p.psi + turn * length_m / radius_m;
  out.p = c - turn * radius_m * Left(out.psi);
  return out;
}

DubinsPath DubinsPath::Shortest(const PathPose& start, const PathPose& goal, double radius_m, double lead_in_m) {
  if (!(radius_m > 0.0) || !std::isfinite(radius_m) || !(lead_in_m >= 0.0) || !std::isfinite(lead_in_m)) {
    throw std::invalid_argument("Dubins path: the radius must be > 0 and the lead-in >= 0, got " +
                                internal::Str(radius_m) + " and " + internal::Str(lead_in_m));
  }
  if (!start.p.allFinite() || !goal.p.allFinite() || !std::isfinite(start.psi) || !std::isfinite(goal.psi)) {
    throw std::invalid_argument("Dubins path: the start and goal poses must be finite");
  }
  const double R = radius_m;
  PathPose pre = goal;
  pre.p -= lead_in_m * Eigen::Vector2d(std::cos(goal.psi), std::sin(goal.psi));
  Word best;
  double best_length = std::numeric_limits<double>::infinity();
  const auto consider = [&](const Word& w) {
    if (w.valid && w.Length() < best_length && Ends(w, start, pre, R)) {
      best = w;
      best_length = w.Length();
    }
  };
  for (int t1 : {1, -1}) {
    for (int t2 : {1, -1}) consider(CurveStraightCurve(start, pre, t1, t2, R));
    for (int side : {1, -1}) consider(CurveCurveCurve(start, pre, t1, R, side));
  }
  if (!best.valid) {
    // cannot happen for finite input (LSL always exists); a guard against a construction error
    throw std::logic_error("Dubins path: no word reaches the goal");
  }
  DubinsPath path;
  path.start_ = start;
  path.radius_ = R;
  for (const PathSegment& seg : best.seg) {
    if (seg.length_m > 0.0) path.segments_[path.size_++] = seg;
  }
  if (lead_in_m > 0.0) path.segments_[path.size_++] = PathSegment{0, lead_in_m};
  path.Finish();
  return path;
}

void DubinsPath::Finish() {
  PathPose p = start_;
  double s = 0.0;
  for (int i = 0; i < size_; ++i) {
    segment_start_[i] = p;
    segment_s_[i] = s;
    p = AdvanceAlong(p, segments_[i].turn, segments_[i].length_m, radius_);
    s += segments_[i].length_m;
  }
  length_ = s;
}

std::array<char, DubinsPath::kMaxSegments + 1> DubinsPath::word() const {
  std::array<char, kMaxSegments + 1> w{};
  for (int i = 0; i < size_; ++i) w[i] = segments_[i].turn > 0 ? 'L' : (segments_[i].turn < 0 ? 'R' : 'S');
  return w;
}

PathPose DubinsPath::At(double s_m) const {
  if (size_ == 0) return start_;
  const double s = std::clamp(s_m, 0.0, length_);
  int i = size_ - 1;
  while (i > 0 && segment_s_[i] > s) --i;
  return AdvanceAlong(segment_start_[i], segments_[i].turn, s - segment_s_[i], radius_);
}

double DubinsPath::CurvatureAt(double s_m) const {
  if (size_ == 0) return 0.0;
  const double s = std::clamp(s_m, 0.0, length_);
  int i = size_ - 1;
  while (i > 0 && segment_s_[i] > s) --i;
  return segments_[i].turn / radius_;
}

double DubinsPath::Project(const Eigen::Vector2d& q, double s_lo, double s_hi) const {
  if (size_ == 0) return 0.0;
  const double lo = std::clamp(std::min(s_lo, s_hi), 0.0, length_);
  const double hi = std::clamp(std::max(s_lo, s_hi), 0.0, length_);
  double best_s = lo, best_d2 = (At(lo).p - q).squaredNorm();
  const auto consider = [&](double s) {
    const double d2 = (At(s).p - q).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best_s = s;
    }
  };
  for (int i = 0; i < size_; ++i) {
    const double a = std::max(lo, segment_s_[i]);
    const double b = std::min(hi, segment_s_[i] + segments_[i].length_m);
    if (a > b) continue;
    const PathPose& p0 = segment_start_[i];
    if (segments_[i].turn == 0) {
      const double t = (q - p0.p).dot(Eigen::Vector2d(std::cos(p0.psi), std::sin(p0.psi)));
      consider(std::clamp(segment_s_[i] + t, a, b));
    } else {
      // the circle point nearest q, as arc length from the piece's start in the direction of motion
      const int turn = segments_[i].turn;
      const Eigen::Vector2d c = Centre(p0, turn, radius_);
      const double tau = radius_ * Mod2Pi(turn * (Angle(q - c) - Angle(p0.p - c)));
      consider(std::clamp(segment_s_[i] + tau, a, b));
      consider(std::clamp(segment_s_[i] + tau - kTwoPi * radius_, a, b));
      consider(a);
      consider(b);
    }
  }
  return best_s;
}

}  // namespace oms::control
