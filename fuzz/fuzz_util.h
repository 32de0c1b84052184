#pragma once

// What every harness asks of an error: one printable line that says something. Anything else a parser lets out — a
// crash, a sanitizer report, an exception of another type, a hang — is a finding.
#include <cstdio>
#include <cstdlib>
#include <string_view>

namespace oms::fuzz {

inline void RequireOneLine(std::string_view message) {
  for (const char c : message) {
    if (c == '\n' || c == '\r' || message.empty()) {
      std::fputs("fuzz: the error is not one line: [", stderr);
      std::fwrite(message.data(), 1, message.size(), stderr);
      std::fputs("]\n", stderr);
      std::abort();
    }
  }
  if (message.empty()) {
    std::fprintf(stderr, "fuzz: the error is empty\n");
    std::abort();
  }
}

}  // namespace oms::fuzz
