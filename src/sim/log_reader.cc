#include "oms/sim/log_reader.h"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string_view>
#include <variant>

#include "internal/format.h"

namespace oms::sim {

namespace {

// one value of a flat JSON object: a number, a string or a boolean (null is kept as NaN and rejected where needed)
using Value = std::variant<double, std::string, bool>;
using Record = std::map<std::string, Value, std::less<>>;

// a parser of one flat JSON object per line, enough for JsonlLog's records; throws std::runtime_error with the column
class LineParser {
 public:
  explicit LineParser(std::string_view s) : s_(s) {}

  Record Parse() {
    Record out;
    Skip();
    Expect('{');
    Skip();
    if (Peek() == '}') {
      ++i_;
    } else {
      while (true) {
        Skip();
        std::string key = ParseString();
        Skip();
        Expect(':');
        Skip();
        out[key] = ParseValue();
        Skip();
        if (Peek() == ',') {
          ++i_;
          continue;
        }
        Expect('}');
        break;
      }
    }
    Skip();
    if (i_ != s_.size()) Fail("trailing characters after the object");
    return out;
  }

 private:
  [[noreturn]] void Fail(const std::string& what) const {
    throw std::runtime_error(what + " at column " + std::to_string(i_ + 1));
  }
  char Peek() const { return i_ < s_.size() ? s_[i_] : '\0'; }
  void Skip() {
    while (i_ < s_.size() && (s_[i_] == ' ' || s_[i_] == '\t' || s_[i_] == '\r')) ++i_;
  }
  void Expect(char c) {
    if (Peek() != c) Fail(std::string("expected '") + c + "'");
    ++i_;
  }
  std::string ParseString() {
    Expect('"');
    std::string out;
    while (true) {
      if (i_ >= s_.size()) Fail("unterminated string");
      const char c = s_[i_++];
      if (c == '"') return out;
      if (c != '\\') {
        out.push_back(c);
        continue;
      }
      if (i_ >= s_.size()) Fail("unterminated escape");
      const char e = s_[i_++];
      switch (e) {
        case '"': out.push_back('"'); break;
        case '\\': out.push_back('\\'); break;
        case '/': out.push_back('/'); break;
        case 'b': out.push_back('\b'); break;
        case 'f': out.push_back('\f'); break;
        case 'n': out.push_back('\n'); break;
        case 'r': out.push_back('\r'); break;
        case 't': out.push_back('\t'); break;
        case 'u': {
          if (i_ + 4 > s_.size()) Fail("short \\u escape");
          const unsigned code = static_cast<unsigned>(std::strtoul(std::string(s_.substr(i_, 4)).c_str(), nullptr, 16));
          i_ += 4;
          // UTF-8 of a BMP code point (surrogate pairs are not written by JsonlLog)
          if (code < 0x80) {
            out.push_back(static_cast<char>(code));
          } else if (code < 0x800) {
            out.push_back(static_cast<char>(0xC0 | (code >> 6)));
            out.push_back(static_cast<char>(0x80 | (code & 0x3F)));
          } else {
            out.push_back(static_cast<char>(0xE0 | (code >> 12)));
            out.push_back(static_cast<char>(0x80 | ((code >> 6) & 0x3F)));
            out.push_back(static_cast<char>(0x80 | (code & 0x3F)));
          }
          break;
        }
        default: Fail(std::string("bad escape '\\") + e + "'");
      }
    }
  }
  Value ParseValue() {
    const char c = Peek();
    if (c == '"') return ParseString();
    if (s_.substr(i_, 4) == "true") {
      i_ += 4;
      return true;
    }
    if (s_.substr(i_, 5) == "false") {
      i_ += 5;
      return false;
    }
    if (s_.substr(i_, 4) == "null") {
      i_ += 4;
      return std::nan("");
    }
    // a number: strtod on a NUL-terminated copy of the token (17 significant digits round-trip exactly)
    std::size_t j = i_;
    while (j < s_.size() && (std::isdigit(static_cast<unsigned char>(s_[j])) || s_[j] == '-' || s_[j] == '+' ||
                             s_[j] == '.' || s_[j] == 'e' || s_[j] == 'E')) {
      ++j;
    }
    if (j == i_) Fail("expected a value");
    const std::string token(s_.substr(i_, j - i_));
    char* end = nullptr;
    const double v = std::strtod(token.c_str(), &end);
    if (end != token.c_str() + token.size()) Fail("bad number '" + token + "'");
    i_ = j;
    return v;
  }

  std::string_view s_;
  std::size_t i_ = 0;
};

// typed field access with "<source>:<line>: …" messages
class RecordView {
 public:
  RecordView(const Record& r, const std::string& where) : r_(r), where_(where) {}

  double Num(std::string_view key) const {
    const auto it = r_.find(key);
    if (it == r_.end()) throw std::runtime_error(where_ + ": missing field '" + std::string(key) + "'");
    const double* v = std::get_if<double>(&it->second);
    if (v == nullptr) throw std::runtime_error(where_ + ": field '" + std::string(key) + "' is not a number");
    if (!std::isfinite(*v)) throw std::runtime_error(where_ + ": field '" + std::string(key) + "' is not finite");
    return *v;
  }
  std::optional<std::string> Str(std::string_view key) const {
    const auto it = r_.find(key);
    if (it == r_.end()) return std::nullopt;
    const std::string* v = std::get_if<std::string>(&it->second);
    if (v == nullptr) return std::nullopt;
    return *v;
  }
  bool Bool(std::string_view key) const {
    const auto it = r_.find(key);
    if (it == r_.end()) throw std::runtime_error(where_ + ": missing field '" + std::string(key) + "'");
    const bool* v = std::get_if<bool>(&it->second);
    if (v == nullptr) throw std::runtime_error(where_ + ": field '" + std::string(key) + "' is not a boolean");
    return *v;
  }

 private:
  const Record& r_;
  const std::string& where_;
};

}  // namespace

double LogHeader::Number(const std::string& key) const {
  const auto it = numbers.find(key);
  if (it == numbers.end()) throw std::runtime_error("log header has no numeric field '" + key + "'");
  return it->second;
}

std::string LogHeader::String(const std::string& key, const std::string& fallback) const {
  const auto it = strings.find(key);
  return it == strings.end() ? fallback : it->second;
}

namespace {

SimLog ReadSimLogLines(std::istream& in, const std::string& source, bool include_truth) {
  SimLog log;
  log.source = source;
  std::string line;
  int line_number = 0;
  bool have_header = false;
  while (std::getline(in, line)) {
    ++line_number;
    // a final line without its newline is a write cut short: parse it if it is complete, else drop it
    const bool last_without_newline = in.eof();
    if (line.find_first_not_of(" \t\r") == std::string::npos) continue;
    const std::string where = source + ":" + std::to_string(line_number);
    Record r;
    try {
      r = LineParser(line).Parse();
    } catch (const std::runtime_error& e) {
      if (last_without_newline && have_header) {
        log.truncated_last_line = true;
        break;
      }
      throw std::runtime_error(where + ": not a JSON object (" + e.what() + ")");
    }
    const RecordView v(r, where);
    ++log.records;
    // the header comes first and only once
    if (!have_header) {
      if (v.Str("type") != "header") throw std::runtime_error(where + ": the first record is not the log header");
      for (const auto& [key, value] : r) {
        if (const double* d = std::get_if<double>(&value)) log.header.numbers[key] = *d;
        if (const std::string* s = std::get_if<std::string>(&value)) log.header.strings[key] = *s;
      }
      have_header = true;
      continue;
    }
    const std::optional<std::string> stream = v.Str("stream");
    if (!stream) throw std::runtime_error(where + ": record without a 'stream'");
    const double t = v.Num("t");
    // the streams the sensors deliver, field by field as World::LogStep writes them
    if (*stream == "force") {
      ForceReading f;
      f.stamp_s = v.Num("stamp_s");
      f.f_W = Eigen::Vector3d(v.Num("fx_N"), v.Num("fy_N"), v.Num("fz_N"));
      log.force.push_back(f);
    } else if (*stream == "finger") {
      FingerReading f;
      f.stamp_s = v.Num("stamp_s");
      f.p_WF = Eigen::Vector3d(v.Num("x_m"), v.Num("y_m"), v.Num("z_m"));
      f.v_WF = Eigen::Vector3d(v.Num("vx_mps"), v.Num("vy_mps"), v.Num("vz_mps"));
      log.finger.push_back(f);
    } else if (*stream == "camera") {
      CameraReading c;
      c.stamp_s = v.Num("stamp_s");
      c.arrival_s = v.Num("arrival_s");
      const double seq = v.Num("sequence");
      if (seq < 0.0) throw std::runtime_error(where + ": negative camera sequence");
      c.sequence = static_cast<std::uint64_t>(seq);
      c.X_WO = geometry::Pose2(v.Num("x_m"), v.Num("y_m"), v.Num("yaw_rad"));
      log.camera.push_back(c);
    } else if (*stream == "event") {
      LogEvent e;
      e.t_s = t;
      e.kind = v.Str("kind").value_or("");
      for (const auto& [key, value] : r) {
        if (const double* d = std::get_if<double>(&value); d != nullptr && key != "t") e.numbers[key] = *d;
      }
      log.events.push_back(std::move(e));
    } else if (*stream == "truth" && include_truth) {
      LogTruthSample s;
      s.t_s = t;
      s.X_WO = geometry::Pose2(v.Num("x_m"), v.Num("y_m"), v.Num("yaw_rad"));
      s.contact = v.Bool("contact");
      s.p_WF = Eigen::Vector2d(v.Num("finger_x_m"), v.Num("finger_y_m"));
      log.truth.push_back(s);
    }
  }
  if (!have_header) throw std::runtime_error(source + ": empty log (no header record)");
  return log;
}

}  // namespace

SimLog ReadSimLog(std::istream& in, const std::string& source, bool include_truth) {
  try {
    return ReadSimLogLines(in, source, include_truth);
  } catch (const std::runtime_error& e) {
    // the message quotes the line: keep it the one line the programs promise
    throw std::runtime_error(internal::OneLine(e.what()));
  }
}

SimLog ReadSimLogFile(const std::string& path, bool include_truth) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open the log");
  return ReadSimLog(in, path, include_truth);
}

}  // namespace oms::sim
