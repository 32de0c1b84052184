#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "oms/prediction/perturbation_monitor.h"
#include "oms/sim/controlled_push.h"
#include "oms/sim/topple_slide_run.h"

namespace oms::frontend {

/// Alerts and outcomes back to the high level as short sentences (seed fig. 3.1: the low level reports what the
/// object did). Numbers are rounded for reading; the structured fields beside them keep full precision.

/// "the ice tea box" for "ice-tea".
std::string ObjectPhrase(std::string_view object);

/// One alert of the perturbation monitor, e.g. "the coffee box moved 6 mm and 3.0° off its predicted path at
/// t = 3.2 s; the push continued". `push_end_s`: when the push ended (the alert says whether it came before).
std::string DescribeAlert(const prediction::Alert& alert, std::string_view object, double push_end_s);

/// Alerts of one kind close in time, told once: a monitor that fires on every frame while the object keeps
/// misbehaving says so in one sentence, not in hundreds.
struct AlertEvent {
  prediction::AlertKind kind = prediction::AlertKind::kPerturbation;
  double first_t_s = 0.0, last_t_s = 0.0;  ///< detection times of the first and the last alert [s]
  int count = 0;                           ///< alerts merged
  double max_size_m = 0.0, max_size_rad = 0.0;
  std::string text;
};
/// Groups `alerts` per kind: an alert within `gap_s` of the previous one of its kind joins its event. Events are in
/// the order of their first alert. A single alert reads as DescribeAlert says; a group as e.g. "the cereal box kept
/// moving off its predicted path from t = 20.2 s to 60.0 s (212 alerts, up to 11 mm and 12.6°); the push continued".
std::vector<AlertEvent> GroupAlerts(const std::vector<prediction::Alert>& alerts, std::string_view object,
                                    double push_end_s, double gap_s = 1.0);

/// The outcome of a controlled push, e.g. "the ice tea box reached its goal, 0.6 mm and 0.3° off, in 14.2 s".
std::string DescribePushOutcome(const sim::ControlledPushResult& result, std::string_view object);

/// The outcome of a topple (or slide at the sliding height), e.g. "the coffee box toppled: pushed at 0.14 m with
/// 1.3 N, it tipped past 18.2°".
std::string DescribeToppleOutcome(const sim::ToppleSlideResult& result, std::string_view object);

}  // namespace oms::frontend
