#include "oms/robot/kinematic_chain.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include <kdl/chain.hpp>
#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainjnttojacsolver.hpp>
#include <kdl/jacobian.hpp>
#include <kdl/jntarray.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>
#include <urdf_parser/urdf_parser.h>

namespace oms::robot {

struct KinematicChain::Impl {
  KDL::Chain chain;
  std::vector<std::string> joint_names;
  Eigen::VectorXd q_min, q_max, qdot_max;
  Eigen::Isometry3d X_WR = Eigen::Isometry3d::Identity();
  // solvers and workspaces, preallocated once: the evaluation methods allocate nothing
  std::unique_ptr<KDL::ChainFkSolverPos_recursive> fk;
  std::unique_ptr<KDL::ChainJntToJacSolver> jac;
  KDL::JntArray q_kdl;
  KDL::Jacobian J_kdl;

  void MakeSolvers() {
    fk = std::make_unique<KDL::ChainFkSolverPos_recursive>(chain);
    jac = std::make_unique<KDL::ChainJntToJacSolver>(chain);
    q_kdl = KDL::JntArray(chain.getNrOfJoints());
    J_kdl = KDL::Jacobian(chain.getNrOfJoints());
  }

  void CheckSize(const Eigen::VectorXd& q) const {
    if (q.size() != static_cast<Eigen::Index>(joint_names.size())) {
      throw std::invalid_argument("KinematicChain: q has " + std::to_string(q.size()) + " entries, the chain has " +
                                  std::to_string(joint_names.size()) + " joints");
    }
  }

  Eigen::Isometry3d ToIsometry(const KDL::Frame& F) const {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) X.linear()(r, c) = F.M(r, c);
      X.translation()(r) = F.p(r);
    }
    return X;
  }
};

namespace {

// the chain root → tip of a parsed URDF, with the locked joints turned into rigid segments
std::unique_ptr<KinematicChain::Impl> BuildImpl(const urdf::ModelInterfaceSharedPtr& model, const ChainSpec& spec,
                                                const std::string& source) {
  if (!model) throw std::runtime_error("KinematicChain: malformed URDF in " + source);
  KDL::Tree tree;
  if (!kdl_parser::treeFromUrdfModel(*model, tree)) {
    throw std::runtime_error("KinematicChain: cannot build a KDL tree from the URDF in " + source);
  }
  KDL::Chain full;
  if (!tree.getChain(spec.root_link, spec.tip_link, full)) {
    throw std::invalid_argument("KinematicChain: no chain from link '" + spec.root_link + "' to link '" +
                                spec.tip_link + "' in " + source);
  }

  // rebuild the chain segment by segment, locking the requested joints
  auto impl = std::make_unique<KinematicChain::Impl>();
  std::vector<bool> lock_used(spec.locked_joints.size(), false);
  for (unsigned int i = 0; i < full.getNrOfSegments(); ++i) {
    const KDL::Segment& seg = full.getSegment(i);
    const std::string& jname = seg.getJoint().getName();
    bool locked = false;
    for (size_t k = 0; k < spec.locked_joints.size(); ++k) {
      if (spec.locked_joints[k].first == jname && seg.getJoint().getType() != KDL::Joint::Fixed) {
        impl->chain.addSegment(KDL::Segment(seg.getName(), KDL::Joint(jname, KDL::Joint::Fixed),
                                            seg.pose(spec.locked_joints[k].second), seg.getInertia()));
        lock_used[k] = true;
        locked = true;
      }
    }
    if (locked) continue;
    impl->chain.addSegment(seg);
    if (seg.getJoint().getType() == KDL::Joint::Fixed) continue;
    impl->joint_names.push_back(jname);
  }
  for (size_t k = 0; k < spec.locked_joints.size(); ++k) {
    if (!lock_used[k]) {
      throw std::invalid_argument("KinematicChain: locked joint '" + spec.locked_joints[k].first +
                                  "' is not a moving joint between '" + spec.root_link + "' and '" + spec.tip_link +
                                  "'");
    }
  }

  // joint limits from the URDF (continuous joints: unbounded)
  const auto n = static_cast<Eigen::Index>(impl->joint_names.size());
  const double inf = std::numeric_limits<double>::infinity();
  impl->q_min.setConstant(n, -inf);
  impl->q_max.setConstant(n, inf);
  impl->qdot_max.setConstant(n, inf);
  for (Eigen::Index j = 0; j < n; ++j) {
    const auto joint = model->getJoint(impl->joint_names[static_cast<size_t>(j)]);
    if (joint && joint->limits) {
      if (joint->type != urdf::Joint::CONTINUOUS) {
        impl->q_min(j) = joint->limits->lower;
        impl->q_max(j) = joint->limits->upper;
      }
      if (joint->limits->velocity > 0.0) impl->qdot_max(j) = joint->limits->velocity;
    }
  }
  impl->MakeSolvers();
  return impl;
}

}  // namespace

KinematicChain KinematicChain::FromUrdfFile(const std::string& urdf_path, const ChainSpec& spec) {
  std::ifstream in(urdf_path);
  if (!in) throw std::runtime_error("KinematicChain: cannot open URDF file '" + urdf_path + "'");
  std::ostringstream text;
  text << in.rdbuf();
  return KinematicChain(BuildImpl(urdf::parseURDF(text.str()), spec, "'" + urdf_path + "'"));
}

KinematicChain KinematicChain::FromUrdfString(const std::string& urdf_xml, const ChainSpec& spec) {
  return KinematicChain(BuildImpl(urdf::parseURDF(urdf_xml), spec, "the given URDF text"));
}

KinematicChain::KinematicChain(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

KinematicChain::KinematicChain(const KinematicChain& other) : impl_(std::make_unique<Impl>()) { *this = other; }

KinematicChain& KinematicChain::operator=(const KinematicChain& other) {
  if (this == &other) return *this;
  if (!impl_) impl_ = std::make_unique<Impl>();
  impl_->chain = other.impl_->chain;
  impl_->joint_names = other.impl_->joint_names;
  impl_->q_min = other.impl_->q_min;
  impl_->q_max = other.impl_->q_max;
  impl_->qdot_max = other.impl_->qdot_max;
  impl_->X_WR = other.impl_->X_WR;
  impl_->MakeSolvers();
  return *this;
}

KinematicChain::KinematicChain(KinematicChain&&) noexcept = default;
KinematicChain& KinematicChain::operator=(KinematicChain&&) noexcept = default;
KinematicChain::~KinematicChain() = default;

int KinematicChain::num_joints() const { return static_cast<int>(impl_->joint_names.size()); }
const std::vector<std::string>& KinematicChain::joint_names() const { return impl_->joint_names; }
const Eigen::VectorXd& KinematicChain::q_min() const { return impl_->q_min; }
const Eigen::VectorXd& KinematicChain::q_max() const { return impl_->q_max; }
const Eigen::VectorXd& KinematicChain::qdot_max() const { return impl_->qdot_max; }
const Eigen::Isometry3d& KinematicChain::X_WR() const { return impl_->X_WR; }
void KinematicChain::set_X_WR(const Eigen::Isometry3d& X_WR) { impl_->X_WR = X_WR; }

Eigen::Isometry3d KinematicChain::CalcPose(const Eigen::VectorXd& q) const {
  impl_->CheckSize(q);
  impl_->q_kdl.data = q;
  KDL::Frame F_RT;
  impl_->fk->JntToCart(impl_->q_kdl, F_RT);
  return impl_->X_WR * impl_->ToIsometry(F_RT);
}

void KinematicChain::CalcPoseAndJacobian(const Eigen::VectorXd& q, Eigen::Isometry3d& X_WT, Jacobian& J_W) const {
  impl_->CheckSize(q);
  if (J_W.cols() != q.size()) {
    throw std::invalid_argument("KinematicChain: J_W has " + std::to_string(J_W.cols()) + " columns, expected " +
                                std::to_string(q.size()));
  }
  impl_->q_kdl.data = q;
  KDL::Frame F_RT;
  impl_->fk->JntToCart(impl_->q_kdl, F_RT);
  X_WT = impl_->X_WR * impl_->ToIsometry(F_RT);
  // KDL: expressed in R, reference point at the tip; rotate both halves into W
  impl_->jac->JntToJac(impl_->q_kdl, impl_->J_kdl);
  const Eigen::Matrix3d& R_WR = impl_->X_WR.linear();
  J_W.topRows<3>().noalias() = R_WR * impl_->J_kdl.data.topRows<3>();
  J_W.bottomRows<3>().noalias() = R_WR * impl_->J_kdl.data.bottomRows<3>();
}

void KinematicChain::CalcSegmentOrigins(const Eigen::VectorXd& q, std::vector<Eigen::Vector3d>& p_W) const {
  impl_->CheckSize(q);
  impl_->q_kdl.data = q;
  const int segments = static_cast<int>(impl_->chain.getNrOfSegments());
  p_W.resize(static_cast<std::size_t>(segments) + 1);
  p_W[0] = impl_->X_WR.translation();
  for (int i = 1; i <= segments; ++i) {
    KDL::Frame F_RS;
    impl_->fk->JntToCart(impl_->q_kdl, F_RS, i);  // the frame at the end of segment i
    p_W[static_cast<std::size_t>(i)] = impl_->X_WR * impl_->ToIsometry(F_RS).translation();
  }
}

}  // namespace oms::robot
