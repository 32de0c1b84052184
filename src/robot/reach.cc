#include "oms/robot/reach.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace oms::robot {
namespace {

// shoulder (joints 1/2) to fingertip when stretched: d3 + d5 + flange + palm + finger, with a little slack
constexpr double kShoulderHeightM = 0.31;
// home: finger down above (0.75, −0.2, 1.0), found by VFclik from a bent-elbow seed (docs/robot.md)
constexpr double kHome[7] = {0.4777, 1.1980, 0.4820, -1.5375, 2.4617, -1.5508, 0.3947};
constexpr double kMaxReachM = 0.40 + 0.39 + 0.078 + 0.06 + 0.1408;
constexpr double kMaxObstacleSizeM = 100.0;

void CheckRequest(const ReachRequest& r) {
  std::ostringstream msg;
  if (!r.p_WT_goal.allFinite()) {
    msg << "reach: goal must be finite, got (" << r.p_WT_goal.x() << ", " << r.p_WT_goal.y() << ", "
        << r.p_WT_goal.z() << ")";
  } else if (r.R_WG && (!r.R_WG->allFinite() || !(*r.R_WG * r.R_WG->transpose()).isIdentity(1e-9) ||
                         !(r.R_WG->determinant() > 0.0))) {
    msg << "reach: the goal orientation must be a rotation matrix";
  } else if (!(r.dt_s > 0.0) || !std::isfinite(r.dt_s)) {
    msg << "reach: dt must be > 0, got " << r.dt_s;
  } else if (!(r.time_limit_s > 0.0) || !std::isfinite(r.time_limit_s)) {
    msg << "reach: time limit must be > 0, got " << r.time_limit_s;
  } else if (!(r.safety_margin_m >= 0.0) || !std::isfinite(r.safety_margin_m)) {
    msg << "reach: safety margin must be >= 0, got " << r.safety_margin_m;
  } else if (!(r.position_tolerance_m > 0.0) || !(r.orientation_tolerance_rad > 0.0)) {
    msg << "reach: tolerances must be > 0, got " << r.position_tolerance_m << " m, " << r.orientation_tolerance_rad
        << " rad";
  } else {
    for (const ReachObstacle& o : r.obstacles) {
      if (!o.p_WO.allFinite() || !(o.radius_m > 0.0) || !std::isfinite(o.radius_m)) {
        msg << "reach: obstacle must have a finite centre and radius > 0, got (" << o.p_WO.x() << ", " << o.p_WO.y()
            << ", " << o.p_WO.z() << ") r = " << o.radius_m;
        break;
      }
      // a room around the robot: beyond it distances lose their digits (and overflow when squared)
      if (!(o.p_WO.cwiseAbs().maxCoeff() <= kMaxObstacleSizeM) || !(o.radius_m <= kMaxObstacleSizeM)) {
        msg << "reach: obstacle centre and radius must be within " << kMaxObstacleSizeM << " m, got ("
            << o.p_WO.x() << ", " << o.p_WO.y() << ", " << o.p_WO.z() << ") r = " << o.radius_m;
        break;
      }
      if ((r.p_WT_goal - o.p_WO).norm() <= o.radius_m + r.safety_margin_m) {
        msg << "reach: the goal lies inside an obstacle's safety sphere (radius " << o.radius_m << " m + margin "
            << r.safety_margin_m << " m): no motion can reach it";
        break;
      }
    }
  }
  if (!msg.str().empty()) throw std::invalid_argument(msg.str());
}

double AngleOf(const Eigen::Matrix3d& R) { return Eigen::AngleAxisd(R).angle(); }

}  // namespace

const char* ToString(ReachStatus status) {
  switch (status) {
    case ReachStatus::kReached: return "reached";
    case ReachStatus::kNotReached: return "not_reached";
    case ReachStatus::kOutOfReach: return "out_of_reach";
  }
  return "unknown";
}

Eigen::Matrix3d FingerDownOrientation() {
  // tool x = W x, tool z = −W z (so tool y = −W y)
  Eigen::Matrix3d R;
  R << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  return R;
}

Eigen::VectorXd HomeJointAngles() {
  Eigen::VectorXd q(7);
  q << kHome[0], kHome[1], kHome[2], kHome[3], kHome[4], kHome[5], kHome[6];
  return q;
}

ReachResult RunReach(const ReachRequest& request) {
  CheckRequest(request);
  const std::string path = request.urdf_path.empty() ? DefaultRobotUrdfPath() : request.urdf_path;
  const KinematicChain arm = LoadArmWithFinger(path, NominalFingerTheta(), CalcRosieRightArmMount());
  return RunReachFrom(request, arm, HomeJointAngles());
}

ReachResult RunReachFrom(const ReachRequest& request, const KinematicChain& arm, const Eigen::VectorXd& q_start) {
  CheckRequest(request);
  ReachResult result;
  const Eigen::Matrix3d R_WG = request.R_WG ? *request.R_WG : FingerDownOrientation();

  // the repellers push out of their safety spheres: a fingertip that starts inside one has no way out
  const Eigen::Vector3d p_WT_start = arm.CalcPose(q_start).translation();
  for (const ReachObstacle& o : request.obstacles) {
    if ((p_WT_start - o.p_WO).norm() <= o.radius_m + request.safety_margin_m) {
      std::ostringstream msg;
      msg << "reach: the fingertip starts inside an obstacle's safety sphere (centre (" << o.p_WO.x() << ", "
          << o.p_WO.y() << ", " << o.p_WO.z() << ") m, radius " << o.radius_m << " m + margin "
          << request.safety_margin_m << " m)";
      throw std::invalid_argument(msg.str());
    }
  }

  // out of reach: farther from the shoulder than the stretched arm
  const Eigen::Vector3d p_WS = arm.X_WR() * Eigen::Vector3d(0, 0, kShoulderHeightM);
  if ((request.p_WT_goal - p_WS).norm() > kMaxReachM) {
    result.status = ReachStatus::kOutOfReach;
    result.message = "the goal is farther from the shoulder than the arm reaches";
  }

  // the fields: the saturated pose attractor, a repeller per obstacle, the table
  VectorField field;
  PoseAttractor goal;
  goal.p_WG = request.p_WT_goal;
  goal.R_WG = R_WG;
  field.Add(goal);
  for (const ReachObstacle& o : request.obstacles) {
    SphereRepeller s;
    s.p_WO = o.p_WO;
    s.radius_m = o.radius_m;
    s.safety_margin_m = request.safety_margin_m;
    field.Add(s);
  }
  // the table: barrier only (a soft push would offset goals near the table)
  PlaneRepeller table;
  table.p_WP = Eigen::Vector3d(0, 0, 0.85);
  table.safety_m = 0.005;
  table.gain_m_per_s = 0.0;
  field.Add(table);
  VfClik clik(arm, field);

  // integrate the kinematic arm until both tolerances hold or time runs out
  Eigen::VectorXd q = q_start;
  const Eigen::VectorXd& q_min = arm.q_min();
  const Eigen::VectorXd& q_max = arm.q_max();
  double min_margin = std::numeric_limits<double>::infinity();
  double min_clear = std::numeric_limits<double>::infinity(), min_safe = min_clear, min_sigma = min_clear;
  const int max_steps = static_cast<int>(std::ceil(request.time_limit_s / request.dt_s));
  Eigen::Isometry3d X_WT = arm.CalcPose(q);
  int step = 0;
  while (result.status != ReachStatus::kOutOfReach) {
    // the run's extremes at the current configuration
    min_margin = std::min(min_margin, std::min((q - q_min).minCoeff(), (q_max - q).minCoeff()));
    min_clear = std::min(min_clear, clik.field().CalcObstacleClearance(X_WT.translation()));
    min_safe = std::min(min_safe, clik.field().CalcSafetyClearance(X_WT.translation()));
    const double e_p = (X_WT.translation() - request.p_WT_goal).norm();
    const double e_r = AngleOf(R_WG * X_WT.linear().transpose());
    if (e_p <= request.position_tolerance_m && e_r <= request.orientation_tolerance_rad) {
      result.status = ReachStatus::kReached;
      result.message = "within both tolerances";
      break;
    }
    if (step >= max_steps) {
      result.status = ReachStatus::kNotReached;
      result.message = "time limit reached before both tolerances held";
      break;
    }
    const Eigen::VectorXd& qdot = clik.Step(q, request.dt_s);
    min_sigma = std::min(min_sigma, clik.ik().last_sigma_min());
    q += qdot * request.dt_s;
    X_WT = arm.CalcPose(q);
    ++step;
  }

  result.reached = result.status == ReachStatus::kReached;
  result.position_error_mm = 1e3 * (X_WT.translation() - request.p_WT_goal).norm();
  result.orientation_error_deg = AngleOf(R_WG * X_WT.linear().transpose()) * 180.0 / M_PI;
  result.min_obstacle_clearance_m = min_clear;
  result.min_safety_clearance_m = min_safe;
  result.min_joint_limit_margin_deg = min_margin * 180.0 / M_PI;
  result.duration_s = step * request.dt_s;
  result.min_sigma = min_sigma;
  result.steps = step;
  result.q_final = q;
  result.p_WT_final = X_WT.translation();
  return result;
}

}  // namespace oms::robot
