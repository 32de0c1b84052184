#pragma once

// Helpers shared by the test files.

#include <stdexcept>

#include <Eigen/Core>
#include <string>

namespace oms::testing {

/// The message of the std::invalid_argument that f() throws, or "<no exception>".
template <typename F>
std::string ThrownMessage(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "<no exception>";
}

/// A contact on a face of an lx × ly rectangle centred at O: the point and the inward normal, in O.
struct FaceContact {
  Eigen::Vector2d p_OC;
  Eigen::Vector2d n_C_O;
};

/// Face 0..3 = +x, +y, −x, −y; u ∈ [−1, 1] runs along the face, corners included.
inline FaceContact ContactOnFace(double lx, double ly, int face, double u) {
  switch (face) {
    case 0: return {{lx / 2, u * ly / 2}, {-1, 0}};
    case 1: return {{u * lx / 2, ly / 2}, {0, -1}};
    case 2: return {{-lx / 2, u * ly / 2}, {1, 0}};
    default: return {{u * lx / 2, -ly / 2}, {0, 1}};
  }
}

}  // namespace oms::testing
