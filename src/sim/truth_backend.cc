#include "oms/sim/truth_backend.h"

#include <stdexcept>
#include <string>

namespace oms::sim {

void TruthBackend::ScaleTableFriction(double /*factor*/) {
  throw std::logic_error("the " + std::string(name()) + " truth cannot change its table friction");
}

}  // namespace oms::sim
