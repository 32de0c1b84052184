#include "oms/models/object_yaml.h"

#include <fstream>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "internal/yaml_reader.h"

namespace oms::models {

BoxParams ParseObjectYaml(std::string_view text, std::string_view source) {
  const internal::YamlReader parser(source);
  const YAML::Node root = parser.LoadMapping(text, "object fields (name, shape, dimensions_m, ...)");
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
  p.dimensions_m = parser.Vector<3>(parser.Require(root, "dimensions_m"), "dimensions_m");
  p.mass_kg = parser.Number(parser.Require(root, "mass_kg"), "mass_kg");
  p.mu_table = parser.Friction(parser.Require(root, "mu_table"), "mu_table");
  p.mu_finger = parser.Friction(parser.Require(root, "mu_finger"), "mu_finger");
  if (root["com_offset_m"]) p.com_offset_m = parser.Vector<3>(root["com_offset_m"], "com_offset_m");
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
