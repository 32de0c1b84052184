#include "oms/frontend/event_sentences.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>

namespace oms::frontend {
namespace {

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

std::string Format(const char* format, double a, double b = 0.0, double c = 0.0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, format, a, b, c);
  return buf;
}

// why a push that was not declined ended short of its goal, in words
std::string EndReasonWords(const std::string& reason) {
  if (reason == "time_limit") return "it ran out of time";
  if (reason == "lost_contact") return "the finger lost contact";
  if (reason == "leaving") return "the box was moving away from its goal";
  if (reason == "passed") return "the box passed its goal";
  if (reason == "no_contact") return "the finger found no contact";
  if (reason == "reached") return "the controller stopped at the goal's tolerance";
  return reason;
}

}  // namespace

std::string ObjectPhrase(std::string_view object) {
  std::string words(object);
  for (char& c : words) c = (c == '-' || c == '_') ? ' ' : c;
  return "the " + words + " box";
}

std::string DescribeAlert(const prediction::Alert& alert, std::string_view object, double push_end_s) {
  const std::string who = ObjectPhrase(object);
  const std::string after = alert.t_s <= push_end_s ? "; the push continued" : ", after the push";
  switch (alert.kind) {
    case prediction::AlertKind::kPerturbation:
      return who + Format(" moved %.0f mm and %.1f\xC2\xB0 off its predicted path at t = %.1f s", 1e3 * alert.size_m,
                          alert.size_rad * kRadToDeg, alert.onset_stamp_s) +
             after;
    case prediction::AlertKind::kWrongParameters:
      return who + Format(" moves unlike its model (%.1f mm and %.1f\xC2\xB0 RMS off the prediction) at t = %.1f s",
                          1e3 * alert.size_m, alert.size_rad * kRadToDeg, alert.t_s) +
             after;
    case prediction::AlertKind::kLostContact:
      return "the finger lost contact with " + who + Format(" at t = %.1f s", alert.t_s);
  }
  return who + ": unknown alert";
}

std::vector<AlertEvent> GroupAlerts(const std::vector<prediction::Alert>& alerts, std::string_view object,
                                    double push_end_s, double gap_s) {
  std::vector<AlertEvent> events;
  std::vector<const prediction::Alert*> firsts;  // the first alert of each event, for its single-alert sentence
  for (const prediction::Alert& a : alerts) {
    // the newest event of this kind, if the alert is close enough to join it
    AlertEvent* open = nullptr;
    for (auto it = events.rbegin(); it != events.rend(); ++it) {
      if (it->kind == a.kind) {
        if (a.t_s - it->last_t_s <= gap_s) open = &*it;
        break;
      }
    }
    if (open == nullptr) {
      events.push_back({a.kind, a.t_s, a.t_s, 0, 0.0, 0.0, ""});
      firsts.push_back(&a);
      open = &events.back();
    }
    open->last_t_s = a.t_s;
    ++open->count;
    open->max_size_m = std::max(open->max_size_m, a.size_m);
    open->max_size_rad = std::max(open->max_size_rad, a.size_rad);
  }
  const std::string who = ObjectPhrase(object);
  for (std::size_t k = 0; k < events.size(); ++k) {
    AlertEvent& e = events[k];
    if (e.count == 1) {
      e.text = DescribeAlert(*firsts[k], object, push_end_s);
      continue;
    }
    const std::string span = Format("from t = %.1f s to %.1f s (", e.first_t_s, e.last_t_s) +
                             std::to_string(e.count) + " alerts";
    const std::string after = e.last_t_s <= push_end_s ? "; the push continued" : "";
    switch (e.kind) {
      case prediction::AlertKind::kPerturbation:
        e.text = who + " kept moving off its predicted path " + span +
                 Format(", up to %.0f mm and %.1f\xC2\xB0)", 1e3 * e.max_size_m, e.max_size_rad * kRadToDeg) + after;
        break;
      case prediction::AlertKind::kWrongParameters:
        e.text = who + " moved unlike its model " + span +
                 Format(", up to %.1f mm and %.1f\xC2\xB0 RMS)", 1e3 * e.max_size_m, e.max_size_rad * kRadToDeg) +
                 after;
        break;
      case prediction::AlertKind::kLostContact:
        e.text = "the finger lost contact with " + who + " " + span + ")";
        break;
    }
  }
  return events;
}

std::string DescribePushOutcome(const sim::ControlledPushResult& r, std::string_view object) {
  const std::string who = ObjectPhrase(object);
  if (r.declined) {
    std::string s = who + " was not pushed: " + r.feasibility.reason;
    if (r.feasibility.extra_distance_m > 0.0) {
      s += Format("; it would need to start %.2f m farther from its goal", r.feasibility.extra_distance_m);
    }
    return s;
  }
  const std::string off = Format("%.1f mm and %.1f\xC2\xB0", 1e3 * r.final_error_m, r.final_error_rad * kRadToDeg);
  if (r.reached) return who + " reached its goal, " + off + " off, in " + Format("%.1f s", r.duration_s);
  std::string s = who + " stopped " + off + " from its goal after " + Format("%.1f s", r.duration_s) + ": " +
                  EndReasonWords(r.end_reason);
  if (r.faces_touched > 1) s += Format(", and the finger touched %.0f faces", r.faces_touched);
  if (r.disturbed_beyond_reach) {
    s += Format("; a disturbance had left the goal out of reach of one push (predicted %.1f mm and %.1f\xC2\xB0 off)",
                1e3 * r.replan_predicted_error_m, r.replan_predicted_error_rad * kRadToDeg);
  }
  return s;
}

std::string DescribeToppleOutcome(const sim::ToppleSlideResult& r, std::string_view object) {
  const std::string who = ObjectPhrase(object);
  const bool topple = r.mode == mechanics::PushMode::kTopple;
  if (!r.feasible) return who + " cannot be " + (topple ? "toppled" : "slid") + " by one finger: " + r.note;
  const std::string how = Format("pushed at %.3f m with %.2f N", r.height_m, r.force_N);
  if (topple) {
    return r.toppled ? who + " toppled: " + how + Format(", it tipped past %.1f\xC2\xB0", r.tip_angle_deg)
                     : who + " did not topple: " + how + Format(", it tilted %.1f\xC2\xB0 at most", r.tilt_max_deg);
  }
  return r.toppled ? who + " toppled although it was to slide: " + how
                   : who + Format(" slid %.3f m, tilting %.1f\xC2\xB0 at most: ", r.slid_m, r.tilt_max_deg) + how;
}

}  // namespace oms::frontend
