#include "shape_geometry.hpp"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <vector>

namespace marmot::constraints::detail {

namespace {

double signOf(double x) { return x < 0.0 ? -1.0 : 1.0; }

/// A piece of a primitive's surface in the shape frame, parametrised by s (0, 1 or 2 values):
/// vertex p = o; edge o + s0 u; face o + s0 u + s1 v; rim (circle) o + r (cos s0 u + sin s0 v);
/// cylinder side r (cos s0 x + sin s0 y) + s1 z. Only the rim and the side are curved, both in s0.
struct Feature {
  enum class Kind { Vertex, Edge, Face, Rim, Side } kind;
  Vec3<double> o = Vec3<double>::Zero(), u = Vec3<double>::UnitX(), v = Vec3<double>::UnitY();
  double r = 0.0;
  /// Bounds of the parameters on the shape (a box around a cap's disc; none for angles).
  double lo[2] = {-kUnbounded, -kUnbounded}, hi[2] = {kUnbounded, kUnbounded};
  static constexpr double kUnbounded = std::numeric_limits<double>::infinity();

  /// True when s is farther than `slack` outside the bounds: Newton is heading for a point of the
  /// feature's unbounded extension, which cannot certify.
  bool outside(const double* s, double slack) const {
    for (int i = 0; i < dim(); ++i)
      if (s[i] < lo[i] - slack || s[i] > hi[i] + slack) return true;
    return false;
  }

  int dim() const {
    switch (kind) {
      case Kind::Vertex: return 0;
      case Kind::Edge:
      case Kind::Rim: return 1;
      case Kind::Face:
      case Kind::Side: return 2;
    }
    return 0;
  }
  bool curved() const { return kind == Kind::Rim || kind == Kind::Side; }

  Vec3<double> point(const double* s) const {
    switch (kind) {
      case Kind::Vertex: return o;
      case Kind::Edge: return o + s[0] * u;
      case Kind::Face: return o + s[0] * u + s[1] * v;
      case Kind::Rim: return o + r * (std::cos(s[0]) * u + std::sin(s[0]) * v);
      case Kind::Side: return Vec3<double>(r * std::cos(s[0]), r * std::sin(s[0]), s[1]);
    }
    return o;
  }
  /// dp/ds_i.
  Vec3<double> tangent(const double* s, int i) const {
    switch (kind) {
      case Kind::Vertex: return Vec3<double>::Zero();
      case Kind::Edge: return u;
      case Kind::Face: return i == 0 ? u : v;
      case Kind::Rim: return r * (-std::sin(s[0]) * u + std::cos(s[0]) * v);
      case Kind::Side:
        return i == 0 ? Vec3<double>(-r * std::sin(s[0]), r * std::cos(s[0]), 0.0) : Vec3<double>::UnitZ();
    }
    return Vec3<double>::Zero();
  }
  /// d^2p/ds0^2 (every other second derivative is zero).
  Vec3<double> curvature(const double* s) const {
    if (kind == Kind::Rim) return -r * (std::cos(s[0]) * u + std::sin(s[0]) * v);
    if (kind == Kind::Side) return Vec3<double>(-r * std::cos(s[0]), -r * std::sin(s[0]), 0.0);
    return Vec3<double>::Zero();
  }
  /// The parameters of the feature point nearest (approximately) to p.
  void initial(const Vec3<double>& p, double* s) const {
    const Vec3<double> d = p - o;
    switch (kind) {
      case Kind::Vertex: break;
      case Kind::Edge: s[0] = d.dot(u); break;
      case Kind::Face: s[0] = d.dot(u), s[1] = d.dot(v); break;
      case Kind::Rim: s[0] = std::atan2(d.dot(v), d.dot(u)); break;
      case Kind::Side: s[0] = std::atan2(p.y(), p.x()), s[1] = p.z(); break;
    }
  }
};

/// The vertices, edges and faces (in that order) of a hull within `tol` of p (shape frame). A face
/// is parametrised by an orthonormal basis of its plane, bounded by its polygon's bounding box.
void hullFeaturesAt(const ConvexHull& hull, const Vec3<double>& p, double tol, std::vector<Feature>& out) {
  using K = Feature::Kind;
  for (const Vec3<double>& v : hull.vertices)
    if ((p - v).norm() <= tol) out.push_back(Feature{K::Vertex, v});
  for (const auto& [i, j] : hull.edges) {
    const Vec3<double>&a = hull.vertices[i], &b = hull.vertices[j];
    if (pointSegmentDistance(p, a, b) > tol) continue;
    Feature f{K::Edge, a, (b - a).normalized()};
    f.lo[0] = 0.0, f.hi[0] = (b - a).norm();
    out.push_back(f);
  }
  for (std::size_t k = 0; k < hull.faces.size(); ++k) {
    const Vec3<double>& n = hull.normals[k];
    if (std::abs(n.dot(p) - hull.offsets[k]) > tol) continue;
    const std::vector<int>& face = hull.faces[k];
    // Within tol of the polygon: inside every edge's half-plane, less tol.
    bool near = true;
    for (std::size_t i = 0; i < face.size() && near; ++i) {
      const Vec3<double>& a = hull.vertices[face[i]];
      const Vec3<double> e = hull.vertices[face[(i + 1) % face.size()]] - a;
      near = e.cross(p - a).dot(n) >= -tol * e.norm();
    }
    if (!near) continue;
    Feature f{K::Face, hull.vertices[face[0]]};
    f.u = (hull.vertices[face[1]] - f.o).normalized();
    f.v = n.cross(f.u);
    f.lo[0] = f.lo[1] = std::numeric_limits<double>::infinity();
    f.hi[0] = f.hi[1] = -std::numeric_limits<double>::infinity();
    for (int i : face) {
      const Vec3<double> d = hull.vertices[i] - f.o;
      f.lo[0] = std::min(f.lo[0], d.dot(f.u)), f.hi[0] = std::max(f.hi[0], d.dot(f.u));
      f.lo[1] = std::min(f.lo[1], d.dot(f.v)), f.hi[1] = std::max(f.hi[1], d.dot(f.v));
    }
    out.push_back(f);
  }
}

/// The features whose closure holds the point p (shape frame) to within `tol`.
std::vector<Feature> featuresAt(const Shape& shape, const Vec3<double>& p, double tol) {
  std::vector<Feature> out;
  using K = Feature::Kind;
  if (shape.type == ShapeType::Box) {
    const Vec3<double> h = shape.size / 2;
    std::vector<int> at;
    for (int i = 0; i < 3; ++i)
      if (std::abs(p[i]) >= h[i] - tol) at.push_back(i);
    const int n = static_cast<int>(at.size());
    // Vertices, then edges, then faces: the caller stops at the first pair that certifies.
    std::vector<int> masks;
    for (int bits = n; bits >= 1; --bits)
      for (int mask = 1; mask < (1 << n); ++mask)
        if (__builtin_popcount(mask) == bits) masks.push_back(mask);
    for (int mask : masks) {
      Feature f{K::Vertex};
      std::vector<int> free_axes;
      bool fixed[3] = {false, false, false};
      for (int j = 0; j < n; ++j)
        if (mask & (1 << j)) fixed[at[j]] = true;
      for (int i = 0; i < 3; ++i) {
        if (fixed[i])
          f.o[i] = signOf(p[i]) * h[i];
        else
          free_axes.push_back(i);
      }
      if (free_axes.size() == 1) f.kind = K::Edge, f.u = Vec3<double>::Unit(free_axes[0]);
      if (free_axes.size() == 2)
        f.kind = K::Face, f.u = Vec3<double>::Unit(free_axes[0]), f.v = Vec3<double>::Unit(free_axes[1]);
      for (std::size_t i = 0; i < free_axes.size(); ++i) f.lo[i] = -h[free_axes[i]], f.hi[i] = h[free_axes[i]];
      out.push_back(f);
    }
  } else if (shape.type == ShapeType::ConvexHull) {
    hullFeaturesAt(*shape.hull, p, tol, out);
  } else if (shape.type == ShapeType::Cylinder) {
    const double R = shape.size.x(), H = shape.size.y() / 2;
    const bool side = std::abs(std::hypot(p.x(), p.y()) - R) <= tol;
    const bool cap = std::abs(std::abs(p.z()) - H) <= tol;
    const Vec3<double> capCentre(0.0, 0.0, signOf(p.z()) * H);
    if (side && cap) out.push_back(Feature{K::Rim, capCentre, Vec3<double>::UnitX(), Vec3<double>::UnitY(), R});
    if (side) {
      Feature f{K::Side, Vec3<double>::Zero(), Vec3<double>::UnitX(), Vec3<double>::UnitY(), R};
      f.lo[1] = -H, f.hi[1] = H;  // s0 is the angle
      out.push_back(f);
    }
    if (cap) {
      Feature f{K::Face, capCentre};
      f.lo[0] = f.lo[1] = -R, f.hi[0] = f.hi[1] = R;
      out.push_back(f);
    }
  }
  return out;
}

/// Largest extent of a shape (sets the feature-detection tolerance). A hull's size is its bounding
/// box, like a box's.
double extent(const Shape& s) {
  return s.type == ShapeType::Cylinder ? std::max(s.size.x(), s.size.y()) : s.size.maxCoeff();
}

/// Minimises |oMa pa(s) - oMb pb(t)|^2 / 2 over (s, t) from the parameters of the given points:
/// Newton with exact second derivatives, eigenvalue-clipped (the pair need not be unique) and a
/// backtracking line search; stops early when the parameters leave the features (by 10 % of the
/// shapes' extents). Returns the two world points.
std::pair<Vec3<double>, Vec3<double>> newtonPair(const Feature& fa, const SE3<double>& oMa, double extent_a,
                                                 const Feature& fb, const SE3<double>& oMb, double extent_b,
                                                 const Vec3<double>& pa0, const Vec3<double>& pb0) {
  const int na = fa.dim(), nb = fb.dim(), n = na + nb;
  double x[4] = {0, 0, 0, 0};
  fa.initial(oMa.actInv(pa0), x);
  fb.initial(oMb.actInv(pb0), x + na);
  auto residual = [&](const double* y) { return Vec3<double>(oMa.act(fa.point(y)) - oMb.act(fb.point(y + na))); };
  if (n == 0) return {oMa.act(fa.point(x)), oMb.act(fb.point(x + na))};
  for (int iteration = 0; iteration < 50; ++iteration) {
    const Vec3<double> r = residual(x);
    Eigen::Matrix<double, 3, Eigen::Dynamic, 0, 3, 4> J(3, n);
    for (int i = 0; i < na; ++i) J.col(i) = oMa.R * fa.tangent(x, i);
    for (int i = 0; i < nb; ++i) J.col(na + i) = -(oMb.R * fb.tangent(x + na, i));
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 4, 4> H = J.transpose() * J;
    if (fa.curved()) H(0, 0) += r.dot(oMa.R * fa.curvature(x));
    if (fb.curved()) H(na, na) -= r.dot(oMb.R * fb.curvature(x + na));
    const Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 4, 1> g = J.transpose() * r;
    // The Newton step where H is safely positive definite (the usual case near a unique pair);
    // otherwise each eigenvalue replaced by its magnitude, floored: a descent direction even where
    // the pair is not unique (parallel features) or the model is concave.
    Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 4, 1> step(n);
    const Eigen::LLT<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 4, 4>> llt(H);
    const double diagonal = H.diagonal().cwiseAbs().maxCoeff();
    if (llt.info() == Eigen::Success && llt.matrixLLT().diagonal().minCoeff() > 1e-6 * std::sqrt(diagonal)) {
      step = -llt.solve(g);
    } else {
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 4, 4>> eig(H);
      const double floor = 1e-12 * std::max(1.0, eig.eigenvalues().cwiseAbs().maxCoeff());
      step.setZero();
      for (int i = 0; i < n; ++i) {
        const auto& e = eig.eigenvectors().col(i);
        step -= e * (e.dot(g) / std::max(std::abs(eig.eigenvalues()[i]), floor));
      }
    }
    // Near the solution f changes by less than its rounding (f - f* ~ |s - s*|^2; r is a
    // difference of points ~|p| from the origin, so f is rounded at ~eps |r| |p|): allow that much,
    // so that the last Newton steps, which fix the points to ~1e-16 m, are taken.
    const double f0 = 0.5 * r.squaredNorm();
    const double slack = 32 * std::numeric_limits<double>::epsilon() *
                         (f0 + r.norm() * (1.0 + oMa.act(fa.point(x)).norm() + oMb.act(fb.point(x + na)).norm()));
    double alpha = 1.0, y[4];
    bool moved = false;
    for (int k = 0; k < 40; ++k, alpha *= 0.5) {
      for (int i = 0; i < n; ++i) y[i] = x[i] + alpha * step[i];
      if (0.5 * residual(y).squaredNorm() <= f0 + slack) {
        moved = true;
        break;
      }
    }
    if (!moved) break;
    double change = 0.0;
    for (int i = 0; i < n; ++i) change = std::max(change, std::abs(y[i] - x[i])), x[i] = y[i];
    if (change < 1e-15) break;
    if (fa.outside(x, 0.1 * extent_a) || fb.outside(x + na, 0.1 * extent_b)) break;
  }
  return {oMa.act(fa.point(x)), oMb.act(fb.point(x + na))};
}

}  // namespace

BoundingCapsule boundingCapsule(const Shape& shape) {
  const Vec3<double>& s = shape.size;
  switch (shape.type) {
    case ShapeType::Cylinder: return {Vec3<double>(0.0, 0.0, 0.5 * s.y()), s.x()};
    case ShapeType::Sphere: return {Vec3<double>::Zero(), s.x()};
    case ShapeType::Box: {
      Eigen::Index longest = 0;
      s.maxCoeff(&longest);
      BoundingCapsule c;
      c.half_axis[longest] = 0.5 * s[longest];
      const Eigen::Index i = (longest + 1) % 3, j = (longest + 2) % 3;
      c.radius = 0.5 * std::hypot(s[i], s[j]);
      return c;
    }
    case ShapeType::ConvexHull: {
      // The axis of the vertices' bounding box along its longest side, through its centre; every
      // vertex lies between the end planes, so its distance to the segment is that to the line.
      // A capsule holding every vertex holds their hull (both are convex).
      const std::vector<Vec3<double>>& v = shape.hull->vertices;
      Vec3<double> lo = v.front(), hi = v.front();
      for (const Vec3<double>& p : v) lo = lo.cwiseMin(p), hi = hi.cwiseMax(p);
      Eigen::Index longest = 0;
      (hi - lo).maxCoeff(&longest);
      BoundingCapsule c;
      c.centre = 0.5 * (lo + hi);
      c.half_axis[longest] = 0.5 * (hi[longest] - lo[longest]);
      const Eigen::Index i = (longest + 1) % 3, j = (longest + 2) % 3;
      for (const Vec3<double>& p : v) c.radius = std::max(c.radius, std::hypot(p[i] - c.centre[i], p[j] - c.centre[j]));
      return c;
    }
  }
  throw std::logic_error("boundingCapsule: unknown shape type");
}

double boundingRadius(const Shape& shape) {
  const Vec3<double>& s = shape.size;
  switch (shape.type) {
    case ShapeType::Box: return 0.5 * s.norm();
    case ShapeType::Cylinder: return std::hypot(s.x(), 0.5 * s.y());
    case ShapeType::Sphere: return s.x();
    case ShapeType::ConvexHull: {
      double r = 0.0;
      for (const Vec3<double>& p : shape.hull->vertices) r = std::max(r, p.norm());
      return r;
    }
  }
  throw std::logic_error("boundingRadius: unknown shape type");
}

double segmentDistance(const Vec3<double>& p0, const Vec3<double>& p1, const Vec3<double>& q0, const Vec3<double>& q1) {
  // Closest points of two segments (Ericson, Real-Time Collision Detection, 5.1.9): minimise
  // |p0 + s d1 - q0 - t d2| over s, t in [0, 1], clamping s, recomputing t, and clamping again.
  const Vec3<double> d1 = p1 - p0, d2 = q1 - q0, r = p0 - q0;
  const double a = d1.squaredNorm(), e = d2.squaredNorm(), f = d2.dot(r);
  constexpr double kPoint = 1e-24;
  double s = 0.0, t = 0.0;
  if (a <= kPoint && e <= kPoint) return r.norm();
  if (a <= kPoint) {
    t = std::clamp(f / e, 0.0, 1.0);
  } else {
    const double c = d1.dot(r);
    if (e <= kPoint) {
      s = std::clamp(-c / a, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = a * e - b * b;
      s = denom > 0.0 ? std::clamp((b * f - c * e) / denom, 0.0, 1.0) : 0.0;  // parallel: any s
      t = (b * s + f) / e;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / a, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / a, 0.0, 1.0);
      }
    }
  }
  return (p0 + s * d1 - q0 - t * d2).norm();
}

PointDistance pointToShape(const Shape& shape, const Vec3<double>& p) {
  switch (shape.type) {
    case ShapeType::Sphere: {
      const double R = shape.size.x(), len = p.norm();
      const Vec3<double> n = len > 0.0 ? Vec3<double>(p / len) : Vec3<double>::UnitZ();
      return {len - R, R * n, n};
    }
    case ShapeType::Box: {
      const Vec3<double> h = shape.size / 2;
      const Vec3<double> clamped = p.cwiseMax(-h).cwiseMin(h);
      const Vec3<double> out = p - clamped;
      if (out.norm() > 0.0) return {out.norm(), clamped, out / out.norm()};
      Eigen::Index i;
      const double depth = (h - p.cwiseAbs()).minCoeff(&i);
      Vec3<double> surface = p, n = Vec3<double>::Zero();
      surface[i] = signOf(p[i]) * h[i];
      n[i] = signOf(p[i]);
      return {-depth, surface, n};
    }
    case ShapeType::Cylinder: {
      const double R = shape.size.x(), H = shape.size.y() / 2;
      const double rho = std::hypot(p.x(), p.y());
      const Vec3<double> u = rho > 0.0 ? Vec3<double>(p.x() / rho, p.y() / rho, 0.0) : Vec3<double>::UnitX();
      const double dr = rho - R, dz = std::abs(p.z()) - H, sz = signOf(p.z());
      const Vec3<double> side(R * u.x(), R * u.y(), p.z()), cap(p.x(), p.y(), sz * H);
      if (dr > 0.0 && dz > 0.0) {  // beyond the rim
        const Vec3<double> rim(R * u.x(), R * u.y(), sz * H);
        return {(p - rim).norm(), rim, (p - rim).normalized()};
      }
      if (dr > 0.0 || (dz <= 0.0 && dr > dz)) return {dr, side, u};
      return {dz, cap, Vec3<double>(0.0, 0.0, sz)};
    }
    case ShapeType::ConvexHull: return pointToHull(*shape.hull, p);
  }
  throw std::logic_error("pointToShape: unknown shape type");
}

std::optional<SignedDistance> polishNearestPoints(const Shape& a, const SE3<double>& oMa, const Shape& b,
                                                  const SE3<double>& oMb, const SignedDistance& gjk) {
  if (!(gjk.distance > 0.0) || a.type == ShapeType::Sphere || b.type == ShapeType::Sphere) return std::nullopt;
  const Vec3<double> la = oMa.actInv(gjk.point_a), lb = oMb.actInv(gjk.point_b);
  const std::vector<Feature> fas = featuresAt(a, la, 1e-5 * extent(a));
  const std::vector<Feature> fbs = featuresAt(b, lb, 1e-5 * extent(b));
  // Certificate tolerance: far below GJK's point error (~1e-7 m), far above Newton's (~1e-15 m).
  const double certify = 1e-11 * std::max({1.0, extent(a), extent(b)});
  // A certified pair is a nearest pair, and all nearest pairs have the same distance: the first
  // one found is the answer (the features come lowest-dimensional first, the cheapest Newton).
  for (const Feature& fa : fas)
    for (const Feature& fb : fbs) {
      const auto [pa, pb] = newtonPair(fa, oMa, extent(a), fb, oMb, extent(b), gjk.point_a, gjk.point_b);
      const double d = (pb - pa).norm();
      if (!(d > 0.0) || d > gjk.distance + 1e-9) continue;
      const PointDistance toA = pointToShape(a, oMa.actInv(pb)), toB = pointToShape(b, oMb.actInv(pa));
      if (!(toA.s > 0.0 && toB.s > 0.0)) continue;
      if ((oMa.act(toA.surface) - pa).norm() > certify || (oMb.act(toB.surface) - pb).norm() > certify) continue;
      return SignedDistance{d, pa, pb, (pb - pa) / d};
    }
  return std::nullopt;
}

}  // namespace marmot::constraints::detail
