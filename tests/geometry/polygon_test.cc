#include "oms/geometry/polygon.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace oms::geometry {
namespace {

using ::testing::HasSubstr;
using V = Eigen::Vector2d;

// an L: the unit square [0,2]×[0,2] minus the top-right quadrant [1,2]×[1,2]
Polygon LShape() { return Polygon({V(0, 0), V(2, 0), V(2, 1), V(1, 1), V(1, 2), V(0, 2)}); }

// a U-like notch: [0,3]×[0,2] with the slot [1,2]×[1,2] cut from the top
Polygon Notch() { return Polygon({V(0, 0), V(3, 0), V(3, 2), V(2, 2), V(2, 1), V(1, 1), V(1, 2), V(0, 2)}); }

std::string ThrowMessage(const std::vector<V>& v) {
  try {
    Polygon p(v);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "no throw";
}

// distance from q to segment ab
double SegmentDistance(const V& a, const V& b, const V& q) {
  const V e = b - a;
  const double s = std::clamp((q - a).dot(e) / e.squaredNorm(), 0.0, 1.0);
  return (a + s * e - q).norm();
}

double BoundaryDistance(const Polygon& p, const V& q) {
  double d = INFINITY;
  for (int i = 0; i < p.size(); ++i) d = std::min(d, SegmentDistance(p.vertex(i), p.vertex(i + 1), q));
  return d;
}

TEST(Polygon, RectangleAreaCentroid) {
  const Polygon r = Polygon::Rectangle(0.3, 0.2, V(1.0, -2.0));
  EXPECT_NEAR(r.Area(), 0.06, 1e-15);
  EXPECT_NEAR(r.Centroid().x(), 1.0, 1e-14);
  EXPECT_NEAR(r.Centroid().y(), -2.0, 1e-14);
  EXPECT_TRUE(r.IsConvex());
  const auto [lo, hi] = r.Bounds();
  EXPECT_NEAR(lo.x(), 0.85, 1e-15);
  EXPECT_NEAR(hi.y(), -1.9, 1e-15);
}

TEST(Polygon, LShapeAreaCentroid) {
  // three unit squares with centres (0.5,0.5), (1.5,0.5), (0.5,1.5): centroid (5/6, 5/6)
  const Polygon l = LShape();
  EXPECT_NEAR(l.Area(), 3.0, 1e-14);
  EXPECT_NEAR(l.Centroid().x(), 5.0 / 6.0, 1e-14);
  EXPECT_NEAR(l.Centroid().y(), 5.0 / 6.0, 1e-14);
  EXPECT_FALSE(l.IsConvex());
}

TEST(Polygon, ClockwiseInputIsReversed) {
  const Polygon cw({V(0, 0), V(0, 1), V(2, 1), V(2, 0)});
  EXPECT_NEAR(cw.Area(), 2.0, 1e-15);  // positive: counter-clockwise now
  EXPECT_EQ(cw.vertex(0), V(2, 0));    // reversed order
  EXPECT_EQ(cw.vertex(1), V(2, 1));
  EXPECT_EQ(cw.vertex(-1), V(0, 0));   // modulo indexing, also negative
  EXPECT_EQ(cw.vertex(5), V(2, 1));
  EXPECT_NEAR(cw.Centroid().x(), 1.0, 1e-15);
  EXPECT_NEAR(cw.Centroid().y(), 0.5, 1e-15);
}

TEST(Polygon, Contains) {
  const Polygon r = Polygon::Rectangle(2.0, 2.0);
  EXPECT_TRUE(r.Contains(V(0.2, -0.3)));
  EXPECT_FALSE(r.Contains(V(1.2, 0.0)));
  EXPECT_TRUE(r.Contains(V(1.0, 0.3)));   // on an edge
  EXPECT_TRUE(r.Contains(V(-1.0, -1.0))); // on a vertex
  const Polygon n = Notch();
  EXPECT_FALSE(n.Contains(V(1.5, 1.5)));  // in the slot
  EXPECT_TRUE(n.Contains(V(1.5, 0.5)));   // below the slot
  EXPECT_TRUE(n.Contains(V(0.5, 1.5)));   // left prong
  EXPECT_TRUE(n.Contains(V(2.5, 1.5)));   // right prong
  EXPECT_TRUE(n.Contains(V(1.5, 1.0)));   // slot bottom edge
  EXPECT_TRUE(n.Contains(V(2.0, 1.5)));   // slot wall
  EXPECT_FALSE(n.Contains(V(1.5, 2.0)));  // across the slot opening: outside
  EXPECT_FALSE(n.Contains(V(-0.1, 1.0)));
}

TEST(Polygon, NearestBoundaryPointHandCases) {
  const Polygon r = Polygon::Rectangle(2.0, 2.0);
  // outside, facing the +x edge
  BoundaryPoint b = r.NearestBoundaryPoint(V(3.0, 0.5));
  EXPECT_NEAR(b.distance, 2.0, 1e-15);
  EXPECT_NEAR(b.point.x(), 1.0, 1e-15);
  EXPECT_NEAR(b.point.y(), 0.5, 1e-15);
  EXPECT_NEAR(b.normal.x(), 1.0, 1e-15);
  EXPECT_NEAR(b.normal.y(), 0.0, 1e-15);
  EXPECT_FALSE(b.inside);
  EXPECT_GT(b.edge_param, 0.0);
  EXPECT_LT(b.edge_param, 1.0);
  // inside, nearest the −y edge: normal still outward
  b = r.NearestBoundaryPoint(V(0.1, -0.8));
  EXPECT_NEAR(b.distance, 0.2, 1e-15);
  EXPECT_NEAR(b.normal.y(), -1.0, 1e-15);
  EXPECT_TRUE(b.inside);
  // outside a corner: the vertex, normal pointing to the query
  b = r.NearestBoundaryPoint(V(2.0, 2.0));
  EXPECT_NEAR(b.distance, std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(b.point.x(), 1.0, 1e-15);
  EXPECT_NEAR(b.point.y(), 1.0, 1e-15);
  EXPECT_NEAR(b.normal.x(), std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(b.normal.y(), std::sqrt(0.5), 1e-15);
  // on a vertex: the mean of the two edge normals
  b = r.NearestBoundaryPoint(V(-1.0, 1.0));
  EXPECT_NEAR(b.distance, 0.0, 1e-15);
  EXPECT_NEAR(b.normal.x(), -std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(b.normal.y(), std::sqrt(0.5), 1e-15);
  // inside an L, nearest the reflex vertex (1,1): outward normal points from the query to the vertex
  b = LShape().NearestBoundaryPoint(V(0.8, 0.8));
  EXPECT_NEAR(b.distance, std::sqrt(0.08), 1e-14);
  EXPECT_NEAR(b.normal.x(), std::sqrt(0.5), 1e-14);
  EXPECT_NEAR(b.normal.y(), std::sqrt(0.5), 1e-14);
  EXPECT_TRUE(b.inside);
}

TEST(Polygon, NearestBoundaryPointProperty) {
  // random queries against a non-convex polygon: the point is on the boundary, nothing sampled is closer, and the
  // normal is outward (a small step along it from an edge point leaves the polygon)
  const Polygon n = Notch();
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> ux(-1.0, 4.0), uy(-1.0, 3.0);
  std::vector<V> samples;
  for (int i = 0; i < n.size(); ++i) {
    for (int k = 0; k < 400; ++k) samples.push_back(n.vertex(i) + (k / 400.0) * (n.vertex(i + 1) - n.vertex(i)));
  }
  for (int trial = 0; trial < 300; ++trial) {
    const V q(ux(rng), uy(rng));
    const BoundaryPoint b = n.NearestBoundaryPoint(q);
    EXPECT_NEAR(BoundaryDistance(n, b.point), 0.0, 1e-12);
    EXPECT_NEAR((b.point - q).norm(), b.distance, 1e-12);
    for (const V& s : samples) ASSERT_GE((s - q).norm(), b.distance - 1e-12);
    EXPECT_EQ(b.inside, n.Contains(q));
    EXPECT_NEAR(b.normal.norm(), 1.0, 1e-12);
    if (b.edge_param > 1e-3 && b.edge_param < 1.0 - 1e-3) {
      EXPECT_FALSE(n.Contains(b.point + 1e-6 * b.normal));
      EXPECT_TRUE(n.Contains(b.point - 1e-6 * b.normal));
    }
  }
}

// The point of a given edge nearest a query: on that edge even where another lies nearer (a finger inside a believed
// outline larger than the real one, near a corner), agreeing with NearestBoundaryPoint where that edge is the nearest,
// and against 400 samples along the edge for random queries.
TEST(Polygon, NearestPointOnEdge) {
  const Polygon r = Polygon::Rectangle(2.0, 2.0);  // edges: 0 −y, 1 +x, 2 +y, 3 −x
  // inside near the (+x, +y) corner, a little nearer +y: the nearest edge is +y, the +x face's point is (1, 0.75)
  const V q(0.74, 0.75);
  EXPECT_EQ(r.NearestBoundaryPoint(q).edge, 2);
  BoundaryPoint b = r.NearestPointOnEdge(q, 1);
  EXPECT_EQ(b.edge, 1);
  EXPECT_NEAR(b.point.x(), 1.0, 1e-15);
  EXPECT_NEAR(b.point.y(), 0.75, 1e-15);
  EXPECT_NEAR(b.distance, 0.26, 1e-15);
  EXPECT_NEAR(b.normal.x(), 1.0, 1e-15);
  EXPECT_NEAR(b.normal.y(), 0.0, 1e-15);
  EXPECT_TRUE(b.inside);
  EXPECT_NEAR(b.edge_param, 0.875, 1e-15);
  // index modulo the size, and beyond the edge's end: its end vertex, the edge's own normal
  b = r.NearestPointOnEdge(V(3.0, 2.0), 1 + 4 * 3);
  EXPECT_EQ(b.edge, 1);
  EXPECT_NEAR(b.point.y(), 1.0, 1e-15);
  EXPECT_NEAR(b.edge_param, 1.0, 1e-15);
  EXPECT_NEAR(b.distance, std::sqrt(5.0), 1e-15);
  EXPECT_NEAR(b.normal.x(), 1.0, 1e-15);
  EXPECT_FALSE(b.inside);
  EXPECT_EQ(r.NearestPointOnEdge(q, -3).edge, 1);
  // ContactPoint: the given face, or without one (−1) the nearest edge
  EXPECT_EQ(r.ContactPoint(q, 1).edge, 1);
  EXPECT_NEAR(r.ContactPoint(q, 1).distance, 0.26, 1e-15);
  EXPECT_EQ(r.ContactPoint(q, -1).edge, 2);
  EXPECT_NEAR(r.ContactPoint(q, -1).distance, 0.25, 1e-15);
  const Polygon n = Notch();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ux(-1.0, 4.0), uy(-1.0, 3.0);
  for (int trial = 0; trial < 200; ++trial) {
    const V p(ux(rng), uy(rng));
    const int e = trial % n.size();
    const BoundaryPoint on = n.NearestPointOnEdge(p, e);
    double best = 1e9;
    for (int k = 0; k <= 400; ++k) {
      best = std::min(best, (n.vertex(e) + (k / 400.0) * (n.vertex(e + 1) - n.vertex(e)) - p).norm());
    }
    EXPECT_LE(on.distance, best + 1e-12);
    EXPECT_GE(on.distance, best - 0.01);  // the samples are 400 per edge
    EXPECT_EQ(on.inside, n.Contains(p));
    const BoundaryPoint nearest = n.NearestBoundaryPoint(p);
    if (nearest.edge == e && nearest.edge_param > 0.0 && nearest.edge_param < 1.0) {
      EXPECT_NEAR((on.point - nearest.point).norm(), 0.0, 1e-12);
    }
  }
}

TEST(Polygon, IntersectRayFromInside) {
  const Polygon r = Polygon::Rectangle(2.0, 1.0);
  auto hit = r.IntersectRay(V(0, 0), V(3.0, 0.0));  // non-unit direction
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->t, 1.0, 1e-15);
  EXPECT_NEAR(hit->point.x(), 1.0, 1e-15);
  EXPECT_NEAR(hit->normal.x(), 1.0, 1e-15);
  hit = r.IntersectRay(V(0, 0), V(1.0, 1.0));  // exits through the top edge y = 0.5
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->t, 0.5 * std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(hit->point.y(), 0.5, 1e-15);
  EXPECT_NEAR(hit->normal.y(), 1.0, 1e-15);
  hit = r.IntersectRay(V(0.2, -0.1), V(-1.0, 0.0));
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->t, 1.2, 1e-15);
}

TEST(Polygon, IntersectRayMissesAndEnters) {
  const Polygon r = Polygon::Rectangle(2.0, 1.0);
  EXPECT_FALSE(r.IntersectRay(V(3, 0), V(1, 0)).has_value());  // pointing away
  EXPECT_FALSE(r.IntersectRay(V(3, 2), V(0, 1)).has_value());  // passes beside
  EXPECT_FALSE(r.IntersectRay(V(-3, 0.6), V(1, 0)).has_value());  // parallel above
  const auto hit = r.IntersectRay(V(-3, 0), V(1, 0));  // from outside: the entry point
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->t, 2.0, 1e-15);
  EXPECT_NEAR(hit->normal.x(), -1.0, 1e-15);
}

TEST(Polygon, IntersectRayNonConvexFirstCrossing) {
  // a ray along y = 1.5 from the left prong crosses the slot walls x = 1 (exit), x = 2 (re-entry), x = 3 (exit)
  const Polygon n = Notch();
  const auto hit = n.IntersectRay(V(0.5, 1.5), V(1, 0));
  ASSERT_TRUE(hit.has_value());
  EXPECT_NEAR(hit->t, 0.5, 1e-15);
  EXPECT_NEAR(hit->point.x(), 1.0, 1e-15);
  EXPECT_NEAR(hit->normal.x(), 1.0, 1e-15);  // the left prong's right wall faces +x
  const auto hit2 = n.IntersectRay(V(1.5, 1.5), V(1, 0));  // from inside the slot: enters the right prong
  ASSERT_TRUE(hit2.has_value());
  EXPECT_NEAR(hit2->t, 0.5, 1e-15);
  EXPECT_NEAR(hit2->normal.x(), -1.0, 1e-15);
}

TEST(Polygon, IntersectRayAgreesWithMarching) {
  // the exit distance from random interior points matches the first sample at which Contains becomes false
  const Polygon l = LShape();
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0.0, 2.0), ang(-M_PI, M_PI);
  for (int trial = 0; trial < 100; ++trial) {
    const V o(u(rng), u(rng));
    if (!l.Contains(o) || l.NearestBoundaryPoint(o).distance < 1e-3) continue;
    const double a = ang(rng);
    const V d(std::cos(a), std::sin(a));
    const auto hit = l.IntersectRay(o, d);
    ASSERT_TRUE(hit.has_value());
    double t = 0.0;
    while (l.Contains(o + t * d)) t += 1e-4;
    EXPECT_NEAR(hit->t, t, 2e-4);
  }
}

TEST(Polygon, ConvexHullContainsAllPoints) {
  std::mt19937_64 rng(1234);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<V> pts;
    for (int i = 0; i < 50; ++i) pts.emplace_back(g(rng), g(rng));
    const Polygon h = Polygon::ConvexHull(pts);
    EXPECT_TRUE(h.IsConvex());
    EXPECT_GT(h.Area(), 0.0);
    for (const V& p : pts) EXPECT_TRUE(h.Contains(p) || h.NearestBoundaryPoint(p).distance < 1e-12);
    // every hull vertex is one of the input points
    for (const V& v : h.vertices()) EXPECT_NE(std::find(pts.begin(), pts.end(), v), pts.end());
  }
  // collinear points are dropped
  const Polygon sq = Polygon::ConvexHull({V(0, 0), V(1, 0), V(2, 0), V(2, 2), V(0, 2), V(1, 1), V(0, 1)});
  EXPECT_EQ(sq.size(), 4);
  EXPECT_NEAR(sq.Area(), 4.0, 1e-15);
}

TEST(Polygon, Translated) {
  const Polygon l = LShape().Translated(V(1.0, -1.0));
  EXPECT_NEAR(l.Area(), 3.0, 1e-14);
  EXPECT_NEAR(l.Centroid().x(), 5.0 / 6.0 + 1.0, 1e-14);
  EXPECT_NEAR(l.Centroid().y(), 5.0 / 6.0 - 1.0, 1e-14);
}

TEST(Polygon, Throws) {
  EXPECT_THAT(ThrowMessage({V(0, 0), V(1, 0)}), HasSubstr("at least 3 vertices, got 2"));
  EXPECT_THAT(ThrowMessage({V(0, 0), V(1, 1), V(1, 0), V(0, 1)}), HasSubstr("self-intersecting"));
  EXPECT_THAT(ThrowMessage({V(0, 0), V(2, 1), V(2, 0), V(0, 3)}), HasSubstr("self-intersecting"));
  EXPECT_THAT(ThrowMessage({V(0, 0), V(NAN, 0), V(1, 1)}), HasSubstr("not finite"));
  EXPECT_THAT(ThrowMessage({V(0, 0), V(1, 1), V(2, 2)}), HasSubstr("self-intersecting"));  // folds back on itself
  EXPECT_THAT(ThrowMessage({V(0, 0), V(1, 0), V(1, 0), V(0, 1)}), HasSubstr("repeated consecutive"));
  try {
    Polygon::ConvexHull({V(0, 0), V(1, 1), V(2, 2), V(3, 3)});
    ADD_FAILURE() << "collinear hull did not throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("do not span an area"));
  }
  try {
    Polygon::Rectangle(-1.0, 1.0);
    ADD_FAILURE() << "negative rectangle did not throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("lx=-1"));
  }
  try {
    (void)Polygon::Rectangle(1.0, 1.0).IntersectRay(V(0, 0), V(0, 0));
    ADD_FAILURE() << "zero ray direction did not throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("non-zero direction"));
  }
}

}  // namespace
}  // namespace oms::geometry
