#include "oms/models/object_catalog.h"

#include <filesystem>
#include <stdexcept>
#include <string>

#include "oms/models/object_yaml.h"

namespace oms::models {
namespace {

BoxParams Make(std::string name, double lx, double ly, double lz, double mass, double mu_ts, double mu_tk,
               double mu_fs, double mu_fk) {
  BoxParams p;
  p.name = std::move(name);
  p.dimensions_m = {lx, ly, lz};
  p.mass_kg = mass;
  p.mu_table = {mu_ts, mu_tk};
  p.mu_finger = {mu_fs, mu_fk};
  p.Validate();
  return p;
}

}  // namespace

const std::vector<BoxParams>& BuiltinCatalog() {
  // table 4.2: weight, μs/μk object–table, μs/μk finger–object
  static const std::vector<BoxParams> catalog = {
      Make("ice-tea", 0.09, 0.09, 0.23, 0.419, 0.298, 0.269, 0.693, 0.567),
      Make("coffee", 0.062, 0.093, 0.18, 0.510, 0.313, 0.240, 0.885, 0.733),
      Make("cereal", 0.052, 0.192, 0.26, 0.241, 0.343, 0.292, 0.938, 0.660),
  };
  return catalog;
}

std::optional<BoxParams> FindCatalogObject(std::string_view name) {
  for (const auto& p : BuiltinCatalog()) {
    if (p.name == name) return p;
  }
  return std::nullopt;
}

BoxParams ResolveObject(std::string_view name_or_path) {
  if (auto p = FindCatalogObject(name_or_path)) return *p;
  const std::string s(name_or_path);
  std::error_code ec;
  if (std::filesystem::is_regular_file(s, ec)) return LoadObjectYaml(s);
  std::string names;
  for (const auto& p : BuiltinCatalog()) names += (names.empty() ? "" : ", ") + p.name;
  throw std::invalid_argument("unknown object '" + s + "': not a catalog name (" + names + ") nor a YAML file");
}

}  // namespace oms::models
