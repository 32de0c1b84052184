// The object outlines of recorded pushes (the MIT push dataset's shapes.json), shared by `oms predict` and
// `oms identify`.
#pragma once

#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "oms/geometry/polygon.h"

namespace oms::cli {

/// Outlines by shape name from a shapes.json: {"name": [[x, y], ...], ...} in metres, object frame.
/// @throws std::runtime_error naming the file (and the shape) when it cannot be read or parsed.
inline std::map<std::string, geometry::Polygon> LoadShapes(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open the shapes file");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::runtime_error(path + ": not valid JSON (" + e.what() + ")");
  }
  if (!j.is_object()) throw std::runtime_error(path + ": expected an object {shape: [[x, y], ...]}");
  std::map<std::string, geometry::Polygon> out;
  for (const auto& [name, list] : j.items()) {
    try {
      std::vector<Eigen::Vector2d> vertices;
      for (const auto& v : list) vertices.emplace_back(v.at(0).get<double>(), v.at(1).get<double>());
      out.emplace(name, geometry::Polygon(std::move(vertices)));
    } catch (const std::exception& e) {
      throw std::runtime_error(path + ": shape '" + name + "': " + e.what());
    }
  }
  return out;
}

/// --shapes (`flag`), else <dir>/shapes.json, else <dir>/../shapes.json (the dataset keeps it beside the surface
/// folders); nullopt when none exists.
inline std::optional<std::string> FindShapesFile(const std::string& log, const std::string& flag) {
  if (!flag.empty()) return flag;
  const std::filesystem::path dir = std::filesystem::absolute(log).parent_path();
  for (const auto& candidate : {dir / "shapes.json", dir.parent_path() / "shapes.json"}) {
    if (std::filesystem::is_regular_file(candidate)) return candidate.lexically_normal().string();
  }
  return std::nullopt;
}

}  // namespace oms::cli
