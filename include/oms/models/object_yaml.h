#pragma once

#include <string>
#include <string_view>

#include "oms/models/box_params.h"

namespace oms::models {

/// Parses an object description in YAML:
/// ```yaml
/// name: book
/// shape: box                          # the only shape so far
/// dimensions_m: [0.24, 0.17, 0.04]    # lx (depth), ly (width), lz (height) [m]
/// mass_kg: 0.8
/// mu_table: {static: 0.35, kinetic: 0.30}
/// mu_finger: {static: 0.70, kinetic: 0.60}
/// com_offset_m: [0.0, 0.0, 0.0]       # optional, from the box's geometric centre [m]
/// ```
/// `source` names the input in error messages (a path, or "<string>").
/// @throws std::invalid_argument with one line naming the source and the field: not YAML, not a mapping, missing or
/// unknown field, wrong type, unknown shape, or a value BoxParams::Validate rejects.
BoxParams ParseObjectYaml(std::string_view text, std::string_view source = "<string>");

/// Reads and parses a YAML object file. @throws std::invalid_argument as ParseObjectYaml, or if unreadable.
BoxParams LoadObjectYaml(const std::string& path);

}  // namespace oms::models
