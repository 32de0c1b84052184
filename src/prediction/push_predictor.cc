#include "oms/prediction/push_predictor.h"

#include <cmath>

namespace oms::prediction {

bool PredictPushTwist(const geometry::Polygon& outline_O, const mechanics::PlanarSlidingModel& sliding,
                      double mu_finger, PredictionInput input, const PushingTest& test, const geometry::Pose2& X_WO,
                      double face_offset_m, const FingerInput& in, Eigen::Vector3d& V_WO_O) {
  if (!in.touching) return false;
  const Eigen::Vector2d p_OF = X_WO.TransformToChild(in.p_WF);
  const geometry::BoundaryPoint bp = outline_O.ContactPoint(p_OF, in.face_edge);
  const double signed_distance = bp.inside ? -bp.distance : bp.distance;
  if (std::abs(signed_distance - in.radius_m - face_offset_m) > test.touch_window_m) return false;
  const Eigen::Vector2d n_in = -bp.normal;
  const Eigen::Vector2d v_F_O = X_WO.RotateToChild(in.v_WF);
  if (v_F_O.dot(n_in) <= 0.0) return false;
  // the real face lies face_offset outside the believed one
  const Eigen::Vector2d p_OC = bp.point + face_offset_m * bp.normal;
  mechanics::PushResult push;
  if (input == PredictionInput::kFingerForce) {
    const Eigen::Vector2d F_C_O = X_WO.RotateToChild(in.f_W);
    if (sliding.CalcContactLimitFunction(p_OC, F_C_O) < test.force_share * test.force_share) return false;
    push = sliding.CalcPushFromForce(p_OC, n_in, F_C_O, v_F_O);
    // a force pointing out of the face's reach (noise at a light touch): the kinematic push instead
    if (push.mode == mechanics::ContactMode::kSeparating) push = sliding.CalcPush(p_OC, n_in, v_F_O, mu_finger);
  } else {
    push = sliding.CalcPush(p_OC, n_in, v_F_O, mu_finger);
  }
  if (push.mode == mechanics::ContactMode::kSeparating) return false;
  V_WO_O = push.V_WO_O.vector();
  return true;
}

CameraPredictor::CameraPredictor(const models::BoxModel& believed, PredictionInput input, const PushingTest& test,
                                 double gate_position_m, double gate_yaw_rad)
    : model_(believed), input_(input), test_(test), gate_position_m_(gate_position_m), gate_yaw_rad_(gate_yaw_rad) {}

void CameraPredictor::Propagate(const FingerInput& in) {
  const double dt = in.t_s - t_;
  if (!(dt > 0.0)) return;
  t_ = in.t_s;
  if (!initialized_) return;
  Eigen::Vector3d V;
  if (PredictPushTwist(model_.support_O(), model_.sliding(), model_.params().mu_finger.mu_kinetic, input_, test_, X_,
                       0.0, in, V)) {
    X_ = X_.Integrate(geometry::Twist2(V), dt);
  }
}

void CameraPredictor::OnCamera(const sim::CameraReading& frame) {
  if (!frame.X_WO.vector().allFinite()) return;
  if (initialized_ && ((frame.X_WO.translation() - X_.translation()).norm() > gate_position_m_ ||
                       std::abs(geometry::WrapAngle(frame.X_WO.theta() - X_.theta())) > gate_yaw_rad_)) {
    // three in a row: the prediction, not the camera, is off; believe the camera again
    if (++gated_in_a_row_ < 3) return;
  }
  gated_in_a_row_ = 0;
  X_ = frame.X_WO;
  initialized_ = true;
}

}  // namespace oms::prediction
