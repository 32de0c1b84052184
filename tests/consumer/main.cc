// Uses the installed library: the ice-tea box's ellipsoidal limit surface must match the catalog values.
#include <cmath>
#include <cstdio>

#include "oms/models/box_model.h"
#include "oms/models/object_catalog.h"

int main() {
  const oms::models::BoxModel model(*oms::models::FindCatalogObject("ice-tea"));
  const double f_max = model.limit_surface().f_max();
  const double expected = 0.269 * 0.419 * 9.81;
  std::printf("f_max_N=%.6f c_m=%.6f\n", f_max, model.limit_surface().c());
  return std::abs(f_max - expected) < 1e-9 && model.limit_surface().c() > 0.0 ? 0 : 1;
}
