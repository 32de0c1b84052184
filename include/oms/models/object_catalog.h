#pragma once

#include <optional>
#include <string_view>
#include <vector>

#include "oms/models/box_params.h"

namespace oms::models {

/// The built-in catalog: the thesis' three objects, masses and friction coefficients from table 4.2, sizes from the
/// thesis and its original setup (ice-tea 0.09×0.09×0.23 m, coffee 0.062×0.093×0.18 m, cereal 0.052×0.192×0.26 m).
const std::vector<BoxParams>& BuiltinCatalog();

/// The catalog entry with this name (`ice-tea`, `coffee`, `cereal`), if any.
std::optional<BoxParams> FindCatalogObject(std::string_view name);

/// A catalog name or a path to a YAML object file (see object_yaml.h).
/// @throws std::invalid_argument naming the object when it is neither, or when the file is bad.
BoxParams ResolveObject(std::string_view name_or_path);

}  // namespace oms::models
