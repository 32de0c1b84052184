#pragma once

#include <array>

#include <Eigen/Core>

namespace oms::control {

/// A planar pose of a point moving forward along its heading: position (x, y) [m] and heading ψ [rad], in W.
struct PathPose {
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
  double psi = 0.0;
};

/// One piece of a path: an arc turning left (+1) or right (−1) on a circle of the path's radius, or straight (0).
struct PathSegment {
  int turn = 0;
  double length_m = 0.0;
};

/// The shortest forward path of curvature at most 1/R between two poses (Dubins 1957): three pieces, CSC or CCC,
/// optionally followed by a straight lead-in of fixed length that ends at the goal along its heading. Built by the
/// tangent construction on the turning circles (docs/control.md, "The planned path"); the candidate words are
/// checked by integrating them, so a word whose end misses the goal is never returned.
///
/// Used by the pushing controller as the path of the object's nonholonomic point: a unicycle whose curvature the
/// finger's friction cone bounds. Evaluation and projection allocate nothing.
class DubinsPath {
 public:
  static constexpr int kMaxSegments = 4;

  DubinsPath() = default;

  /// The shortest path from `start` to `goal` with turning radius `radius_m`, whose last `lead_in_m` is straight
  /// along the goal heading. @throws std::invalid_argument for a radius ≤ 0, a negative lead-in or non-finite poses.
  static DubinsPath Shortest(const PathPose& start, const PathPose& goal, double radius_m, double lead_in_m = 0.0);

  const PathPose& start() const { return start_; }
  double radius_m() const { return radius_; }
  double length_m() const { return length_; }
  int size() const { return size_; }
  const PathSegment& segment(int i) const { return segments_[i]; }
  /// The word, e.g. "LSR" or "RLRS" (the lead-in appended as S).
  std::array<char, kMaxSegments + 1> word() const;

  /// The pose at arc length s ∈ [0, length] (clamped).
  PathPose At(double s_m) const;
  /// Signed curvature at s [1/m]: +1/R on a left arc, −1/R on a right one, 0 on a straight piece.
  double CurvatureAt(double s_m) const;
  /// The arc length in [s_lo, s_hi] of the path point nearest `q` (exact per piece: a line foot or a circle angle).
  double Project(const Eigen::Vector2d& q, double s_lo, double s_hi) const;

 private:
  PathPose start_;
  double radius_ = 1.0;
  double length_ = 0.0;
  int size_ = 0;
  std::array<PathSegment, kMaxSegments> segments_{};
  std::array<PathPose, kMaxSegments> segment_start_{};  // the pose where each piece begins
  std::array<double, kMaxSegments> segment_s_{};        // arc length where each piece begins

  void Finish();  // fills segment_start_, segment_s_, length_
};

/// The pose at the end of a piece of length `length_m` and turn direction `turn` started at `p` with radius R.
PathPose AdvanceAlong(const PathPose& p, int turn, double length_m, double radius_m);

}  // namespace oms::control
