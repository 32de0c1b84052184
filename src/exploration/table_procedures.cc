#include "oms/exploration/table_procedures.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "internal/format.h"
#include "oms/mechanics/push_height_planner.h"
#include "oms/models/box_model.h"
#include "oms/sim/random.h"
#include "oms/sim/world.h"

namespace oms::exploration {
namespace {

using internal::Str;
constexpr double kG = models::kGravity;
constexpr std::uint64_t kTiltStream = 0x74696c74ULL;    // "tilt"
constexpr std::uint64_t kCalibrationStream = 0x63616c6962ULL;  // "calib"
constexpr std::uint64_t kSlideStream = 0x736c6964ULL;   // "slid"
constexpr double kControlPeriod_s = 1e-3;  // the world's step, the robot's command period [s]

// ---------------------------------------------------------------------------------------------------------------
// The simulated world. This is the only place that reads the truth: it builds the scenario. The procedures below
// get the World and the believed object only.
// ---------------------------------------------------------------------------------------------------------------

sim::Scenario MakeScenario(const models::BoxParams& truth, const TableProcedureOptions& o, std::uint64_t seed,
                           const Eigen::Vector3d& p_WF0) {
  sim::Scenario s;
  s.source = "table exploration";
  s.object = truth;
  s.truth = o.world;
  s.seed = seed;
  s.duration_s = 1e4;  // the procedure decides when to stop
  s.dt_s = kControlPeriod_s;
  s.finger_height_m = p_WF0.z();
  s.finger_start_W = p_WF0.head<2>();
  s.mujoco = o.mujoco;
  const Eigen::Vector2d offset_G = truth.com_offset_m.head<2>();
  if (o.world == sim::TruthKind::kExact) {
    // the exact truth keeps O at the geometric centre and carries the true centre of pressure itself
    s.object.com_offset_m.setZero();
    s.exact.com_offset_m = offset_G;
    s.initial_pose = o.X_WG;
  } else {
    // ellipsoid and mujoco place O (the centre of mass projected) at X_WG · offset
    s.initial_pose = geometry::Pose2(o.X_WG * offset_G, o.X_WG.theta());
  }
  return s;
}

// ---------------------------------------------------------------------------------------------------------------
// The robot's side of the boundary: velocity commands in, readings out, kept with their stamps.
// ---------------------------------------------------------------------------------------------------------------

struct ForceSample {
  double t;
  Eigen::Vector3d f_W;  // tared
};
struct FingerSample {
  double t;
  Eigen::Vector3d p_WF;
};
struct CameraSample {
  double t;
  geometry::Pose2 X_WO;
};

class Probe {
 public:
  explicit Probe(sim::World& world) : world_(world) {}

  double time() const { return world_.time(); }
  const Eigen::Vector3d& p_WF() const { return p_WF_; }   // latest finger reading [m]
  bool has_finger() const { return have_finger_; }
  const std::vector<ForceSample>& force() const { return force_; }
  const std::vector<FingerSample>& finger() const { return finger_; }
  const std::vector<CameraSample>& camera() const { return camera_; }

  // one world step; returns whether a new force reading arrived
  bool Step(const Eigen::Vector3d& v_cmd_W) {
    const sim::Readings& r = world_.Step(v_cmd_W);
    if (r.finger) {
      p_WF_ = r.finger->p_WF;
      have_finger_ = true;
      finger_.push_back({r.finger->stamp_s, r.finger->p_WF});
    }
    if (r.camera) camera_.push_back({r.camera->stamp_s, r.camera->X_WO});
    if (r.force) {
      force_.push_back({r.force->stamp_s, r.force->f_W - bias_W_});
      return true;
    }
    return false;
  }

  void Wait(double duration_s) {
    const double t_end = time() + duration_s;
    while (time() < t_end - 1e-9) Step(Eigen::Vector3d::Zero());
  }

  // tare: the finger is still and touches nothing, so the mean reading is the sensor's bias
  void Tare(double duration_s) {
    const double t0 = time();
    Wait(duration_s);
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int n = 0;
    for (const auto& s : force_) {
      if (s.t > t0) {
        sum += s.f_W + bias_W_;
        ++n;
      }
    }
    if (n == 0) throw std::runtime_error("tare: no force reading in " + Str(duration_s) + " s");
    bias_W_ = sum / n;
  }

  // the mean of the last finger readings while still (noise averaged)
  Eigen::Vector3d StillFingerPosition(int n_max = 10) const {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int n = 0;
    for (auto it = finger_.rbegin(); it != finger_.rend() && n < n_max; ++it, ++n) sum += it->p_WF;
    if (n == 0) throw std::runtime_error("no finger reading yet");
    return sum / n;
  }

  // free-space move to p_target_W at `speed` along a straight line: the displacement from the (averaged) current
  // position is commanded open loop at constant speed (the lag keeps the integral of the command), then waits
  // for the finger to come to rest
  void MoveTo(const Eigen::Vector3d& p_target_W, double speed_mps) {
    const Eigen::Vector3d delta = p_target_W - StillFingerPosition(5);
    const double dist = delta.norm();
    if (dist < 1e-6) return;
    const Eigen::Vector3d v = delta / dist * speed_mps;
    const double dt = kControlPeriod_s;
    const auto steps = static_cast<std::int64_t>(std::llround(dist / speed_mps / dt));
    for (std::int64_t i = 0; i < steps; ++i) Step(v);
    Wait(0.15);
  }

 private:
  sim::World& world_;
  Eigen::Vector3d bias_W_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_WF_ = Eigen::Vector3d::Zero();
  bool have_finger_ = false;
  std::vector<ForceSample> force_;
  std::vector<FingerSample> finger_;
  std::vector<CameraSample> camera_;
};

// least-squares line ξ(t) = a + b t through the finger readings in [t0, t1], projected on d_W
std::optional<Eigen::Vector2d> FitLine(const std::vector<FingerSample>& finger, const Eigen::Vector3d& d_W, double t0,
                                       double t1) {
  double n = 0, st = 0, sx = 0, stt = 0, stx = 0;
  for (const auto& s : finger) {
    if (s.t < t0 || s.t > t1) continue;
    const double x = s.p_WF.dot(d_W);
    n += 1;
    st += s.t;
    sx += x;
    stt += s.t * s.t;
    stx += s.t * x;
  }
  const double det = n * stt - st * st;
  if (n < 3 || det <= 0.0) return std::nullopt;
  const double b = (n * stx - st * sx) / det;
  return Eigen::Vector2d((sx - b * st) / n, b);
}

// median of the camera's translation along d_W in [t0, t1] (medians reject the tracker's outliers)
std::optional<double> CameraMedian(const std::vector<CameraSample>& camera, const Eigen::Vector2d& d_W, double t0,
                                   double t1) {
  std::vector<double> v;
  for (const auto& c : camera) {
    if (c.t >= t0 && c.t <= t1) v.push_back(c.X_WO.translation().dot(d_W));
  }
  if (v.empty()) return std::nullopt;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

// creeps along d_W at `speed` from where the finger is until the tared force along d_W exceeds the threshold in two
// consecutive readings; returns the contact time (midway between the last reading below and the first above)
std::optional<double> CreepToContact(Probe& probe, const Eigen::Vector3d& d_W, double speed, double threshold_N,
                                     double max_distance_m) {
  const double t_end = probe.time() + max_distance_m / speed;
  int above = 0;
  while (probe.time() < t_end) {
    if (!probe.Step(speed * d_W)) continue;
    const auto& f = probe.force();
    if (f.back().f_W.dot(d_W) > threshold_N) {
      if (++above == 2) {
        const std::size_t k = f.size() - 2;  // first reading above
        return k > 0 ? 0.5 * (f[k - 1].t + f[k].t) : f[k].t;
      }
    } else {
      above = 0;
    }
  }
  return std::nullopt;
}

// ---------------------------------------------------------------------------------------------------------------
// Weight by tilting
// ---------------------------------------------------------------------------------------------------------------

struct TiltSide {
  bool ok = false;
  std::string why;
  double moment_Nm = 0.0;  // tipping moment of the finger about the pivot edge, M = z_C f_ξ − (ξ_C − ξ_P) f_z
  double tilt_rad = 0.0;
};

struct TiltGeometry {
  double lx = 0, lz = 0, z_cm = 0, radius = 0, height = 0, tilt_target = 0;
  double inset = 0;  // pivot edge inside the base outline [m]
};

// The tilt φ of a box pivoting about an edge P of its support, from the finger's centre F that stays on the near
// face: the face is the plane at distance l_x − e from P (e: the pivot's inset from the base edge) along its outward
// normal n = (−cos φ, sin φ) in (ξ, z), and F is r outside it, so with u = ξ_P − ξ_F and L = l_x − e + r:
//   u cos φ + z_F sin φ = L  ⇒  φ = atan2(z_F, u) − acos(L/√(u² + z_F²)).
double TiltFromFinger(double u, double z_F, double lever) {
  const double R = std::hypot(u, z_F);
  return std::atan2(z_F, u) - std::acos(std::clamp(lever / R, -1.0, 1.0));
}

// one side: push along d_W (from face −s·x toward +s·x), tilt, hold, read, retreat. The finger starts still in
// front of the face at the push height.
TiltSide TiltOneSide(Probe& probe, const Eigen::Vector3d& d_W, const TiltGeometry& g,
                     const TableProcedureOptions& o) {
  TiltSide out;
  const double v = o.tilt_speed_mps;
  probe.Tare(o.tare_time_s);
  const double t_push0 = probe.time();
  const auto t_contact = CreepToContact(probe, d_W, v, o.contact_threshold_N, o.approach_gap_m + 0.02);
  if (!t_contact) {
    out.why = "no contact within " + Str(o.approach_gap_m + 0.02) + " m of the approach start";
    return out;
  }
  // the finger's position along the push at contact, from the line through its readings (it moves at constant
  // velocity: the object never stops it)
  const auto line0 = FitLine(probe.finger(), d_W, t_push0 + 0.15, probe.time());
  if (!line0) {
    out.why = "too few finger readings before contact";
    return out;
  }
  const double xi_c = (*line0)(0) + (*line0)(1) * *t_contact;
  const double lever = g.lx - g.inset + g.radius;  // from the pivot to the finger centre along the face normal
  const double xi_P = xi_c + lever;                // the far base edge, the pivot

  // push on until the tilt read from the finger reaches the target (or the force shows something wrong)
  const double max_time = probe.time() + 3.0 * (g.height * std::tan(g.tilt_target) + 0.02) / v;
  bool reached = false;
  while (probe.time() < max_time) {
    probe.Step(v * d_W);
    const double u = xi_P - probe.p_WF().dot(d_W);
    if (TiltFromFinger(u, probe.p_WF().z(), lever) >= g.tilt_target) {
      reached = true;
      break;
    }
    if (!probe.force().empty() && probe.force().back().f_W.dot(d_W) < 0.3 * o.contact_threshold_N &&
        probe.time() > *t_contact + 0.2) {
      out.why = "contact lost while tilting";
      return out;
    }
  }
  if (!reached) {
    out.why = "tilt target not reached";
    return out;
  }

  // hold still, let it settle, average force, finger position and the camera
  probe.Wait(o.settle_time_s);
  const double t_hold0 = probe.time();
  probe.Wait(o.hold_time_s);
  const double t_hold1 = probe.time();
  Eigen::Vector3d f = Eigen::Vector3d::Zero();
  int nf = 0;
  for (const auto& s : probe.force()) {
    if (s.t > t_hold0) {
      f += s.f_W;
      ++nf;
    }
  }
  Eigen::Vector3d p = Eigen::Vector3d::Zero();
  int np = 0;
  for (const auto& s : probe.finger()) {
    if (s.t > t_hold0) {
      p += s.p_WF;
      ++np;
    }
  }
  if (nf == 0 || np == 0) {
    out.why = "no readings while holding";
    return out;
  }
  f /= nf;
  p /= np;

  // the contact's compliance: before the box starts to tilt the force rises along F = k (ξ − ξ₀) (soft finger and
  // support); fit it on the rising readings between 15 % and 80 % of the held force, so the tilt counts only the
  // advance beyond the compression, ξ_F − ξ₀ − F/k
  const double f_hold = f.dot(d_W);
  double f_top = 0.0;  // the force at which the box started to tilt: the highest one before the hold
  for (const auto& s : probe.force()) {
    if (s.t >= *t_contact && s.t < t_hold0) f_top = std::max(f_top, s.f_W.dot(d_W));
  }
  double n = 0, sx = 0, sf = 0, sxx = 0, sxf = 0;
  for (const auto& s : probe.force()) {
    if (s.t < *t_contact - 0.1) continue;
    const double fs = s.f_W.dot(d_W);
    if (fs > 0.8 * f_top || s.t > t_hold0) break;
    if (fs < 0.15 * f_top) continue;
    const double x = (*line0)(0) + (*line0)(1) * s.t;
    n += 1;
    sx += x;
    sf += fs;
    sxx += x * x;
    sxf += x * fs;
  }
  double xi_P_corrected = xi_P;
  double compression = 0.0;
  if (n >= 3 && n * sxx - sx * sx > 0.0) {
    const double k = (n * sxf - sx * sf) / (n * sxx - sx * sx);
    if (k > 0.0) {
      const double xi_0 = (sx - sf / k) / n;  // where the force line starts: the first touch
      compression = f_hold / k;
      xi_P_corrected = xi_0 + compression + lever;
    }
  }

  // tilt and the finger's tipping moment about the pivot edge
  const double xi_F = p.dot(d_W);
  const double phi = TiltFromFinger(xi_P_corrected - xi_F, p.z(), lever);
  const double xi_C = xi_F + g.radius * std::cos(phi);
  const double z_C = p.z() - g.radius * std::sin(phi);
  const double f_xi = f.dot(d_W);
  out.moment_Nm = z_C * f_xi - (xi_C - xi_P) * f.z();
  out.tilt_rad = phi;

  // did it tilt or slide? Tilting moves the centre of mass's projection by ≈ (l/2)(1 − cos φ) + z_Cm sin φ, sliding
  // by the whole advance of the finger: the camera tells which is nearer
  const Eigen::Vector2d d2 = d_W.head<2>();
  const auto cam0 = CameraMedian(probe.camera(), d2, t_push0 - 1.0, t_push0 + 0.05);
  const auto cam1 = CameraMedian(probe.camera(), d2, t_hold0, t_hold1);
  if (!cam0 || !cam1) {
    out.why = "no camera frame before contact or while holding";
    return out;
  }
  const double moved = *cam1 - *cam0;
  const double if_tilted = 0.5 * g.lx * (1.0 - std::cos(phi)) + g.z_cm * std::sin(phi);
  const double if_slid = xi_F - xi_c;
  if (std::abs(moved - if_slid) < std::abs(moved - if_tilted)) {
    out.why = "the box slid instead of tilting (camera moved " + Str(moved) + " m, finger advanced " + Str(if_slid) +
              " m)";
    // let go before reporting
  } else {
    out.ok = true;
  }

  // let the box down: back off along the push
  probe.MoveTo(probe.StillFingerPosition(5) - (if_slid + 0.005) * d_W, 0.02);
  return out;
}

struct TiltRepetition {
  bool ok = false;
  std::string why;
  double mass_kg = 0.0;
  double com_offset_x_m = 0.0;
};

// one repetition: tilt from face −x (push +x_G) and from face +x (push −x_G), combine
TiltRepetition RunTiltRepetition(sim::World& world, const models::BoxParams& believed, const TiltGeometry& g,
                                 const TableProcedureOptions& o) {
  Probe probe(world);
  const Eigen::Vector2d x_W = o.X_WG.RotateToParent(Eigen::Vector2d::UnitX());
  const double y_push = believed.com_offset_m.y();  // the believed centre of mass's y
  TiltSide side[2];
  for (int k = 0; k < 2; ++k) {
    const double s = k == 0 ? 1.0 : -1.0;
    const Eigen::Vector3d d_W(s * x_W.x(), s * x_W.y(), 0.0);
    const Eigen::Vector2d start_xy =
        o.X_WG * Eigen::Vector2d(-s * (0.5 * g.lx + g.radius + o.approach_gap_m), y_push);
    const Eigen::Vector3d start(start_xy.x(), start_xy.y(), g.height);
    if (k == 1) {
      // over the box to the other side
      const double z_clear = g.lz + g.radius + 0.02;
      Eigen::Vector3d up = probe.StillFingerPosition(5);
      up.z() = z_clear;
      probe.MoveTo(up, o.transit_speed_mps);
      probe.MoveTo(Eigen::Vector3d(start.x(), start.y(), z_clear), o.transit_speed_mps);
      probe.MoveTo(start, o.transit_speed_mps);
    } else {
      probe.Wait(0.05);  // first readings
      probe.MoveTo(start, o.transit_speed_mps);
    }
    side[k] = TiltOneSide(probe, d_W, g, o);
    if (!side[k].ok) return {false, side[k].why, 0.0, 0.0};
  }
  // Σ_s M_s/(g cos φ_s) = m (l_x − z_Cm (tan φ₊ + tan φ₋)); the side +x pivot gives m c_x
  const double cp = std::cos(side[0].tilt_rad), cm = std::cos(side[1].tilt_rad);
  const double denom = g.lx - 2.0 * g.inset - g.z_cm * (std::tan(side[0].tilt_rad) + std::tan(side[1].tilt_rad));
  TiltRepetition r;
  r.mass_kg = (side[0].moment_Nm / cp + side[1].moment_Nm / cm) / (kG * denom);
  if (!(r.mass_kg > 0.0) || !std::isfinite(r.mass_kg)) {
    return {false, "non-positive tipping moments (mass " + Str(r.mass_kg) + " kg)", 0.0, 0.0};
  }
  r.com_offset_x_m = 0.5 * g.lx - g.inset - g.z_cm * std::tan(side[0].tilt_rad) - side[0].moment_Nm / (r.mass_kg * kG * cp);
  r.ok = true;
  return r;
}

// ---------------------------------------------------------------------------------------------------------------
// Object–table friction
// ---------------------------------------------------------------------------------------------------------------

struct SlideRepetition {
  bool ok = false;
  std::string why;
  double mu_static = 0.0;
  double mu_kinetic = 0.0;
};

SlideRepetition RunSlideRepetition(sim::World& world, const models::BoxParams& believed, double mass_kg,
                                   double height_m, const TableProcedureOptions& o) {
  Probe probe(world);
  const double r_f = sim::FingerParams{}.radius_m;  // the robot's own fingertip
  const double ly = believed.dimensions_m.y();
  const Eigen::Vector2d y_W = o.X_WG.RotateToParent(Eigen::Vector2d::UnitY());
  const Eigen::Vector3d d_W(y_W.x(), y_W.y(), 0.0);
  const Eigen::Vector2d start_xy =
      o.X_WG * Eigen::Vector2d(believed.com_offset_m.x(), -(0.5 * ly + r_f + o.approach_gap_m));
  probe.Wait(0.05);
  probe.MoveTo(Eigen::Vector3d(start_xy.x(), start_xy.y(), height_m), o.transit_speed_mps);
  probe.Tare(o.tare_time_s);
  const double t_push0 = probe.time();
  const double v = o.slide_speed_mps;
  const auto t_contact = CreepToContact(probe, d_W, v, o.contact_threshold_N, o.approach_gap_m + 0.02);
  if (!t_contact) return {false, "no contact within " + Str(o.approach_gap_m + 0.02) + " m", 0.0, 0.0};

  // keep pushing at the same constant speed through the break-away, the settling and the averaging windows
  const double t_end = *t_contact + o.breakaway_window_s + o.slide_settle_s + o.slide_average_s;
  while (probe.time() < t_end) probe.Step(v * d_W);
  probe.Wait(0.1);

  // the static peak: the highest 5-reading moving average of the force along the push in the break-away window
  const auto& f = probe.force();
  double peak = -1.0, peak_fz = 0.0;
  for (std::size_t i = 2; i + 2 < f.size(); ++i) {
    if (f[i].t < *t_contact || f[i].t > *t_contact + o.breakaway_window_s) continue;
    double fx = 0.0, fz = 0.0;
    for (std::size_t j = i - 2; j <= i + 2; ++j) {
      fx += f[j].f_W.dot(d_W);
      fz += f[j].f_W.z();
    }
    if (fx / 5.0 > peak) {
      peak = fx / 5.0;
      peak_fz = fz / 5.0;
    }
  }
  // the kinetic force: the mean over the averaging window
  const double t_avg0 = *t_contact + o.breakaway_window_s + o.slide_settle_s;
  double sum = 0.0, sum_z = 0.0;
  int n = 0;
  for (const auto& s : f) {
    if (s.t >= t_avg0 && s.t <= t_end) {
      sum += s.f_W.dot(d_W);
      sum_z += s.f_W.z();
      ++n;
    }
  }
  if (n == 0 || peak <= 0.0) return {false, "no force readings while sliding", 0.0, 0.0};

  // it must have slid: the camera's displacement along the push follows the finger's advance
  const Eigen::Vector2d d2 = d_W.head<2>();
  const auto cam0 = CameraMedian(probe.camera(), d2, t_push0 - 1.0, *t_contact);
  const auto cam1 = CameraMedian(probe.camera(), d2, t_end - 0.5, t_end);
  const double advance = v * (t_end - *t_contact);
  if (!cam0 || !cam1) return {false, "no camera frame before contact or at the end of the push", 0.0, 0.0};
  if (*cam1 - *cam0 < 0.5 * advance) {
    return {false, "the box did not slide (camera moved " + Str(*cam1 - *cam0) + " m of " + Str(advance) + " m)",
            0.0, 0.0};
  }
  // eq. 4.27 with the table's normal force N = m g − f_z (the finger's vertical force on the box)
  SlideRepetition r;
  r.mu_static = peak / (mass_kg * kG - peak_fz);
  r.mu_kinetic = (sum / n) / (mass_kg * kG - sum_z / n);
  r.ok = true;
  probe.MoveTo(probe.StillFingerPosition(5) - 0.01 * d_W, o.transit_speed_mps);
  return r;
}

std::string Summary(int failed, int total, const std::string& first_reason) {
  return std::to_string(failed) + " of " + std::to_string(total) + " repetitions failed (" + first_reason + ")";
}

}  // namespace

void TableProcedureOptions::Validate() const {
  const auto positive = [](const char* name, double value) {
    if (!(std::isfinite(value) && value > 0.0)) {
      throw std::invalid_argument(std::string(name) + " must be finite and > 0, got " + Str(value));
    }
  };
  if (repetitions < 1) throw std::invalid_argument("repetitions must be >= 1, got " + std::to_string(repetitions));
  positive("tilt_angle_rad", tilt_angle_rad);
  positive("max_tilt_share_of_topple", max_tilt_share_of_topple);
  if (max_tilt_share_of_topple >= 1.0) {
    throw std::invalid_argument("max_tilt_share_of_topple must be < 1, got " + Str(max_tilt_share_of_topple));
  }
  positive("tilt_speed_mps", tilt_speed_mps);
  positive("hold_time_s", hold_time_s);
  positive("slide_speed_mps", slide_speed_mps);
  positive("breakaway_window_s", breakaway_window_s);
  positive("slide_settle_s", slide_settle_s);
  positive("slide_average_s", slide_average_s);
  if (!std::isnan(slide_height_m)) positive("slide_height_m", slide_height_m);
  positive("approach_gap_m", approach_gap_m);
  positive("contact_threshold_N", contact_threshold_N);
  positive("tare_time_s", tare_time_s);
  positive("settle_time_s", settle_time_s);
  positive("transit_speed_mps", transit_speed_mps);
  if (!(support_inset_share >= 0.0 && support_inset_share < 0.25)) {
    throw std::invalid_argument("support_inset_share must be in [0, 0.25), got " + Str(support_inset_share));
  }
  if (!X_WG.translation().allFinite() || !std::isfinite(X_WG.theta())) {
    throw std::invalid_argument("X_WG must be finite");
  }
  mujoco.Validate();
}

TiltEstimates MeasureMassAndComByTilting(const models::BoxParams& believed, const models::BoxParams& truth,
                                         const TableProcedureOptions& options) {
  believed.Validate();
  truth.Validate();
  options.Validate();
  TiltEstimates out;
  const std::string method = "tilt";
  const auto unmeasurable = [&](const std::string& why) {
    out.mass = Unmeasurable("mass_kg", method, why);
    out.com_offset_x = Unmeasurable("com_offset_x_m", method, why);
    return out;
  };

  // plan on the believed box: a horizontal push along ±x must tip it before it could slide (sec. 5.1, topple mode);
  // the highest admissible height has the largest margin against sliding
  const models::BoxModel model(believed);
  const double lz = believed.dimensions_m.z();
  const sim::FingerParams finger;  // the simulated robot's fingertip
  mechanics::PushHeightOptions plan_options;
  plan_options.finger_diameter_m = 2.0 * finger.radius_m;
  for (double s : {1.0, -1.0}) {
    const auto plan = mechanics::PlanPushHeight(model.topple_slide(), lz, Eigen::Vector2d(s, 0.0),
                                                mechanics::PushMode::kTopple, plan_options);
    if (!plan.feasible) return unmeasurable("the box would slide before it tilts: " + plan.message);
  }
  TiltGeometry g;
  g.lx = believed.dimensions_m.x();
  g.lz = lz;
  g.z_cm = believed.p_GCm().z();
  g.radius = finger.radius_m;
  g.height = lz - 0.5 * plan_options.finger_diameter_m * plan_options.height_margin;
  // never near the toppling angle atan((l_x/2 − |c_x|)/z_Cm)
  const double topple = std::atan(((0.5 - options.support_inset_share) * g.lx - std::abs(believed.com_offset_m.x())) / g.z_cm);
  g.inset = options.support_inset_share * g.lx;
  g.tilt_target = std::min(options.tilt_angle_rad, options.max_tilt_share_of_topple * topple);

  std::vector<double> masses, offsets;
  int failed = 0;
  std::string first_reason;
  for (int i = 0; i < options.repetitions; ++i) {
    const std::uint64_t seed = sim::StreamSeed(options.seed, kTiltStream + static_cast<std::uint64_t>(i));
    const Eigen::Vector2d p0 = options.X_WG * Eigen::Vector2d(-(0.5 * g.lx + g.radius + 0.03), 0.0);
    sim::World world(MakeScenario(truth, options, seed, Eigen::Vector3d(p0.x(), p0.y(), g.height)));
    const TiltRepetition r = RunTiltRepetition(world, believed, g, options);
    if (r.ok) {
      masses.push_back(r.mass_kg);
      offsets.push_back(r.com_offset_x_m);
    } else {
      if (failed++ == 0) first_reason = r.why;
    }
  }
  if (2 * failed > options.repetitions) return unmeasurable(Summary(failed, options.repetitions, first_reason));
  const std::string m = failed == 0 ? method : method + ", " + Summary(failed, options.repetitions, first_reason);
  out.mass = Summarize("mass_kg", m, masses);
  out.com_offset_x = Summarize("com_offset_x_m", m, offsets);
  return out;
}

Estimate MeasureMassByTilting(const models::BoxParams& believed, const models::BoxParams& truth,
                              const TableProcedureOptions& options) {
  return MeasureMassAndComByTilting(believed, truth, options).mass;
}

TableFrictionEstimates MeasureTableFriction(const models::BoxParams& believed, const models::BoxParams& truth,
                                            double mass_kg, const TableProcedureOptions& options) {
  believed.Validate();
  truth.Validate();
  options.Validate();
  if (!std::isnan(mass_kg) && !(std::isfinite(mass_kg) && mass_kg > 0.0)) {
    throw std::invalid_argument("mass_kg must be NaN (believed) or finite and > 0, got " + Str(mass_kg));
  }
  const bool measured = !std::isnan(mass_kg);
  const double m = measured ? mass_kg : believed.mass_kg;
  const std::string method = measured ? "slide, measured mass" : "slide, believed mass";
  TableFrictionEstimates out;

  // the push must slide the believed box without tipping it (sec. 5.1, slide mode)
  const models::BoxModel model(believed);
  const sim::FingerParams finger;
  mechanics::PushHeightOptions plan_options;
  plan_options.finger_diameter_m = 2.0 * finger.radius_m;
  const auto plan = mechanics::PlanPushHeight(model.topple_slide(), believed.dimensions_m.z(),
                                              Eigen::Vector2d(0.0, 1.0), mechanics::PushMode::kSlide, plan_options);
  const double height = std::isnan(options.slide_height_m) ? plan.h_min_m : options.slide_height_m;
  if (!plan.feasible || height > plan.h_max_m) {
    const std::string why = "the box would tip before it slides: " + plan.message;
    out.mu_static = Unmeasurable("mu_table_static", method, why);
    out.mu_kinetic = Unmeasurable("mu_table_kinetic", method, why);
    return out;
  }

  std::vector<double> mu_s, mu_k;
  int failed = 0;
  std::string first_reason;
  for (int i = 0; i < options.repetitions; ++i) {
    const std::uint64_t seed = sim::StreamSeed(options.seed, kSlideStream + static_cast<std::uint64_t>(i));
    const Eigen::Vector2d p0 =
        options.X_WG * Eigen::Vector2d(0.0, -(0.5 * believed.dimensions_m.y() + finger.radius_m + 0.03));
    sim::World world(MakeScenario(truth, options, seed, Eigen::Vector3d(p0.x(), p0.y(), height)));
    const SlideRepetition r = RunSlideRepetition(world, believed, m, height, options);
    if (r.ok) {
      mu_s.push_back(r.mu_static);
      mu_k.push_back(r.mu_kinetic);
    } else if (failed++ == 0) {
      first_reason = r.why;
    }
  }
  if (2 * failed > options.repetitions) {
    const std::string why = Summary(failed, options.repetitions, first_reason);
    out.mu_static = Unmeasurable("mu_table_static", method, why);
    out.mu_kinetic = Unmeasurable("mu_table_kinetic", method, why);
    return out;
  }
  const std::string mm = failed == 0 ? method : method + ", " + Summary(failed, options.repetitions, first_reason);
  out.mu_static = Summarize("mu_table_static", mm, mu_s);
  out.mu_kinetic = Summarize("mu_table_kinetic", mm, mu_k);
  return out;
}

models::BoxParams ForceCalibrationReference() {
  models::BoxParams p;
  p.name = "reference-weight";
  p.dimensions_m = {0.08, 0.08, 0.20};
  p.mass_kg = 1.0;
  p.mu_table = {0.6, 0.5};
  p.mu_finger = {0.8, 0.6};
  p.Validate();
  return p;
}

Estimate CalibrateForceGain(const TableProcedureOptions& options) {
  options.Validate();
  const models::BoxParams reference = ForceCalibrationReference();
  TableProcedureOptions o = options;
  o.seed = sim::StreamSeed(options.seed, kCalibrationStream);
  const Estimate m = MeasureMassByTilting(reference, reference, o);
  const std::string method = "tilt reference";
  if (!m.ok()) return Unmeasurable("force_gain", method, "the reference weight could not be weighed: " + m.status);
  std::vector<double> gains;
  gains.reserve(m.samples.size());
  for (double mass : m.samples) gains.push_back(mass / reference.mass_kg);
  return Summarize("force_gain", m.method == "tilt" ? method : method + " (" + m.method + ")", gains);
}

Estimate CorrectForGain(const Estimate& mass, const Estimate& gain) {
  if (!mass.ok() || !gain.ok() || !(gain.value > 0.0)) return mass;
  Estimate out = mass;
  out.method = mass.method + ", gain-corrected";
  for (double& s : out.samples) s /= gain.value;
  out.value = mass.value / gain.value;
  const double rel_m = mass.value != 0.0 ? mass.std / mass.value : 0.0;
  // each corrected repetition keeps its own spread; the gain's is that of its mean (common to all of them)
  const double rel_g = gain.std / gain.value / std::sqrt(static_cast<double>(std::max<std::size_t>(1, gain.samples.size())));
  out.std = std::abs(out.value) * std::hypot(rel_m, rel_g);
  return out;
}

}  // namespace oms::exploration
