#pragma once

#include <string>

#include <Eigen/Core>

#include "oms/mechanics/topple_slide_model.h"

namespace oms::mechanics {

/// Safety margins of the push-height planner (seed sec. 5.1). Defaults are the thesis's.
struct PushHeightOptions {
  double finger_diameter_m = 0.02;  ///< fingertip diameter along the table normal, h_finger [m]
  double slide_margin = 1.1;        ///< sliding is sure above slide_margin · m g μ_s (eq. 5.2)
  double no_slide_margin = 0.9;     ///< sliding is excluded below no_slide_margin · m g μ_s (eq. 5.1)
  double height_margin = 1.2;       ///< pushing heights within [h_finger/2 · margin, h_object − h_finger/2 · margin]
                                    ///< (eq. 5.5)
};

/// What the push should do to the object.
enum class PushMode {
  kSlide,   ///< slide without tipping
  kTopple,  ///< tip without sliding
};

/// A pushing height and force for a horizontal push (seed sec. 5.1).
struct PushHeightPlan {
  bool feasible = false;
  double height_m = 0.0;      ///< pushing height above the table [m] (meaningful when feasible)
  /// The tipping threshold m g d / h at height_m [N]: the midpoint (F_low + F_high)/2 unless the height was clamped
  /// to [h_min, h_max]. Slide mode: push with any force in [F_low, force_N) — it slides before it could tip.
  /// Topple mode: push beyond force_N but below F_high — it tips before it could slide.
  double force_N = 0.0;
  double force_low_N = 0.0;   ///< F_low [N]: slide 1.1 m g μ_s; topple m g d / h_max
  double force_high_N = 0.0;  ///< F_high [N]: slide m g d / h_min; topple 0.9 m g μ_s
  double h_min_m = 0.0;       ///< lowest admissible height h_finger/2 · 1.2 [m] (eq. 5.5)
  double h_max_m = 0.0;       ///< highest admissible height h_object − h_finger/2 · 1.2 [m] (eq. 5.5)
  std::string message;        ///< why it is infeasible, or a summary of the plan, with the numbers
};

/// Chooses the height of a horizontal push along push_dir_O (seed sec. 5.1, eq. 5.1–5.5, fig. 5.2). The tipping
/// threshold at height h is F_t(h) = m g d / h (eq. 5.3, with d the distance from the centre of mass's projection to
/// the support hull's boundary along push_dir_O; d = l/2 for a centred box). Slide mode needs a force window
/// F_low = 1.1 m g μ_s < F_high = F_t(h_min); topple mode F_low = F_t(h_max) < F_high = 0.9 m g μ_s. When the
/// window exists, F = (F_low + F_high)/2 and h = m g d / F (the thesis prints (F_a − F_b)/2: corrected, see
/// docs/topple_slide.md); h is clamped into [h_min, h_max]. Infeasible (feasible = false, message with the numbers)
/// when h_min > h_max or F_low >= F_high.
/// @param object_height_m  height of the object's top above the table [m]
/// @param push_dir_O       horizontal pushing direction in O (need not be unit)
/// @throws std::invalid_argument for a non-finite or non-positive object height, a zero or non-finite direction, or
/// non-finite / non-positive options.
PushHeightPlan PlanPushHeight(const ToppleSlideModel& model, double object_height_m, const Eigen::Vector2d& push_dir_O,
                              PushMode mode, const PushHeightOptions& options = {});

}  // namespace oms::mechanics
