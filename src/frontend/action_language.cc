#include "oms/frontend/action_language.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <initializer_list>
#include <numbers>

#include "oms/models/object_model.h"

namespace oms::frontend {
namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;

// ---------------------------------------------------------------------------------------------------------------
// tokens: lower-case ASCII words, unsigned or signed decimal numbers, clause separators; each keeps its byte span
struct Token {
  enum class Type { kWord, kNumber, kSeparator, kEnd };
  Type type = Type::kEnd;
  std::string text;   // the word, lower case ("deg" for °, "in" for ")
  double value = 0.0; // kNumber
  std::size_t at = 0, len = 0;
};

bool IsLetter(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }
bool IsDigit(char c) { return c >= '0' && c <= '9'; }
char Lower(char c) { return (c >= 'A' && c <= 'Z') ? static_cast<char>(c - 'A' + 'a') : c; }

// a printable name of the byte sequence starting at s[i] that the tokenizer refuses: the character itself when it is
// printable ASCII or valid UTF-8, else its bytes in hex; `len` receives its length in bytes
std::string CharacterName(std::string_view s, std::size_t i, std::size_t* len) {
  const auto c = static_cast<unsigned char>(s[i]);
  *len = 1;
  if (c >= 0x20 && c < 0x7F) return std::string(1, static_cast<char>(c));
  std::size_t n = c >= 0xF0 && c < 0xF8 ? 4 : c >= 0xE0 ? 3 : c >= 0xC2 && c < 0xE0 ? 2 : 0;
  if (n > 0 && i + n <= s.size()) {
    bool valid = true;
    for (std::size_t k = 1; k < n; ++k) valid = valid && (static_cast<unsigned char>(s[i + k]) & 0xC0) == 0x80;
    if (valid && c < 0xF8) {
      *len = n;
      return std::string(s.substr(i, n));
    }
  }
  char buf[8];
  std::snprintf(buf, sizeof buf, "\\x%02X", static_cast<unsigned>(c));
  return buf;
}

struct Lexed {
  std::vector<Token> tokens;
  std::optional<ParseError> error;
};

Lexed Tokenize(std::string_view s) {
  Lexed out;
  auto& t = out.tokens;
  std::size_t i = 0;
  bool ended = false;  // a '.', '!' or '?' ended the sentence: only blanks may follow
  std::size_t end_at = 0;
  while (i < s.size()) {
    const char c = s[i];
    if (c == ' ' || c == '\t' || c == '\n' || c == '\r') {
      ++i;
      continue;
    }
    if (ended) {
      out.error = ParseError{std::string(s.substr(end_at)), end_at, "one sentence at a time", ""};
      return out;
    }
    const bool number_start = IsDigit(c) || (c == '.' && i + 1 < s.size() && IsDigit(s[i + 1]));
    const bool signed_number = (c == '-' || c == '+') && i + 1 < s.size() &&
                               (IsDigit(s[i + 1]) || (s[i + 1] == '.' && i + 2 < s.size() && IsDigit(s[i + 2])));
    if (number_start || signed_number) {
      std::size_t j = i + (signed_number ? 1 : 0);
      while (j < s.size() && IsDigit(s[j])) ++j;
      if (j + 1 < s.size() && s[j] == '.' && IsDigit(s[j + 1])) {
        ++j;
        while (j < s.size() && IsDigit(s[j])) ++j;
      }
      Token k{Token::Type::kNumber, std::string(s.substr(i, j - i)), 0.0, i, j - i};
      const char* first = s.data() + i + (c == '+' ? 1 : 0);
      const auto [ptr, ec] = std::from_chars(first, s.data() + j, k.value);
      if (ec != std::errc() || ptr != s.data() + j || !std::isfinite(k.value)) {
        out.error = ParseError{k.text, i, "is not a number I can use", ""};
        return out;
      }
      t.push_back(std::move(k));
      i = j;
      continue;
    }
    if (IsLetter(c)) {
      std::size_t j = i;
      std::string w;
      while (j < s.size() && (IsLetter(s[j]) || (s[j] == '\'' && j + 1 < s.size() && IsLetter(s[j + 1])))) {
        if (s[j] != '\'') w.push_back(Lower(s[j]));
        ++j;
      }
      t.push_back({Token::Type::kWord, std::move(w), 0.0, i, j - i});
      i = j;
      continue;
    }
    if (c == ',' || c == ';') {
      t.push_back({Token::Type::kSeparator, std::string(1, c), 0.0, i, 1});
      ++i;
      continue;
    }
    if (c == '.' || c == '!' || c == '?') {
      ended = true;
      end_at = i;
      ++i;
      continue;
    }
    if (c == '-' || c == ':' || c == '=' || c == '(' || c == ')') {  // "ice-tea", "x: 0.7", "x=0.7", "(0.7, -0.1)"
      ++i;
      continue;
    }
    if (c == '"' && !t.empty() && t.back().type == Token::Type::kNumber) {  // 6" = 6 in
      t.push_back({Token::Type::kWord, "in", 0.0, i, 1});
      ++i;
      continue;
    }
    if (static_cast<unsigned char>(c) == 0xC2 && i + 1 < s.size() && static_cast<unsigned char>(s[i + 1]) == 0xB0) {
      t.push_back({Token::Type::kWord, "deg", 0.0, i, 2});  // °
      i += 2;
      continue;
    }
    std::size_t len = 1;
    const std::string name = CharacterName(s, i, &len);
    out.error = ParseError{std::string(s.substr(i, len)), i,
                           "the character '" + name + "' is not part of the language (words, numbers, units)", ""};
    return out;
  }
  t.push_back({Token::Type::kEnd, "", 0.0, s.size(), 0});
  return out;
}

bool In(std::string_view w, std::initializer_list<std::string_view> set) {
  return std::find(set.begin(), set.end(), w) != set.end();
}

// the vocabulary (docs/action_language.md)
bool IsPushVerb(std::string_view w) { return In(w, {"slide", "push", "move", "shift", "shove", "nudge", "bring"}); }
bool IsTurnVerb(std::string_view w) { return In(w, {"turn", "rotate", "spin"}); }
bool IsToppleVerb(std::string_view w) { return In(w, {"topple", "tip", "knock", "overturn"}); }
bool IsArticle(std::string_view w) { return In(w, {"the", "a", "an", "this", "that", "my", "our", "your"}); }
bool IsNoun(std::string_view w) {
  return In(w, {"box", "carton", "pack", "package", "packet", "container", "cube", "object", "can", "cylinder", "jar",
                "tin", "bottle"});
}

// a length unit's size in metres, or 0
double LengthUnit(std::string_view w) {
  if (In(w, {"m", "meter", "meters", "metre", "metres"})) return 1.0;
  if (In(w, {"cm", "centimeter", "centimeters", "centimetre", "centimetres"})) return 0.01;
  if (In(w, {"mm", "millimeter", "millimeters", "millimetre", "millimetres"})) return 0.001;
  if (In(w, {"in", "inch", "inches"})) return 0.0254;
  return 0.0;
}
// an angle unit's size in radians, or 0
double AngleUnit(std::string_view w) {
  if (In(w, {"deg", "degree", "degrees"})) return kDegToRad;
  if (In(w, {"rad", "radian", "radians"})) return 1.0;
  return 0.0;
}

std::string Lowered(std::string_view s) {
  std::string o(s);
  for (char& c : o) c = Lower(c);
  return o;
}

// the object name's words: "ice-tea" → {"ice", "tea"}
std::vector<std::string> NameWords(const std::string& name) {
  std::vector<std::string> words;
  std::string cur;
  for (const char c : Lowered(name)) {
    if (c == '-' || c == '_' || c == ' ') {
      if (!cur.empty()) words.push_back(cur);
      cur.clear();
    } else {
      cur.push_back(c);
    }
  }
  if (!cur.empty()) words.push_back(cur);
  return words;
}

std::size_t EditDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string Number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}

// ---------------------------------------------------------------------------------------------------------------
class Parser {
 public:
  Parser(std::string_view sentence, std::vector<Token> tokens, const std::vector<std::string>& objects)
      : s_(sentence), t_(std::move(tokens)), objects_(objects) {}

  ParseResult Run() {
    ParseResult r;
    if (!ParseSentence()) {
      r.error = error_;
      return r;
    }
    r.task = task_;
    return r;
  }

 private:
  const Token& Peek(std::size_t k = 0) const { return t_[std::min(i_ + k, t_.size() - 1)]; }
  bool IsWord(std::size_t k, std::string_view w) const {
    return Peek(k).type == Token::Type::kWord && Peek(k).text == w;
  }
  bool AtEnd() const { return Peek().type == Token::Type::kEnd; }
  bool Accept(std::string_view w) {
    if (!IsWord(0, w)) return false;
    ++i_;
    return true;
  }

  // the example sentence for the object named so far (or the first known one)
  std::string Obj() const {
    const std::string name = !task_.object.empty() ? task_.object : !objects_.empty() ? objects_.front() : "ice-tea";
    std::string words;
    for (const auto& w : NameWords(name)) words += (words.empty() ? "" : " ") + w;
    return words;
  }
  std::string PushExample() const { return "slide the " + Obj() + " box 15 cm to the front"; }
  std::string TurnExample() const { return "push the " + Obj() + " box 10 cm left and turn it 30 degrees"; }
  std::string PlaceExample() const { return "move the " + Obj() + " box to x 0.7 y -0.12"; }

  // an error about token span [first, last]
  bool Fail(std::size_t first, std::size_t last, std::string message, std::string example) {
    const Token& a = t_[std::min(first, t_.size() - 1)];
    const Token& b = t_[std::min(std::max(first, last), t_.size() - 1)];
    error_.at = a.at;
    error_.part = std::string(s_.substr(a.at, b.at + b.len - a.at));
    error_.message = std::move(message);
    error_.example = std::move(example);
    return false;
  }
  bool FailHere(std::string message, std::string example) {
    return Fail(i_, i_, std::move(message), std::move(example));
  }

  bool ParseSentence() {
    if (AtEnd()) return FailHere("the sentence is empty", PushExample());
    // politeness: "please", "can/could/would you [please]", "robot[,]"
    Accept("please");
    if ((IsWord(0, "can") || IsWord(0, "could") || IsWord(0, "would")) && IsWord(1, "you")) i_ += 2;
    Accept("please");
    if (AtEnd()) return FailHere("the sentence says nothing to do", PushExample());
    if (!ParseVerb()) return false;
    if (!ParseObject()) return false;
    if (!ParseClauses()) return false;
    return Finish();
  }

  bool ParseVerb() {
    const Token& v = Peek();
    if (v.type != Token::Type::kWord) {
      return FailHere("a sentence starts with a verb: slide, push, move, turn, rotate or topple", PushExample());
    }
    task_.verb = v.text;
    if (IsPushVerb(v.text)) {
      task_.kind = ActionKind::kPush;
    } else if (IsTurnVerb(v.text)) {
      task_.kind = ActionKind::kPush;
      turn_verb_ = true;
    } else if (IsToppleVerb(v.text)) {
      task_.kind = ActionKind::kTopple;
    } else if (In(v.text, {"pull", "drag", "draw", "tug", "yank"})) {
      return FailHere("the finger can only push, never pull", "push the " + Obj() + " box 10 cm towards me");
    } else if (In(v.text, {"lift", "pick", "grab", "grasp", "take", "carry", "raise", "hold", "throw", "put", "place",
                           "stack", "open", "squeeze", "hand", "give", "fetch"})) {
      return FailHere("the robot has one finger: it slides or topples a box, it cannot grasp or lift one",
                      PushExample());
    } else {
      return FailHere("a sentence starts with a verb: slide, push, move, turn, rotate or topple", PushExample());
    }
    ++i_;
    // "tip over the box", "push over the box"
    if (IsWord(0, "over") && (task_.kind == ActionKind::kTopple || task_.verb == "push")) {
      task_.kind = ActionKind::kTopple;
      over_ = true;
      ++i_;
    }
    return true;
  }

  // [article] name [noun] | [article] noun "of" name
  bool ParseObject() {
    const std::size_t start = i_;
    bool article = false;
    if (Peek().type == Token::Type::kWord && IsArticle(Peek().text)) {
      ++i_;
      article = true;
    }
    if (IsWord(0, "it") || IsWord(0, "them")) {
      return FailHere("names no object: say which one (" + KnownList() + ")", PushExample());
    }
    bool noun_first = false;
    if (Peek().type == Token::Type::kWord && IsNoun(Peek().text) && IsWord(1, "of")) {
      i_ += 2;
      noun_first = true;
    }
    if (MatchName()) {
      if (!noun_first && Peek().type == Token::Type::kWord && IsNoun(Peek().text)) ++i_;
      task_.object_words = std::string(s_.substr(t_[start + (article ? 1 : 0)].at,
                                                 t_[i_ - 1].at + t_[i_ - 1].len - t_[start + (article ? 1 : 0)].at));
      return true;
    }
    // not a known object: name the words that were meant as one
    const std::size_t first = i_;
    std::string said;
    while (Peek().type == Token::Type::kWord && !IsKeyword(Peek().text)) {
      const bool noun = IsNoun(Peek().text);
      if (!noun) said += Peek().text;
      ++i_;
      if (noun) break;
    }
    if (i_ == first) {
      if (AtEnd()) return FailHere("names no object (" + KnownList() + ")", PushExample());
      return FailHere("is not an object: say which one first (" + KnownList() + ")", PushExample());
    }
    if (said.empty()) {
      return Fail(first, i_ - 1, "which one? the known objects are " + KnownList(), PushExample());
    }
    // the closest known name, for the example
    std::string best = objects_.empty() ? "" : objects_.front();
    std::size_t best_d = std::string::npos;
    for (const auto& name : objects_) {
      std::string joined;
      for (const auto& w : NameWords(name)) joined += w;
      const std::size_t d = EditDistance(said, joined);
      if (d < best_d) {
        best_d = d;
        best = name;
      }
    }
    task_.object = best;  // for the example only: the result is an error
    return Fail(first, i_ - 1, "is not an object I know (" + KnownList() + ")", PushExample());
  }

  std::string KnownList() const {
    if (objects_.empty()) return "no objects are known";
    std::string list;
    for (std::size_t k = 0; k < objects_.size(); ++k) list += (k ? ", " : "") + objects_[k];
    return list;
  }

  // words that are never part of an object's name
  bool IsKeyword(std::string_view w) const {
    return IsTurnVerb(w) || LengthUnit(w) > 0.0 || AngleUnit(w) > 0.0 || DirectionOf(w).has_value() ||
           In(w, {"and", "then", "by", "to", "towards", "toward", "over", "it", "please", "x", "y", "yaw", "of",
                  "clockwise", "counterclockwise", "anticlockwise", "counter", "anti", "cw", "ccw", "around"});
  }

  // the longest known name (its words in order, or run together as one word) at the cursor
  bool MatchName() {
    std::size_t best_len = 0;
    const std::string* best = nullptr;
    for (const auto& name : objects_) {
      const auto words = NameWords(name);
      if (words.empty()) continue;
      std::size_t k = 0;
      while (k < words.size() && IsWord(k, words[k])) ++k;
      if (k == words.size() && k > best_len) {
        best_len = k;
        best = &name;
      }
      std::string joined;
      for (const auto& w : words) joined += w;
      if (words.size() > 1 && IsWord(0, joined) && best_len < 1) {
        best_len = 1;
        best = &name;
      }
    }
    if (best == nullptr) return false;
    task_.object = *best;
    i_ += best_len;
    return true;
  }

  // a direction word: its unit vector in W
  static std::optional<Eigen::Vector2d> DirectionOf(std::string_view w) {
    if (In(w, {"front", "forward", "forwards", "ahead", "away", "further", "farther"})) return Eigen::Vector2d(1, 0);
    if (In(w, {"back", "backward", "backwards", "rear", "closer", "nearer"})) return Eigen::Vector2d(-1, 0);
    if (w == "left") return Eigen::Vector2d(0, 1);
    if (w == "right") return Eigen::Vector2d(0, -1);
    return std::nullopt;
  }

  // [to|towards|toward] [the] DIRECTION [side] [from me] | towards me | to me — a unit vector in W, or nullopt
  // (the cursor unchanged)
  std::optional<Eigen::Vector2d> ParseDirection() {
    const std::size_t save = i_;
    const bool to = Accept("to") || Accept("towards") || Accept("toward");
    if (to && (Accept("me") || Accept("you"))) return Eigen::Vector2d(-1, 0);
    if (to && IsWord(0, "the") && IsWord(1, "robot")) {
      i_ += 2;
      return Eigen::Vector2d(-1, 0);
    }
    Accept("the");
    if (Peek().type == Token::Type::kWord) {
      if (auto d = DirectionOf(Peek().text)) {
        const std::string w = Peek().text;
        ++i_;
        Accept("side");
        if (w == "away" || w == "further" || w == "farther") {
          if (IsWord(0, "from") && (IsWord(1, "me") || IsWord(1, "you"))) i_ += 2;
          if (IsWord(0, "from") && IsWord(1, "the") && IsWord(2, "robot")) i_ += 3;
        }
        if ((w == "back" || w == "closer" || w == "nearer") &&
            (IsWord(0, "to") || IsWord(0, "towards") || IsWord(0, "toward")) && (IsWord(1, "me") || IsWord(1, "you"))) {
          i_ += 2;
        }
        return d;
      }
    }
    i_ = save;
    return std::nullopt;
  }

  // NUMBER [length unit]: metres; `unit_required` demands the unit
  bool ParseLength(bool unit_required, double* out_m, bool* had_unit = nullptr) {
    const Token& n = Peek();
    if (n.type != Token::Type::kNumber) return FailHere("expected a distance such as '15 cm'", PushExample());
    ++i_;
    double unit = Peek().type == Token::Type::kWord ? LengthUnit(Peek().text) : 0.0;
    if (had_unit) *had_unit = unit > 0.0;
    if (unit > 0.0) {
      ++i_;
    } else if (unit_required) {
      if (Peek().type == Token::Type::kWord && AngleUnit(Peek().text) > 0.0) {
        return Fail(i_ - 1, i_, "is an angle where a distance belongs", TurnExample());
      }
      return Fail(i_ - 1, i_ - 1, "a distance needs its unit (m, cm, mm or in)", PushExample());
    } else {
      unit = 1.0;
    }
    *out_m = n.value * unit;
    return true;
  }

  // the clauses after the object
  bool ParseClauses() {
    while (!AtEnd()) {
      // separators between clauses: ",", "and", "then", "and then", "also"
      bool separated = false;
      while (Peek().type == Token::Type::kSeparator || IsWord(0, "and") || IsWord(0, "then") || IsWord(0, "also")) {
        ++i_;
        separated = true;
      }
      if (AtEnd()) {
        if (separated) return FailHere("the sentence ends after 'and': what else?", TurnExample());
        break;
      }
      if (Accept("please")) continue;
      if (!ParseClause()) return false;
    }
    return true;
  }

  bool ParseClause() {
    const Token& k = Peek();
    // "over": tip over
    if (IsWord(0, "over")) {
      if (task_.kind == ActionKind::kTopple || task_.verb == "push") {
        task_.kind = ActionKind::kTopple;
        over_ = true;
        ++i_;
        return true;
      }
      return FailHere("'over' belongs to toppling", "topple the " + Obj() + " box");
    }
    // turn [it] [by] ANGLE [sense] | turn it around | turn it to YAW
    if (k.type == Token::Type::kWord && IsTurnVerb(k.text)) {
      ++i_;
      if (!(Accept("it") || Accept("them"))) {
        // "turn the box", "turn the ice tea box": the same object again
        const std::size_t save = i_;
        Accept("the");
        const std::string named = task_.object;
        if (Peek().type == Token::Type::kWord && IsNoun(Peek().text)) {
          ++i_;
        } else if (MatchName()) {
          if (task_.object != named) {
            task_.object = named;
            return Fail(save, i_ - 1, "names a second object: one sentence moves one object", TurnExample());
          }
          if (Peek().type == Token::Type::kWord && IsNoun(Peek().text)) ++i_;
        } else {
          i_ = save;
        }
      }
      return ParseTurn();
    }
    if (turn_verb_ && !turned_ && (k.type == Token::Type::kNumber || IsWord(0, "by") || IsSense(0) ||
                                   IsWord(0, "around") || IsWord(0, "to"))) {
      if (!(IsWord(0, "to") && !(Peek(1).type == Token::Type::kNumber || IsWord(1, "yaw")))) return ParseTurn();
    }
    // "to x 0.7 y -0.12", "to 0.7, -0.12": a place
    if (IsWord(0, "to") && (IsWord(1, "x") || IsWord(1, "y") || Peek(1).type == Token::Type::kNumber ||
                            IsWord(1, "position") || IsWord(1, "pose") || IsWord(1, "point") ||
                            (IsWord(1, "the") && (IsWord(2, "position") || IsWord(2, "pose") || IsWord(2, "point"))))) {
      ++i_;
      return ParsePlace();
    }
    // [by] LENGTH DIRECTION | [by] ANGLE [sense]
    if (IsWord(0, "by") || k.type == Token::Type::kNumber) {
      const std::size_t first = i_;
      Accept("by");
      if (Peek().type != Token::Type::kNumber) {
        return FailHere("expected a number after 'by'", PushExample());
      }
      if (Peek(1).type == Token::Type::kWord && AngleUnit(Peek(1).text) > 0.0) return ParseTurn();
      double d = 0.0;
      bool had_unit = false;
      const std::size_t number_at = i_;
      if (!ParseLength(false, &d, &had_unit)) return false;
      const auto dir = ParseDirection();
      if (!dir) {
        if (!had_unit) {
          return Fail(number_at, number_at, "a number without a unit or a direction", PushExample());
        }
        return Fail(first, i_, "a distance needs a direction: front, back, left, right, away or towards me",
                    PushExample());
      }
      if (!had_unit) return Fail(number_at, number_at, "a distance needs its unit (m, cm, mm or in)", PushExample());
      return AddMove(first, d, *dir, false);
    }
    // DIRECTION [by LENGTH | LENGTH]
    const std::size_t first = i_;
    if (auto dir = ParseDirection()) {
      if (task_.kind == ActionKind::kTopple) {
        if ((*dir - Eigen::Vector2d(1, 0)).norm() < 1e-12 && Peek().type != Token::Type::kNumber &&
            !IsWord(0, "by")) {
          return true;  // "topple the box away": the way it always falls
        }
        return Fail(first, i_ - 1, "a box topples away from the robot, by no distance", "topple the " + Obj() + " box");
      }
      if (Accept("by") || Peek().type == Token::Type::kNumber) {
        double d = 0.0;
        if (!ParseLength(true, &d)) return false;
        return AddMove(first, d, *dir, false);
      }
      return AddMove(first, kDefaultDistance_m, *dir, true);
    }
    return Unexpected();
  }

  bool Unexpected() {
    const Token& k = Peek();
    if (k.type == Token::Type::kWord && (IsPushVerb(k.text) || IsToppleVerb(k.text))) {
      return FailHere("one action per sentence: a turn may follow a move, another push may not", TurnExample());
    }
    if (k.type == Token::Type::kWord && In(k.text, {"up", "down", "above", "below", "upward", "upwards", "downward"})) {
      return FailHere("the box moves on the table: front, back, left, right, away or towards me", PushExample());
    }
    if (k.type == Token::Type::kWord && In(k.text, {"one", "two", "three", "four", "five", "six", "seven", "eight",
                                                    "nine", "ten", "twenty", "thirty", "forty", "fifty", "hundred",
                                                    "half", "quarter", "few", "some", "bit", "little", "lot"})) {
      return FailHere("write the amount in digits with its unit", PushExample());
    }
    if (task_.kind == ActionKind::kTopple) {
      return FailHere("toppling takes no distance or turn", "topple the " + Obj() + " box");
    }
    return FailHere("expected a move (15 cm to the front), a turn (turn it 30 degrees) or a place (to x 0.7 y -0.12)",
                    PushExample());
  }

  bool IsSense(std::size_t k) const {
    return IsWord(k, "clockwise") || IsWord(k, "cw") || IsWord(k, "counterclockwise") || IsWord(k, "ccw") ||
           IsWord(k, "anticlockwise") || ((IsWord(k, "counter") || IsWord(k, "anti")) && IsWord(k + 1, "clockwise")) ||
           IsWord(k, "left") || IsWord(k, "right") ||
           (IsWord(k, "to") && IsWord(k + 1, "the") && (IsWord(k + 2, "left") || IsWord(k + 2, "right")));
  }
  // clockwise → −1, counter-clockwise / left → +1; 0 when none at the cursor
  int ParseSense() {
    if (Accept("clockwise") || Accept("cw")) return -1;
    if (Accept("counterclockwise") || Accept("ccw") || Accept("anticlockwise")) return +1;
    if ((IsWord(0, "counter") || IsWord(0, "anti")) && IsWord(1, "clockwise")) {
      i_ += 2;
      return +1;
    }
    if (IsWord(0, "to") && IsWord(1, "the") && (IsWord(2, "left") || IsWord(2, "right"))) {
      i_ += 3;
      return t_[i_ - 1].text == "left" ? +1 : -1;
    }
    if (Accept("left")) return +1;
    if (Accept("right")) return -1;
    return 0;
  }

  // after "turn [it]": [by] ANGLE [sense] | [sense] [by] ANGLE | around | to YAW
  bool ParseTurn() {
    const std::size_t first = i_;
    if (task_.kind == ActionKind::kTopple) return FailHere("toppling takes no turn", "topple the " + Obj() + " box");
    if (turned_ || task_.yaw_goal_rad) return FailHere("a second turn: say one", TurnExample());
    if (Accept("around")) {
      turned_ = true;
      task_.turn_rad = std::numbers::pi;
      return true;
    }
    if (Accept("to")) {  // an absolute yaw
      Accept("yaw");
      double yaw = 0.0;
      if (!ParseAngle(&yaw)) return false;
      if (ParseSense() != 0) return Fail(first, i_ - 1, "an absolute yaw has no sense of turning", PlaceExample());
      task_.yaw_goal_rad = geometry::WrapAngle(yaw);
      turned_ = true;
      return true;
    }
    int sense = ParseSense();
    Accept("by");
    double angle = 0.0;
    if (Peek().type != Token::Type::kNumber) {
      return FailHere("a turn needs its angle, such as '30 degrees'", TurnExample());
    }
    if (!ParseAngle(&angle)) return false;
    const int after = ParseSense();
    if (sense != 0 && after != 0) return Fail(first, i_ - 1, "two senses of turning", TurnExample());
    if (after == 0) {  // "15 degrees to the front": an angle where a distance was meant
      const std::size_t angle_end = i_;
      if (ParseDirection()) return Fail(first, angle_end - 1, "is an angle where a distance belongs", PushExample());
    }
    sense = sense != 0 ? sense : after;
    if (sense != 0 && angle < 0.0) {
      return Fail(first, i_ - 1, "a negative angle with a sense of turning is ambiguous", TurnExample());
    }
    if (sense == 0) sense = 1;
    if (std::abs(angle) > std::numbers::pi + 1e-12) {
      return Fail(first, i_ - 1,
                  "a turn beyond 180 degrees: the box reaches a pose, not a path, so say the smaller turn the other "
                  "way",
                  TurnExample());
    }
    task_.turn_rad = sense * angle;
    turned_ = true;
    return true;
  }

  // NUMBER [angle unit]: degrees by default
  bool ParseAngle(double* rad) {
    if (Peek().type != Token::Type::kNumber) return FailHere("expected an angle such as '30 degrees'", TurnExample());
    const double v = Peek().value;
    ++i_;
    double unit = kDegToRad;
    if (Peek().type == Token::Type::kWord) {
      if (const double u = AngleUnit(Peek().text); u > 0.0) {
        unit = u;
        ++i_;
      } else if (LengthUnit(Peek().text) > 0.0) {
        return Fail(i_ - 1, i_, "is a distance where an angle belongs", TurnExample());
      }
    }
    *rad = v * unit;
    return true;
  }

  // after "to": x X [unit] y Y [unit] [yaw A [unit]] in any order, or X, Y[, A]
  bool ParsePlace() {
    const std::size_t first = i_ - 1;
    if (task_.kind == ActionKind::kTopple) {
      return Fail(first, i_, "a box topples where it stands", "topple the " + Obj() + " box");
    }
    if (place_ || moved_) {
      return Fail(first, i_, "a goal is either a place (to x 0.7 y -0.12) or a move (15 cm to the front), not both",
                  PlaceExample());
    }
    place_ = true;
    Accept("the");
    (void)(Accept("position") || Accept("pose") || Accept("point"));
    std::optional<double> x, y, yaw;
    if (Peek().type == Token::Type::kNumber) {
      double v = 0.0;
      if (!ParseLength(false, &v)) return false;
      x = v;
      while (Peek().type == Token::Type::kSeparator) ++i_;
      if (Peek().type != Token::Type::kNumber) return FailHere("a place needs x and y", PlaceExample());
      if (!ParseLength(false, &v)) return false;
      y = v;
      if (Peek().type == Token::Type::kSeparator && Peek(1).type == Token::Type::kNumber) {
        ++i_;
        double a = 0.0;
        if (!ParseAngle(&a)) return false;
        yaw = a;
      }
    } else {
      while (true) {
        while (Peek().type == Token::Type::kSeparator || (IsWord(0, "and") && (IsWord(1, "x") || IsWord(1, "y") ||
                                                                                IsWord(1, "yaw")))) {
          ++i_;
        }
        const std::size_t axis_at = i_;
        std::string axis;
        if (IsWord(0, "x") || IsWord(0, "y")) {
          axis = Peek().text;
        } else if (IsWord(0, "yaw") || IsWord(0, "theta") || IsWord(0, "heading") || IsWord(0, "orientation")) {
          axis = "yaw";
        } else {
          break;
        }
        ++i_;
        Accept("of");
        Accept("at");
        std::optional<double>& slot = axis == "x" ? x : axis == "y" ? y : yaw;
        if (slot) return Fail(axis_at, axis_at, "is given twice", PlaceExample());
        double v = 0.0;
        if (Peek().type != Token::Type::kNumber) {
          return FailHere("expected the number of " + axis, PlaceExample());
        }
        if (axis == "yaw") {
          if (!ParseAngle(&v)) return false;
        } else if (!ParseLength(false, &v)) {
          return false;
        }
        slot = v;
      }
    }
    if (!x || !y) return Fail(first, i_ > first ? i_ - 1 : first, "a place needs both x and y", PlaceExample());
    for (const double c : {*x, *y}) {
      if (std::abs(c) > kMaxCoordinate_m) {
        return Fail(first, i_ - 1,
                    "a coordinate beyond " + Number(kMaxCoordinate_m) + " m is off any table the robot reaches",
                    PlaceExample());
      }
    }
    task_.p_W_goal = Eigen::Vector2d(*x, *y);
    if (yaw) {
      if (turned_) return Fail(first, i_ - 1, "a turn and an absolute yaw: say one", PlaceExample());
      task_.yaw_goal_rad = geometry::WrapAngle(*yaw);
      turned_ = true;
    }
    return true;
  }

  bool AddMove(std::size_t first, double d_m, const Eigen::Vector2d& dir, bool defaulted) {
    if (task_.kind == ActionKind::kTopple) {
      return Fail(first, i_ - 1, "toppling takes no distance", "topple the " + Obj() + " box");
    }
    if (place_) {
      return Fail(first, i_ - 1, "a goal is either a place (to x 0.7 y -0.12) or a move (15 cm to the front), not both",
                  PlaceExample());
    }
    if (d_m < 0.0) return Fail(first, i_ - 1, "a distance is a size: turn the direction round instead", PushExample());
    if (d_m > kMaxMove_m) {
      return Fail(first, i_ - 1, "a move beyond " + Number(kMaxMove_m) + " m leaves the robot's reach", PushExample());
    }
    task_.move_W_m += d_m * dir;
    task_.distance_defaulted = task_.distance_defaulted || defaulted;
    moved_ = true;
    return true;
  }

  bool Finish() {
    if (task_.kind == ActionKind::kTopple) {
      if (task_.verb == "knock" && !over_) {
        return Fail(t_.size() - 1, t_.size() - 1, "knock it over, or say topple", "knock the " + Obj() + " box over");
      }
      return true;
    }
    if (!moved_ && !place_ && !turned_) {
      return Fail(t_.size() - 1, t_.size() - 1,
                  "says which object but not where: give a distance and direction, a turn or a place",
                  turn_verb_ ? TurnExample() : PushExample());
    }
    if (task_.move_W_m.norm() > kMaxMove_m) {
      return Fail(t_.size() - 1, t_.size() - 1, "the moves add up beyond " + Number(kMaxMove_m) + " m", PushExample());
    }
    if (!place_ && task_.move_W_m.norm() < 1e-9 && task_.turn_rad == 0.0 && !task_.yaw_goal_rad) {
      return Fail(t_.size() - 1, t_.size() - 1,
                  moved_ ? "the moves cancel: the goal is where the box already is"
                         : "a turn by 0: the goal is where the box already is",
                  turn_verb_ ? TurnExample() : PushExample());
    }
    return true;
  }

  std::string_view s_;
  std::vector<Token> t_;
  const std::vector<std::string>& objects_;
  std::size_t i_ = 0;
  ActionTask task_;
  ParseError error_;
  bool turn_verb_ = false, turned_ = false, moved_ = false, place_ = false, over_ = false;
};

}  // namespace

const char* ActionKindName(ActionKind kind) { return kind == ActionKind::kTopple ? "topple" : "push"; }
const char* ActionModelName(ActionKind kind) {
  return kind == ActionKind::kTopple ? "topple_slide" : "planar_sliding";
}

geometry::Pose2 ActionTask::Goal(const geometry::Pose2& X_WO) const {
  const Eigen::Vector2d p = p_W_goal ? *p_W_goal : Eigen::Vector2d(X_WO.translation() + move_W_m);
  const double yaw = yaw_goal_rad ? *yaw_goal_rad : geometry::WrapAngle(X_WO.theta() + turn_rad);
  return {p, yaw};
}

std::string ParseError::What() const {
  // the part is the sentence's own bytes: control characters and bytes that are not UTF-8 are written as escapes,
  // so the message stays one printable line
  std::string shown;
  for (std::size_t i = 0; i < part.size();) {
    std::size_t len = 1;
    const std::string name = CharacterName(part, i, &len);
    shown += name == "\\" ? "\\\\" : name;
    i += len;
  }
  std::string line = part.empty() ? "did not understand the end of the sentence"
                                  : "did not understand '" + shown + "' (at " + std::to_string(at) + ")";
  line += ": " + message;
  if (!example.empty()) line += "; say e.g. '" + example + "'";
  return line;
}

ParseResult ParseAction(std::string_view sentence, const std::vector<std::string>& objects) {
  if (sentence.size() > kMaxSentenceBytes) {
    ParseResult r;
    r.error = ParseError{"", kMaxSentenceBytes,
                         "the sentence is " + std::to_string(sentence.size()) + " bytes long, more than the " +
                             std::to_string(kMaxSentenceBytes) + " read",
                         "slide the ice tea box 15 cm to the front"};
    return r;
  }
  Lexed lexed = Tokenize(sentence);
  if (lexed.error) {
    ParseResult r;
    r.error = *lexed.error;
    if (r.error.example.empty()) r.error.example = "slide the ice tea box 15 cm to the front";
    return r;
  }
  return Parser(sentence, std::move(lexed.tokens), objects).Run();
}

std::vector<std::string> CatalogObjectNames() { return models::KnownObjectNames(); }

namespace {

// a number the language reads back: fixed notation, no exponent (the parser takes none), no trailing zeros, no "-0"
std::string Decimal(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9f", v);
  std::string t = buf;
  while (!t.empty() && t.back() == '0') t.pop_back();
  if (!t.empty() && t.back() == '.') t.pop_back();
  if (t == "-0") t = "0";
  return t;
}

}  // namespace

std::string CanonicalSentence(const ActionTask& task) {
  // "the ice-tea box", but "the soda-can" when the name ends in a noun of its own
  const auto words = NameWords(task.object);
  const std::string object = "the " + task.object + (!words.empty() && IsNoun(words.back()) ? "" : " box");
  if (task.kind == ActionKind::kTopple) return "topple " + object;
  std::vector<std::string> clauses;
  if (task.p_W_goal) {
    std::string place = "to x " + Decimal(task.p_W_goal->x()) + " y " + Decimal(task.p_W_goal->y());
    if (task.yaw_goal_rad) place += " yaw " + Decimal(*task.yaw_goal_rad / kDegToRad) + " degrees";
    clauses.push_back(place);
  }
  const auto axis = [&](double v, const char* plus, const char* minus) {
    if (task.p_W_goal || v == 0.0) return;
    clauses.push_back(Decimal(std::abs(v) * 1e3) + " mm " + (v > 0 ? plus : minus));
  };
  axis(task.move_W_m.x(), "to the front", "to the back");
  axis(task.move_W_m.y(), "to the left", "to the right");
  const bool moves = !clauses.empty();
  if (!task.p_W_goal && task.yaw_goal_rad) {
    clauses.push_back(std::string(moves ? "turn it " : "") + "to " + Decimal(*task.yaw_goal_rad / kDegToRad) +
                      " degrees");
  }
  if (task.turn_rad != 0.0) {
    clauses.push_back(std::string(moves ? "turn it " : "") + Decimal(std::abs(task.turn_rad) / kDegToRad) +
                      " degrees " + (task.turn_rad > 0 ? "counterclockwise" : "clockwise"));
  }
  std::string s = (task.p_W_goal ? "move " : moves ? "push " : "turn ") + object;
  for (std::size_t k = 0; k < clauses.size(); ++k) s += (k ? " and " : " ") + clauses[k];
  return s;
}

}  // namespace oms::frontend
