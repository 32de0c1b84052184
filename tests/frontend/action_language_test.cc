#include "oms/frontend/action_language.h"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "oms/sim/random.h"

namespace oms::frontend {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kNoValue = 1e300;  // "not set" in the table below

const std::vector<std::string>& Objects() {
  static const std::vector<std::string> objects = CatalogObjectNames();
  return objects;
}

// one row: a sentence and what it must parse to (a relative move, a place, a topple) or the error it must give
struct Row {
  std::string sentence;
  bool ok = false;
  // when ok
  ActionKind kind = ActionKind::kPush;
  std::string object;
  double dx_m = 0.0, dy_m = 0.0, turn_deg = 0.0;
  double x_m = kNoValue, y_m = kNoValue, yaw_deg = kNoValue;  // a place
  bool defaulted = false;
  // when not ok: the part it names and a word of its message
  std::string part;
  std::string message_has;
};

Row Move(std::string s, std::string object, double dx, double dy, double turn_deg = 0.0) {
  Row r;
  r.sentence = std::move(s);
  r.ok = true;
  r.object = std::move(object);
  r.dx_m = dx;
  r.dy_m = dy;
  r.turn_deg = turn_deg;
  return r;
}
Row Defaulted(std::string s, std::string object, double dx, double dy) {
  Row r = Move(std::move(s), std::move(object), dx, dy);
  r.defaulted = true;
  return r;
}
Row Place(std::string s, std::string object, double x, double y, double yaw_deg = kNoValue, double turn_deg = 0.0) {
  Row r = Move(std::move(s), std::move(object), 0.0, 0.0);
  r.x_m = x;
  r.y_m = y;
  r.yaw_deg = yaw_deg;
  r.turn_deg = turn_deg;
  return r;
}
Row Topple(std::string s, std::string object) {
  Row r = Move(std::move(s), std::move(object), 0.0, 0.0);
  r.kind = ActionKind::kTopple;
  return r;
}
Row Error(std::string s, std::string part, std::string message_has) {
  Row r;
  r.sentence = std::move(s);
  r.ok = false;
  r.part = std::move(part);
  r.message_has = std::move(message_has);
  return r;
}

std::vector<Row> Table() {
  const std::string long_sentence = "slide the ice tea box " + std::string(600, 'a');
  std::string long_spaces = "slide the ice tea box 15 cm to the front";
  long_spaces.insert(5, 480, ' ');  // 520 bytes, over the limit even if mostly blank
  return {
      // the issue's examples
      Move("slide the ice tea box 15 cm to the front", "ice-tea", 0.15, 0.0),
      Move("push the cereal box 10 cm left and turn it 30 degrees", "cereal", 0.0, 0.10, 30.0),
      Place("move the coffee box to x 0.7 y -0.12", "coffee", 0.7, -0.12),
      Topple("topple the coffee box", "coffee"),
      Defaulted("push the ice tea box away", "ice-tea", kDefaultDistance_m, 0.0),
      // paraphrases
      Move("Slide the ice-tea box 15 cm to the front.", "ice-tea", 0.15, 0.0),
      Move("please slide the icetea box 15cm forward", "ice-tea", 0.15, 0.0),
      Move("push the ice tea 15 cm ahead", "ice-tea", 0.15, 0.0),
      Move("move the ice tea box forwards by 15 cm", "ice-tea", 0.15, 0.0),
      Move("shift the ice tea box to the front by 15 centimetres", "ice-tea", 0.15, 0.0),
      Move("nudge the ice tea box 15 cm away from me", "ice-tea", 0.15, 0.0),
      Move("could you push the coffee box 5 cm to the back, please", "coffee", -0.05, 0.0),
      Move("can you please push the coffee box 5 cm backwards", "coffee", -0.05, 0.0),
      Move("bring the coffee box 5 cm closer", "coffee", -0.05, 0.0),
      Move("push the coffee box 5 cm towards me", "coffee", -0.05, 0.0),
      Move("push the coffee box 5 cm toward me!", "coffee", -0.05, 0.0),
      Move("push the coffee box back towards me by 5 cm", "coffee", -0.05, 0.0),
      Move("slide the box of cereal 8 cm to the right", "cereal", 0.0, -0.08),
      Move("slide that cereal carton 8 cm right", "cereal", 0.0, -0.08),
      Move("SLIDE THE CEREAL BOX 8 CM TO THE RIGHT SIDE", "cereal", 0.0, -0.08),
      Move("push the cereal box left 10 cm", "cereal", 0.0, 0.10),
      Move("push the cereal box to the left by 10 cm", "cereal", 0.0, 0.10),
      Move("push the soda can 10 cm left", "soda-can", 0.0, 0.10),  // a cylinder: the name ends in its noun
      Topple("knock over the soda can", "soda-can"),
      // units
      Move("slide the coffee box 0.15 m to the front", "coffee", 0.15, 0.0),
      Move("slide the coffee box 0.15 meters to the front", "coffee", 0.15, 0.0),
      Move("slide the coffee box .15 metres to the front", "coffee", 0.15, 0.0),
      Move("slide the coffee box 150 mm to the front", "coffee", 0.15, 0.0),
      Move("slide the coffee box 150 millimeters to the front", "coffee", 0.15, 0.0),
      Move("slide the coffee box 6 in to the front", "coffee", 6 * 0.0254, 0.0),
      Move("slide the coffee box 6 inches to the front", "coffee", 6 * 0.0254, 0.0),
      Move("slide the coffee box 6\" to the front", "coffee", 6 * 0.0254, 0.0),
      Move("turn the coffee box 0.5 rad", "coffee", 0.0, 0.0, 0.5 / kDeg),
      Move("turn the coffee box 45\xC2\xB0", "coffee", 0.0, 0.0, 45.0),
      Move("rotate the cereal box 90", "cereal", 0.0, 0.0, 90.0),
      Move("rotate the cereal box 20 deg clockwise", "cereal", 0.0, 0.0, -20.0),
      // turns
      Move("turn the ice tea box 30 degrees", "ice-tea", 0.0, 0.0, 30.0),
      Move("turn the ice tea box by 30 degrees counterclockwise", "ice-tea", 0.0, 0.0, 30.0),
      Move("turn the ice tea box 30 degrees counter-clockwise", "ice-tea", 0.0, 0.0, 30.0),
      Move("turn the ice tea box 30 degrees anticlockwise", "ice-tea", 0.0, 0.0, 30.0),
      Move("turn the ice tea box clockwise by 30 degrees", "ice-tea", 0.0, 0.0, -30.0),
      Move("turn the ice tea box 30 degrees to the right", "ice-tea", 0.0, 0.0, -30.0),
      Move("turn the ice tea box left 30 degrees", "ice-tea", 0.0, 0.0, 30.0),
      Move("turn the ice tea box -30 degrees", "ice-tea", 0.0, 0.0, -30.0),
      Move("turn the ice tea box 30 cw", "ice-tea", 0.0, 0.0, -30.0),
      Move("spin the ice tea box around", "ice-tea", 0.0, 0.0, 180.0),
      Move("turn the ice tea box 180 degrees", "ice-tea", 0.0, 0.0, 180.0),
      // compound moves
      Move("push the cereal box 10 cm left and 5 cm to the front", "cereal", 0.05, 0.10),
      Move("push the cereal box 10 cm left, 5 cm to the front", "cereal", 0.05, 0.10),
      Move("push the cereal box 10 cm left then 5 cm forward and then turn it 10 degrees clockwise", "cereal", 0.05,
           0.10, -10.0),
      Move("push the cereal box 10 cm left and turn the box 30 degrees", "cereal", 0.0, 0.10, 30.0),
      Move("push the cereal box 10 cm left and turn the cereal box 30 degrees", "cereal", 0.0, 0.10, 30.0),
      Move("push the coffee box 20 cm to the front and 20 cm to the back and turn it 15 degrees", "coffee", 0.0, 0.0,
           15.0),
      Move("push the coffee box 30 degrees clockwise and 10 cm left", "coffee", 0.0, 0.10, -30.0),
      Move("push the coffee box 10 cm left and 10 cm left", "coffee", 0.0, 0.20),
      // places
      Place("move the coffee box to x 0.7, y -0.12", "coffee", 0.7, -0.12),
      Place("move the coffee box to x = 0.7 and y = -0.12", "coffee", 0.7, -0.12),
      Place("move the coffee box to y -0.12 x 0.7", "coffee", 0.7, -0.12),
      Place("move the coffee box to x 70 cm y -12 cm", "coffee", 0.7, -0.12),
      Place("move the coffee box to 0.7, -0.12", "coffee", 0.7, -0.12),
      Place("move the coffee box to (0.7, -0.12, 30)", "coffee", 0.7, -0.12, 30.0),
      Place("move the coffee box to the position x 0.7 y -0.12 yaw 30 degrees", "coffee", 0.7, -0.12, 30.0),
      Place("move the coffee box to x 0.7 y -0.12 and turn it 20 degrees", "coffee", 0.7, -0.12, kNoValue, 20.0),
      Place("push the coffee box to x 0.7 y -0.12 and turn it to 90 degrees", "coffee", 0.7, -0.12, 90.0),
      Place("move the coffee box to x 0.7 y -0.12 yaw 270", "coffee", 0.7, -0.12, -90.0),
      // toppling
      Topple("tip the coffee box over", "coffee"),
      Topple("tip over the coffee box", "coffee"),
      Topple("knock the coffee box over", "coffee"),
      Topple("push the coffee box over", "coffee"),
      Topple("topple the ice tea box away", "ice-tea"),
      Topple("please topple the cereal box.", "cereal"),
      // unknown objects
      Error("slide the milk box 15 cm to the front", "milk box", "not an object I know"),
      Error("slide the ice box 15 cm to the front", "ice box", "not an object I know"),
      Error("slide the box 15 cm to the front", "box", "which one"),
      Error("slide it 15 cm to the front", "it", "names no object"),
      Error("slide 15 cm to the front", "15", "not an object"),
      Error("slide the", "", "names no object"),
      Error("push the cereal box 10 cm left and turn the coffee box 30 degrees", "the coffee", "second object"),
      // nonsense and bad verbs
      Error("fly the ice tea box to the moon", "fly", "starts with a verb"),
      Error("pull the ice tea box 10 cm towards me", "pull", "only push"),
      Error("lift the coffee box", "lift", "cannot grasp or lift"),
      Error("colorless green ideas sleep furiously", "colorless", "starts with a verb"),
      Error("15 cm to the front", "15", "starts with a verb"),
      Error("slide the ice tea box 15 cm up", "15 cm up", "needs a direction"),
      Error("slide the ice tea box up", "up", "moves on the table"),
      Error("slide the ice tea box ten cm to the front", "ten", "digits"),
      Error("slide the ice tea box 15 to the front", "15", "unit"),
      Error("slide the ice tea box 15 cm", "15 cm", "needs a direction"),
      Error("slide the ice tea box 15 degrees to the front", "15 degrees", "angle where a distance"),
      Error("turn the ice tea box 10 cm", "10 cm", "distance where an angle"),
      Error("slide the ice tea box", "", "not where"),
      Error("turn the ice tea box", "", "not where"),
      Error("turn the ice tea box left", "", "needs its angle"),
      Error("turn the ice tea box 270 degrees", "270 degrees", "beyond 180"),
      Error("turn the ice tea box 30 degrees and turn it 10 degrees", "10", "second turn"),
      Error("turn the ice tea box -30 degrees clockwise", "-30 degrees clockwise", "ambiguous"),
      Error("turn the ice tea box clockwise 30 degrees counterclockwise", "clockwise 30 degrees counterclockwise",
            "two senses"),
      Error("slide the ice tea box -15 cm to the front", "-15 cm to the front", "is a size"),
      Error("slide the ice tea box 3 m to the front", "3 m to the front", "beyond"),
      Error("slide the ice tea box 150 cm to the front and 150 cm left", "", "add up beyond"),
      Error("slide the ice tea box 10 cm left and 10 cm right", "", "cancel"),
      Error("push the cereal box and and turn it 0 degrees", "", "a turn by 0"),  // found by scripts/fuzz.sh
      Error("slide the ice tea box 15 cm to the front and push it back", "push", "one action"),
      Error("slide the ice tea box 15 cm to the front and", "", "ends after 'and'"),
      Error("slide the ice tea box 15 cm to the front. then topple it", ". then topple it", "one sentence"),
      // places gone wrong
      Error("move the coffee box to x 0.7", "to x 0.7", "both x and y"),
      Error("move the coffee box to x 0.7 x 0.8 y 0", "x", "twice"),
      Error("move the coffee box to x 0.7 y -0.12 and 10 cm left", "10 cm left", "either a place"),
      Error("move the coffee box 10 cm left to x 0.7 y -0.12", "to x", "either a place"),
      Error("move the coffee box to x 70 y 0", "to x 70 y 0", "off any table"),
      Error("move the coffee box to x 0.7 y -0.12 yaw 30 and turn it 10 degrees", "10", "second turn"),
      Error("move the coffee box to x y", "y", "number of x"),
      // toppling gone wrong
      Error("topple the coffee box 10 cm to the front", "10 cm to the front", "toppling takes no distance"),
      Error("topple the coffee box to the left", "to the left", "topples away"),
      Error("topple the coffee box to x 0.7 y 0", "to x", "topples where it stands"),
      Error("topple the coffee box and turn it 30 degrees", "30", "no turn"),
      Error("knock the coffee box", "", "knock it over"),
      Error("turn the coffee box 30 degrees over", "over", "belongs to toppling"),
      // empty, blank, odd characters, long input
      Error("", "", "empty"),
      Error("   \t\n ", "", "empty"),
      Error("please", "", "nothing to do"),
      Error("slide the ice tea box 15 cm to the front #now", "#", "not part of the language"),
      Error("slide the ice tea box 15 cm to the fr\xC3\xB6nt", "\xC3\xB6", "not part of the language"),
      Error(std::string("slide the ice tea box 15 cm\0 to the front", 42), std::string("\0", 1),
            "\\x00"),
      Error("slide the ice tea box 15 cm to the front \xFF\xFE", "\xFF", "\\xFF"),
      Error("slide the ice tea box 99999999999999999999999999999999999999 cm to the front",
            "99999999999999999999999999999999999999 cm to the front", "beyond"),
      Error(long_sentence, "", "more than the 500 read"),
      Error(long_spaces, "", "more than the 500 read"),
  };
}

TEST(ActionLanguage, TheTableOfSentencesParsesAsExpected) {
  const auto table = Table();
  ASSERT_GE(table.size(), 80u);
  for (const Row& row : table) {
    SCOPED_TRACE("sentence: \"" + row.sentence + "\"");
    const ParseResult r = ParseAction(row.sentence, Objects());
    ASSERT_EQ(r.ok(), row.ok) << (r.ok() ? CanonicalSentence(*r.task) : r.error.What());
    if (!row.ok) {
      EXPECT_EQ(r.error.part, row.part) << r.error.What();
      EXPECT_NE(r.error.What().find(row.message_has), std::string::npos) << r.error.What();
      EXPECT_FALSE(r.error.example.empty());
      // the example it offers is itself a valid sentence
      EXPECT_TRUE(ParseAction(r.error.example, Objects()).ok()) << r.error.example;
      // the part is the sentence's own text, where it says
      if (!r.error.part.empty()) {
        EXPECT_EQ(row.sentence.substr(r.error.at, r.error.part.size()), r.error.part);
      }
      continue;
    }
    const ActionTask& t = *r.task;
    EXPECT_EQ(t.kind, row.kind);
    EXPECT_EQ(t.object, row.object);
    EXPECT_EQ(t.distance_defaulted, row.defaulted);
    if (row.kind == ActionKind::kTopple) {
      EXPECT_EQ(t.move_W_m.norm(), 0.0);
      EXPECT_FALSE(t.p_W_goal);
      continue;
    }
    EXPECT_NEAR(t.turn_rad, row.turn_deg * kDeg, 1e-12);
    if (row.x_m != kNoValue) {
      ASSERT_TRUE(t.p_W_goal);
      EXPECT_NEAR(t.p_W_goal->x(), row.x_m, 1e-12);
      EXPECT_NEAR(t.p_W_goal->y(), row.y_m, 1e-12);
      ASSERT_EQ(t.yaw_goal_rad.has_value(), row.yaw_deg != kNoValue);
      if (t.yaw_goal_rad) {
        EXPECT_NEAR(*t.yaw_goal_rad, row.yaw_deg * kDeg, 1e-12);
      }
    } else {
      EXPECT_FALSE(t.p_W_goal);
      EXPECT_NEAR(t.move_W_m.x(), row.dx_m, 1e-12);
      EXPECT_NEAR(t.move_W_m.y(), row.dy_m, 1e-12);
    }
  }
}

TEST(ActionLanguage, TheGoalIsTakenFromThePoseWhenTheActionRuns) {
  const geometry::Pose2 X_WO(0.96, -0.28, 10.0 * kDeg);
  const auto move = ParseAction("push the cereal box 10 cm left and turn it 30 degrees", Objects());
  ASSERT_TRUE(move.ok());
  const geometry::Pose2 G = move.task->Goal(X_WO);
  EXPECT_NEAR(G.x(), 0.96, 1e-12);  // directions are in W, not in the object's frame
  EXPECT_NEAR(G.y(), -0.18, 1e-12);
  EXPECT_NEAR(G.theta(), 40.0 * kDeg, 1e-12);
  const auto place = ParseAction("move the coffee box to x 0.7 y -0.12", Objects());
  ASSERT_TRUE(place.ok());
  const geometry::Pose2 P = place.task->Goal(X_WO);
  EXPECT_NEAR(P.x(), 0.7, 1e-12);
  EXPECT_NEAR(P.y(), -0.12, 1e-12);
  EXPECT_NEAR(P.theta(), 10.0 * kDeg, 1e-12);  // a place without a yaw keeps the yaw
  const auto around = ParseAction("turn the coffee box 170 degrees", Objects());
  ASSERT_TRUE(around.ok());
  EXPECT_NEAR(around.task->Goal(X_WO).theta(), 180.0 * kDeg, 1e-12);  // wrapped to (−π, π]
}

TEST(ActionLanguage, TheCanonicalSentenceParsesBackToTheSameTask) {
  // each form of goal, including the ones scripts/fuzz.sh found unprintable: an absolute yaw alone or after a move,
  // and a yaw that wraps to a rounding residue (-9000° is 0 up to 1e-13 rad: printed with an exponent, unreadable)
  for (const std::string s : {"rotate the coffee box to 6\xC2\xB0", "push cereal front turn To-9000", "push the coffee box 10 cm left and turn it to 90",
                              "move the coffee box to x 0.7 y -0.12 yaw 30 and", "topple the cereal box",
                              "move the coffee box to 0.7, -0.12 and turn it 20 degrees clockwise",
                              "turn the ice tea box 0.1 rad"}) {
    SCOPED_TRACE(s);
    const ParseResult r = ParseAction(s, Objects());
    if (!r.ok()) {
      EXPECT_NE(r.error.What().find("ends after 'and'"), std::string::npos) << r.error.What();
      continue;
    }
    const std::string canonical = CanonicalSentence(*r.task);
    const ParseResult again = ParseAction(canonical, Objects());
    ASSERT_TRUE(again.ok()) << canonical << ": " << again.error.What();
    EXPECT_EQ(again.task->kind, r.task->kind);
    EXPECT_NEAR((again.task->move_W_m - r.task->move_W_m).norm(), 0.0, 1e-9);
    EXPECT_NEAR(again.task->turn_rad, r.task->turn_rad, 1e-9);
    EXPECT_EQ(again.task->p_W_goal.has_value(), r.task->p_W_goal.has_value());
    EXPECT_EQ(again.task->yaw_goal_rad.has_value(), r.task->yaw_goal_rad.has_value());
    if (r.task->yaw_goal_rad) {
      EXPECT_NEAR(*again.task->yaw_goal_rad, *r.task->yaw_goal_rad, 1e-9);
    }
  }
  EXPECT_EQ(CanonicalSentence(*ParseAction("rotate the coffee box to 6 degrees", Objects()).task),
            "turn the coffee box to 6 degrees");
}

TEST(ActionLanguage, OnlyTheObjectsItIsGivenAreKnown) {
  // the knowledge base may add instances; a name with a hyphen may be said with a space or run together
  const std::vector<std::string> objects = {"ice-tea", "milk-carton", "tea"};
  const auto milk = ParseAction("push the milk carton 5 cm left", objects);
  ASSERT_TRUE(milk.ok()) << milk.error.What();
  EXPECT_EQ(milk.task->object, "milk-carton");
  const auto longest = ParseAction("push the ice tea 5 cm left", objects);
  ASSERT_TRUE(longest.ok());
  EXPECT_EQ(longest.task->object, "ice-tea");  // the longest name wins over "tea"
  const auto none = ParseAction("push the coffee box 5 cm left", {});
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.error.What().find("no objects are known"), std::string::npos) << none.error.What();
}

TEST(ActionLanguage, TheUnknownObjectsExampleNamesTheClosestKnownOne) {
  const auto r = ParseAction("slide the cereals box 15 cm to the front", Objects());
  ASSERT_FALSE(r.ok());
  EXPECT_EQ(r.error.example, "slide the cereal box 15 cm to the front");
  EXPECT_EQ(r.error.What(),
            "did not understand 'cereals box' (at 10): is not an object I know (ice-tea, coffee, cereal, soda-can); say e.g. "
            "'slide the cereal box 15 cm to the front'");
}

// random sentences from the grammar, with the meaning they were built from: each must parse back to that meaning,
// and its canonical sentence too (seeded; the 10-minute run is `oms fuzz-parse`, docs/action_language.md)
TEST(ActionLanguage, RandomGrammaticalSentencesMeanWhatTheyWereBuiltFrom) {
  sim::Rng rng(7, 0x6c616e67ULL);
  const std::vector<std::string> names = Objects();
  const std::vector<std::pair<std::string, Eigen::Vector2d>> dirs = {
      {"to the front", {1, 0}}, {"forward", {1, 0}},     {"away", {1, 0}},         {"to the back", {-1, 0}},
      {"towards me", {-1, 0}},  {"back", {-1, 0}},       {"to the left", {0, 1}},  {"left", {0, 1}},
      {"to the right", {0, -1}}, {"right", {0, -1}}};
  const std::vector<std::pair<std::string, double>> units = {{"m", 1.0}, {"cm", 0.01}, {"mm", 0.001}, {"in", 0.0254}};
  for (int n = 0; n < 2000; ++n) {
    const std::string& name = names[static_cast<std::size_t>(rng.Uniform01() * names.size()) % names.size()];
    std::string object_words = name;
    for (char& c : object_words) c = c == '-' ? ' ' : c;
    std::string s = (rng.Uniform01() < 0.5 ? "push the " : "slide the ") + object_words + " box";
    Eigen::Vector2d move = Eigen::Vector2d::Zero();
    const int moves = 1 + static_cast<int>(rng.Uniform01() * 3.0);
    for (int k = 0; k < moves; ++k) {
      const auto& [dir_words, dir] = dirs[static_cast<std::size_t>(rng.Uniform01() * dirs.size()) % dirs.size()];
      const auto& [unit, size] = units[static_cast<std::size_t>(rng.Uniform01() * units.size()) % units.size()];
      // ≤ 0.3 m per move; metres in decimals ("0.123 m"), the other units in whole numbers
      double amount = 0.0;
      std::string amount_text;
      if (unit == "m") {
        const int mm = 1 + static_cast<int>(rng.Uniform01() * 300.0);
        amount = mm / 1000.0;
        char buf[16];
        std::snprintf(buf, sizeof buf, "%.3f", amount);
        amount_text = buf;
      } else {
        const int whole = 1 + static_cast<int>(rng.Uniform01() * 0.3 / size);
        amount = whole;
        amount_text = std::to_string(whole);
      }
      s += (k ? " and " : " ") + amount_text + " " + unit + " " + dir_words;
      move += amount * size * dir;
    }
    double turn = 0.0;
    if (rng.Uniform01() < 0.5) {
      const int deg = 1 + static_cast<int>(rng.Uniform01() * 170.0);
      const bool cw = rng.Uniform01() < 0.5;
      s += " and turn it " + std::to_string(deg) + " degrees " + (cw ? "clockwise" : "counterclockwise");
      turn = (cw ? -deg : deg) * kDeg;
    }
    SCOPED_TRACE(s);
    const ParseResult r = ParseAction(s, names);
    if (move.norm() < 1e-9 && turn == 0.0) {
      EXPECT_FALSE(r.ok());  // the moves cancel
      continue;
    }
    ASSERT_TRUE(r.ok()) << r.error.What();
    EXPECT_EQ(r.task->object, name);
    EXPECT_NEAR((r.task->move_W_m - move).norm(), 0.0, 1e-12);
    EXPECT_NEAR(r.task->turn_rad, turn, 1e-12);
    const ParseResult again = ParseAction(CanonicalSentence(*r.task), names);
    ASSERT_TRUE(again.ok()) << CanonicalSentence(*r.task) << ": " << again.error.What();
    EXPECT_NEAR((again.task->move_W_m - move).norm(), 0.0, 1e-9);
    EXPECT_NEAR(again.task->turn_rad, turn, 1e-9);
  }
}

// seeded mutations of the table's sentences (bytes flipped, inserted, deleted, words swapped in, cut short) and
// random bytes: every input gives a task or one printable error line whose part is the input's own text — never an
// exception, never a crash (the coverage-guided run is scripts/fuzz.sh, docs/action_language.md)
TEST(ActionLanguage, MutatedAndRandomInputsGiveATaskOrOnePrintableErrorLine) {
  sim::Rng rng(11, 0x6d757461ULL);
  const auto table = Table();
  const std::vector<std::string> words = {"and", "to", "the", "cm", "degrees", "left", "x", "y", "yaw", "turn", "it",
                                          "over", "by", "-", "0.7", "-1e308", "1e999", ".", ",", "\xC2\xB0", "box"};
  const auto pick = [&](std::size_t n) { return static_cast<std::size_t>(rng.Uniform01() * n) % n; };
  int parsed = 0, refused = 0;
  for (int n = 0; n < 100000; ++n) {
    std::string s;
    if (n % 10 == 9) {  // random bytes
      s.resize(pick(80));
      for (char& c : s) c = static_cast<char>(pick(256));
    } else {
      s = table[pick(table.size())].sentence;
      const int edits = 1 + static_cast<int>(pick(4));
      for (int e = 0; e < edits && !s.empty(); ++e) {
        const std::size_t at = pick(s.size());
        switch (pick(5)) {
          case 0: s[at] = static_cast<char>(pick(256)); break;
          case 1: s.insert(at, 1, static_cast<char>(pick(128))); break;
          case 2: s.erase(at, 1 + pick(8)); break;
          case 3: s.insert(at, " " + words[pick(words.size())] + " "); break;
          default: s.resize(at); break;
        }
      }
    }
    ParseResult r;
    ASSERT_NO_THROW(r = ParseAction(s, Objects())) << s;
    if (r.ok()) {
      ++parsed;
      const ActionTask& t = *r.task;
      ASSERT_TRUE(t.move_W_m.allFinite() && std::isfinite(t.turn_rad)) << s;
      ASSERT_LE(t.move_W_m.norm(), kMaxMove_m + 1e-12) << s;
      ASSERT_LE(std::abs(t.turn_rad), std::numbers::pi + 1e-12) << s;
      continue;
    }
    ++refused;
    const std::string line = r.error.What();
    ASSERT_FALSE(r.error.message.empty()) << s;
    ASSERT_LE(r.error.at + r.error.part.size(), s.size()) << s;
    ASSERT_EQ(s.substr(r.error.at, r.error.part.size()), r.error.part) << s;
    for (const char c : line) ASSERT_TRUE(static_cast<unsigned char>(c) >= 0x20) << "not one printable line: " << line;
  }
  // both outcomes are exercised (about 1 in 100 inputs still parses)
  EXPECT_GT(parsed, 500);
  EXPECT_GT(refused, 90000);
}

}  // namespace
}  // namespace oms::frontend
