#pragma once

#include <cstddef>
#include <cstdint>
#include <ostream>
#include <string>
#include <string_view>

namespace oms::sim {

/// A log in JSON Lines: one JSON object per line, written as it happens (a crash leaves complete lines only).
/// The first record is a header {"type":"header", ...}; every other record is a sample
/// {"t":<s>,"stream":"<name>", <field>:<value>, ...}. Numbers are written with 17 significant digits, so a log
/// round-trips doubles exactly and the same run gives a byte-identical log. Field names carry their units
/// (`x_m`, `yaw_rad`, `fx_N`). Allocation-free per record once the line buffer has grown.
class JsonlLog {
 public:
  explicit JsonlLog(std::ostream& out) : out_(out) {}

  /// Starts a record: {"t":t,"stream":"name" — or the header when stream is empty.
  JsonlLog& Begin(double t_s, std::string_view stream);
  JsonlLog& BeginHeader();
  JsonlLog& Field(std::string_view key, double value);
  JsonlLog& Field(std::string_view key, std::int64_t value);
  JsonlLog& Field(std::string_view key, int value) { return Field(key, static_cast<std::int64_t>(value)); }
  JsonlLog& Field(std::string_view key, bool value);
  JsonlLog& Field(std::string_view key, std::string_view value);
  JsonlLog& Field(std::string_view key, const char* value) { return Field(key, std::string_view(value)); }
  /// An array of `count` points of three numbers each, [[x, y, z], …], from `xyz` (3·count doubles, point-major).
  JsonlLog& Points3(std::string_view key, const double* xyz, std::size_t count);
  /// Writes the line; @throws std::runtime_error if the stream failed (disk full, closed pipe).
  void End();

  std::int64_t records() const { return records_; }

 private:
  void Key(std::string_view key);
  void Number(double v);
  void String(std::string_view s);

  std::ostream& out_;
  std::string line_;
  std::int64_t records_ = 0;
};

}  // namespace oms::sim
