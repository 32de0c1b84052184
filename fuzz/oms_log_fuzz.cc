// libFuzzer harness for oms logs (JSON Lines, docs/simulator.md "Logs"), through both readers: the identification
// and replay reader (sim::ReadSimLog) and the viewer's (viewer::ReadReplayLog). Any bytes give a log whose values are
// all finite or a std::runtime_error with one line naming the line. Built and run by scripts/fuzz.sh.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <string>

#include "fuzz_util.h"
#include "oms/sim/log_reader.h"
#include "oms/viewer/replay_report.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    std::istringstream in(text);
    const oms::sim::SimLog log = oms::sim::ReadSimLog(in, "fuzz.jsonl", /*include_truth=*/true);
    for (const auto& c : log.camera) {
      if (!std::isfinite(c.stamp_s) || !c.X_WO.vector().allFinite()) std::abort();
    }
    for (const auto& f : log.force) {
      if (!std::isfinite(f.stamp_s) || !f.f_W.allFinite()) std::abort();
    }
    for (const auto& t : log.truth) {
      if (!std::isfinite(t.t_s) || !t.X_WO.vector().allFinite() || !t.p_WF.allFinite()) std::abort();
    }
  } catch (const std::runtime_error& e) {
    oms::fuzz::RequireOneLine(e.what());
  }
  try {
    std::istringstream in(text);
    const oms::viewer::ReplayLog log = oms::viewer::ReadReplayLog(in, "fuzz.jsonl");
    if (log.lines == 0) std::abort();
  } catch (const std::runtime_error& e) {
    oms::fuzz::RequireOneLine(e.what());
  }
  return 0;
}
