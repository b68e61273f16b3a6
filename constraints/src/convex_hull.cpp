// Convex hulls: construction with qhull's reentrant C library, and the exact nearest point of a
// hull to a point (for the sphere closed form and the certification of polishNearestPoints).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <map>
#include <set>
#include <stdexcept>
#include <string>

#include "shape_geometry.hpp"

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

namespace marmot::constraints::detail {

namespace {

/// One qhull run; frees qhull's memory on every path out (qhull reports errors by return code:
/// qh_new_qhull sets up its own setjmp).
class QhullRun {
 public:
  QhullRun() {
    errors_ = open_memstream(&text_, &text_size_);
    qh_zero(&qh_, errors_);
  }
  ~QhullRun() {
    int curlong = 0, totlong = 0;
    qh_freeqhull(&qh_, !qh_ALL);
    qh_memfreeshort(&qh_, &curlong, &totlong);
    if (errors_) std::fclose(errors_);
    std::free(text_);
  }
  QhullRun(const QhullRun&) = delete;
  QhullRun& operator=(const QhullRun&) = delete;

  /// Runs qhull on n 3-d points (x0 y0 z0 x1 ...); returns qhull's exit code (0: success).
  int run(std::vector<double>& coordinates) {
    char flags[] = "qhull";  // the default: merges coplanar facets (C-0), so faces are polygons
    return qh_new_qhull(&qh_, 3, static_cast<int>(coordinates.size() / 3), coordinates.data(), False, flags,
                        nullptr, errors_);
  }
  /// The first line qhull wrote to its error stream.
  std::string message() {
    if (errors_) std::fflush(errors_);
    std::string m = text_ ? std::string(text_, text_size_) : std::string();
    const auto eol = m.find('\n');
    return eol == std::string::npos ? m : m.substr(0, eol);
  }
  qhT* qh() { return &qh_; }

 private:
  qhT qh_;
  FILE* errors_ = nullptr;
  char* text_ = nullptr;
  std::size_t text_size_ = 0;
};

/// Twice the vector area of a polygon, sum of (a - o) x (b - o) over its edges (a, b), o its first
/// vertex: normal to it, counter-clockwise seen from where it points; not normalised.
Vec3<double> areaNormal(const std::vector<Vec3<double>>& v, const std::vector<int>& face) {
  Vec3<double> n = Vec3<double>::Zero();
  const Vec3<double>& o = v[face[0]];
  for (std::size_t i = 1; i + 1 < face.size(); ++i) n += (v[face[i]] - o).cross(v[face[i + 1]] - o);
  return n;
}

}  // namespace

ConvexHull convexHullOf(const std::vector<Vec3<double>>& points) {
  for (std::size_t i = 0; i < points.size(); ++i)
    if (!points[i].allFinite())
      throw std::invalid_argument("point " + std::to_string(i) + " of " + std::to_string(points.size()) +
                                  " is not finite");
  if (points.size() < 4)
    throw std::invalid_argument("fewer than 4 points (" + std::to_string(points.size()) + "): no volume");
  std::vector<double> coordinates;
  coordinates.reserve(3 * points.size());
  for (const Vec3<double>& p : points) coordinates.insert(coordinates.end(), {p.x(), p.y(), p.z()});

  QhullRun qhull;
  if (qhull.run(coordinates) != 0)
    throw std::invalid_argument("the points have no volume (coplanar or collinear; qhull: " + qhull.message() + ")");
  qhT* qh = qhull.qh();

  ConvexHull hull;
  std::map<int, int> index;  // input point id -> hull vertex
  vertexT* vertex;
  FORALLvertices {
    const int id = qh_pointid(qh, vertex->point);
    index[id] = -1;
  }
  for (auto& [id, i] : index) {  // in input order: deterministic
    i = static_cast<int>(hull.vertices.size());
    hull.vertices.push_back(points[id]);
  }
  facetT* facet;
  std::set<std::pair<int, int>> edges;
  FORALLfacets {
    setT* ordered = qh_facet3vertex(qh, facet);  // the facet's vertices in order around it
    std::vector<int> face;
    vertexT** vertexp;
    FOREACHvertex_(ordered) face.push_back(index.at(qh_pointid(qh, vertex->point)));
    qh_settempfree(qh, &ordered);
    const Vec3<double> qhull_normal(facet->normal[0], facet->normal[1], facet->normal[2]);
    Vec3<double> n = areaNormal(hull.vertices, face);
    if (n.dot(qhull_normal) < 0.0) {
      std::reverse(face.begin(), face.end());
      n = -n;
    }
    // A face degenerate to rounding (qhull keeps none, but be safe): its own plane is meaningless.
    n = n.norm() > 0.0 ? Vec3<double>(n.normalized()) : qhull_normal;
    double offset = -std::numeric_limits<double>::infinity();
    for (int i : face) offset = std::max(offset, n.dot(hull.vertices[i]));
    for (std::size_t i = 0; i < face.size(); ++i) {
      const int a = face[i], b = face[(i + 1) % face.size()];
      edges.insert({std::min(a, b), std::max(a, b)});
    }
    hull.faces.push_back(std::move(face));
    hull.normals.push_back(n);
    hull.offsets.push_back(offset);
  }
  hull.edges.assign(edges.begin(), edges.end());
  // Each face plane holds every vertex on or below it (rounding): lift the offset to the highest
  // vertex, so the hull's planes contain every vertex and a vertex is never "outside".
  for (std::size_t f = 0; f < hull.faces.size(); ++f)
    for (const Vec3<double>& v : hull.vertices) hull.offsets[f] = std::max(hull.offsets[f], hull.normals[f].dot(v));
  return hull;
}

double pointSegmentDistance(const Vec3<double>& p, const Vec3<double>& a, const Vec3<double>& b, Vec3<double>* nearest) {
  const Vec3<double> ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  const Vec3<double> q = a + t * ab;
  if (nearest) *nearest = q;
  return (p - q).norm();
}

PointDistance pointToHull(const ConvexHull& hull, const Vec3<double>& p) {
  double best = std::numeric_limits<double>::infinity();
  Vec3<double> surface = p;
  int deepest = -1;
  double highest = -std::numeric_limits<double>::infinity();
  for (std::size_t f = 0; f < hull.faces.size(); ++f) {
    const Vec3<double>& n = hull.normals[f];
    const double h = n.dot(p) - hull.offsets[f];
    if (h > highest) highest = h, deepest = static_cast<int>(f);
    if (h <= 0.0) continue;
    // A face p is above: the nearest point of its polygon to p.
    const std::vector<int>& face = hull.faces[f];
    const Vec3<double> projection = p - h * n;
    bool inside = true;
    for (std::size_t i = 0; i < face.size() && inside; ++i) {
      const Vec3<double>& a = hull.vertices[face[i]];
      const Vec3<double>& b = hull.vertices[face[(i + 1) % face.size()]];
      inside = (b - a).cross(projection - a).dot(n) >= 0.0;
    }
    if (inside) {
      if (h < best) best = h, surface = projection;
      continue;
    }
    for (std::size_t i = 0; i < face.size(); ++i) {
      Vec3<double> q;
      const double d =
          pointSegmentDistance(p, hull.vertices[face[i]], hull.vertices[face[(i + 1) % face.size()]], &q);
      if (d < best) best = d, surface = q;
    }
  }
  if (std::isfinite(best) && best > 0.0) return {best, surface, (p - surface) / best};
  // Inside or on the surface: the nearest face plane.
  const Vec3<double>& n = hull.normals[deepest];
  return {highest, p - highest * n, n};
}

}  // namespace marmot::constraints::detail
