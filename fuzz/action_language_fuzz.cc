// libFuzzer harness for the action language (docs/action_language.md): any byte sequence must give a task or one
// printable error line naming a part of the input, never a crash, a hang, an exception or a sanitizer report.
// Built and run by scripts/fuzz.sh with Debian's clang (-fsanitize=fuzzer,address,undefined).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>
#include <vector>

#include "oms/frontend/action_language.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::vector<std::string> objects = oms::frontend::CatalogObjectNames();
  const std::string_view sentence(reinterpret_cast<const char*>(data), size);
  const oms::frontend::ParseResult r = oms::frontend::ParseAction(sentence, objects);
  if (r.ok()) {
    const oms::frontend::ActionTask& t = *r.task;
    if (!t.move_W_m.allFinite() || !std::isfinite(t.turn_rad)) std::abort();
    if (t.move_W_m.norm() > oms::frontend::kMaxMove_m + 1e-12) std::abort();
    // the canonical sentence parses back
    if (!oms::frontend::ParseAction(oms::frontend::CanonicalSentence(t), objects).ok()) std::abort();
    return 0;
  }
  if (r.error.message.empty() || r.error.at + r.error.part.size() > size) std::abort();
  if (sentence.substr(r.error.at, r.error.part.size()) != r.error.part) std::abort();
  for (const char c : r.error.What()) {
    if (static_cast<unsigned char>(c) < 0x20) std::abort();
  }
  return 0;
}
