#pragma once

// Private helper for the YAML readers (objects, scenarios): typed field access whose errors name the source and the
// field's full path in one line, e.g. "run.yaml: sensors.camera.fps must be a number, got 'fast'".

#include <cstdint>
#include <cstdio>
#include <set>
#include <stdexcept>
#include <string>
#include <string_view>

#include <Eigen/Core>
#include <yaml-cpp/yaml.h>

#include "internal/format.h"
#include "oms/mechanics/coulomb_friction.h"

namespace oms::internal {

class YamlReader {
 public:
  explicit YamlReader(std::string_view source) : source_(source) {}

  /// Throws "<source>: <what>", made one line (the message may quote the input).
  [[noreturn]] void Fail(const std::string& what) const {
    throw std::invalid_argument(OneLine(source_ + ": " + what));
  }

  /// Parses a whole document and requires a mapping at its root.
  YAML::Node LoadMapping(std::string_view text, const std::string& what) const {
    YAML::Node root;
    try {
      root = YAML::Load(std::string(text));
    } catch (const YAML::Exception& e) {
      Fail("not valid YAML (line " + std::to_string(e.mark.line + 1) + "): " + e.msg);
    }
    if (!root.IsMap()) Fail("expected a mapping of " + what);
    return root;
  }

  YAML::Node Require(const YAML::Node& map, const std::string& key, const std::string& prefix = "") const {
    const YAML::Node n = map[key];
    if (!n) Fail("missing field '" + prefix + key + "'");
    return n;
  }

  void RequireMap(const YAML::Node& n, const std::string& field) const {
    if (!n.IsMap()) Fail("field '" + field + "' must be a mapping");
  }

  double Number(const YAML::Node& n, const std::string& field) const {
    if (!n.IsScalar()) Fail("field '" + field + "' must be a number");
    try {
      return n.as<double>();
    } catch (const YAML::Exception&) {
      Fail("field '" + field + "' must be a number, got '" + n.Scalar() + "'");
    }
  }

  /// A finite number within [lo, hi].
  double Bounded(const YAML::Node& n, const std::string& field, double lo, double hi) const {
    const double v = Number(n, field);
    if (!(v >= lo && v <= hi)) {
      Fail("field '" + field + "' must be in [" + Str(lo) + ", " + Str(hi) + "], got " + Str(v));
    }
    return v;
  }

  std::int64_t Integer(const YAML::Node& n, const std::string& field, std::int64_t lo, std::int64_t hi) const {
    if (!n.IsScalar()) Fail("field '" + field + "' must be an integer");
    std::int64_t v = 0;
    try {
      v = n.as<std::int64_t>();
    } catch (const YAML::Exception&) {
      Fail("field '" + field + "' must be an integer, got '" + n.Scalar() + "'");
    }
    if (v < lo || v > hi) {
      Fail("field '" + field + "' must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "], got " +
           std::to_string(v));
    }
    return v;
  }

  bool Bool(const YAML::Node& n, const std::string& field) const {
    if (!n.IsScalar()) Fail("field '" + field + "' must be true or false");
    try {
      return n.as<bool>();
    } catch (const YAML::Exception&) {
      Fail("field '" + field + "' must be true or false, got '" + n.Scalar() + "'");
    }
  }

  std::string String(const YAML::Node& n, const std::string& field) const {
    if (!n.IsScalar() || n.Scalar().empty()) Fail("field '" + field + "' must be a non-empty string");
    return n.Scalar();
  }

  template <int N>
  Eigen::Matrix<double, N, 1> Vector(const YAML::Node& n, const std::string& field) const {
    if (!n.IsSequence() || n.size() != N) {
      Fail("field '" + field + "' must be a list of " + std::to_string(N) + " numbers");
    }
    Eigen::Matrix<double, N, 1> v;
    for (int i = 0; i < N; ++i) v[i] = Number(n[i], field + "[" + std::to_string(i) + "]");
    return v;
  }

  mechanics::FrictionCoefficients Friction(const YAML::Node& n, const std::string& field) const {
    if (!n.IsMap()) Fail("field '" + field + "' must be a mapping {static: μs, kinetic: μk}");
    RejectUnknown(n, {"static", "kinetic"}, field + ".");
    return {Number(Require(n, "static", field + "."), field + ".static"),
            Number(Require(n, "kinetic", field + "."), field + ".kinetic")};
  }

  void RejectUnknown(const YAML::Node& map, const std::set<std::string>& known, const std::string& prefix) const {
    for (const auto& kv : map) {
      const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : std::string("<non-scalar key>");
      if (!known.contains(key)) Fail("unknown field '" + prefix + key + "'");
    }
  }

  static std::string Str(double v) { return internal::Str(v); }

 private:
  std::string source_;
};

}  // namespace oms::internal
