#pragma once

#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>

#include "oms/geometry/pose2.h"

namespace oms::frontend {

/// What a movement sentence asks the low level to do, and so which Object Model serves it (seed fig. 3.7: the
/// action selects the model, the object its properties, the rest the goal).
enum class ActionKind {
  kPush,    ///< slide the object on the table to a goal pose: the planar sliding model and the pushing controller
  kTopple,  ///< tip the object over one base edge: the topple/slide model at its toppling height
};
/// "push", "topple".
const char* ActionKindName(ActionKind kind);
/// The model the action selects: "planar_sliding" for kPush, "topple_slide" for kTopple.
const char* ActionModelName(ActionKind kind);

/// The default distance of a direction said without one ("push the ice tea box away") [m].
inline constexpr double kDefaultDistance_m = 0.20;
/// Limits on what a sentence may ask: a relative move's length [m], an absolute coordinate [m], a turn [rad].
inline constexpr double kMaxMove_m = 2.0;
inline constexpr double kMaxCoordinate_m = 5.0;
/// The longest sentence read [bytes]; longer input is an error, not truncated.
inline constexpr std::size_t kMaxSentenceBytes = 500;

/// A parsed movement sentence. Directions are in the robot frame W (front = +x away from the robot, left = +y,
/// turns counter-clockwise about +z positive). A goal is either relative to the object's pose when the action runs
/// (`move_W_m`, `turn_rad`) or a place (`p_W_goal`, with a turn or an absolute yaw), never both.
struct ActionTask {
  ActionKind kind = ActionKind::kPush;
  std::string verb;                           ///< the verb as said ("slide", "tip"), lower case
  std::string object;                         ///< the object's name as the catalog / knowledge base knows it
  std::string object_words;                   ///< the words that named it ("ice tea box")
  Eigen::Vector2d move_W_m = Eigen::Vector2d::Zero();  ///< relative translation in W [m]
  double turn_rad = 0.0;                      ///< relative turn, counter-clockwise positive [rad]
  std::optional<Eigen::Vector2d> p_W_goal;    ///< an absolute goal position in W [m] ("to x 0.7 y -0.12")
  std::optional<double> yaw_goal_rad;         ///< an absolute goal yaw in W [rad] ("… yaw 30")
  bool distance_defaulted = false;            ///< a direction came without a distance: kDefaultDistance_m was used

  /// The goal pose X_WG for an object at X_WO when the action runs (kPush only).
  geometry::Pose2 Goal(const geometry::Pose2& X_WO) const;
};

/// Why a sentence was not understood: the part (a substring of the sentence, empty at its end), where it starts
/// [byte offset], what was expected, and the closest valid form to say instead.
struct ParseError {
  std::string part;
  std::size_t at = 0;
  std::string message;   ///< what was wrong, without the example
  std::string example;   ///< the closest valid sentence
  /// One line: "did not understand 'up' (at 26): <message>; say e.g. '<example>'".
  std::string What() const;
};

/// Either a task or an error, never both.
struct ParseResult {
  std::optional<ActionTask> task;
  ParseError error;  ///< meaningful when !task
  bool ok() const { return task.has_value(); }
};

/// Parses one movement sentence (grammar: docs/action_language.md) naming one of `objects` (names such as
/// "ice-tea"; a hyphen may be said as a space or left out). Any byte sequence is accepted as input: a sentence it
/// cannot map gives an error naming the part, never a guess, never an exception (except std::bad_alloc).
ParseResult ParseAction(std::string_view sentence, const std::vector<std::string>& objects);

/// Every object the built-in catalog knows by name, boxes and other shapes (models::KnownObjectNames).
std::vector<std::string> CatalogObjectNames();

/// A sentence in the language's own words that parses back to `task` (for reports and round-trip tests), e.g.
/// "push the ice-tea box 15 cm to the front and turn it 30 degrees counterclockwise".
std::string CanonicalSentence(const ActionTask& task);

}  // namespace oms::frontend
