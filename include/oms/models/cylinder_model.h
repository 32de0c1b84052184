#pragma once

#include <string>
#include <string_view>

#include "oms/mechanics/coulomb_friction.h"
#include "oms/models/object_model.h"

namespace oms::models {

/// The parameters of the cylinder Object Model: an upright cylinder standing on its flat base (a can, a jar), with
/// its centre of mass on its axis. SI units. Frame O: origin at the base's centre on the table, z up along the axis.
struct CylinderParams {
  std::string name;
  double radius_m = 0.0;
  double height_m = 0.0;
  double mass_kg = 0.0;
  double com_height_m = 0.0;                   ///< centre of mass above the table; 0: half the height [m]
  mechanics::FrictionCoefficients mu_table;   ///< object–table
  mechanics::FrictionCoefficients mu_finger;  ///< finger–object

  /// @throws std::invalid_argument naming the first bad field and its value.
  void Validate() const;
  double weight_N() const { return mass_kg * kGravity; }
  /// The centre of mass height actually used [m].
  double com_z_m() const { return com_height_m > 0.0 ? com_height_m : 0.5 * height_m; }
};

/// The cylinder Object Model (shape "cylinder"). The same mechanics as the box serve, on a round base:
/// - the support is the base circle as a regular polygon of kSupportVertices vertices on the circle, for the static
///   model (Algorithm 4.1 takes the vertices of the support's hull). Pushed horizontally at height h, the cylinder
///   tips about the rim when F h > m g d, with d = R along a vertex and R cos(π/N) between two (0.12 % less for
///   N = 64);
/// - the limit surface of uniform pressure on a disc, in closed form: f_max = μ m g and
///   m_max = μ (m g / πR²) ∫₀^R r · 2πr dr = (2/3) μ m g R, so c = m_max/f_max = 2R/3. Checked against the
///   numerical integration (tests/models/cylinder_model_test.cc).
/// The pushing controller and the simulator's truths handle boxes only so far (ObjectModel::box() is nullptr).
class CylinderModel final : public ObjectModel {
 public:
  static constexpr int kSupportVertices = 64;

  /// @throws std::invalid_argument if the params are invalid (CylinderParams::Validate).
  explicit CylinderModel(CylinderParams params);

  const CylinderParams& params() const { return params_; }

  std::string_view shape() const override { return "cylinder"; }
  const std::string& name() const override { return params_.name; }
  double mass_kg() const override { return params_.mass_kg; }
  double height_m() const override { return params_.height_m; }
  const geometry::Polygon& support_O() const override { return support_O_; }
  const mechanics::ToppleSlideModel& topple_slide() const override { return topple_slide_; }
  const mechanics::PlanarSlidingModel& sliding() const override { return sliding_; }
  const mechanics::EllipsoidalLimitSurface& limit_surface() const override { return limit_surface_; }
  std::vector<NamedValue> Parameters() const override;

 private:
  CylinderParams params_;
  geometry::Polygon support_O_;
  mechanics::ToppleSlideModel topple_slide_;
  mechanics::EllipsoidalLimitSurface limit_surface_;
  mechanics::PlanarSlidingModel sliding_;
};

/// Parses a cylinder's object description:
/// ```yaml
/// name: soda-can
/// shape: cylinder
/// radius_m: 0.033
/// height_m: 0.122
/// mass_kg: 0.37
/// com_height_m: 0.05        # optional (default half the height)
/// mu_table: {static: 0.30, kinetic: 0.25}
/// mu_finger: {static: 0.60, kinetic: 0.50}
/// ```
/// @throws std::invalid_argument with one line naming the source and the field.
CylinderParams ParseCylinderYaml(std::string_view text, std::string_view source = "<string>");

}  // namespace oms::models
