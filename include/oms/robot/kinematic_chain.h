#pragma once

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace oms::robot {

/// 6 × n geometric Jacobian: rows (v; ω) of the tip point, columns joint rates.
using Jacobian = Eigen::Matrix<double, 6, Eigen::Dynamic>;

/// Where and how to cut a serial chain out of a URDF tree.
struct ChainSpec {
  std::string root_link;  ///< frame R of the chain's root
  std::string tip_link;   ///< frame T of the chain's tip (the tool point)
  /// Joints of the root→tip path held at a fixed angle [rad] (or position [m]): they become rigid segments, as
  /// the thesis "locked" the joints a kinematic chain did not need (sec. A.2.3.1). E.g. the finger joints in the
  /// arm chain, so the fingertip is the arm's tool frame (fig. A.12).
  std::vector<std::pair<std::string, double>> locked_joints;
};

/// A serial kinematic chain from a URDF file, evaluated with Orocos KDL (ChainFkSolverPos_recursive,
/// ChainJntToJacSolver). Mounted at X_WR in the world W. Positions in m, angles in rad.
///
/// The evaluation methods reuse preallocated KDL workspaces and allocate nothing; therefore a chain is not
/// safe to use from two threads at once (copy it: copies are independent).
class KinematicChain {
 public:
  /// Loads `spec` from the URDF file at `urdf_path` (urdfdom + kdl_parser).
  /// @throws std::runtime_error if the file is missing or malformed; std::invalid_argument if a link or a locked
  ///         joint is not on the chain.
  static KinematicChain FromUrdfFile(const std::string& urdf_path, const ChainSpec& spec);
  /// The same from URDF text.
  static KinematicChain FromUrdfString(const std::string& urdf_xml, const ChainSpec& spec);

  KinematicChain(const KinematicChain& other);
  KinematicChain& operator=(const KinematicChain& other);
  KinematicChain(KinematicChain&&) noexcept;
  KinematicChain& operator=(KinematicChain&&) noexcept;
  ~KinematicChain();

  int num_joints() const;
  const std::vector<std::string>& joint_names() const;  ///< the moving joints, root to tip
  const Eigen::VectorXd& q_min() const;                 ///< lower joint limits [rad] (−inf for continuous)
  const Eigen::VectorXd& q_max() const;                 ///< upper joint limits [rad]
  const Eigen::VectorXd& qdot_max() const;              ///< velocity limits [rad/s] (+inf if none)

  /// Pose of the root R in W (identity unless set).
  const Eigen::Isometry3d& X_WR() const;
  void set_X_WR(const Eigen::Isometry3d& X_WR);

  /// Tip pose X_WT for joint angles q (size num_joints()). @throws std::invalid_argument on a size mismatch.
  Eigen::Isometry3d CalcPose(const Eigen::VectorXd& q) const;
  /// Tip pose and the Jacobian J_W (6 × n, expressed in W, reference point at T): V_WT_W = J_W q̇.
  /// J_W must already have n columns (it is not resized, so the call does not allocate).
  void CalcPoseAndJacobian(const Eigen::VectorXd& q, Eigen::Isometry3d& X_WT, Jacobian& J_W) const;
  /// The origins of the root R and of every segment's end frame, root to tip, in W [m] (num_segments() + 1 points:
  /// what a drawing of the arm connects). `p_W` is resized (allocates; for logs and displays, not control loops).
  /// @throws std::invalid_argument on a size mismatch of q.
  void CalcSegmentOrigins(const Eigen::VectorXd& q, std::vector<Eigen::Vector3d>& p_W) const;

 struct Impl;  ///< the KDL chain, its solvers and workspaces (opaque: KDL stays out of the public headers)
  explicit KinematicChain(std::unique_ptr<Impl> impl);

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace oms::robot
