#pragma once

#include <string_view>

#include <Eigen/Core>

#include "oms/geometry/polygon.h"
#include "oms/mechanics/ellipsoidal_limit_surface.h"
#include "oms/mechanics/planar_sliding.h"
#include "oms/mechanics/topple_slide_model.h"
#include "oms/models/box_params.h"

namespace oms::models {

/// A lateral face of the box, named by its outward normal in O.
enum class Face { kPosX, kNegX, kPosY, kNegY };

/// Parses "+x", "-x", "+y", "-y". @throws std::invalid_argument naming the bad value.
Face ParseFace(std::string_view name);
std::string_view FaceName(Face face);

/// A point on a lateral face, in the object frame O.
struct FacePoint {
  Eigen::Vector3d p_OP = Eigen::Vector3d::Zero();        ///< the point [m] (z = height above the table)
  Eigen::Vector2d n_in_O = Eigen::Vector2d::Zero();      ///< inward unit normal (the pushing direction)
};

/// The box Object Model (seed chapter 4): one immutable object built from BoxParams that holds the two sub-models
/// the controller and predictor share — planar sliding (ellipsoidal limit surface with the kinetic object–table
/// coefficient, as during sliding) and toppling/sliding (static coefficient, before motion).
///
/// Frame O: origin at the centre of pressure (centre of mass projected on the table), axes of the box (see
/// docs/notation.md). A centre-of-mass offset moves O off the geometric centre and makes the pressure under the
/// base linear instead of uniform; m_max is then integrated numerically over that pressure.
class BoxModel {
 public:
  /// @throws std::invalid_argument if the params are invalid (BoxParams::Validate).
  explicit BoxModel(BoxParams params);

  const BoxParams& params() const { return params_; }
  /// The base rectangle in O [m] (the support region, also the outline seen from above).
  const geometry::Polygon& support_O() const { return support_O_; }
  /// Centre of mass in O [m]: (0, 0, height above the table).
  Eigen::Vector3d p_OCm() const { return {0.0, 0.0, params_.p_GCm().z()}; }
  /// Geometric centre of the base in O [m].
  Eigen::Vector2d p_OG() const { return -params_.com_offset_m.head<2>(); }

  const mechanics::EllipsoidalLimitSurface& limit_surface() const { return limit_surface_; }
  const mechanics::PlanarSlidingModel& sliding() const { return sliding_; }
  const mechanics::ToppleSlideModel& topple_slide() const { return topple_slide_; }
  /// The pressure's second moment about O, J = (1/f_n) ∫ p ρ ρᵀ dA [m²] (ρ from O). Along a unit direction h,
  /// hᵀ J h is the square of the characteristic length the exact (integrated Coulomb) limit surface has near a pure
  /// translation along h; the ellipsoid uses one c for all (docs/limit_surface.md, "Near a pure translation").
  /// Closed form for a centred box; with a centre-of-mass offset, summed on the linear pressure's grid at each call.
  Eigen::Matrix2d CalcPressureSecondMoment() const;

  /// The point of `face` at `offset_m` from the face centre (along +y on the ±x faces, along +x on the ±y faces) and
  /// `height_m` above the table. @throws std::invalid_argument if the point is off the face.
  FacePoint PointOnFace(Face face, double offset_m, double height_m) const;

 private:
  BoxParams params_;
  geometry::Polygon support_O_;
  mechanics::EllipsoidalLimitSurface limit_surface_;
  mechanics::PlanarSlidingModel sliding_;
  mechanics::ToppleSlideModel topple_slide_;
};

}  // namespace oms::models
