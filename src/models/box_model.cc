#include "oms/models/box_model.h"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "oms/mechanics/pressure_distribution.h"

#include "internal/format.h"

namespace oms::models {
namespace {

const BoxParams& Validated(const BoxParams& p) {
  p.Validate();
  return p;
}

// base rectangle in O: the geometric centre sits at −offset from the centre of pressure
geometry::Polygon MakeSupport(const BoxParams& p) {
  return geometry::Polygon::Rectangle(p.dimensions_m.x(), p.dimensions_m.y(), -p.com_offset_m.head<2>());
}

// grid used to integrate m_max when the pressure is not uniform (centre of mass off the base centre)
constexpr int kPressureCells = 256;

mechanics::EllipsoidalLimitSurface MakeLimitSurface(const BoxParams& p, const geometry::Polygon& support_O) {
  const double mu = p.mu_table.mu_kinetic;  // the model slides: kinetic coefficient
  if (p.com_offset_m.head<2>().isZero()) {
    return mechanics::EllipsoidalLimitSurface::ForRectangle(p.dimensions_m.x(), p.dimensions_m.y(), mu, p.weight_N());
  }
  // linear pressure with its resultant at the centre of mass projection (O's origin)
  const auto pressure =
      mechanics::PressureDistribution::Linear(support_O, Eigen::Vector2d::Zero(), p.weight_N(), kPressureCells);
  return mechanics::EllipsoidalLimitSurface::ForPressure(pressure, mu);
}

using internal::Str;

}  // namespace

Face ParseFace(std::string_view name) {
  if (name == "+x") return Face::kPosX;
  if (name == "-x") return Face::kNegX;
  if (name == "+y") return Face::kPosY;
  if (name == "-y") return Face::kNegY;
  throw std::invalid_argument("unknown face '" + std::string(name) + "' (expected +x, -x, +y or -y)");
}

std::string_view FaceName(Face face) {
  switch (face) {
    case Face::kPosX: return "+x";
    case Face::kNegX: return "-x";
    case Face::kPosY: return "+y";
    case Face::kNegY: return "-y";
  }
  return "?";
}

BoxModel::BoxModel(BoxParams params)
    : params_(Validated(params)),
      support_O_(MakeSupport(params_)),
      limit_surface_(MakeLimitSurface(params_, support_O_)),
      sliding_(limit_surface_),
      topple_slide_(support_O_, p_OCm(), params_.mass_kg, params_.mu_table.mu_static) {}

// J = (1/f_n) Σ p_i ρ_i ρ_iᵀ about O: diag(l_x², l_y²)/12 for the uniform pressure of a centred rectangle, summed on
// the linear pressure's grid (the one m_max is integrated on) otherwise
Eigen::Matrix2d BoxModel::CalcPressureSecondMoment() const {
  const Eigen::Vector3d& d = params_.dimensions_m;
  if (params_.com_offset_m.head<2>().isZero()) {
    return Eigen::Vector2d(d.x() * d.x() / 12.0, d.y() * d.y() / 12.0).asDiagonal();
  }
  const auto pressure =
      mechanics::PressureDistribution::Linear(support_O_, Eigen::Vector2d::Zero(), params_.weight_N(), kPressureCells);
  Eigen::Matrix2d j = Eigen::Matrix2d::Zero();
  for (std::size_t i = 0; i < pressure.forces().size(); ++i) {
    const Eigen::Vector2d rho = pressure.point(static_cast<int>(i));
    j += pressure.forces()[i] * rho * rho.transpose();
  }
  return j / pressure.total_force();
}

FacePoint BoxModel::PointOnFace(Face face, double offset_m, double height_m) const {
  const Eigen::Vector3d& d = params_.dimensions_m;
  if (!std::isfinite(height_m) || height_m < 0.0 || height_m > d.z()) {
    throw std::invalid_argument("height must be within the face, 0.." + Str(d.z()) + " m, got " + Str(height_m));
  }
  const bool x_face = face == Face::kPosX || face == Face::kNegX;
  const double half_width = 0.5 * (x_face ? d.y() : d.x());
  if (!std::isfinite(offset_m) || std::abs(offset_m) > half_width) {
    throw std::invalid_argument("offset must be within the face, |offset| <= " + Str(half_width) + " m, got " +
                                Str(offset_m));
  }
  const Eigen::Vector2d c = p_OG();
  FacePoint fp;
  switch (face) {
    case Face::kPosX: fp.n_in_O = {-1, 0}; fp.p_OP = {c.x() + 0.5 * d.x(), c.y() + offset_m, height_m}; break;
    case Face::kNegX: fp.n_in_O = {1, 0}; fp.p_OP = {c.x() - 0.5 * d.x(), c.y() + offset_m, height_m}; break;
    case Face::kPosY: fp.n_in_O = {0, -1}; fp.p_OP = {c.x() + offset_m, c.y() + 0.5 * d.y(), height_m}; break;
    case Face::kNegY: fp.n_in_O = {0, 1}; fp.p_OP = {c.x() + offset_m, c.y() - 0.5 * d.y(), height_m}; break;
  }
  return fp;
}

}  // namespace oms::models
