#pragma once

namespace oms {

/// The library version, written into every log header.
inline constexpr const char* kVersion = "0.1.0";

}  // namespace oms
