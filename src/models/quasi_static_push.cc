#include "oms/models/quasi_static_push.h"

#include <cmath>
#include <stdexcept>

namespace oms::models {

PushRollout RollOutStraightPush(const BoxModel& model, const geometry::Pose2& X_WO0, Face face, double offset_m,
                                const Eigen::Vector2d& v_WF_W, const PushRolloutOptions& options) {
  if (!(options.dt_s > 0.0) || !std::isfinite(options.dt_s)) throw std::invalid_argument("dt must be > 0");
  if (!(options.duration_s >= 0.0) || !std::isfinite(options.duration_s)) {
    throw std::invalid_argument("duration must be >= 0");
  }
  if (!v_WF_W.allFinite()) throw std::invalid_argument("finger velocity must be finite");

  // the face as a line in O: a point on it, its inward normal, its tangent and half-width
  const FacePoint start = model.PointOnFace(face, offset_m, 0.5 * model.params().dimensions_m.z());
  const Eigen::Vector2d n_O = start.n_in_O;
  const Eigen::Vector2d t_O(-n_O.y(), n_O.x());
  const Eigen::Vector2d face_centre_O = model.PointOnFace(face, 0.0, 0.0).p_OP.head<2>();
  const bool x_face = face == Face::kPosX || face == Face::kNegX;
  const double half_width = 0.5 * (x_face ? model.params().dimensions_m.y() : model.params().dimensions_m.x());
  const double mu_finger = model.params().mu_finger.mu_kinetic;

  PushRollout r;
  geometry::Pose2 X_WO = X_WO0;
  Eigen::Vector2d p_WF = X_WO0 * Eigen::Vector2d(start.p_OP.head<2>());
  const int steps = static_cast<int>(std::ceil(options.duration_s / options.dt_s - 1e-9));
  for (int k = 0; k < steps; ++k) {
    // where the finger touches the face: its position in O projected on the face line
    const Eigen::Vector2d p_OF = X_WO.TransformToChild(p_WF);
    const double s = t_O.dot(p_OF - face_centre_O);
    if (std::abs(s) > half_width) {
      r.contact_lost = true;
      break;
    }
    const Eigen::Vector2d p_OC = face_centre_O + s * t_O;
    const Eigen::Vector2d v_F_O = X_WO.RotateToChild(v_WF_W);
    const mechanics::PushResult push = model.sliding().CalcPush(p_OC, n_O, v_F_O, mu_finger);
    if (push.mode == mechanics::ContactMode::kSeparating) {
      r.contact_lost = true;
      break;
    }
    // advance the object along its body twist and the finger along its command
    X_WO = X_WO.Integrate(push.V_WO_O, options.dt_s);
    p_WF += v_WF_W * options.dt_s;
    r.slip_distance_m += push.v_slip_O.norm() * options.dt_s;
    r.finger_travel_m += v_WF_W.norm() * options.dt_s;
    ++r.steps;
  }
  r.duration_s = r.steps * options.dt_s;
  r.X_WO_final = X_WO;
  return r;
}

}  // namespace oms::models
