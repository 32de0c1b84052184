#pragma once

// Helpers shared by the test files.

#include <stdexcept>
#include <string>

namespace oms::testing {

/// The message of the std::invalid_argument that f() throws, or "<no exception>".
template <typename F>
std::string ThrownMessage(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "<no exception>";
}

}  // namespace oms::testing
