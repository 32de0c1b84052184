#include "oms/sim/jsonl_log.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace oms::sim {

JsonlLog& JsonlLog::Begin(double t_s, std::string_view stream) {
  line_.clear();
  line_ += "{\"t\":";
  Number(t_s);
  line_ += ",\"stream\":";
  String(stream);
  return *this;
}

JsonlLog& JsonlLog::BeginHeader() {
  line_.clear();
  line_ += "{\"type\":\"header\"";
  return *this;
}

void JsonlLog::Key(std::string_view key) {
  line_ += ',';
  String(key);
  line_ += ':';
}

void JsonlLog::Number(double v) {
  // JSON has no NaN or infinity: write null so the line stays valid, and readers treat it as missing
  if (!std::isfinite(v)) {
    line_ += "null";
    return;
  }
  char buf[32];
  const int n = std::snprintf(buf, sizeof buf, "%.17g", v);
  line_.append(buf, static_cast<std::size_t>(n));
}

void JsonlLog::String(std::string_view s) {
  line_ += '"';
  for (const char c : s) {
    switch (c) {
      case '"': line_ += "\\\""; break;
      case '\\': line_ += "\\\\"; break;
      case '\n': line_ += "\\n"; break;
      case '\t': line_ += "\\t"; break;
      case '\r': line_ += "\\r"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
          line_ += buf;
        } else {
          line_ += c;
        }
    }
  }
  line_ += '"';
}

JsonlLog& JsonlLog::Field(std::string_view key, double value) {
  Key(key);
  Number(value);
  return *this;
}

JsonlLog& JsonlLog::Points3(std::string_view key, const double* xyz, std::size_t count) {
  Key(key);
  line_ += '[';
  for (std::size_t i = 0; i < count; ++i) {
    line_ += i == 0 ? "[" : ",[";
    for (std::size_t k = 0; k < 3; ++k) {
      if (k > 0) line_ += ',';
      Number(xyz[3 * i + k]);
    }
    line_ += ']';
  }
  line_ += ']';
  return *this;
}

JsonlLog& JsonlLog::Field(std::string_view key, std::int64_t value) {
  Key(key);
  char buf[24];
  const int n = std::snprintf(buf, sizeof buf, "%lld", static_cast<long long>(value));
  line_.append(buf, static_cast<std::size_t>(n));
  return *this;
}

JsonlLog& JsonlLog::Field(std::string_view key, bool value) {
  Key(key);
  line_ += value ? "true" : "false";
  return *this;
}

JsonlLog& JsonlLog::Field(std::string_view key, std::string_view value) {
  Key(key);
  String(value);
  return *this;
}

void JsonlLog::End() {
  line_ += "}\n";
  out_.write(line_.data(), static_cast<std::streamsize>(line_.size()));
  if (!out_) throw std::runtime_error("log: write failed");
  ++records_;
}

}  // namespace oms::sim
