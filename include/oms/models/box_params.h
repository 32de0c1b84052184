#pragma once

#include <string>
#include <string_view>

#include <Eigen/Core>

#include "oms/mechanics/coulomb_friction.h"

namespace oms::models {

/// Standard gravity used by every model [m/s²].
inline constexpr double kGravity = 9.81;

/// The parameters of the box Object Model (seed sec. 4.4, table 4.2): what exploration measures and the knowledge
/// base stores. Plain aggregate in SI units.
///
/// Frames: the box's geometric frame G has its origin at the centre of the base (on the table), x along
/// dimensions_m[0] (depth), y along dimensions_m[1] (width), z up. The object frame O used by the models has the same
/// axes and its origin at the centre of pressure: the centre of mass projected on the table (seed assumption 5).
struct BoxParams {
  std::string name;
  Eigen::Vector3d dimensions_m = Eigen::Vector3d::Zero();  ///< (lx, ly, lz) [m]
  double mass_kg = 0.0;
  /// Centre of mass relative to the geometric centre of the box (lx/2, ly/2, lz/2 above the base centre) [m].
  Eigen::Vector3d com_offset_m = Eigen::Vector3d::Zero();
  mechanics::FrictionCoefficients mu_table;   ///< object–table
  mechanics::FrictionCoefficients mu_finger;  ///< finger–object

  /// @throws std::invalid_argument naming the first bad field and its value (non-finite, dimensions <= 0,
  /// mass <= 0, friction outside 0 <= μ_k <= μ_s, centre of mass outside the box).
  void Validate() const;

  double weight_N() const { return mass_kg * kGravity; }
  /// Centre of mass in the geometric frame G [m].
  Eigen::Vector3d p_GCm() const { return Eigen::Vector3d(0, 0, 0.5 * dimensions_m.z()) + com_offset_m; }
};

}  // namespace oms::models
