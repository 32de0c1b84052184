// libFuzzer harness for the simulator's scenarios (docs/simulator.md): any bytes give a scenario that validates or a
// std::invalid_argument with one line "<source>: <field>: <problem>". Object paths resolve against an empty
// directory, so only catalog names and inline objects load. Built and run by scripts/fuzz.sh.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <string_view>

#include "fuzz_util.h"
#include "oms/sim/scenario.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string empty_dir = [] {
    const auto d = std::filesystem::temp_directory_path() / "oms_fuzz_scenario_empty";
    std::filesystem::create_directories(d);
    return d.string();
  }();
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const oms::sim::Scenario s = oms::sim::ParseScenarioYaml(text, "fuzz.yaml", empty_dir);
    s.Validate();  // what the parser returns is a valid scenario
  } catch (const std::invalid_argument& e) {
    oms::fuzz::RequireOneLine(e.what());
  }
  return 0;
}
