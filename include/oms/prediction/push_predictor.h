#pragma once

#include <cmath>

#include <Eigen/Core>

#include "oms/geometry/pose2.h"
#include "oms/mechanics/planar_sliding.h"
#include "oms/models/box_model.h"
#include "oms/sim/sensors.h"

namespace oms::prediction {

/// How the model turns the finger's measurements into the object's motion while it pushes.
enum class PredictionInput {
  /// Kinematic push (eq. 4.22–4.25): the finger velocity, the believed finger–object friction decides stick or slip.
  kFingerVelocity,
  /// The thesis' predictor (eq. 4.28): the direction of the measured force gives the contact velocity n_C = B F_C,
  /// scaled so that its normal part equals the finger's; the friction coefficient is not used.
  kFingerForce,
};

/// The finger's measurements at one robot step, in W (what the robot reports).
struct FingerInput {
  double t_s = 0.0;                                ///< time of the reading [s]
  Eigen::Vector2d p_WF = Eigen::Vector2d::Zero();  ///< fingertip centre [m]
  Eigen::Vector2d v_WF = Eigen::Vector2d::Zero();  ///< its velocity [m/s]
  Eigen::Vector2d f_W = Eigen::Vector2d::Zero();   ///< force of the finger on the object, tare removed [N]
  double radius_m = 0.01;                          ///< fingertip radius [m]
  bool touching = false;                           ///< the force sensor says the finger touches the object
  /// the face (outline edge) the finger pushes, when the caller knows it: the contact is on that face
  /// (Polygon::NearestPointOnEdge) even where another edge of the believed outline lies nearer; −1: the nearest edge
  int face_edge = -1;
};

/// The predictor's input from a robot's finger reading (3D, W; the table-plane part is used), the force of the
/// finger on the object with the sensor's tare removed [N, W], the fingertip radius and the touch verdict.
inline FingerInput MakeFingerInput(const sim::FingerReading& reading, const Eigen::Vector3d& f_tared_W, double radius_m,
                                   bool touching) {
  FingerInput in;
  in.t_s = reading.stamp_s;
  in.p_WF = reading.p_WF.head<2>();
  in.v_WF = reading.v_WF.head<2>();
  in.f_W = f_tared_W.head<2>();
  in.radius_m = radius_m;
  in.touching = touching;
  return in;
}

/// When the predictor counts the finger as pushing (sec. 4.5.2: a force threshold from eq. 4.14 and the distance
/// to the faces).
struct PushingTest {
  /// the finger centre must lie within this of radius + face_offset off the nearest face [m]
  double touch_window_m = 0.01;
  /// PredictionInput::kFingerForce: the force must reach this share of the force that slides the object there
  /// (G(F_C)/m_max² ≥ share², eq. 4.14); below it the finger rests on the object without moving it
  double force_share = 0.5;
};

/// The object twist V_WO_O (expressed in O) the planar sliding model `sliding` predicts for an object at `X_WO` with
/// outline `outline_O`, pushed by the finger `in` with finger–object friction `mu_finger`, the touched face lying
/// `face_offset_m` outside the believed outline. Returns false (and leaves V untouched) when the finger does not
/// push: no touch, too far from the faces, moving out of the face, or (force input) too weak a force.
/// Allocation-free.
bool PredictPushTwist(const geometry::Polygon& outline_O, const mechanics::PlanarSlidingModel& sliding,
                      double mu_finger, PredictionInput input, const PushingTest& test, const geometry::Pose2& X_WO,
                      double face_offset_m, const FingerInput& in, Eigen::Vector3d& V_WO_O);

/// The baseline of seed sec. 4.5.2: "believe the camera, predict in between". Each arriving frame replaces the
/// estimate (at its arrival: the frame's latency is not compensated, its calibration error not known); between
/// frames the model integrates the finger's measurements. What the fused estimate (PoseFilter) is measured against.
class CameraPredictor {
 public:
  /// `gate_position_m`, `gate_yaw_rad`: frames farther than these from the prediction are ignored unless three come
  /// in a row (infinite: every frame is believed, as in the seed).
  CameraPredictor(const models::BoxModel& believed, PredictionInput input = PredictionInput::kFingerVelocity,
                  const PushingTest& test = {}, double gate_position_m = INFINITY, double gate_yaw_rad = INFINITY);
  bool initialized() const { return initialized_; }
  const geometry::Pose2& estimate() const { return X_; }
  void Propagate(const FingerInput& in);
  void OnCamera(const sim::CameraReading& frame);

 private:
  models::BoxModel model_;
  PredictionInput input_;
  PushingTest test_;
  double gate_position_m_, gate_yaw_rad_;
  int gated_in_a_row_ = 0;
  bool initialized_ = false;
  double t_ = 0.0;
  geometry::Pose2 X_;
};

}  // namespace oms::prediction
