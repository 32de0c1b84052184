#include "oms/models/box_params.h"

#include <cmath>
#include <sstream>
#include <stdexcept>

#include "internal/format.h"

namespace oms::models {
namespace {

[[noreturn]] void Fail(const std::string& name, const std::string& what) {
  throw std::invalid_argument("object '" + name + "': " + what);
}

using internal::Str;

}  // namespace

void BoxParams::Validate() const {
  // every dimension is finite and positive
  const char* axes[3] = {"lx", "ly", "lz"};
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(dimensions_m[i]) || dimensions_m[i] <= 0.0) {
      Fail(name, std::string("dimensions_m ") + axes[i] + " must be > 0, got " + Str(dimensions_m[i]));
    }
  }
  if (!std::isfinite(mass_kg) || mass_kg <= 0.0) Fail(name, "mass_kg must be > 0, got " + Str(mass_kg));
  // the centre of mass lies strictly inside the box
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(com_offset_m[i]) || std::abs(com_offset_m[i]) >= 0.5 * dimensions_m[i]) {
      Fail(name, std::string("com_offset_m ") + "xyz"[i] + " must lie inside the box (|offset| < " +
                     Str(0.5 * dimensions_m[i]) + "), got " + Str(com_offset_m[i]));
    }
  }
  try {
    mechanics::ValidateFriction(mu_table, "mu_table");
    mechanics::ValidateFriction(mu_finger, "mu_finger");
  } catch (const std::invalid_argument& e) {
    Fail(name, e.what());
  }
}

}  // namespace oms::models
