#pragma once

#include <memory>
#include <string>
#include <vector>
#include <string_view>

#include <Eigen/Core>

#include "oms/geometry/pose2.h"
#include "oms/models/box_params.h"
#include "oms/sim/truth_backend.h"

// MuJoCo's C types, declared here so that users of this header need not see <mujoco/mujoco.h>.
struct mjModel_;
struct mjData_;

namespace oms::sim {

/// Which of the object's two Coulomb coefficients MuJoCo uses (it has one coefficient per contact pair, with no
/// separate static value).
enum class MujocoFriction {
  kKinetic,  ///< μ_k for both table and finger: right while sliding (most of a push), break-away too easy
  kStatic,   ///< μ_s: right for the break-away force, the sliding friction too high
};

/// Options of the MuJoCo truth. Every field has a default chosen for 1 kHz worlds and the catalog objects; see
/// docs/mujoco_truth.md for why each value was picked.
struct MujocoOptions {
  /// MuJoCo integration step [s]; used when `substeps` is 0.
  double timestep_s = 5e-4;
  /// mj_step calls per Step(dt); 0 picks n = ⌈dt / timestep_s⌉ so that each is dt/n ≤ timestep_s.
  int substeps = 0;
  /// Support spheres per axis under the base (an n×n grid at the centres of n×n equal cells), ≥ 2.
  int support_points_per_axis = 7;
  /// Radius of each support sphere [m]; the spheres touch the base plane from inside the box.
  double support_sphere_radius_m = 0.002;
  /// Box–table contact: MuJoCo solref (time constant [s], damping ratio) and solimp (d_min, d_max, width [m]).
  Eigen::Vector2d table_solref = {0.004, 1.0};
  Eigen::Vector3d table_solimp = {0.95, 0.99, 0.001};
  /// Finger–box contact: solref and solimp, as above.
  Eigen::Vector2d finger_solref = {0.004, 1.0};
  Eigen::Vector3d finger_solimp = {0.95, 0.99, 0.001};
  /// Friction coefficient used for both pairs.
  MujocoFriction friction = MujocoFriction::kKinetic;
  /// MuJoCo's ratio of frictional to normal constraint impedance (> 0); larger values make friction stiffer. 100
  /// keeps the finger sticking on the face (at 1 it creeps at 0.5–3 mm/s where the exact truth sticks).
  double impratio = 100.0;
  /// Constraint solver (Newton) iterations per mj_step and the noslip post-pass iterations (0: off).
  int solver_iterations = 50;
  int noslip_iterations = 0;
  /// Time the object is left to settle on its support when the truth is built [s] (finds the rest height).
  double settle_time_s = 0.2;
  /// Relative finger–face tangential speed below which the finger counts as sticking [m/s].
  double stick_speed_threshold_mps = 1e-3;
  /// Speed of any point of the object above which it counts as moving [m/s].
  double moving_speed_threshold_mps = 5e-4;

  /// @throws std::invalid_argument naming the first bad field and its value.
  void Validate() const;
};

/// Checks that an MJCF text compiles in MuJoCo (loaded from memory through a virtual file system; no file is
/// written). @throws std::runtime_error carrying MuJoCo's message if it does not.
void CheckMjcfCompiles(const std::string& mjcf);

/// The `mujoco` truth: rigid-body dynamics of the box in MuJoCo 2.2.2 (inertia, tipping, lift-off, soft contacts with
/// elliptic friction cones), pushed by a kinematic fingertip.
///
/// The model (written as MJCF in memory, see mjcf()): a table plane z = 0; the box as a free body B whose origin is
/// the geometric centre, with its mass and the inertia of a uniform box about the centre of mass p_BCm = (0, 0, 0)
/// + com_offset; its contact with the table is a grid of small spheres on the base (so the pressure spreads like a
/// real base instead of MuJoCo's corner points), and a box geom of the full size that only the finger touches; the
/// fingertip is a body on three slide joints (x, y, z in W) with a sphere of the finger radius that only touches the
/// box; Step() sets its position and velocity to the command at every sub-step, so that the contact sees the finger's
/// velocity (a mocap body would have none, see docs/mujoco_truth.md). Gravity 9.81 m/s² along
/// −z. Frames: W the table (z up), O the object frame of the models (origin at the centre of mass projected on the
/// table, yaw of the box about z), F the fingertip centre, C the contact point.
///
/// Deterministic (single-threaded MuJoCo, no randomness). Step() allocates nothing. Not copyable.
class MujocoTruth final : public TruthBackend {
 public:
  /// Builds and compiles the model, lets the box settle at the origin, and puts it at rest at X_WO = identity.
  /// @throws std::invalid_argument for bad params (BoxParams::Validate), a finger radius that is not finite and > 0,
  ///         or bad options (MujocoOptions::Validate).
  /// @throws std::runtime_error with MuJoCo's message if the model fails to compile or the simulation goes unstable.
  MujocoTruth(const models::BoxParams& params, double finger_radius_m, const MujocoOptions& options = {});
  ~MujocoTruth() override;
  MujocoTruth(const MujocoTruth&) = delete;
  MujocoTruth& operator=(const MujocoTruth&) = delete;

  std::string_view name() const override { return "mujoco"; }
  /// Puts the object at rest at X_WO, parks the finger away from it and clears the external force and the time.
  void Reset(const geometry::Pose2& X_WO) override;
  /// Moves the finger along p_WF + v_WF·s: at the start of each of the n sub-steps k = 0…n−1 its joints are set to
  /// p_WF + v_WF·k·dt/n with velocity v_WF, then MuJoCo integrates (the finger ends the step at p_WF + v_WF·dt).
  /// The reported forces are those of the last sub-step.
  /// @throws std::invalid_argument if dt is not finite and > 0, the finger state is not finite, or its radius
  ///         differs from the one the model was built with.
  /// @throws std::runtime_error if MuJoCo reports an instability or a full contact buffer.
  void Step(const FingerState& finger, double dt) override;
  const TruthState& state() const override { return state_; }
  /// Places the object at rest at X_WO (flat on the table), keeping the finger where it is.
  void Displace(const geometry::Pose2& X_WO) override;
  /// Sets a horizontal force f_W [N] applied at the centre of mass (MuJoCo's xfrc_applied) until set again.
  /// @throws std::invalid_argument if f_W is not finite.
  void SetExternalForce(const Eigen::Vector2d& f_W) override;
  /// Scales the sliding friction of the support spheres (the table's own is 0: MuJoCo's max rule takes theirs).
  void ScaleTableFriction(double factor) override;

  /// The MJCF text the model was compiled from.
  const std::string& mjcf() const { return mjcf_; }
  /// Simulated time since the last Reset [s].
  double time_s() const;
  /// Centre of mass in W [m].
  Eigen::Vector3d p_WCm() const;
  /// Sum of the normal forces of the table on the support spheres at the last sub-step [N].
  double support_normal_force_N() const { return support_normal_N_; }
  /// Number of table contacts at the last sub-step.
  int support_contact_count() const { return support_contacts_; }

 private:
  struct ModelDeleter {
    void operator()(mjModel_* m) const;
  };
  struct DataDeleter {
    void operator()(mjData_* d) const;
  };

  void PlaceAtRest(const geometry::Pose2& X_WO);
  void SetFinger(const Eigen::Vector3d& p_WF, const Eigen::Vector3d& v_WF);
  void CheckWarnings();
  void UpdateState(const Eigen::Vector3d& v_WF);

  models::BoxParams params_;
  double finger_radius_m_;
  MujocoOptions options_;
  std::string mjcf_;
  std::unique_ptr<mjModel_, ModelDeleter> model_;
  std::unique_ptr<mjData_, DataDeleter> data_;
  int box_body_ = -1;
  std::vector<int> support_geoms_;     ///< the support spheres
  std::vector<double> support_mu_;     ///< their sliding friction as compiled
  int finger_body_ = -1;
  int finger_qpos_ = 0;  ///< qpos address of the finger's x slide joint (y, z follow)
  int finger_qvel_ = 0;  ///< dof address of the finger's x slide joint
  int box_geom_ = -1;
  int finger_geom_ = -1;
  int table_geom_ = -1;
  int box_qpos_ = 0;
  int box_qvel_ = 0;
  double z_rest_ = 0.0;          ///< height of B's origin at rest [m]
  Eigen::Vector3d p_WF_park_;    ///< where the finger waits after Reset [m]
  Eigen::Vector2d f_ext_W_ = Eigen::Vector2d::Zero();
  double support_normal_N_ = 0.0;
  int support_contacts_ = 0;
  int warnings_seen_[8] = {};
  TruthState state_;
};

}  // namespace oms::sim
