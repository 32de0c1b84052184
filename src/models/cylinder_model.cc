#include "oms/models/cylinder_model.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "internal/format.h"
#include "internal/yaml_reader.h"

namespace oms::models {
namespace {

using internal::Str;

const CylinderParams& Validated(const CylinderParams& p) {
  p.Validate();
  return p;
}

// the base circle as a regular polygon with its vertices on the circle, the first on +x
geometry::Polygon MakeSupport(double radius_m) {
  std::vector<Eigen::Vector2d> v;
  for (int k = 0; k < CylinderModel::kSupportVertices; ++k) {
    const double a = 2.0 * std::numbers::pi * k / CylinderModel::kSupportVertices;
    v.emplace_back(radius_m * std::cos(a), radius_m * std::sin(a));
  }
  return geometry::Polygon(std::move(v));
}

void RequirePositive(double v, const char* field) {
  if (!(std::isfinite(v) && v > 0.0)) {
    throw std::invalid_argument(std::string("cylinder ") + field + " must be finite and > 0, got " + Str(v));
  }
}

}  // namespace

void CylinderParams::Validate() const {
  if (name.empty()) throw std::invalid_argument("cylinder name must not be empty");
  RequirePositive(radius_m, "radius_m");
  RequirePositive(height_m, "height_m");
  RequirePositive(mass_kg, "mass_kg");
  if (!(std::isfinite(com_height_m) && com_height_m >= 0.0 && com_height_m < height_m)) {
    throw std::invalid_argument("cylinder com_height_m must be in [0, height_m) (0: half the height), got " +
                                Str(com_height_m));
  }
  mechanics::ValidateFriction(mu_table, "mu_table");
  mechanics::ValidateFriction(mu_finger, "mu_finger");
}

CylinderModel::CylinderModel(CylinderParams params)
    : params_(Validated(params)),
      support_O_(MakeSupport(params_.radius_m)),
      topple_slide_(support_O_, Eigen::Vector3d(0.0, 0.0, params_.com_z_m()), params_.mass_kg,
                    params_.mu_table.mu_static, kGravity),
      // uniform pressure on the disc: f_max = μ m g, m_max = (2/3) μ m g R (the model slides: kinetic μ)
      limit_surface_(params_.mu_table.mu_kinetic * params_.weight_N(),
                     2.0 / 3.0 * params_.mu_table.mu_kinetic * params_.weight_N() * params_.radius_m),
      sliding_(limit_surface_) {}

std::vector<NamedValue> CylinderModel::Parameters() const {
  return {{"radius_m", params_.radius_m},
          {"height_m", params_.height_m},
          {"mass_kg", params_.mass_kg},
          {"com_height_m", params_.com_z_m()},
          {"mu_table_static", params_.mu_table.mu_static},
          {"mu_table_kinetic", params_.mu_table.mu_kinetic},
          {"mu_finger_static", params_.mu_finger.mu_static},
          {"mu_finger_kinetic", params_.mu_finger.mu_kinetic},
          {"f_max_N", limit_surface_.f_max()},
          {"m_max_Nm", limit_surface_.m_max()},
          {"c_m", limit_surface_.c()}};
}

CylinderParams ParseCylinderYaml(std::string_view text, std::string_view source) {
  const internal::YamlReader parser(source);
  const YAML::Node root = parser.LoadMapping(text, "object fields (name, shape, radius_m, ...)");
  parser.RejectUnknown(root, {"name", "shape", "radius_m", "height_m", "mass_kg", "com_height_m", "mu_table",
                              "mu_finger"},
                       "");
  CylinderParams p;
  const YAML::Node name = parser.Require(root, "name");
  if (!name.IsScalar() || name.Scalar().empty()) parser.Fail("field 'name' must be a non-empty string");
  p.name = name.Scalar();
  const YAML::Node shape = parser.Require(root, "shape");
  if (!shape.IsScalar() || shape.Scalar() != "cylinder") parser.Fail("field 'shape' must be 'cylinder'");
  p.radius_m = parser.Number(parser.Require(root, "radius_m"), "radius_m");
  p.height_m = parser.Number(parser.Require(root, "height_m"), "height_m");
  p.mass_kg = parser.Number(parser.Require(root, "mass_kg"), "mass_kg");
  if (root["com_height_m"]) p.com_height_m = parser.Number(root["com_height_m"], "com_height_m");
  p.mu_table = parser.Friction(parser.Require(root, "mu_table"), "mu_table");
  p.mu_finger = parser.Friction(parser.Require(root, "mu_finger"), "mu_finger");
  try {
    p.Validate();
  } catch (const std::invalid_argument& e) {
    parser.Fail(e.what());
  }
  return p;
}

}  // namespace oms::models
