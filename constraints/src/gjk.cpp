// A second GJK for separated pairs with a convex hull, used where FCL 0.7's answer is provably not
// the distance (its duality gap is open): on hulls with many coplanar vertices (a tessellated
// cylinder's 64-gon cap) FCL's libccd GJK was seen to stop one rim vertex short, 3e-3 m too far,
// at any tolerance and with or without its vertex-neighbour walk. This one stops on the duality
// gap |v|^2 - v.w <= tol |v|^2 (Gilbert, Johnson and Keerthi 1988; van den Bergen 1999).
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "shape_geometry.hpp"

namespace marmot::constraints::detail {

namespace {

/// A vertex of the Minkowski difference A - B, with the points of A and B it comes from (world).
struct Vertex {
  Vec3<double> w, a, b;
};

/// The closest point to the origin of the simplex s (1 to 4 vertices): it is replaced by the
/// smallest sub-simplex holding that point, `lambda` its barycentric weights. Returns false when
/// the origin is inside a tetrahedron (overlap).
bool closest(std::vector<Vertex>& s, std::vector<double>& lambda);

/// Closest point of the segment [p, q] to the origin: weights (1 - t, t).
double segmentParameter(const Vec3<double>& p, const Vec3<double>& q) {
  const Vec3<double> d = q - p;
  const double len2 = d.squaredNorm();
  return len2 > 0.0 ? std::clamp(-p.dot(d) / len2, 0.0, 1.0) : 0.0;
}

/// Closest point of triangle (a, b, c) to the origin as barycentric weights (Ericson, Real-Time
/// Collision Detection, 5.1.5, with the origin as the query point); a degenerate triangle as the
/// best of its edges.
std::array<double, 3> triangleWeights(const Vec3<double>& a, const Vec3<double>& b, const Vec3<double>& c) {
  const Vec3<double> ab = b - a, ac = c - a, ap = -a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return {1, 0, 0};
  const Vec3<double> bp = -b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return {0, 1, 0};
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) {
    const double t = d1 / (d1 - d3);
    return {1 - t, t, 0};
  }
  const Vec3<double> cp = -c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return {0, 0, 1};
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) {
    const double t = d2 / (d2 - d6);
    return {1 - t, 0, t};
  }
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && (d4 - d3) >= 0.0 && (d5 - d6) >= 0.0) {
    const double t = (d4 - d3) / ((d4 - d3) + (d5 - d6));
    return {0, 1 - t, t};
  }
  const double sum = va + vb + vc;
  if (!(sum > 1e-30 * ab.cross(ac).norm() + std::numeric_limits<double>::min())) {
    // Degenerate: the best edge.
    const double t0 = segmentParameter(a, b), t1 = segmentParameter(b, c), t2 = segmentParameter(a, c);
    const double e0 = (a + t0 * (b - a)).norm(), e1 = (b + t1 * (c - b)).norm(), e2 = (a + t2 * (c - a)).norm();
    if (e0 <= e1 && e0 <= e2) return {1 - t0, t0, 0};
    if (e1 <= e2) return {0, 1 - t1, t1};
    return {1 - t2, 0, t2};
  }
  return {va / sum, vb / sum, vc / sum};
}

/// Keeps the vertices of s with a positive weight.
void reduce(std::vector<Vertex>& s, std::vector<double>& lambda, const double* weights) {
  std::vector<Vertex> kept;
  std::vector<double> kept_lambda;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (weights[i] > 0.0) kept.push_back(s[i]), kept_lambda.push_back(weights[i]);
  if (kept.empty()) kept.push_back(s[0]), kept_lambda.push_back(1.0);
  s = std::move(kept);
  lambda = std::move(kept_lambda);
}

bool closest(std::vector<Vertex>& s, std::vector<double>& lambda) {
  switch (s.size()) {
    case 1: lambda = {1.0}; return true;
    case 2: {
      const double t = segmentParameter(s[0].w, s[1].w);
      const double weights[2] = {1 - t, t};
      reduce(s, lambda, weights);
      return true;
    }
    case 3: {
      const std::array<double, 3> weights = triangleWeights(s[0].w, s[1].w, s[2].w);
      reduce(s, lambda, weights.data());
      return true;
    }
    default: {
      // The origin inside the tetrahedron (on the inner side of each face plane): overlap.
      // Otherwise the closest of its four faces.
      const int faces[4][4] = {{0, 1, 2, 3}, {0, 1, 3, 2}, {0, 2, 3, 1}, {1, 2, 3, 0}};
      // A flat tetrahedron (coplanar support points of coplanar faces) holds nothing inside.
      const Vec3<double> e1 = s[1].w - s[0].w, e2 = s[2].w - s[0].w, e3 = s[3].w - s[0].w;
      const double scale = std::max({e1.norm(), e2.norm(), e3.norm()});
      bool inside = std::abs(e1.cross(e2).dot(e3)) > 1e-12 * scale * scale * scale;
      double best = std::numeric_limits<double>::infinity();
      std::vector<Vertex> best_s;
      std::vector<double> best_lambda;
      for (const auto& f : faces) {
        const Vec3<double>&a = s[f[0]].w, &b = s[f[1]].w, &c = s[f[2]].w, &opposite = s[f[3]].w;
        const Vec3<double> n = (b - a).cross(c - a);
        if (n.dot(-a) * n.dot(opposite - a) < 0.0) inside = false;  // origin and opposite on either side
        std::vector<Vertex> face = {s[f[0]], s[f[1]], s[f[2]]};
        std::vector<double> weights;
        closest(face, weights);
        Vec3<double> v = Vec3<double>::Zero();
        for (std::size_t i = 0; i < face.size(); ++i) v += weights[i] * face[i].w;
        if (v.norm() < best) best = v.norm(), best_s = face, best_lambda = weights;
      }
      if (inside) return false;
      s = std::move(best_s);
      lambda = std::move(best_lambda);
      return true;
    }
  }
}

}  // namespace

Vec3<double> supportPoint(const Shape& shape, const Vec3<double>& d) {
  switch (shape.type) {
    case ShapeType::Box: {
      const Vec3<double> h = shape.size / 2;
      return Vec3<double>(d.x() >= 0 ? h.x() : -h.x(), d.y() >= 0 ? h.y() : -h.y(), d.z() >= 0 ? h.z() : -h.z());
    }
    case ShapeType::Cylinder: {
      const double R = shape.size.x(), H = shape.size.y() / 2, rho = std::hypot(d.x(), d.y());
      const Vec3<double> radial = rho > 0.0 ? Vec3<double>(R * d.x() / rho, R * d.y() / rho, 0.0) : Vec3<double>::Zero();
      return radial + Vec3<double>(0.0, 0.0, d.z() >= 0 ? H : -H);
    }
    case ShapeType::Sphere: {
      const double len = d.norm();
      return len > 0.0 ? Vec3<double>(shape.size.x() * d / len) : Vec3<double>::Zero();
    }
    case ShapeType::ConvexHull: {
      const std::vector<Vec3<double>>& v = shape.hull->vertices;
      std::size_t best = 0;
      for (std::size_t i = 1; i < v.size(); ++i)
        if (d.dot(v[i]) > d.dot(v[best])) best = i;
      return v[best];
    }
  }
  return Vec3<double>::Zero();
}

double distanceLowerBound(const Shape& a, const SE3<double>& oMa, const Shape& b, const SE3<double>& oMb,
                          const Vec3<double>& n) {
  const Vec3<double> pa = oMa.act(supportPoint(a, oMa.R.transpose() * n));
  const Vec3<double> pb = oMb.act(supportPoint(b, oMb.R.transpose() * -n));
  return n.dot(pb - pa);
}

std::optional<SignedDistance> gjkDistance(const Shape& a, const SE3<double>& oMa, const Shape& b, const SE3<double>& oMb,
                                          const Vec3<double>& initial, double tolerance) {
  auto support = [&](const Vec3<double>& d) {  // of A - B, in direction d (world)
    Vertex x;
    x.a = oMa.act(supportPoint(a, oMa.R.transpose() * d));
    x.b = oMb.act(supportPoint(b, oMb.R.transpose() * -d));
    x.w = x.a - x.b;
    return x;
  };
  Vec3<double> v = initial.norm() > 0.0 ? initial : Vec3<double>(oMa.p - oMb.p);
  if (!(v.norm() > 0.0)) v = Vec3<double>::UnitX();
  std::vector<Vertex> simplex;
  std::vector<double> lambda;
  for (int iteration = 0; iteration < 200; ++iteration) {
    const Vertex w = support(-v);
    const double vv = v.squaredNorm();
    if (!simplex.empty() && vv - v.dot(w.w) <= tolerance * vv) break;  // duality gap closed
    bool repeated = false;
    for (const Vertex& s : simplex) repeated = repeated || s.w == w.w;
    if (repeated) break;  // no new support point: v is as close as rounding allows
    simplex.push_back(w);
    if (!closest(simplex, lambda)) return std::nullopt;
    Vec3<double> next = Vec3<double>::Zero();
    for (std::size_t i = 0; i < simplex.size(); ++i) next += lambda[i] * simplex[i].w;
    if (!(next.norm() > 0.0)) return std::nullopt;  // touching or overlapping
    if (simplex.size() > 1 && next.squaredNorm() >= vv) break;  // no progress (rounding)
    v = next;
  }
  SignedDistance out;
  for (std::size_t i = 0; i < simplex.size(); ++i) out.point_a += lambda[i] * simplex[i].a, out.point_b += lambda[i] * simplex[i].b;
  const Vec3<double> ab = out.point_b - out.point_a;
  out.distance = ab.norm();
  if (!(out.distance > 0.0)) return std::nullopt;
  out.normal = ab / out.distance;
  return out;
}

}  // namespace marmot::constraints::detail
