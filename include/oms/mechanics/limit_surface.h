#pragma once

#include "oms/geometry/twist2.h"
#include "oms/geometry/wrench2.h"

namespace oms::mechanics {

/// A limit surface (Goyal, Ruina & Papadopoulos; seed sec. 4.1.2): the set of loads under which a part slides
/// quasi-statically on its support. For a sliding twist V_O (expressed in and about the object frame O, origin at
/// the centre of pressure) it gives the load F_O that must be applied to the part to keep it sliding with that
/// twist — equal and opposite to the friction load of eq. 4.2. The twist is normal to the surface at that load.
/// The load depends only on the twist's direction, not on its magnitude. Units: N, N·m; m/s, rad/s.
class LimitSurface {
 public:
  virtual ~LimitSurface() = default;

  /// Applied load on the surface for a sliding twist. @throws std::invalid_argument for a zero or non-finite twist.
  virtual geometry::Wrench2 CalcWrench(const geometry::Twist2& V_O) const = 0;
  /// Largest friction force, reached in pure translation [N].
  virtual double f_max() const = 0;
  /// Largest friction torque about O, reached in pure rotation about O [N·m].
  virtual double m_max() const = 0;
};

}  // namespace oms::mechanics
