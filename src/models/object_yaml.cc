#include "oms/models/object_yaml.h"

#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

namespace oms::models {
namespace {

class Parser {
 public:
  explicit Parser(std::string_view source) : source_(source) {}

  [[noreturn]] void Fail(const std::string& what) const { throw std::invalid_argument(source_ + ": " + what); }

  YAML::Node Require(const YAML::Node& map, const std::string& key) const {
    const YAML::Node n = map[key];
    if (!n) Fail("missing field '" + key + "'");
    return n;
  }

  double Number(const YAML::Node& n, const std::string& field) const {
    if (!n.IsScalar()) Fail("field '" + field + "' must be a number");
    try {
      return n.as<double>();
    } catch (const YAML::Exception&) {
      Fail("field '" + field + "' must be a number, got '" + n.Scalar() + "'");
    }
  }

  Eigen::Vector3d Vector3(const YAML::Node& n, const std::string& field) const {
    if (!n.IsSequence() || n.size() != 3) Fail("field '" + field + "' must be a list of 3 numbers [m]");
    Eigen::Vector3d v;
    for (int i = 0; i < 3; ++i) v[i] = Number(n[i], field + "[" + std::to_string(i) + "]");
    return v;
  }

  mechanics::FrictionCoefficients Friction(const YAML::Node& n, const std::string& field) const {
    if (!n.IsMap()) Fail("field '" + field + "' must be a mapping {static: μs, kinetic: μk}");
    RejectUnknown(n, {"static", "kinetic"}, field + ".");
    return {Number(Require(n, "static"), field + ".static"), Number(Require(n, "kinetic"), field + ".kinetic")};
  }

  void RejectUnknown(const YAML::Node& map, const std::set<std::string>& known, const std::string& prefix) const {
    for (const auto& kv : map) {
      const std::string key = kv.first.IsScalar() ? kv.first.Scalar() : std::string("<non-scalar key>");
      if (!known.contains(key)) Fail("unknown field '" + prefix + key + "'");
    }
  }

 private:
  std::string source_;
};

}  // namespace

BoxParams ParseObjectYaml(std::string_view text, std::string_view source) {
  const Parser parser(source);
  YAML::Node root;
  try {
    root = YAML::Load(std::string(text));
  } catch (const YAML::Exception& e) {
    parser.Fail("not valid YAML (line " + std::to_string(e.mark.line + 1) + "): " + e.msg);
  }
  if (!root.IsMap()) parser.Fail("expected a mapping of object fields (name, shape, dimensions_m, ...)");
  parser.RejectUnknown(root, {"name", "shape", "dimensions_m", "mass_kg", "mu_table", "mu_finger", "com_offset_m"}, "");

  BoxParams p;
  const YAML::Node name = parser.Require(root, "name");
  if (!name.IsScalar() || name.Scalar().empty()) parser.Fail("field 'name' must be a non-empty string");
  p.name = name.Scalar();
  const YAML::Node shape = parser.Require(root, "shape");
  if (!shape.IsScalar() || shape.Scalar() != "box") {
    parser.Fail("unknown shape '" + (shape.IsScalar() ? shape.Scalar() : std::string("<non-scalar>")) +
                "' (supported: box)");
  }
  p.dimensions_m = parser.Vector3(parser.Require(root, "dimensions_m"), "dimensions_m");
  p.mass_kg = parser.Number(parser.Require(root, "mass_kg"), "mass_kg");
  p.mu_table = parser.Friction(parser.Require(root, "mu_table"), "mu_table");
  p.mu_finger = parser.Friction(parser.Require(root, "mu_finger"), "mu_finger");
  if (root["com_offset_m"]) p.com_offset_m = parser.Vector3(root["com_offset_m"], "com_offset_m");
  try {
    p.Validate();
  } catch (const std::invalid_argument& e) {
    parser.Fail(e.what());
  }
  return p;
}

BoxParams LoadObjectYaml(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::invalid_argument(path + ": cannot open object file");
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw std::invalid_argument(path + ": cannot read object file");
  return ParseObjectYaml(s.str(), path);
}

}  // namespace oms::models
