#include "oms/geometry/polygon.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace oms::geometry {
namespace {

// z component of the planar cross product a × b
double Cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

std::string Str(const Eigen::Vector2d& p) {
  std::ostringstream os;
  os << "(" << p.x() << ", " << p.y() << ")";
  return os.str();
}

// sign of the orientation of (a, b, c): +1 left turn, −1 right turn, 0 collinear
int Orientation(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  const double o = Cross(b - a, c - a);
  return (o > 0.0) - (o < 0.0);
}

// whether c, known to be collinear with segment ab, lies on the closed segment
bool OnSegment(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c) {
  return std::min(a.x(), b.x()) <= c.x() && c.x() <= std::max(a.x(), b.x()) && std::min(a.y(), b.y()) <= c.y() &&
         c.y() <= std::max(a.y(), b.y());
}

// closed segments ab and cd share at least one point
bool SegmentsIntersect(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                       const Eigen::Vector2d& d) {
  const int o1 = Orientation(a, b, c), o2 = Orientation(a, b, d);
  const int o3 = Orientation(c, d, a), o4 = Orientation(c, d, b);
  if (o1 != o2 && o3 != o4 && o1 * o2 <= 0 && o3 * o4 <= 0) return true;
  if (o1 == 0 && OnSegment(a, b, c)) return true;
  if (o2 == 0 && OnSegment(a, b, d)) return true;
  if (o3 == 0 && OnSegment(c, d, a)) return true;
  if (o4 == 0 && OnSegment(c, d, b)) return true;
  return false;
}

// twice the signed area (shoelace), taken about the first vertex for accuracy
double TwiceSignedArea(const std::vector<Eigen::Vector2d>& v) {
  double a2 = 0.0;
  for (size_t i = 1; i + 1 < v.size(); ++i) a2 += Cross(v[i] - v[0], v[i + 1] - v[0]);
  return a2;
}

// length scale of a vertex set: the diagonal of its bounding box
double Scale(const std::vector<Eigen::Vector2d>& v) {
  Eigen::Vector2d lo = v[0], hi = v[0];
  for (const auto& p : v) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return (hi - lo).norm();
}

// outward unit normal of edge a→b of a counter-clockwise polygon
Eigen::Vector2d OutwardNormal(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d e = (b - a).normalized();
  return {e.y(), -e.x()};
}

}  // namespace

Polygon::Polygon(std::vector<Eigen::Vector2d> vertices) : vertices_(std::move(vertices)) {
  const int n = size();
  if (n < 3) throw std::invalid_argument("polygon needs at least 3 vertices, got " + std::to_string(n));
  for (int i = 0; i < n; ++i) {
    if (!vertices_[i].allFinite())
      throw std::invalid_argument("polygon vertex " + std::to_string(i) + " is not finite: " + Str(vertices_[i]));
  }
  for (int i = 0; i < n; ++i) {
    if (vertices_[i] == vertices_[(i + 1) % n])
      throw std::invalid_argument("polygon has repeated consecutive vertices " + std::to_string(i) + " and " +
                                  std::to_string((i + 1) % n) + " at " + Str(vertices_[i]));
  }

  // self-intersection: non-adjacent edges must not touch; adjacent edges must not fold back onto each other
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d& a = vertices_[i];
    const Eigen::Vector2d& b = vertices_[(i + 1) % n];
    for (int j = i + 1; j < n; ++j) {
      const Eigen::Vector2d& c = vertices_[j];
      const Eigen::Vector2d& d = vertices_[(j + 1) % n];
      bool bad = false;
      if (j == i + 1) {
        // shared vertex b == c: bad only if d folds back along ab (or a along cd)
        bad = Orientation(a, b, d) == 0 && (OnSegment(a, b, d) || OnSegment(c, d, a));
      } else if ((j + 1) % n == i) {
        // shared vertex d == a
        bad = Orientation(c, d, b) == 0 && (OnSegment(c, d, b) || OnSegment(a, b, c));
      } else {
        bad = SegmentsIntersect(a, b, c, d);
      }
      if (bad)
        throw std::invalid_argument("polygon is self-intersecting: edge " + std::to_string(i) + " " + Str(a) + "-" +
                                    Str(b) + " meets edge " + std::to_string(j) + " " + Str(c) + "-" + Str(d));
    }
  }

  // orientation and area
  const double a2 = TwiceSignedArea(vertices_);
  const double scale = Scale(vertices_);
  if (!(std::abs(a2) > 1e-12 * scale * scale))
    throw std::invalid_argument("polygon has zero area (signed area " + std::to_string(0.5 * a2) + ")");
  if (a2 < 0.0) std::reverse(vertices_.begin(), vertices_.end());

  // per-edge data the queries reuse
  edges_.resize(n);
  inv_edge_sq_.resize(n);
  normals_.resize(n);
  for (int i = 0; i < n; ++i) {
    edges_[i] = vertices_[(i + 1) % n] - vertices_[i];
    inv_edge_sq_[i] = 1.0 / edges_[i].squaredNorm();
    normals_[i] = OutwardNormal(vertices_[i], vertices_[(i + 1) % n]);
  }
  tolerance_ = 1e-12 * scale;
  convex_ = IsConvex();
}

Polygon Polygon::Rectangle(double lx, double ly, const Eigen::Vector2d& center) {
  if (!(lx > 0.0) || !(ly > 0.0) || !std::isfinite(lx) || !std::isfinite(ly))
    throw std::invalid_argument("rectangle sides must be finite and > 0, got lx=" + std::to_string(lx) +
                                ", ly=" + std::to_string(ly));
  const double hx = 0.5 * lx, hy = 0.5 * ly;
  return Polygon({center + Eigen::Vector2d(-hx, -hy), center + Eigen::Vector2d(hx, -hy),
                  center + Eigen::Vector2d(hx, hy), center + Eigen::Vector2d(-hx, hy)});
}

Polygon Polygon::ConvexHull(const std::vector<Eigen::Vector2d>& points) {
  for (size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite())
      throw std::invalid_argument("convex hull point " + std::to_string(i) + " is not finite: " + Str(points[i]));
  }
  std::vector<Eigen::Vector2d> p = points;
  std::sort(p.begin(), p.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  p.erase(std::unique(p.begin(), p.end()), p.end());
  if (p.size() < 3)
    throw std::invalid_argument("convex hull: points do not span an area (" + std::to_string(p.size()) +
                                " distinct points)");

  // monotone chain: lower hull left to right, then upper hull right to left; pop on non-left turns
  std::vector<Eigen::Vector2d> h(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && Cross(h[k - 1] - h[k - 2], p[i] - h[k - 2]) <= 0.0) --k;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, lower = k + 1; i-- > 0;) {
    while (k >= lower && Cross(h[k - 1] - h[k - 2], p[i] - h[k - 2]) <= 0.0) --k;
    h[k++] = p[i];
  }
  h.resize(k - 1);  // the last point repeats the first
  if (h.size() < 3)
    throw std::invalid_argument("convex hull: points do not span an area (all " + std::to_string(p.size()) +
                                " points are collinear)");
  return Polygon(std::move(h));
}

const Eigen::Vector2d& Polygon::vertex(int i) const {
  const int n = size();
  return vertices_[((i % n) + n) % n];
}

double Polygon::Area() const { return 0.5 * TwiceSignedArea(vertices_); }

Eigen::Vector2d Polygon::Centroid() const {
  // sum of triangle (v0, vi, vi+1) centroids weighted by their signed areas
  const Eigen::Vector2d& o = vertices_[0];
  double a2 = 0.0;
  Eigen::Vector2d s = Eigen::Vector2d::Zero();
  for (int i = 1; i + 1 < size(); ++i) {
    const Eigen::Vector2d p = vertices_[i] - o, q = vertices_[i + 1] - o;
    const double w = Cross(p, q);
    a2 += w;
    s += w * (p + q) / 3.0;
  }
  return o + s / a2;
}

bool Polygon::IsConvex() const {
  for (int i = 0; i < size(); ++i) {
    if (Cross(vertex(i + 1) - vertex(i), vertex(i + 2) - vertex(i + 1)) < 0.0) return false;
  }
  return true;
}

std::pair<Eigen::Vector2d, Eigen::Vector2d> Polygon::Bounds() const {
  Eigen::Vector2d lo = vertices_[0], hi = vertices_[0];
  for (const auto& p : vertices_) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  return {lo, hi};
}

bool Polygon::CrossingInside(const Eigen::Vector2d& p) const {
  bool inside = false;
  const int n = size();
  for (int i = 0, j = n - 1; i < n; j = i++) {
    const Eigen::Vector2d& a = vertices_[j];
    const Eigen::Vector2d& b = vertices_[i];
    if ((a.y() > p.y()) != (b.y() > p.y())) {
      const Eigen::Vector2d& e = edges_[j];
      const double x = a.x() + (p.y() - a.y()) * e.x() / e.y();
      if (p.x() < x) inside = !inside;
    }
  }
  return inside;
}

bool Polygon::Contains(const Eigen::Vector2d& p) const {
  // boundary first (within a tiny relative tolerance), then the crossing number of a ray towards +x
  const int n = size();
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d& a = vertices_[i];
    const double s = std::clamp((p - a).dot(edges_[i]) * inv_edge_sq_[i], 0.0, 1.0);
    if ((a + s * edges_[i] - p).squaredNorm() <= tolerance_ * tolerance_) return true;
  }
  return CrossingInside(p);
}

BoundaryPoint Polygon::NearestBoundaryPoint(const Eigen::Vector2d& p) const {
  // closest point over all edges
  BoundaryPoint best;
  double best_sq = std::numeric_limits<double>::infinity();
  const int n = size();
  bool behind_all_edges = true;  // decides inside for a convex polygon, saving the crossing-number pass
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d& a = vertices_[i];
    const Eigen::Vector2d ap = p - a;
    behind_all_edges = behind_all_edges && ap.dot(normals_[i]) <= 0.0;
    const double s = std::clamp(ap.dot(edges_[i]) * inv_edge_sq_[i], 0.0, 1.0);
    const Eigen::Vector2d q = a + s * edges_[i];
    const double d_sq = (p - q).squaredNorm();
    if (d_sq < best_sq) {
      best.point = q;
      best.edge = i;
      best.edge_param = s;
      best_sq = d_sq;
    }
  }
  best.distance = std::sqrt(best_sq);
  best.inside = best.distance <= tolerance_ || (convex_ ? behind_all_edges : CrossingInside(p));

  // outward normal: the edge's inside an edge; at a vertex the direction to (or from) the query
  const int i = best.edge;
  if (best.edge_param > 0.0 && best.edge_param < 1.0) {
    best.normal = normals_[i];
  } else if (best.distance > 0.0) {
    const Eigen::Vector2d u = (p - best.point) / best.distance;
    best.normal = best.inside ? Eigen::Vector2d(-u) : u;
  } else {
    const int v = best.edge_param <= 0.0 ? i : i + 1;  // the vertex the query sits on
    best.normal = (OutwardNormal(vertex(v - 1), vertex(v)) + OutwardNormal(vertex(v), vertex(v + 1))).normalized();
  }
  return best;
}

BoundaryPoint Polygon::NearestPointOnEdge(const Eigen::Vector2d& p, int edge) const {
  const int n = size();
  const int i = ((edge % n) + n) % n;
  const Eigen::Vector2d& a = vertices_[i];
  BoundaryPoint out;
  out.edge = i;
  out.edge_param = std::clamp((p - a).dot(edges_[i]) * inv_edge_sq_[i], 0.0, 1.0);
  out.point = a + out.edge_param * edges_[i];
  out.distance = (p - out.point).norm();
  out.normal = normals_[i];
  out.inside = Contains(p);
  return out;
}

std::optional<RayHit> Polygon::IntersectRay(const Eigen::Vector2d& origin, const Eigen::Vector2d& dir) const {
  if (!origin.allFinite() || !dir.allFinite() || !(dir.norm() > 0.0))
    throw std::invalid_argument("IntersectRay needs a finite origin and a finite non-zero direction, got origin " +
                                Str(origin) + ", dir " + Str(dir));
  const Eigen::Vector2d u = dir.normalized();
  const double tol = tolerance_;
  std::optional<RayHit> best;
  const int n = size();
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d& a = vertices_[i];
    const Eigen::Vector2d& b = vertex(i + 1);
    // 2D Plücker side products: the edge's endpoints on the same strict side of the ray's line → no hit
    const double sa = Cross(u, a - origin), sb = Cross(u, b - origin);
    if ((sa > 0.0 && sb > 0.0) || (sa < 0.0 && sb < 0.0)) continue;
    const Eigen::Vector2d e = b - a;
    const double den = Cross(u, e);
    double t;
    if (den == 0.0) {
      // edge on the ray's line: the nearer endpoint ahead of the origin
      const double ta = (a - origin).dot(u), tb = (b - origin).dot(u);
      if (ta < -tol && tb < -tol) continue;
      t = (ta >= -tol && tb >= -tol) ? std::min(ta, tb) : 0.0;
    } else {
      t = Cross(a - origin, e) / den;
      if (t < -tol) continue;
    }
    t = std::max(t, 0.0);
    if (!best || t < best->t) {
      RayHit hit;
      hit.t = t;
      hit.point = origin + t * u;
      hit.normal = OutwardNormal(a, b);
      hit.edge = i;
      best = hit;
    }
  }
  return best;
}

Polygon Polygon::Translated(const Eigen::Vector2d& d) const {
  std::vector<Eigen::Vector2d> v = vertices_;
  for (auto& p : v) p += d;
  return Polygon(std::move(v));
}

}  // namespace oms::geometry
