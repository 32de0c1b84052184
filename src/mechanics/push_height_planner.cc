#include "oms/mechanics/push_height_planner.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

namespace oms::mechanics {
namespace {

void CheckPositive(double v, const char* name) {
  if (!std::isfinite(v) || !(v > 0.0))
    throw std::invalid_argument(std::string("PlanPushHeight: ") + name + " must be finite and > 0, got " +
                                std::to_string(v));
}

std::string Format(const char* fmt, double a, double b, double c = 0.0, double d = 0.0) {
  char buf[256];
  std::snprintf(buf, sizeof buf, fmt, a, b, c, d);
  return buf;
}

}  // namespace

PushHeightPlan PlanPushHeight(const ToppleSlideModel& model, double object_height_m, const Eigen::Vector2d& push_dir_O,
                              PushMode mode, const PushHeightOptions& options) {
  CheckPositive(object_height_m, "object height [m]");
  CheckPositive(options.finger_diameter_m, "finger_diameter_m");
  CheckPositive(options.slide_margin, "slide_margin");
  CheckPositive(options.no_slide_margin, "no_slide_margin");
  CheckPositive(options.height_margin, "height_margin");
  if (!push_dir_O.allFinite() || !(push_dir_O.norm() > 0.0))
    throw std::invalid_argument("PlanPushHeight: push direction must be finite and non-zero, got (" +
                                std::to_string(push_dir_O.x()) + ", " + std::to_string(push_dir_O.y()) + ")");

  // lever arm of the weight about the tipping edge: COM projection to the hull boundary along the push
  const Eigen::Vector2d c = model.p_OCm().head<2>();
  const auto hit = model.hull_O().IntersectRay(c, push_dir_O);
  const double d = hit ? hit->t : 0.0;  // the COM projection is inside the hull, so the ray always exits
  const double mg = model.weight_N();
  const double mu = model.mu_static();
  auto topple_force = [&](double h) { return mg * d / h; };  // eq. 5.3 / 5.4 with l/2 → d

  PushHeightPlan plan;
  // admissible heights (eq. 5.5)
  plan.h_min_m = 0.5 * options.finger_diameter_m * options.height_margin;
  plan.h_max_m = object_height_m - plan.h_min_m;
  if (plan.h_min_m > plan.h_max_m) {
    plan.message = Format("no admissible pushing height: h_min = %.4g m > h_max = %.4g m (object too low for the "
                          "finger)",
                          plan.h_min_m, plan.h_max_m);
    return plan;
  }

  // force window (eq. 5.1–5.4)
  const bool slide = mode == PushMode::kSlide;
  if (slide) {
    plan.force_low_N = options.slide_margin * mg * mu;    // sure to slide (eq. 5.2)
    plan.force_high_N = topple_force(plan.h_min_m);       // does not tip even at the lowest height (eq. 5.4)
  } else {
    plan.force_low_N = topple_force(plan.h_max_m);        // tips even at the highest height (eq. 5.3)
    plan.force_high_N = options.no_slide_margin * mg * mu;  // sure not to slide (eq. 5.1)
  }
  if (plan.force_low_N >= plan.force_high_N) {
    plan.message = slide ? Format("slide-only push impossible: sliding needs F >= %.4g N but the object tips above "
                                  "%.4g N even at the lowest height h_min = %.4g m",
                                  plan.force_low_N, plan.force_high_N, plan.h_min_m)
                         : Format("topple-only push impossible: tipping needs F > %.4g N even at the highest height "
                                  "h_max = %.4g m but the object slides above %.4g N",
                                  plan.force_low_N, plan.h_max_m, plan.force_high_N);
    return plan;
  }

  // the middle of the window, and the height whose tipping threshold it is (h = m g d / F)
  const double f_mid = 0.5 * (plan.force_low_N + plan.force_high_N);
  const double h = d > 0.0 ? mg * d / f_mid : plan.h_min_m;
  plan.feasible = true;
  plan.height_m = std::clamp(h, plan.h_min_m, plan.h_max_m);
  plan.force_N = topple_force(plan.height_m);
  plan.message = Format(slide ? "slide: push at h = %.4g m; it slides at %.4g N, below the tipping threshold %.4g N"
                              : "topple: push at h = %.4g m; it tips at %.4g N, below the sliding threshold %.4g N",
                        plan.height_m, slide ? mg * mu : plan.force_N, slide ? plan.force_N : mg * mu);
  if (plan.height_m != h) plan.message += Format(" (height clamped from %.4g m)", h, 0.0);
  return plan;
}

}  // namespace oms::mechanics
