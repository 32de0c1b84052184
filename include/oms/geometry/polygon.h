#pragma once

#include <optional>
#include <vector>

#include <Eigen/Core>

namespace oms::geometry {

/// Nearest point of a polygon's boundary to a query point, with the outward unit normal there.
struct BoundaryPoint {
  Eigen::Vector2d point = Eigen::Vector2d::Zero();   ///< nearest boundary point [m], polygon frame
  Eigen::Vector2d normal = Eigen::Vector2d::Zero();  ///< outward unit normal of the edge (at a vertex: the
                                                     ///< normalized direction from the point to the query, or
                                                     ///< the mean of the two edge normals if the query is on it)
  int edge = -1;              ///< index i of edge (v_i, v_{i+1})
  double edge_param = 0.0;    ///< position along the edge in [0, 1]
  double distance = 0.0;      ///< unsigned distance from the query [m]
  bool inside = false;        ///< whether the query point lies inside the polygon
};

/// A ray hitting a polygon's boundary.
struct RayHit {
  double t = 0.0;  ///< distance along the (unit) ray direction [m]
  Eigen::Vector2d point = Eigen::Vector2d::Zero();
  Eigen::Vector2d normal = Eigen::Vector2d::Zero();  ///< outward unit normal of the hit edge
  int edge = -1;
};

/// A simple polygon (convex or not) in the plane, vertices stored counter-clockwise. Used for support regions
/// (the object–table contact) and for the object's outline seen from above. Coordinates in the frame of the
/// owner (usually O, the object frame), metres.
class Polygon {
 public:
  /// @throws std::invalid_argument with fewer than 3 vertices, non-finite coordinates, zero area, repeated
  /// consecutive vertices, or self-intersecting edges. Clockwise input is reversed to counter-clockwise.
  explicit Polygon(std::vector<Eigen::Vector2d> vertices);

  /// Axis-aligned rectangle of size lx × ly [m] centred at `center`.
  static Polygon Rectangle(double lx, double ly, const Eigen::Vector2d& center = Eigen::Vector2d::Zero());
  /// Convex hull of a point set (Andrew's monotone chain); collinear points are dropped.
  /// @throws std::invalid_argument if the points do not span an area.
  static Polygon ConvexHull(const std::vector<Eigen::Vector2d>& points);

  const std::vector<Eigen::Vector2d>& vertices() const { return vertices_; }
  int size() const { return static_cast<int>(vertices_.size()); }
  const Eigen::Vector2d& vertex(int i) const;  ///< index taken modulo size()

  double Area() const;                 ///< [m²], > 0
  Eigen::Vector2d Centroid() const;    ///< area centroid [m]
  bool IsConvex() const;
  /// Axis-aligned bounds: (min, max) corners.
  std::pair<Eigen::Vector2d, Eigen::Vector2d> Bounds() const;

  /// Point-in-polygon (crossing number); points on the boundary count as inside.
  bool Contains(const Eigen::Vector2d& p) const;
  /// Nearest boundary point, outward normal and inside flag for any query point.
  BoundaryPoint NearestBoundaryPoint(const Eigen::Vector2d& p) const;
  /// The point of edge `edge` (v_edge → v_edge+1, index taken modulo size()) nearest p, with that edge's outward
  /// normal and the inside flag: where a finger known to push that face touches it, even where another edge lies
  /// nearer (a believed outline larger than the real one puts the finger inside it, and near a corner the nearest
  /// edge is then the neighbouring face).
  BoundaryPoint NearestPointOnEdge(const Eigen::Vector2d& p, int edge) const;
  /// The contact of a query with a known face: NearestPointOnEdge(p, edge) for edge >= 0, else NearestBoundaryPoint.
  BoundaryPoint ContactPoint(const Eigen::Vector2d& p, int edge) const {
    return edge >= 0 ? NearestPointOnEdge(p, edge) : NearestBoundaryPoint(p);
  }
  /// First boundary crossing of the ray origin + t·dir, t ≥ 0 (dir need not be unit; t is returned for the unit
  /// direction). Edges are tested by the signs of 2D Plücker side products (the seed's Plücker test reduced to
  /// the plane). From inside the polygon this is the exit point. Empty if the ray misses.
  std::optional<RayHit> IntersectRay(const Eigen::Vector2d& origin, const Eigen::Vector2d& dir) const;

  /// The polygon moved by a pure translation.
  Polygon Translated(const Eigen::Vector2d& d) const;

 private:
  // crossing-number parity of a ray towards +x (points on the boundary are not decided here)
  bool CrossingInside(const Eigen::Vector2d& p) const;

  std::vector<Eigen::Vector2d> vertices_;
  // per edge i = (v_i, v_{i+1}), computed once: e_i, 1/|e_i|², outward unit normal
  std::vector<Eigen::Vector2d> edges_;
  std::vector<double> inv_edge_sq_;
  std::vector<Eigen::Vector2d> normals_;
  bool convex_ = false;     // every turn is to the left: inside = behind every edge line
  double tolerance_ = 0.0;  // boundary tolerance: 1e-12 × the bounding-box diagonal [m]
};

}  // namespace oms::geometry
