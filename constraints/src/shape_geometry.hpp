#pragma once
// Closed-form geometry of the convex primitives (internal to constraints/): the nearest surface
// point to a point, and the Newton polish of a nearest-point pair that FCL's GJK found.

#include <optional>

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

/// Distance between the segments [p0, p1] and [q0, q1] (either may be a point).
double segmentDistance(const Vec3<double>& p0, const Vec3<double>& p1, const Vec3<double>& q0, const Vec3<double>& q1);

/// GJK's nearest points on curved shapes are only good to ~1e-7 m even at a 1e-15 tolerance (the
/// distance converges quadratically, the points linearly), and the normal (pB - pA) / d carries
/// that error divided by d: the distance Jacobian is then noisy at ~1e-6 relative near the margin,
/// enough to stall a solver's stationarity. This refines a separated pair: it reads, from `gjk`'s
/// points, the surface features they lie on (box face / edge / vertex; cylinder side / cap / rim),
/// minimises |pA(s) - pB(t)|^2 over those features' parameters with Newton's method (exact second
/// derivatives), and keeps the result only if it is certified: each point is the exact nearest
/// point of its shape to the other (closed-form projection, pointToShape), which for two convex
/// shapes is the definition of the nearest pair. Returns nullopt when no candidate certifies (the
/// caller keeps GJK's answer). Spheres are not handled here (closed form already).
std::optional<SignedDistance> polishNearestPoints(const Shape& a, const SE3<double>& oMa, const Shape& b,
                                                  const SE3<double>& oMb, const SignedDistance& gjk);

}  // namespace marmot::constraints::detail
