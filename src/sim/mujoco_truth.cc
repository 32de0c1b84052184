#include "oms/sim/mujoco_truth.h"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <locale>
#include <sstream>
#include <stdexcept>
#include <string>

#include <Eigen/Geometry>

namespace oms::sim {
namespace {

constexpr char kModelFileName[] = "oms_mujoco_truth.xml";
// collision channels: the table touches the support spheres, the finger touches the box's side geom
constexpr int kTableBit = 1;
constexpr int kFingerBit = 2;
// the finger body (see docs/mujoco_truth.md, "The finger"): a negligible mass [kg] so that its weight does not load
// the face; a large armature [kg] on the horizontal slide joints so that a contact force F of a few N changes their
// velocity by F·h/armature ≈ 1e-6 m/s in a 0.5 ms sub-step (kinematic there), and a tiny one on the vertical joint
// so that the finger rides up and down with the face instead of holding it by friction (a heavy vertical joint made
// the contact chatter). Side effect, measured: MuJoCo softens the finger contact by the bodies' mean inverse inertia,
// so it settles ≈ 0.8 mm deep at 1 N instead of µm (making it stiff gave a 0.6 N force s.d., see the docs).
constexpr double kFingerMass = 1e-6;
constexpr double kFingerArmatureXY = 1e3;
constexpr double kFingerArmatureZ = 1e-4;

std::string Num(double v) {
  std::ostringstream s;
  s.imbue(std::locale::classic());
  s.precision(17);
  s << v;
  return s.str();
}

std::string Vec(std::initializer_list<double> values) {
  std::ostringstream s;
  s.imbue(std::locale::classic());
  s.precision(17);
  const char* separator = "";
  for (double v : values) {
    s << separator << v;
    separator = " ";
  }
  return s.str();
}

bool Finite(const Eigen::Ref<const Eigen::VectorXd>& v) { return v.allFinite(); }

void RequirePositive(double v, const char* what) {
  if (!std::isfinite(v) || v <= 0.0) {
    throw std::invalid_argument(std::string(what) + " must be finite and > 0, got " + Num(v));
  }
}

void ValidateSolref(const Eigen::Vector2d& solref, const char* what) {
  if (!Finite(solref) || solref[0] <= 0.0 || solref[1] <= 0.0) {
    throw std::invalid_argument(std::string(what) + " must be (time constant > 0, damping ratio > 0), got (" +
                                Vec({solref[0], solref[1]}) + ")");
  }
}

void ValidateSolimp(const Eigen::Vector3d& solimp, const char* what) {
  if (!Finite(solimp) || solimp[0] <= 0.0 || solimp[0] > solimp[1] || solimp[1] >= 1.0 || solimp[2] <= 0.0) {
    throw std::invalid_argument(std::string(what) + " must satisfy 0 < d_min <= d_max < 1 and width > 0, got (" +
                                Vec({solimp[0], solimp[1], solimp[2]}) + ")");
  }
}

// loads MJCF text through an in-memory virtual file system; the caller owns the model
mjModel* LoadFromMemory(const std::string& mjcf) {
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  if (mj_makeEmptyFileVFS(vfs.get(), kModelFileName, static_cast<int>(mjcf.size())) != 0) {
    throw std::runtime_error("MuJoCo: cannot create the in-memory model file");
  }
  const int index = mj_findFileVFS(vfs.get(), kModelFileName);
  std::memcpy(vfs->filedata[index], mjcf.data(), mjcf.size());
  std::array<char, 1024> error{};
  mjModel* model = mj_loadXML(kModelFileName, vfs.get(), error.data(), static_cast<int>(error.size()));
  mj_deleteVFS(vfs.get());
  if (model == nullptr) {
    throw std::runtime_error(std::string("MuJoCo failed to load the model: ") + error.data());
  }
  return model;
}

// the MJCF text of the table, the box and the finger (see docs/mujoco_truth.md)
std::string WriteMjcf(const models::BoxParams& p, double finger_radius, const MujocoOptions& o) {
  const Eigen::Vector3d half = 0.5 * p.dimensions_m;
  const double m = p.mass_kg;
  const double lx = p.dimensions_m.x(), ly = p.dimensions_m.y(), lz = p.dimensions_m.z();
  const double mu_table = o.friction == MujocoFriction::kKinetic ? p.mu_table.mu_kinetic : p.mu_table.mu_static;
  const double mu_finger = o.friction == MujocoFriction::kKinetic ? p.mu_finger.mu_kinetic : p.mu_finger.mu_static;
  const std::string table_sol = "solref=\"" + Vec({o.table_solref[0], o.table_solref[1]}) + "\" solimp=\"" +
                                Vec({o.table_solimp[0], o.table_solimp[1], o.table_solimp[2]}) + "\"";
  const std::string finger_sol = "solref=\"" + Vec({o.finger_solref[0], o.finger_solref[1]}) + "\" solimp=\"" +
                                 Vec({o.finger_solimp[0], o.finger_solimp[1], o.finger_solimp[2]}) + "\"";
  const int n = o.support_points_per_axis;

  std::string x;
  x += "<mujoco model=\"oms_box\">\n";
  x += "  <compiler angle=\"radian\"/>\n";
  x += "  <option timestep=\"" + Num(o.timestep_s) + "\" gravity=\"0 0 " + Num(-models::kGravity) +
       "\" cone=\"elliptic\" impratio=\"" + Num(o.impratio) + "\" solver=\"Newton\" iterations=\"" +
       std::to_string(o.solver_iterations) + "\" noslip_iterations=\"" + std::to_string(o.noslip_iterations) +
       "\"/>\n";
  x += "  <size nconmax=\"" + std::to_string(2 * n * n + 16) + "\" njmax=\"" + std::to_string(8 * n * n + 64) +
       "\"/>\n";
  x += "  <worldbody>\n";
  // table: friction 0 so that MuJoCo's max rule takes the support spheres' coefficient
  x += "    <geom name=\"table\" type=\"plane\" size=\"0 0 1\" friction=\"0 0 0\" condim=\"3\" contype=\"" +
       std::to_string(kTableBit) + "\" conaffinity=\"" + std::to_string(kTableBit) + "\" " + table_sol + "/>\n";
  // box: free body, origin at the geometric centre, uniform-box inertia about the offset centre of mass
  x += "    <body name=\"box\" pos=\"" + Vec({0, 0, half.z()}) + "\">\n";
  x += "      <freejoint name=\"box_free\"/>\n";
  x += "      <inertial pos=\"" + Vec({p.com_offset_m.x(), p.com_offset_m.y(), p.com_offset_m.z()}) + "\" mass=\"" +
       Num(m) + "\" diaginertia=\"" +
       Vec({m / 12.0 * (ly * ly + lz * lz), m / 12.0 * (lx * lx + lz * lz), m / 12.0 * (lx * lx + ly * ly)}) +
       "\"/>\n";
  // the faces the finger touches: never collides with the table
  x += "      <geom name=\"box_sides\" type=\"box\" size=\"" + Vec({half.x(), half.y(), half.z()}) +
       "\" condim=\"3\" friction=\"" + Vec({mu_finger, 0, 0}) + "\" contype=\"0\" conaffinity=\"" +
       std::to_string(kFingerBit) + "\" " + finger_sol + "/>\n";
  // the support: n×n spheres at the cell centres of the base, tangent to the base plane
  const double r = o.support_sphere_radius_m;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const double sx = -half.x() + (i + 0.5) * lx / n;
      const double sy = -half.y() + (j + 0.5) * ly / n;
      x += "      <geom type=\"sphere\" size=\"" + Num(r) + "\" pos=\"" + Vec({sx, sy, -half.z() + r}) +
           "\" condim=\"3\" friction=\"" + Vec({mu_table, 0, 0}) + "\" contype=\"" + std::to_string(kTableBit) +
           "\" conaffinity=\"0\" " + table_sol + "/>\n";
    }
  }
  x += "    </body>\n";
  // fingertip: a body on three slide joints (x, y, z in W) whose position and velocity Step() sets to the command at
  // each sub-step, so that the contact sees the finger's velocity; friction 0 so that the box side's coefficient is
  // used
  x += "    <body name=\"finger\" pos=\"0 0 0\">\n";
  x += "      <inertial pos=\"0 0 0\" mass=\"" + Num(kFingerMass) + "\" diaginertia=\"" +
       Vec({kFingerMass * 1e-4, kFingerMass * 1e-4, kFingerMass * 1e-4}) + "\"/>\n";
  const std::array<const char*, 3> axes = {"1 0 0", "0 1 0", "0 0 1"};
  const std::array<const char*, 3> names = {"finger_x", "finger_y", "finger_z"};
  for (int i = 0; i < 3; ++i) {
    x += "      <joint name=\"" + std::string(names[i]) + "\" type=\"slide\" axis=\"" + axes[i] + "\" armature=\"" +
         Num(i < 2 ? kFingerArmatureXY : kFingerArmatureZ) + "\" damping=\"0\" limited=\"false\"/>\n";
  }
  x += "      <geom name=\"fingertip\" type=\"sphere\" size=\"" + Num(finger_radius) +
       "\" condim=\"3\" friction=\"0 0 0\" contype=\"" + std::to_string(kFingerBit) + "\" conaffinity=\"0\" " +
       finger_sol + "/>\n";
  x += "    </body>\n";
  x += "  </worldbody>\n";
  x += "</mujoco>\n";
  return x;
}

int RequireId(const mjModel* m, int type, const char* name) {
  const int id = mj_name2id(m, type, name);
  if (id < 0) throw std::runtime_error(std::string("MuJoCo model has no object named ") + name);
  return id;
}

}  // namespace

void MujocoOptions::Validate() const {
  RequirePositive(timestep_s, "timestep_s");
  if (substeps < 0) throw std::invalid_argument("substeps must be >= 0, got " + std::to_string(substeps));
  if (support_points_per_axis < 2 || support_points_per_axis > 30) {
    throw std::invalid_argument("support_points_per_axis must be in [2, 30], got " +
                                std::to_string(support_points_per_axis));
  }
  RequirePositive(support_sphere_radius_m, "support_sphere_radius_m");
  ValidateSolref(table_solref, "table_solref");
  ValidateSolimp(table_solimp, "table_solimp");
  ValidateSolref(finger_solref, "finger_solref");
  ValidateSolimp(finger_solimp, "finger_solimp");
  RequirePositive(impratio, "impratio");
  if (solver_iterations < 1) {
    throw std::invalid_argument("solver_iterations must be >= 1, got " + std::to_string(solver_iterations));
  }
  if (noslip_iterations < 0) {
    throw std::invalid_argument("noslip_iterations must be >= 0, got " + std::to_string(noslip_iterations));
  }
  if (!std::isfinite(settle_time_s) || settle_time_s < 0.0) {
    throw std::invalid_argument("settle_time_s must be finite and >= 0, got " + Num(settle_time_s));
  }
  RequirePositive(stick_speed_threshold_mps, "stick_speed_threshold_mps");
  RequirePositive(moving_speed_threshold_mps, "moving_speed_threshold_mps");
}

void CheckMjcfCompiles(const std::string& mjcf) { mj_deleteModel(LoadFromMemory(mjcf)); }

void MujocoTruth::ModelDeleter::operator()(mjModel_* m) const { mj_deleteModel(m); }
void MujocoTruth::DataDeleter::operator()(mjData_* d) const { mj_deleteData(d); }

MujocoTruth::MujocoTruth(const models::BoxParams& params, double finger_radius_m, const MujocoOptions& options)
    : params_(params), finger_radius_m_(finger_radius_m), options_(options) {
  params_.Validate();
  RequirePositive(finger_radius_m_, "finger_radius_m");
  options_.Validate();
  const double sphere_limit = 0.5 * std::min(params_.dimensions_m.x(), params_.dimensions_m.y()) /
                              options_.support_points_per_axis;
  if (options_.support_sphere_radius_m > sphere_limit) {
    throw std::invalid_argument("support_sphere_radius_m must be <= half a support cell (" + Num(sphere_limit) +
                                " m), got " + Num(options_.support_sphere_radius_m));
  }
  // the finger waits well above the box, out of reach
  p_WF_park_ = Eigen::Vector3d(0.0, 0.0, params_.dimensions_m.z() + 1.0 + finger_radius_m_);

  // compile the model and find its parts
  mjcf_ = WriteMjcf(params_, finger_radius_m_, options_);
  model_.reset(LoadFromMemory(mjcf_));
  data_.reset(mj_makeData(model_.get()));
  if (!data_) throw std::runtime_error("MuJoCo could not allocate its data");
  const mjModel* m = model_.get();
  box_body_ = RequireId(m, mjOBJ_BODY, "box");
  finger_body_ = RequireId(m, mjOBJ_BODY, "finger");
  finger_qpos_ = m->jnt_qposadr[RequireId(m, mjOBJ_JOINT, "finger_x")];
  finger_qvel_ = m->jnt_dofadr[RequireId(m, mjOBJ_JOINT, "finger_x")];
  if (m->jnt_qposadr[RequireId(m, mjOBJ_JOINT, "finger_z")] != finger_qpos_ + 2 ||
      m->jnt_dofadr[RequireId(m, mjOBJ_JOINT, "finger_z")] != finger_qvel_ + 2) {
    throw std::runtime_error("MuJoCo model: the finger joints are not consecutive");
  }
  box_geom_ = RequireId(m, mjOBJ_GEOM, "box_sides");
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_bodyid[g] == box_body_ && g != box_geom_) {
      support_geoms_.push_back(g);
      support_mu_.push_back(m->geom_friction[3 * g]);
    }
  }
  finger_geom_ = RequireId(m, mjOBJ_GEOM, "fingertip");
  table_geom_ = RequireId(m, mjOBJ_GEOM, "table");
  const int joint = RequireId(m, mjOBJ_JOINT, "box_free");
  box_qpos_ = m->jnt_qposadr[joint];
  box_qvel_ = m->jnt_dofadr[joint];

  // let the box sink into its soft support to find the rest height
  mjData* d = data_.get();
  mj_resetData(m, d);
  SetFinger(p_WF_park_, Eigen::Vector3d::Zero());
  const int settle_steps = static_cast<int>(std::ceil(options_.settle_time_s / options_.timestep_s));
  for (int k = 0; k < settle_steps; ++k) mj_step(m, d);
  CheckWarnings();
  z_rest_ = settle_steps > 0 ? d->qpos[box_qpos_ + 2] : 0.5 * params_.dimensions_m.z();
  Reset(geometry::Pose2());
}

MujocoTruth::~MujocoTruth() = default;

double MujocoTruth::time_s() const { return data_->time; }

Eigen::Vector3d MujocoTruth::p_WCm() const {
  const double* c = data_->xipos + 3 * box_body_;
  return {c[0], c[1], c[2]};
}

void MujocoTruth::PlaceAtRest(const geometry::Pose2& X_WO) {
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  // B's origin from O's pose: O is the centre of mass projected on the table, so p_WB = p_WO − R(θ)·c_xy
  const Eigen::Vector2d p_WB = X_WO.translation() - X_WO.RotateToParent(params_.com_offset_m.head<2>());
  double* q = d->qpos + box_qpos_;
  q[0] = p_WB.x();
  q[1] = p_WB.y();
  q[2] = z_rest_;
  q[3] = std::cos(0.5 * X_WO.theta());
  q[4] = 0.0;
  q[5] = 0.0;
  q[6] = std::sin(0.5 * X_WO.theta());
  std::fill(d->qvel + box_qvel_, d->qvel + box_qvel_ + 6, 0.0);
  std::fill(d->qacc_warmstart, d->qacc_warmstart + m->nv, 0.0);
  mj_forward(m, d);
}

void MujocoTruth::SetFinger(const Eigen::Vector3d& p_WF, const Eigen::Vector3d& v_WF) {
  for (int i = 0; i < 3; ++i) {
    data_->qpos[finger_qpos_ + i] = p_WF[i];
    data_->qvel[finger_qvel_ + i] = v_WF[i];
  }
}

void MujocoTruth::Reset(const geometry::Pose2& X_WO) {
  const mjModel* m = model_.get();
  mjData* d = data_.get();
  mj_resetData(m, d);
  std::fill(std::begin(warnings_seen_), std::end(warnings_seen_), 0);
  f_ext_W_.setZero();
  SetFinger(p_WF_park_, Eigen::Vector3d::Zero());
  PlaceAtRest(X_WO);
  UpdateState(Eigen::Vector3d::Zero());
}

void MujocoTruth::Displace(const geometry::Pose2& X_WO) {
  PlaceAtRest(X_WO);
  UpdateState(Eigen::Vector3d::Zero());
}

void MujocoTruth::ScaleTableFriction(double factor) {
  if (!std::isfinite(factor) || factor <= 0.0) {
    throw std::invalid_argument("table friction factor must be finite and > 0, got " + std::to_string(factor));
  }
  mjModel* m = model_.get();
  for (std::size_t i = 0; i < support_geoms_.size(); ++i) {
    m->geom_friction[3 * support_geoms_[i]] = factor * support_mu_[i];
  }
}

void MujocoTruth::SetExternalForce(const Eigen::Vector2d& f_W) {
  if (!f_W.allFinite()) {
    throw std::invalid_argument("external force must be finite, got (" + Vec({f_W.x(), f_W.y()}) + ")");
  }
  f_ext_W_ = f_W;
  double* xfrc = data_->xfrc_applied + 6 * box_body_;
  xfrc[0] = f_W.x();
  xfrc[1] = f_W.y();
  xfrc[2] = 0.0;
}

void MujocoTruth::Step(const FingerState& finger, double dt) {
  if (!std::isfinite(dt) || dt <= 0.0) throw std::invalid_argument("dt must be finite and > 0, got " + Num(dt));
  if (!finger.p_WF.allFinite() || !finger.v_WF.allFinite()) {
    throw std::invalid_argument("finger state must be finite, got p_WF (" +
                                Vec({finger.p_WF.x(), finger.p_WF.y(), finger.p_WF.z()}) + "), v_WF (" +
                                Vec({finger.v_WF.x(), finger.v_WF.y(), finger.v_WF.z()}) + ")");
  }
  if (std::abs(finger.radius_m - finger_radius_m_) > 1e-12) {
    throw std::invalid_argument("finger radius must be the model's " + Num(finger_radius_m_) + " m, got " +
                                Num(finger.radius_m));
  }
  mjModel* m = model_.get();
  mjData* d = data_.get();
  // sub-steps of at most timestep_s, unless a fixed count is asked for
  const int n = options_.substeps > 0
                    ? options_.substeps
                    : std::max(1, static_cast<int>(std::ceil(dt / options_.timestep_s - 1e-9)));
  const double h = dt / n;
  m->opt.timestep = h;
  // the finger follows its straight path: at the start of sub-step k it is put on the path with the commanded
  // velocity, which the contact sees, and the integration carries it along (horizontally the contact forces change
  // that velocity by F·h/armature ≈ 1e-6 m/s; vertically the light joint follows the face within the sub-step)
  for (int k = 0; k < n; ++k) {
    SetFinger(finger.p_WF + finger.v_WF * (k * h), finger.v_WF);
    mj_step(m, d);
  }
  CheckWarnings();
  UpdateState(finger.v_WF);
}

void MujocoTruth::CheckWarnings() {
  const mjData* d = data_.get();
  for (int w : {mjWARN_CONTACTFULL, mjWARN_CNSTRFULL, mjWARN_BADQPOS, mjWARN_BADQVEL, mjWARN_BADQACC}) {
    if (d->warning[w].number > warnings_seen_[w]) {
      warnings_seen_[w] = d->warning[w].number;
      throw std::runtime_error(std::string("MuJoCo simulation failed: ") +
                               mju_warningText(w, d->warning[w].lastinfo));
    }
  }
}

void MujocoTruth::UpdateState(const Eigen::Vector3d& v_WF) {
  const mjModel* m = model_.get();
  const mjData* d = data_.get();
  TruthState s;

  // pose of O: the centre of mass projected on the table, the box's yaw about z
  const double* R = d->xmat + 9 * box_body_;  // row-major R_WB
  const double* c = d->xipos + 3 * box_body_;
  s.X_WO = geometry::Pose2(c[0], c[1], std::atan2(R[3], R[0]));
  s.tilt_rad = std::acos(std::clamp(R[8], -1.0, 1.0));
  // lift: height of the body-fixed point O (below the centre of mass, on the base)
  const Eigen::Vector3d p_BO(params_.com_offset_m.x(), params_.com_offset_m.y(), -0.5 * params_.dimensions_m.z());
  const double* pB = d->xpos + 3 * box_body_;
  s.lift_m = pB[2] + R[6] * p_BO.x() + R[7] * p_BO.y() + R[8] * p_BO.z();

  // velocity of the box: ω and the velocity of B's origin, both in W
  mjtNum vel[6];
  mj_objectVelocity(m, d, mjOBJ_XBODY, box_body_, vel, 0);
  const Eigen::Vector3d w_WB(vel[0], vel[1], vel[2]);
  const Eigen::Vector3d v_WB(vel[3], vel[4], vel[5]);
  const Eigen::Vector3d p_WB(pB[0], pB[1], pB[2]);
  const double reach = 0.5 * params_.dimensions_m.norm();
  s.object_moving = v_WB.norm() + w_WB.norm() * reach > options_.moving_speed_threshold_mps;

  // forces: finger on box summed over its contacts, table normal forces summed over the support
  Eigen::Vector3d f_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_weighted = Eigen::Vector3d::Zero();
  double normal_sum = 0.0;
  double support_normal = 0.0;
  int support_contacts = 0;
  Eigen::Vector3d n_in_W = Eigen::Vector3d::Zero();
  bool touching = false;
  for (int i = 0; i < d->ncon; ++i) {
    const mjContact& con = d->contact[i];
    mjtNum f_C[6];
    mj_contactForce(m, d, i, f_C);
    if (con.geom1 == table_geom_ || con.geom2 == table_geom_) {
      support_normal += f_C[0];
      ++support_contacts;
      continue;
    }
    const bool box_first = con.geom1 == box_geom_ && con.geom2 == finger_geom_;
    const bool box_second = con.geom2 == box_geom_ && con.geom1 == finger_geom_;
    if (!box_first && !box_second) continue;
    touching = true;
    // the contact frame's rows are the normal (from geom1 to geom2) and two tangents; f_C acts on geom2
    Eigen::Vector3d f_on_geom2 = Eigen::Vector3d::Zero();
    for (int r = 0; r < 3; ++r) {
      f_on_geom2 += f_C[r] * Eigen::Vector3d(con.frame[3 * r], con.frame[3 * r + 1], con.frame[3 * r + 2]);
    }
    f_W += box_second ? f_on_geom2 : Eigen::Vector3d(-f_on_geom2);
    p_weighted += f_C[0] * Eigen::Vector3d(con.pos[0], con.pos[1], con.pos[2]);
    normal_sum += f_C[0];
    // the contact normal, turned to point into the box
    const Eigen::Vector3d n_con(con.frame[0], con.frame[1], con.frame[2]);
    n_in_W += f_C[0] * (box_second ? n_con : Eigen::Vector3d(-n_con));
  }
  support_normal_N_ = support_normal;
  support_contacts_ = support_contacts;

  s.in_contact = touching && normal_sum > 0.0;
  if (s.in_contact) {
    s.f_W = f_W;
    s.p_WC = p_weighted / normal_sum;
    // slip: finger velocity relative to the box's material point at C, along the face tangent t = ẑ × n
    const Eigen::Vector3d v_WC = v_WB + w_WB.cross(s.p_WC - p_WB);
    const Eigen::Vector3d v_slip = v_WF - v_WC;
    const Eigen::Vector2d n_h = n_in_W.head<2>();
    double slip = 0.0;
    if (n_h.norm() > 1e-9 * n_in_W.norm()) {
      const Eigen::Vector2d n_in = n_h.normalized();
      slip = v_slip.head<2>().dot(Eigen::Vector2d(-n_in.y(), n_in.x()));
    } else {
      // touching the top: no face tangent, report the horizontal slip speed
      slip = v_slip.head<2>().norm();
    }
    s.slip_speed_mps = std::abs(slip);
    if (s.slip_speed_mps < options_.stick_speed_threshold_mps) {
      s.mode = mechanics::ContactMode::kSticking;
    } else {
      s.mode = slip > 0.0 ? mechanics::ContactMode::kSlidingPositive : mechanics::ContactMode::kSlidingNegative;
    }
  }
  state_ = s;
}

}  // namespace oms::sim
