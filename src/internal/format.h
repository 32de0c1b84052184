#pragma once

// Private helpers for error messages: numbers written the same way everywhere (up to 12 significant digits,
// "nan"/"inf" as the stream writes them), and any text made one printable line.

#include <cstdio>
#include <sstream>
#include <string>
#include <string_view>

namespace oms::internal {

inline std::string Str(double value) {
  std::ostringstream out;
  out.precision(12);
  out << value;
  return out.str();
}

/// `text` as one line: control characters (a newline in a quoted YAML key, a NUL in a garbled file) written as
/// \n, \r, \t or \xNN, so that an error that quotes its input stays the one line the programs promise.
inline std::string OneLine(std::string_view text) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c == '\t') {
      out += "\\t";
    } else if (u < 0x20 || u == 0x7f) {
      char hex[5];
      std::snprintf(hex, sizeof hex, "\\x%02x", u);
      out += hex;
    } else {
      out += c;
    }
  }
  return out;
}

}  // namespace oms::internal
