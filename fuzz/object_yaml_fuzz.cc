// libFuzzer harness for the object descriptions (docs/faults.md, "Bad input"): any bytes given to the box parser, the
// cylinder parser and the association map (the path `oms describe FILE.yaml` takes) give a valid object or a
// std::invalid_argument with one line, never a crash, a hang, another exception or a sanitizer report.
// Built and run by scripts/fuzz.sh.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <stdexcept>
#include <string_view>

#include "fuzz_util.h"
#include "oms/models/cylinder_model.h"
#include "oms/models/object_model.h"
#include "oms/models/object_yaml.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const oms::models::BoxParams p = oms::models::ParseObjectYaml(text, "fuzz.yaml");
    p.Validate();  // what the parser returns is a valid box
    if (!std::isfinite(p.mass_kg) || !p.dimensions_m.allFinite() || !p.com_offset_m.allFinite()) std::abort();
  } catch (const std::invalid_argument& e) {
    oms::fuzz::RequireOneLine(e.what());
  }
  try {
    const oms::models::CylinderParams c = oms::models::ParseCylinderYaml(text, "fuzz.yaml");
    c.Validate();
  } catch (const std::invalid_argument& e) {
    oms::fuzz::RequireOneLine(e.what());
  }
  try {
    const auto model = oms::models::AssociationMap::Builtin().FromYaml(text, "fuzz.yaml");
    if (model == nullptr) std::abort();
  } catch (const std::invalid_argument& e) {
    oms::fuzz::RequireOneLine(e.what());
  }
  return 0;
}
