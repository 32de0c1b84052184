#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "oms/geometry/polygon.h"
#include "oms/mechanics/ellipsoidal_limit_surface.h"
#include "oms/mechanics/planar_sliding.h"
#include "oms/mechanics/topple_slide_model.h"
#include "oms/models/box_params.h"

namespace oms::models {

/// One parameter of an Object Model for reports: its name with the unit in it ("radius_m"), and its value (SI).
struct NamedValue {
  std::string name;
  double value = 0.0;
};

/// An Object Model (seed ch. 3, fig. 3.6): what the system knows about one object type. That is its meaningful
/// parameters, and the mechanics of chapter 4 the front end predicts and plans with: the static topple/slide model
/// (sec. 4.2) and the planar sliding model on the ellipsoidal limit surface (sec. 4.3). One class per shape. The
/// AssociationMap maps a shape's name to its class. Frames: O at the centre of pressure on the table, z up.
/// Immutable after construction, so it can be shared.
class ObjectModel {
 public:
  virtual ~ObjectModel() = default;
  /// The shape's name in object descriptions and the association map ("box", "cylinder").
  virtual std::string_view shape() const = 0;
  virtual const std::string& name() const = 0;
  virtual double mass_kg() const = 0;
  /// Height of the object's top above the table [m].
  virtual double height_m() const = 0;
  /// The support region on the table in O [m], also the outline seen from above.
  virtual const geometry::Polygon& support_O() const = 0;
  /// The static model: equilibrium, sliding and tipping under a push (sec. 4.2, Algorithm 4.1).
  virtual const mechanics::ToppleSlideModel& topple_slide() const = 0;
  /// The planar sliding model on the ellipsoidal limit surface (sec. 4.3).
  virtual const mechanics::PlanarSlidingModel& sliding() const = 0;
  virtual const mechanics::EllipsoidalLimitSurface& limit_surface() const = 0;
  /// Its parameters, in order, for reports.
  virtual std::vector<NamedValue> Parameters() const = 0;
  /// The box parameters when the object is a box. The pushing controller and the simulator's truths are built on
  /// them, so a goal pose can be pushed to, or a topple simulated, only for a box today; nullptr otherwise.
  virtual const BoxParams* box() const { return nullptr; }
};

/// The association map of the seed's fig. 3.2: object shape → its Object Model class. An object description (YAML,
/// docs/knowledge.md "Object descriptions") names its `shape`. The map hands the description to the factory
/// registered for it. Adding a shape is a new ObjectModel class, its factory registered here, and a catalog entry.
class AssociationMap {
 public:
  /// Builds the model from the object description's YAML text; `source` names it in error messages.
  /// @throws std::invalid_argument with one line naming the source and the bad field.
  using Factory = std::function<std::unique_ptr<ObjectModel>(std::string_view yaml, std::string_view source)>;

  /// @throws std::invalid_argument if `shape` is empty or already registered, or `factory` is empty.
  void Register(std::string shape, Factory factory);
  bool Knows(std::string_view shape) const;
  /// The registered shapes, sorted.
  std::vector<std::string> Shapes() const;
  /// The model of an object description: its `shape` field selects the factory.
  /// @throws std::invalid_argument naming the source: not YAML, no `shape`, a shape nobody registered (the message
  /// lists the known ones), or what the factory rejects.
  std::unique_ptr<ObjectModel> FromYaml(std::string_view yaml, std::string_view source) const;

  /// The built-in map: "box" (BoxModel) and "cylinder" (CylinderModel).
  static const AssociationMap& Builtin();

 private:
  std::map<std::string, Factory, std::less<>> factories_;
};

/// The box Object Model behind the ObjectModel interface (shape "box").
std::unique_ptr<ObjectModel> MakeBoxObjectModel(const BoxParams& params);

/// The built-in catalog's objects that are not boxes, as object descriptions (YAML), e.g. the soda can (a cylinder).
const std::vector<std::string>& BuiltinShapeCatalogYaml();

/// Every object the system knows by name: the box catalog (BuiltinCatalog) then the other shapes, in catalog order.
std::vector<std::string> KnownObjectNames();

/// The Object Model of a catalog name or of a YAML object file, through `map`.
/// @throws std::invalid_argument naming the object when it is neither, or when its description is bad.
std::unique_ptr<ObjectModel> ResolveObjectModel(std::string_view name_or_path,
                                                const AssociationMap& map = AssociationMap::Builtin());

}  // namespace oms::models
