#include "oms/models/object_model.h"

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <yaml-cpp/yaml.h>

#include "internal/yaml_reader.h"
#include "oms/models/box_model.h"
#include "oms/models/cylinder_model.h"
#include "oms/models/object_catalog.h"
#include "oms/models/object_yaml.h"

namespace oms::models {
namespace {

// the box model behind the interface
class BoxObjectModel final : public ObjectModel {
 public:
  explicit BoxObjectModel(const BoxParams& params) : model_(params) {}
  std::string_view shape() const override { return "box"; }
  const std::string& name() const override { return model_.params().name; }
  double mass_kg() const override { return model_.params().mass_kg; }
  double height_m() const override { return model_.params().dimensions_m.z(); }
  const geometry::Polygon& support_O() const override { return model_.support_O(); }
  const mechanics::ToppleSlideModel& topple_slide() const override { return model_.topple_slide(); }
  const mechanics::PlanarSlidingModel& sliding() const override { return model_.sliding(); }
  const mechanics::EllipsoidalLimitSurface& limit_surface() const override { return model_.limit_surface(); }
  std::vector<NamedValue> Parameters() const override {
    const BoxParams& p = model_.params();
    return {{"lx_m", p.dimensions_m.x()},
            {"ly_m", p.dimensions_m.y()},
            {"lz_m", p.dimensions_m.z()},
            {"mass_kg", p.mass_kg},
            {"mu_table_static", p.mu_table.mu_static},
            {"mu_table_kinetic", p.mu_table.mu_kinetic},
            {"mu_finger_static", p.mu_finger.mu_static},
            {"mu_finger_kinetic", p.mu_finger.mu_kinetic},
            {"f_max_N", model_.limit_surface().f_max()},
            {"m_max_Nm", model_.limit_surface().m_max()},
            {"c_m", model_.limit_surface().c()}};
  }
  const BoxParams* box() const override { return &model_.params(); }

 private:
  BoxModel model_;
};

}  // namespace

std::unique_ptr<ObjectModel> MakeBoxObjectModel(const BoxParams& params) {
  return std::make_unique<BoxObjectModel>(params);
}

void AssociationMap::Register(std::string shape, Factory factory) {
  if (shape.empty()) throw std::invalid_argument("association map: a shape needs a name");
  if (!factory) throw std::invalid_argument("association map: shape '" + shape + "' needs a factory");
  if (factories_.count(shape) > 0) {
    throw std::invalid_argument("association map: shape '" + shape + "' is already registered");
  }
  factories_.emplace(std::move(shape), std::move(factory));
}

bool AssociationMap::Knows(std::string_view shape) const { return factories_.find(shape) != factories_.end(); }

std::vector<std::string> AssociationMap::Shapes() const {
  std::vector<std::string> shapes;
  for (const auto& [shape, factory] : factories_) shapes.push_back(shape);
  return shapes;
}

std::unique_ptr<ObjectModel> AssociationMap::FromYaml(std::string_view yaml, std::string_view source) const {
  const internal::YamlReader parser(source);
  const YAML::Node root = parser.LoadMapping(yaml, "object fields (name, shape, ...)");
  const YAML::Node shape = parser.Require(root, "shape");
  if (!shape.IsScalar()) parser.Fail("field 'shape' must be a name");
  const auto it = factories_.find(shape.Scalar());
  if (it == factories_.end()) {
    std::string known;
    for (const auto& [name, factory] : factories_) known += (known.empty() ? "" : ", ") + name;
    parser.Fail("unknown shape '" + shape.Scalar() + "' (known: " + known + ")");
  }
  return it->second(yaml, source);
}

const AssociationMap& AssociationMap::Builtin() {
  static const AssociationMap map = [] {
    AssociationMap m;
    m.Register("box", [](std::string_view yaml, std::string_view source) {
      return MakeBoxObjectModel(ParseObjectYaml(yaml, source));
    });
    m.Register("cylinder", [](std::string_view yaml, std::string_view source) -> std::unique_ptr<ObjectModel> {
      return std::make_unique<CylinderModel>(ParseCylinderYaml(yaml, source));
    });
    return m;
  }();
  return map;
}

const std::vector<std::string>& BuiltinShapeCatalogYaml() {
  // a 330 ml soda can, full: 66 mm across, 122 mm tall, 0.37 kg (aluminium on a wooden table, a rubber fingertip)
  static const std::vector<std::string> entries = {
      "name: soda-can\n"
      "shape: cylinder\n"
      "radius_m: 0.033\n"
      "height_m: 0.122\n"
      "mass_kg: 0.37\n"
      "mu_table: {static: 0.35, kinetic: 0.30}\n"
      "mu_finger: {static: 0.60, kinetic: 0.50}\n"};
  return entries;
}

std::vector<std::string> KnownObjectNames() {
  std::vector<std::string> names;
  for (const auto& p : BuiltinCatalog()) names.push_back(p.name);
  for (const auto& yaml : BuiltinShapeCatalogYaml()) {
    names.push_back(AssociationMap::Builtin().FromYaml(yaml, "<built-in catalog>")->name());
  }
  return names;
}

std::unique_ptr<ObjectModel> ResolveObjectModel(std::string_view name_or_path, const AssociationMap& map) {
  if (const auto box = FindCatalogObject(name_or_path)) return MakeBoxObjectModel(*box);
  for (const auto& yaml : BuiltinShapeCatalogYaml()) {
    auto model = map.FromYaml(yaml, "<built-in catalog>");
    if (model->name() == name_or_path) return model;
  }
  const std::string path(name_or_path);
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    std::string known;
    for (const auto& n : KnownObjectNames()) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument("unknown object '" + path + "': not in the catalog (" + known +
                                ") and not a YAML object file");
  }
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  if (!in && !in.eof()) throw std::invalid_argument(path + ": cannot read object file");
  return map.FromYaml(s.str(), path);
}

}  // namespace oms::models
