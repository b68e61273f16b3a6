#pragma once
// Closed-form geometry of the convex shapes (internal to constraints/): the nearest surface point
// to a point, and the Newton polish of a nearest-point pair that FCL's GJK found; convex hulls.

#include <optional>
#include <vector>

#include "marmot/constraints/collision_model.hpp"

namespace marmot::constraints::detail {

/// Signed distance from a point p (shape frame) to a shape, the nearest surface point and the
/// outward unit normal there (p = surface + s n). Inside, the nearest face.
struct PointDistance {
  double s;
  Vec3<double> surface, normal;
};
PointDistance pointToShape(const Shape& shape, const Vec3<double>& p);

/// The BoundingCapsule (collision_model.hpp) of a shape.
BoundingCapsule boundingCapsule(const Shape& shape);

/// Radius of a sphere about the shape's origin that contains it.
double boundingRadius(const Shape& shape);

/// The convex hull of points (qhull, reentrant library; convex_hull.cpp). Throws
/// std::invalid_argument saying why for fewer than 4 points, non-finite points, or points without
/// volume.
ConvexHull convexHullOf(const std::vector<Vec3<double>>& points);

/// pointToShape for a convex hull, exact up to rounding: outside, the nearest point of the nearest
/// face visible from p (its projection when that falls inside the face polygon, else the nearest
/// point of the polygon's edges); inside (or on it), minus the distance to the nearest face plane.
PointDistance pointToHull(const ConvexHull& hull, const Vec3<double>& p);

/// Distance from p to the segment [a, b] and the nearest point on it.
double pointSegmentDistance(const Vec3<double>& p, const Vec3<double>& a, const Vec3<double>& b,
                            Vec3<double>* nearest = nullptr);

/// Distance between the segments [p0, p1] and [q0, q1] (either may be a point).
double segmentDistance(const Vec3<double>& p0, const Vec3<double>& p1, const Vec3<double>& q0, const Vec3<double>& q1);

/// A point of the shape (shape frame) maximising d·x: a box's or hull's vertex, a cylinder's rim
/// point, a sphere's surface point.
Vec3<double> supportPoint(const Shape& shape, const Vec3<double>& d);

/// min over a in A, b in B of n·(b - a), for the world direction n: a lower bound of the distance
/// of the separated shapes when n is a unit vector (equal to it along the optimal normal).
double distanceLowerBound(const Shape& a, const SE3<double>& oMa, const Shape& b, const SE3<double>& oMb,
                          const Vec3<double>& n);

/// GJK distance of two shapes (gjk.cpp), its first search direction `initial` (world, a vector of
/// A - B, e.g. pA - pB of an earlier estimate), stopping when the duality gap is below
/// tolerance |v|^2. Exact for polytopes; on curved shapes the points carry GJK's usual error (see
/// polishNearestPoints). nullopt when the shapes touch or overlap.
std::optional<SignedDistance> gjkDistance(const Shape& a, const SE3<double>& oMa, const Shape& b, const SE3<double>& oMb,
                                          const Vec3<double>& initial, double tolerance);

/// GJK's nearest points on curved shapes are only good to ~1e-7 m even at a 1e-15 tolerance (the
/// distance converges quadratically, the points linearly), and the normal (pB - pA) / d carries
/// that error divided by d: the distance Jacobian is then noisy at ~1e-6 relative near the margin,
/// enough to stall a solver's stationarity. This refines a separated pair: it reads, from `gjk`'s
/// points, the surface features they lie on (box or hull face / edge / vertex; cylinder side / cap
/// / rim), minimises |pA(s) - pB(t)|^2 over those features' parameters with Newton's method (exact
/// second derivatives), and keeps the result only if it is certified: each point is the exact
/// nearest point of its shape to the other (closed-form projection, pointToShape), which for two
/// convex shapes is the definition of the nearest pair. Returns nullopt when no candidate certifies (the
/// caller keeps GJK's answer). Spheres are not handled here (closed form already).
std::optional<SignedDistance> polishNearestPoints(const Shape& a, const SE3<double>& oMa, const Shape& b,
                                                  const SE3<double>& oMb, const SignedDistance& gjk);

}  // namespace marmot::constraints::detail
