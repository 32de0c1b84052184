#include "oms/prediction/push_replay.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "oms/mechanics/coulomb_friction.h"
#include "oms/mechanics/ellipsoidal_limit_surface.h"
#include "oms/sim/exact_sliding_physics.h"
#include "oms/sim/table_friction.h"

namespace oms::prediction {
namespace {

using geometry::Pose2;
using geometry::Twist2;

constexpr double kRadToDeg = 180.0 / std::numbers::pi;

// below this the rod centre is on the outline and the direction to it is undefined: use the edge normal [m]
constexpr double kOnOutline = 1e-12;

[[noreturn]] void Invalid(const std::string& what) { throw std::invalid_argument(what); }

void CheckTimes(const std::vector<double>& t, std::size_t n, const char* what) {
  if (t.size() != n) {
    std::ostringstream s;
    s << what << ": " << t.size() << " times for " << n << " samples";
    Invalid(s.str());
  }
  if (n < 2) Invalid(std::string(what) + ": needs at least 2 samples, got " + std::to_string(n));
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(t[i])) Invalid(std::string(what) + ": non-finite time at sample " + std::to_string(i));
    if (i > 0 && !(t[i] > t[i - 1])) {
      Invalid(std::string(what) + ": time not increasing at sample " + std::to_string(i));
    }
  }
}

// index i of the segment [t_i, t_{i+1}] holding t (clamped to the first and last segment)
std::size_t Segment(const std::vector<double>& t, double at) {
  const auto it = std::upper_bound(t.begin(), t.end(), at);
  const std::size_t i = static_cast<std::size_t>(std::max<std::ptrdiff_t>(0, it - t.begin() - 1));
  return std::min(i, t.size() - 2);
}

Eigen::Vector2d PusherAt(const PushRecording& r, double at) {
  const std::size_t i = Segment(r.t_pusher_s, at);
  const double a = (at - r.t_pusher_s[i]) / (r.t_pusher_s[i + 1] - r.t_pusher_s[i]);
  return r.p_WP[i] + a * (r.p_WP[i + 1] - r.p_WP[i]);
}

// linear in position, along the shorter arc in angle
Pose2 ObjectAt(const PushRecording& r, double at) {
  const std::size_t i = Segment(r.t_object_s, at);
  const double a = (at - r.t_object_s[i]) / (r.t_object_s[i + 1] - r.t_object_s[i]);
  const Pose2& A = r.X_WO[i];
  const Pose2& B = r.X_WO[i + 1];
  const double dtheta = geometry::WrapAngle(B.theta() - A.theta());
  return Pose2(A.translation() + a * (B.translation() - A.translation()), A.theta() + a * dtheta);
}

// rotation of the measured object from t0 to t1, unwrapped sample by sample (a push may turn it past ±π)
double MeasuredRotation(const PushRecording& r, double t0, double t1) {
  double sum = 0.0;
  double last = ObjectAt(r, t0).theta();
  for (std::size_t i = 0; i < r.t_object_s.size(); ++i) {
    if (r.t_object_s[i] <= t0 || r.t_object_s[i] >= t1) continue;
    sum += geometry::WrapAngle(r.X_WO[i].theta() - last);
    last = r.X_WO[i].theta();
  }
  return sum + geometry::WrapAngle(ObjectAt(r, t1).theta() - last);
}

double Median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

// rod centre relative to the outline: the nearest boundary point, the inward normal of the rod's contact there
// (along the line from the rod centre to that point, so corners push along the right direction) and the signed
// distance (negative: the centre is inside)
struct RodContact {
  Eigen::Vector2d p_OC;
  Eigen::Vector2d n_in_O;
  double signed_distance_m;
};

RodContact Contact(const geometry::Polygon& outline_O, const Eigen::Vector2d& p_OP) {
  const geometry::BoundaryPoint bp = outline_O.NearestBoundaryPoint(p_OP);
  RodContact c;
  c.p_OC = bp.point;
  c.signed_distance_m = bp.inside ? -bp.distance : bp.distance;
  if (bp.distance > kOnOutline) {
    const Eigen::Vector2d to_rod = (p_OP - bp.point) / bp.distance;
    c.n_in_O = bp.inside ? to_rod : Eigen::Vector2d(-to_rod);
  } else {
    c.n_in_O = -bp.normal;
  }
  return c;
}

// the ellipsoid of the uniform support about its centroid, or with the given c = m_max/f_max (identified)
mechanics::PlanarSlidingModel EllipsoidFor(const geometry::Polygon& outline_O, const Eigen::Vector2d& p_OCentroid,
                                           double c_m) {
  const auto uniform = mechanics::EllipsoidalLimitSurface::ForPolygon(outline_O, p_OCentroid, 1.0, 1.0);
  return std::isfinite(c_m) ? mechanics::PlanarSlidingModel(uniform.f_max(), c_m * uniform.f_max())
                            : mechanics::PlanarSlidingModel(uniform);
}

mechanics::PressureDistribution UniformPressure(const geometry::Polygon& outline_O, const PushReplayParams& p) {
  p.Validate();
  return mechanics::PressureDistribution::Uniform(outline_O, 1.0, p.grid_cells);
}

}  // namespace

PushRecording RecordingFromMitFile(const MitPushFile& file) {
  const CleanedStream tip = CleanStream(file.tip_pose, "tip_pose");
  const CleanedStream object = CleanStream(file.object_pose, "object_pose");
  PushRecording r;
  r.dropped_samples = tip.dropped_nonfinite + tip.dropped_out_of_order + object.dropped_nonfinite +
                      object.dropped_out_of_order;
  const auto n_tip = static_cast<std::size_t>(tip.rows.rows());
  const auto n_obj = static_cast<std::size_t>(object.rows.rows());
  r.t_pusher_s.reserve(n_tip);
  r.p_WP.reserve(n_tip);
  for (Eigen::Index i = 0; i < tip.rows.rows(); ++i) {
    r.t_pusher_s.push_back(tip.rows(i, 0));
    r.p_WP.emplace_back(tip.rows(i, 1), tip.rows(i, 2));
  }
  r.t_object_s.reserve(n_obj);
  r.X_WO.reserve(n_obj);
  for (Eigen::Index i = 0; i < object.rows.rows(); ++i) {
    r.t_object_s.push_back(object.rows(i, 0));
    r.X_WO.emplace_back(object.rows(i, 1), object.rows(i, 2), object.rows(i, 3));
  }
  return r;
}

const char* ToString(LimitSurfaceKind kind) {
  return kind == LimitSurfaceKind::kExact ? "exact" : "ellipsoid";
}

LimitSurfaceKind ParseLimitSurfaceKind(const std::string& name) {
  if (name == "exact") return LimitSurfaceKind::kExact;
  if (name == "ellipsoid") return LimitSurfaceKind::kEllipsoid;
  Invalid("limit surface must be 'exact' or 'ellipsoid', got '" + name + "'");
}

double CalibratedMuFinger(LimitSurfaceKind kind) { return kind == LimitSurfaceKind::kExact ? 0.225 : 0.275; }

void PushReplayParams::Validate() const {
  auto fail = [](const char* field, double v, const char* rule) {
    std::ostringstream s;
    s << "replay " << field << " must be " << rule << ", got " << v;
    Invalid(s.str());
  };
  if (!std::isfinite(mu_finger) || mu_finger < 0) fail("mu_finger", mu_finger, "finite and >= 0");
  if (!std::isfinite(mu_finger_static) || mu_finger_static < mu_finger) {
    fail("mu_finger_static", mu_finger_static, "finite and >= mu_finger");
  }
  if (!std::isfinite(pusher_radius_m) || pusher_radius_m < 0) fail("pusher_radius_m", pusher_radius_m, ">= 0");
  if (!std::isfinite(min_step_m) || min_step_m <= 0) fail("min_step_m", min_step_m, "> 0");
  if (!std::isfinite(max_step_m) || max_step_m < min_step_m) fail("max_step_m", max_step_m, ">= min_step_m");
  if (grid_cells < 4) fail("grid_cells", grid_cells, ">= 4");
  if (!std::isnan(ellipsoid_c_m) && !(std::isfinite(ellipsoid_c_m) && ellipsoid_c_m > 0)) {
    fail("ellipsoid_c_m", ellipsoid_c_m, "NaN (the outline's) or finite and > 0");
  }
  if (!std::isfinite(max_initial_penetration_m) || max_initial_penetration_m < 0) {
    fail("max_initial_penetration_m", max_initial_penetration_m, ">= 0");
  }
}

PushReplayModel::PushReplayModel(geometry::Polygon outline_O, const PushReplayParams& params)
    : outline_O_(std::move(outline_O)),
      params_(params),
      p_OCentroid_(outline_O_.Centroid()),
      pressure_O_(UniformPressure(outline_O_, params_)),
      // the ellipsoid of the same uniform support, about its centre of pressure (the centroid); μ and f_n are 1
      // because both cancel out of the kinematics
      ellipsoid_(EllipsoidFor(outline_O_, p_OCentroid_, params_.ellipsoid_c_m)) {}

PushReplayResult PushReplayModel::Replay(const PushRecording& rec) const {
  CheckTimes(rec.t_pusher_s, rec.p_WP.size(), "pusher stream");
  CheckTimes(rec.t_object_s, rec.X_WO.size(), "object stream");
  for (std::size_t i = 0; i < rec.p_WP.size(); ++i) {
    if (!rec.p_WP[i].allFinite()) Invalid("pusher stream: non-finite position at sample " + std::to_string(i));
  }
  for (std::size_t i = 0; i < rec.X_WO.size(); ++i) {
    if (!rec.X_WO[i].vector().allFinite()) Invalid("object stream: non-finite pose at sample " + std::to_string(i));
  }
  PushReplayResult out;
  out.t_start_s = std::max(rec.t_pusher_s.front(), rec.t_object_s.front());
  out.t_end_s = std::min(rec.t_pusher_s.back(), rec.t_object_s.back());
  if (!(out.t_end_s > out.t_start_s)) {
    std::ostringstream s;
    s.precision(15);
    s << "the pusher stream [" << rec.t_pusher_s.front() << ", " << rec.t_pusher_s.back()
      << "] s and the object stream [" << rec.t_object_s.front() << ", " << rec.t_object_s.back()
      << "] s do not overlap in time";
    Invalid(s.str());
  }
  out.X_WO_start = ObjectAt(rec, out.t_start_s);
  out.X_WO_measured = ObjectAt(rec, out.t_end_s);

  // the rod at the start: an overlap is a measurement offset between the two tracked bodies, not a push
  const Eigen::Vector2d p_WP_start = PusherAt(rec, out.t_start_s);
  const RodContact start = Contact(outline_O_, out.X_WO_start.TransformToChild(p_WP_start));
  out.initial_gap_m = start.signed_distance_m - params_.pusher_radius_m;
  double radius = params_.pusher_radius_m;
  if (out.initial_gap_m < 0.0) {
    if (-out.initial_gap_m > params_.max_initial_penetration_m) {
      std::ostringstream s;
      s << "the pusher starts " << -out.initial_gap_m * 1e3 << " mm inside the object (more than "
        << params_.max_initial_penetration_m * 1e3 << " mm): wrong shape or misaligned streams?";
      Invalid(s.str());
    }
    if (params_.absorb_initial_penetration) radius = start.signed_distance_m;
  }

  // the solver state of this call (the model stays const): exact physics on a uniform table, μ_s = μ_k at the rod
  const mechanics::FrictionCoefficients mu_rod{params_.mu_finger_static, params_.mu_finger};
  std::optional<sim::ExactSlidingPhysics> exact;
  if (params_.limit_surface == LimitSurfaceKind::kExact) {
    exact.emplace(pressure_O_, sim::TableFriction(mechanics::FrictionCoefficients{1.0, 1.0}), mu_rod);
  }

  Pose2 X_WO = out.X_WO_start;
  double rotation = 0.0;        // predicted, unwrapped [rad]
  bool rod_slipping = false;    // the ellipsoid path's stick/slip state (the exact physics keeps its own)
  // one step of the rod from p0 to p1 (in W): project the object out of the rod along the contact normal
  auto step = [&](const Eigen::Vector2d& p0_W, const Eigen::Vector2d& p1_W) {
    ++out.steps;
    const RodContact c = Contact(outline_O_, X_WO.TransformToChild(p1_W));
    const double depth = radius - c.signed_distance_m;
    if (depth <= 0.0) return;
    // the recorded tangential motion, and exactly the normal motion that leaves the rod touching
    const Eigen::Vector2d d_O = X_WO.RotateToChild(p1_W - p0_W);
    const Eigen::Vector2d v_F_O = d_O - d_O.dot(c.n_in_O) * c.n_in_O + depth * c.n_in_O;
    Twist2 V_WO_O;
    bool slipping = false;
    if (exact) {
      const sim::ContactSolution sol = exact->Solve(X_WO, c.p_OC, c.n_in_O, v_F_O);
      if (sol.mode == mechanics::ContactMode::kSeparating) return;
      if (!sol.converged) ++out.unconverged_steps;
      V_WO_O = sol.V_WO_O;
      slipping = sol.mode != mechanics::ContactMode::kSticking;
    } else {
      // the ellipsoid lives about the centroid: solve there, then move the twist's reference point to O
      // static friction keeps a stuck rod stuck; once it slips it slides on the kinetic edge (as the exact path)
      const Eigen::Vector2d p_CcC = c.p_OC - p_OCentroid_;
      mechanics::PushResult push = ellipsoid_.CalcPush(
          p_CcC, c.n_in_O, v_F_O, rod_slipping ? params_.mu_finger : params_.mu_finger_static);
      if (!rod_slipping && push.mode != mechanics::ContactMode::kSticking &&
          params_.mu_finger_static > params_.mu_finger) {
        push = ellipsoid_.CalcPush(p_CcC, c.n_in_O, v_F_O, params_.mu_finger);
      }
      if (push.mode == mechanics::ContactMode::kSeparating) {
        rod_slipping = false;
        return;
      }
      rod_slipping = push.mode != mechanics::ContactMode::kSticking;
      const Twist2& Vc = push.V_WO_O;
      V_WO_O = Twist2(Vc.v + Vc.w * Eigen::Vector2d(p_OCentroid_.y(), -p_OCentroid_.x()), Vc.w);
      slipping = push.mode != mechanics::ContactMode::kSticking;
    }
    X_WO = X_WO.Integrate(V_WO_O, 1.0);
    rotation += V_WO_O.w;
    ++out.pushing_steps;
    if (slipping) ++out.slipping_steps;
  };

  // walk the recorded path: merge samples closer than min_step, split segments longer than max_step
  const std::size_t first = Segment(rec.t_pusher_s, out.t_start_s) + 1;
  Eigen::Vector2d p_last_W = p_WP_start;
  const Eigen::Vector2d p_WP_end = PusherAt(rec, out.t_end_s);
  if (params_.record_path) {
    out.path_t_s.push_back(out.t_start_s);
    out.path_X_WO.push_back(X_WO);
  }
  for (std::size_t i = first; i <= rec.p_WP.size(); ++i) {
    const bool last = i == rec.p_WP.size() || rec.t_pusher_s[i] >= out.t_end_s;
    const Eigen::Vector2d& q_W = last ? p_WP_end : rec.p_WP[i];
    const double length = (q_W - p_last_W).norm();
    if (length < params_.min_step_m && !last) continue;
    const int pieces = std::max(1, static_cast<int>(std::ceil(length / params_.max_step_m)));
    for (int k = 1; k <= pieces; ++k) {
      step(p_last_W + (q_W - p_last_W) * (static_cast<double>(k - 1) / pieces),
           p_last_W + (q_W - p_last_W) * (static_cast<double>(k) / pieces));
    }
    out.pusher_path_m += length;
    p_last_W = q_W;
    if (params_.record_path) {
      out.path_t_s.push_back(last ? out.t_end_s : rec.t_pusher_s[i]);
      out.path_X_WO.push_back(X_WO);
    }
    if (last) break;
  }

  out.X_WO_predicted = X_WO;
  const double measured_rotation = MeasuredRotation(rec, out.t_start_s, out.t_end_s);
  out.final_error_m = (X_WO.translation() - out.X_WO_measured.translation()).norm();
  out.final_error_rad = std::abs(rotation - measured_rotation);
  out.measured_displacement_m = (out.X_WO_measured.translation() - out.X_WO_start.translation()).norm();
  out.measured_rotation_rad = std::abs(measured_rotation);
  out.predicted_displacement_m = (X_WO.translation() - out.X_WO_start.translation()).norm();
  out.predicted_rotation_rad = std::abs(rotation);
  return out;
}

ReplaySummary Summarize(const std::vector<PushReplayResult>& results) {
  ReplaySummary s;
  s.count = static_cast<int>(results.size());
  if (results.empty()) return s;
  std::vector<double> mm, deg;
  for (const PushReplayResult& r : results) {
    mm.push_back(r.final_error_m * 1e3);
    deg.push_back(r.final_error_rad * kRadToDeg);
    s.mean_measured_displacement_mm += r.measured_displacement_m * 1e3;
    s.mean_measured_rotation_deg += r.measured_rotation_rad * kRadToDeg;
  }
  const double n = static_cast<double>(results.size());
  for (std::size_t i = 0; i < results.size(); ++i) {
    s.mean_final_error_mm += mm[i] / n;
    s.mean_final_error_deg += deg[i] / n;
  }
  s.mean_measured_displacement_mm /= n;
  s.mean_measured_rotation_deg /= n;
  s.median_final_error_mm = Median(mm);
  s.median_final_error_deg = Median(deg);
  return s;
}

std::string ShapeFromFileName(const std::string& path) {
  const std::string base = std::filesystem::path(path).filename().string();
  const std::size_t at = base.find("shape=");
  if (at != std::string::npos) {
    const std::size_t begin = at + 6;
    const std::size_t end = base.find('_', begin);
    if (end != std::string::npos && end > begin) return base.substr(begin, end - begin);
  }
  Invalid("cannot tell the shape from the file name '" + base + "' (expected 'shape=<name>_')");
}

FileReplay ReplayMitFile(const std::string& path, const std::map<std::string, geometry::Polygon>& outlines_O,
                         const PushReplayParams& params) {
  FileReplay f;
  f.path = path;
  try {
    f.shape = ShapeFromFileName(path);
    const auto outline = outlines_O.find(f.shape);
    if (outline == outlines_O.end()) Invalid("unknown shape '" + f.shape + "' (not in the shapes file)");
    const PushReplayModel model(outline->second, params);
    const PushRecording recording = RecordingFromMitFile(ReadMitPushFile(path));
    f.dropped_samples = recording.dropped_samples;
    f.result = model.Replay(recording);
  } catch (const std::exception& e) {
    // one line per file: the reader's messages already name the file, the others get its name here
    const std::string what = e.what();
    f.error = what.rfind(path, 0) == 0 ? what : path + ": " + what;
    f.result.reset();
  }
  return f;
}

std::vector<FileReplay> ReplayMitFiles(const std::vector<std::string>& paths,
                                       const std::map<std::string, geometry::Polygon>& outlines_O,
                                       const PushReplayParams& params) {
  std::vector<FileReplay> out;
  out.reserve(paths.size());
  for (const std::string& path : paths) out.push_back(ReplayMitFile(path, outlines_O, params));
  return out;
}

MuCalibration CalibrateMuFinger(const std::vector<ReplayCase>& cases, const std::vector<double>& mu_grid,
                                const PushReplayParams& params) {
  if (mu_grid.empty()) Invalid("calibration needs at least one mu_finger value");
  if (cases.size() < 2) Invalid("calibration needs at least 2 recordings, got " + std::to_string(cases.size()));
  for (const ReplayCase& c : cases) {
    if (c.outline_O == nullptr || c.recording == nullptr) Invalid("calibration case '" + c.name + "' is empty");
  }
  MuCalibration cal;
  cal.mu_grid = mu_grid;
  const std::size_t n = cases.size();
  // every case at every μ: results[k][i]; the per-case cost e_pos/1 mm + e_ang/1°
  std::vector<std::vector<PushReplayResult>> results(mu_grid.size());
  std::vector<std::vector<double>> cost(mu_grid.size(), std::vector<double>(n));
  for (std::size_t k = 0; k < mu_grid.size(); ++k) {
    PushReplayParams p = params;
    p.mu_finger = mu_grid[k];
    p.mu_finger_static = mu_grid[k] * params.mu_finger_static / std::max(params.mu_finger, 1e-300);
    std::map<const geometry::Polygon*, PushReplayModel> models;
    for (std::size_t i = 0; i < n; ++i) {
      auto model = models.find(cases[i].outline_O);
      if (model == models.end()) model = models.emplace(cases[i].outline_O, PushReplayModel(*cases[i].outline_O, p)).first;
      results[k].push_back(model->second.Replay(*cases[i].recording));
      cost[k][i] = results[k][i].final_error_m * 1e3 + results[k][i].final_error_rad * kRadToDeg;
    }
  }
  // argmin of the summed cost, leaving out case `skip` (n: none); strict < keeps the smaller μ on ties
  auto best = [&](std::size_t skip) {
    std::size_t arg = 0;
    double lowest = std::numeric_limits<double>::infinity();
    for (std::size_t k = 0; k < mu_grid.size(); ++k) {
      double sum = 0.0;
      for (std::size_t i = 0; i < n; ++i) {
        if (i != skip) sum += cost[k][i];
      }
      if (sum < lowest) {
        lowest = sum;
        arg = k;
      }
    }
    return arg;
  };
  for (std::size_t k = 0; k < mu_grid.size(); ++k) {
    double sum = 0.0;
    for (double c : cost[k]) sum += c;
    cal.objective.push_back(sum / static_cast<double>(n));
  }
  const std::size_t k_best = best(n);
  cal.mu_best = mu_grid[k_best];
  cal.best_results = results[k_best];
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t k = best(i);
    cal.loo_mu.push_back(mu_grid[k]);
    cal.loo_results.push_back(results[k][i]);
  }
  return cal;
}

}  // namespace oms::prediction
