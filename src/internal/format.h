#pragma once

// Private helper: numbers in error messages, written the same way everywhere (up to 12 significant digits,
// "nan"/"inf" as the stream writes them).

#include <sstream>
#include <string>

namespace oms::internal {

inline std::string Str(double value) {
  std::ostringstream out;
  out.precision(12);
  out << value;
  return out.str();
}

}  // namespace oms::internal
