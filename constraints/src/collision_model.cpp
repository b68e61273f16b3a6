#include "marmot/constraints/collision_model.hpp"

#include <urdf_parser/urdf_parser.h>

#include <cmath>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/narrowphase/collision_object.h>
#include <fcl/narrowphase/distance.h>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <sstream>
#include <tuple>

#include "marmot/dynamics/kinematics.hpp"
#include "mesh_file.hpp"
#include "shape_geometry.hpp"

namespace marmot::constraints {

struct CollisionModel::FclShapes {
  std::vector<std::shared_ptr<fcl::CollisionGeometryd>> shapes;
};

struct CollisionData::FclObjects {
  std::vector<fcl::CollisionObjectd> objects;
};

namespace {

using detail::PointDistance;
using detail::pointToShape;

std::shared_ptr<fcl::CollisionGeometryd> makeFclShape(const Shape& s) {
  switch (s.type) {
    case ShapeType::Box: return std::make_shared<fcl::Boxd>(s.size.x(), s.size.y(), s.size.z());
    case ShapeType::Cylinder: return std::make_shared<fcl::Cylinderd>(s.size.x(), s.size.y());
    case ShapeType::Sphere: return std::make_shared<fcl::Sphered>(s.size.x());
    case ShapeType::ConvexHull: {
      const ConvexHull& hull = *s.hull;
      auto vertices = std::make_shared<const std::vector<fcl::Vector3d>>(hull.vertices.begin(), hull.vertices.end());
      auto faces = std::make_shared<std::vector<int>>();
      for (const std::vector<int>& face : hull.faces) {
        faces->push_back(static_cast<int>(face.size()));
        faces->insert(faces->end(), face.begin(), face.end());
      }
      // throw_if_invalid: a hull that is not watertight would silently lose FCL's support-point
      // walk over vertex neighbours (hulls of more than 32 vertices use it).
      return std::make_shared<fcl::Convexd>(vertices, static_cast<int>(hull.faces.size()),
                                            std::shared_ptr<const std::vector<int>>(std::move(faces)), true);
    }
  }
  throw std::logic_error("makeFclShape: unknown shape type");
}

fcl::Transform3d toFcl(const SE3<double>& m) {
  fcl::Transform3d t = fcl::Transform3d::Identity();
  t.linear() = m.R;
  t.translation() = m.p;
  return t;
}

// FCL 0.7's EPA (signed distance of overlapping shapes) aborts on an assert compiled into
// libfcl.so (ComputeVisiblePatch) for curved shapes at tight tolerances (seen at 1e-8 and below
// for sphere and cylinder pairs), while its GJK distance of separated shapes needs a tight
// tolerance (errors of ~5e-4 m on spheres at 1e-6). So: GJK alone first, at the tight tolerance;
// EPA only for overlapping pairs, at `penetration_tolerance` (no abort in 2 x 20000 random
// overlapping box/cylinder pairs at 1e-6 and 1e-7). The libccd solver throughout (FACTS.md).
fcl::DistanceRequestd distanceRequest(bool signed_distance, double tolerance) {
  return fcl::DistanceRequestd(/*enable_nearest_points=*/true, signed_distance, 0.0, 0.0, tolerance, fcl::GST_LIBCCD);
}

// The distance and its gradient direction from FCL's result; `ca`, `cb` are the shape centres,
// the fallback direction when the nearest points coincide.
SignedDistance fromResult(const fcl::DistanceResultd& r, const Vec3<double>& ca, const Vec3<double>& cb) {
  SignedDistance out;
  out.distance = r.min_distance;
  out.point_a = r.nearest_points[0];
  out.point_b = r.nearest_points[1];
  const Vec3<double> ab = out.point_b - out.point_a;
  const double len = ab.norm();
  // Separated: pB - pA points from A to B. Overlapping: FCL returns pA deep in B and pB deep in A,
  // so pB - pA points from B to A and the sign of the distance flips it back.
  if (len > 1e-12 && std::abs(out.distance) > 0.0) {
    out.normal = (out.distance > 0 ? 1.0 : -1.0) * ab / len;
  } else {
    const Vec3<double> c = cb - ca;
    out.normal = c.norm() > 0.0 ? Vec3<double>(c.normalized()) : Vec3<double>::Zero();
  }
  return out;
}

SignedDistance fclDistance(const fcl::CollisionObjectd& a, const fcl::CollisionObjectd& b, const Vec3<double>& ca,
                           const Vec3<double>& cb, double distance_tolerance, double penetration_tolerance) {
  fcl::DistanceResultd result;
  fcl::distance(&a, &b, distanceRequest(false, distance_tolerance), result);
  if (result.min_distance < 0.0) {  // overlapping: FCL returned -1 without points
    result = fcl::DistanceResultd();
    fcl::distance(&a, &b, distanceRequest(true, penetration_tolerance), result);
  }
  return fromResult(result, ca, cb);
}

// Closed form for a sphere (radius r, world centre c) against shape A at oMa: exact and smooth
// wherever the nearest point is unique, penetration included.
SignedDistance sphereDistance(const Shape& a, const SE3<double>& oMa, double r, const Vec3<double>& c) {
  const PointDistance pd = pointToShape(a, oMa.actInv(c));
  SignedDistance out;
  out.distance = pd.s - r;
  out.normal = oMa.R * pd.normal;
  out.point_a = oMa.act(pd.surface);
  out.point_b = c - r * out.normal;
  return out;
}

SignedDistance pairDistance(const Shape& a, const SE3<double>& oMa, const fcl::CollisionObjectd& fa, const Shape& b,
                            const SE3<double>& oMb, const fcl::CollisionObjectd& fb, double distance_tolerance,
                            double penetration_tolerance, bool exact_nearest_points) {
  if (b.type == ShapeType::Sphere) return sphereDistance(a, oMa, b.size.x(), oMb.p);
  if (a.type == ShapeType::Sphere) {
    SignedDistance swapped = sphereDistance(b, oMb, a.size.x(), oMa.p);
    std::swap(swapped.point_a, swapped.point_b);
    swapped.normal = -swapped.normal;
    return swapped;
  }
  // Accuracy of the points returned, in the world frame (FCL's are: FACTS.md). Separated: certified
  // by polishNearestPoints where it succeeds (box/hull features, cylinder side/cap/rim): exact to
  // ~1e-15 m; otherwise GJK's, exact to rounding for two polytopes (box, hull: GJK ends on the
  // contact features) and ~1e-7 m with a cylinder. Overlapping: EPA's witness points, on the
  // contact features for two polytopes (the Jacobian test holds them to 1e-6), and the depth good
  // to ~penetration_tolerance with a cylinder.
  SignedDistance gjk = fclDistance(fa, fb, oMa.p, oMb.p, distance_tolerance, penetration_tolerance);
  if ((a.type == ShapeType::ConvexHull || b.type == ShapeType::ConvexHull) && gjk.distance > 0.0) {
    // FCL 0.7's GJK can stop early on hulls (gjk.cpp): check its duality gap along its own normal
    // and, where it is open, run ours from FCL's estimate.
    const double gap = gjk.distance - detail::distanceLowerBound(a, oMa, b, oMb, gjk.normal);
    if (gap > 1e-12 * std::max(1.0, gjk.distance))
      if (std::optional<SignedDistance> own = detail::gjkDistance(a, oMa, b, oMb, gjk.point_a - gjk.point_b, 1e-15))
        if (own->distance < gjk.distance) gjk = *own;
  }
  if (exact_nearest_points)
    if (std::optional<SignedDistance> exact = detail::polishNearestPoints(a, oMa, b, oMb, gjk)) return *exact;
  return gjk;
}

void checkDimension(double x, const char* what, const char* shape) {
  if (!(x > 0.0) || !std::isfinite(x))
    throw std::invalid_argument(std::string(shape) + ": " + what + " must be positive and finite, got " +
                                std::to_string(x));
}

/// Shape::convexHull, its errors saying only why.
Shape hullShape(const std::vector<Vec3<double>>& points) {
  Shape s;
  s.type = ShapeType::ConvexHull;
  auto hull = std::make_shared<const ConvexHull>(detail::convexHullOf(points));
  Vec3<double> lo = hull->vertices.front(), hi = lo;
  for (const Vec3<double>& v : hull->vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  s.size = hi - lo;
  s.hull = std::move(hull);
  return s;
}

/// Shape::convexHullOfMesh, its errors saying only why ("cannot be read: ...", "is degenerate: ...").
Shape hullOfMeshFile(const std::string& path, const Vec3<double>& scale) {
  if (!scale.allFinite() || (scale.array() == 0.0).any())
    throw std::invalid_argument("has the scale (" + std::to_string(scale.x()) + ", " + std::to_string(scale.y()) +
                                ", " + std::to_string(scale.z()) + "): it must be finite and nonzero");
  std::vector<Vec3<double>> points;
  try {
    points = detail::readMeshVertices(path);
  } catch (const std::runtime_error& e) {
    throw std::invalid_argument(std::string("cannot be read: ") + e.what());
  }
  for (Vec3<double>& p : points) p = p.cwiseProduct(scale);
  try {
    return hullShape(points);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("is degenerate: ") + e.what());
  }
}

SE3<double> fromPose(const urdf::Pose& pose) {
  const urdf::Rotation& r = pose.rotation;
  const Eigen::Quaterniond quat(r.w, r.x, r.y, r.z);
  return SE3<double>(quat.normalized().toRotationMatrix(), Vec3<double>(pose.position.x, pose.position.y, pose.position.z));
}

FrameIndex bodyFrame(const Model& model, const std::string& link) {
  for (FrameIndex f = 0; f < model.nframes(); ++f)
    if (model.frames[f].type == FrameType::Body && model.frames[f].name == link) return f;
  return -1;
}

std::string linkPair(const std::string& a, const std::string& b) { return "'" + a + "' / '" + b + "'"; }

/// A URDF mesh as a convex hull, or why it is not one (`error`, to follow "mesh '<filename>' ").
struct MeshShape {
  Shape shape;
  std::string error;
};

MeshShape meshShape(const std::string& filename, const Vec3<double>& scale, const CollisionOptions& options) {
  const detail::MeshPath resolved =
      detail::resolveMeshFilename(filename, options.mesh_base_directory, options.package_directories);
  if (resolved.path.empty()) return {Shape{}, "cannot be resolved: it " + resolved.error};
  try {
    return {hullOfMeshFile(resolved.path, scale), ""};
  } catch (const std::invalid_argument& e) {
    return {Shape{}, "(file '" + resolved.path + "') " + e.what()};
  }
}

}  // namespace

const char* toString(ShapeType t) {
  switch (t) {
    case ShapeType::Box: return "box";
    case ShapeType::Cylinder: return "cylinder";
    case ShapeType::Sphere: return "sphere";
    case ShapeType::ConvexHull: return "convex hull";
  }
  return "?";
}

Shape Shape::box(double x, double y, double z) {
  checkDimension(x, "size x", "box");
  checkDimension(y, "size y", "box");
  checkDimension(z, "size z", "box");
  return Shape{ShapeType::Box, Vec3<double>(x, y, z), nullptr};
}

Shape Shape::cylinder(double radius, double length) {
  checkDimension(radius, "radius", "cylinder");
  checkDimension(length, "length", "cylinder");
  return Shape{ShapeType::Cylinder, Vec3<double>(radius, length, 0.0), nullptr};
}

Shape Shape::sphere(double radius) {
  checkDimension(radius, "radius", "sphere");
  return Shape{ShapeType::Sphere, Vec3<double>(radius, 0.0, 0.0), nullptr};
}

Shape Shape::convexHull(const std::vector<Vec3<double>>& points) {
  try {
    return hullShape(points);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("convex hull: ") + e.what());
  }
}

Shape Shape::convexHullOfMesh(const std::string& path, const Vec3<double>& scale) {
  try {
    return hullOfMeshFile(path, scale);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("mesh file '" + path + "' " + e.what());
  }
}

SignedDistance signedDistance(const Shape& a, const SE3<double>& oMa, const Shape& b, const SE3<double>& oMb,
                              double distance_tolerance, double penetration_tolerance) {
  const fcl::CollisionObjectd oa(makeFclShape(a), toFcl(oMa));
  const fcl::CollisionObjectd ob(makeFclShape(b), toFcl(oMb));
  return pairDistance(a, oMa, oa, b, oMb, ob, distance_tolerance, penetration_tolerance, true);
}

// --- CollisionModel -------------------------------------------------------------------------------

CollisionModel::CollisionModel(Model model, std::vector<CollisionGeometry> geometries, const CollisionOptions& options)
    : model_(std::move(model)),
      geometries_(std::move(geometries)),
      distance_tolerance_(options.distance_tolerance),
      penetration_tolerance_(options.penetration_tolerance),
      activation_distance_(options.activation_distance),
      exact_nearest_points_(options.exact_nearest_points) {
  if (!(activation_distance_ > 0.0))
    throw std::invalid_argument("CollisionModel: activation_distance must be positive (infinite: exact everywhere), got " +
                                std::to_string(activation_distance_));
  for (const CollisionGeometry& g : geometries_) {
    const Shape& s = g.shape;
    if (s.type == ShapeType::ConvexHull && (!s.hull || s.hull->vertices.size() < 4 || s.hull->faces.size() < 4))
      throw CollisionModelError("CollisionModel: geometry '" + g.name + "' on link '" + g.link +
                                "' is a convex hull without a polytope (make it with Shape::convexHull)");
    bounding_capsule_.push_back(detail::boundingCapsule(s));
    bounding_radius_.push_back(detail::boundingRadius(s));
  }
  if (!(distance_tolerance_ > 0.0) || !(penetration_tolerance_ > 0.0))
    throw std::invalid_argument("CollisionModel: distance_tolerance and penetration_tolerance must be positive, got " +
                                std::to_string(distance_tolerance_) + " and " + std::to_string(penetration_tolerance_));
  auto shapes = std::make_shared<FclShapes>();
  std::set<std::string> names;
  for (CollisionGeometry& g : geometries_) {
    g.frame = bodyFrame(model_, g.link);
    if (g.frame < 0)
      throw CollisionModelError("CollisionModel: geometry '" + g.name + "' is on link '" + g.link + "', which model '" +
                                model_.name + "' does not have");
    if (!names.insert(g.name).second)
      throw CollisionModelError("CollisionModel: two geometries are named '" + g.name + "'");
    // Re-check dimensions: a Shape can be filled by hand.
    try {
      const Shape& s = g.shape;
      if (s.type == ShapeType::Box) Shape::box(s.size.x(), s.size.y(), s.size.z());
      if (s.type == ShapeType::Cylinder) Shape::cylinder(s.size.x(), s.size.y());
      if (s.type == ShapeType::Sphere) Shape::sphere(s.size.x());
    } catch (const std::invalid_argument& e) {
      throw CollisionModelError("CollisionModel: geometry '" + g.name + "' on link '" + g.link + "': " + e.what());
    }
    g.joint = model_.frames[g.frame].parent_joint;
    g.joint_placement = model_.frames[g.frame].placement * g.link_placement;
    try {
      shapes->shapes.push_back(makeFclShape(g.shape));
    } catch (const std::exception& e) {  // FCL's validation of a hand-made hull
      throw CollisionModelError("CollisionModel: geometry '" + g.name + "' on link '" + g.link + "': " + e.what());
    }
  }
  fcl_shapes_ = std::move(shapes);

  std::set<std::pair<std::string, std::string>> excluded;
  for (const auto& [a, b] : options.excluded_link_pairs) {
    for (const std::string& link : {a, b})
      if (bodyFrame(model_, link) < 0)
        throw CollisionModelError("CollisionModel: excluded pair " + linkPair(a, b) + " names link '" + link +
                                  "', which model '" + model_.name + "' does not have");
    excluded.insert({a, b});
    excluded.insert({b, a});
  }

  for (int i = 0; i < static_cast<int>(geometries_.size()); ++i) {
    for (int j = i + 1; j < static_cast<int>(geometries_.size()); ++j) {
      const CollisionGeometry& a = geometries_[i];
      const CollisionGeometry& b = geometries_[j];
      if (a.link == b.link) continue;
      if (a.joint == b.joint) continue;  // one rigid body (fixed joints)
      if (options.exclude_adjacent &&
          (model_.joints[a.joint].parent == b.joint || model_.joints[b.joint].parent == a.joint))
        continue;
      if (excluded.count({a.link, b.link})) continue;
      pairs_.push_back(CollisionPair{i, j});
    }
  }
}

CollisionModel CollisionModel::fromUrdfString(const std::string& xml, Model model, const CollisionOptions& options,
                                              const std::string& source_name) {
  urdf::ModelInterfaceSharedPtr urdf;
  try {
    urdf = urdf::parseURDF(xml);
  } catch (const std::exception& e) {
    throw CollisionModelError("collision model: URDF " + source_name + " could not be parsed: " + e.what());
  }
  if (!urdf) throw CollisionModelError("collision model: URDF " + source_name + " could not be parsed");

  std::vector<std::string> warnings;
  std::vector<CollisionGeometry> geometries;
  // Each (filename, scale) is resolved, read and hulled once: links often share a mesh.
  std::map<std::tuple<std::string, double, double, double>, MeshShape> meshes;
  for (const Frame& frame : model.frames) {
    if (frame.type != FrameType::Body) continue;
    const urdf::LinkConstSharedPtr link = urdf->getLink(frame.name);
    if (!link)
      throw CollisionModelError("collision model: URDF " + source_name + " has no link '" + frame.name +
                                "' of model '" + model.name + "': was the model built from another URDF?");
    for (std::size_t k = 0; k < link->collision_array.size(); ++k) {
      const urdf::Collision& c = *link->collision_array[k];
      const std::string name = link->name + "/" + (c.name.empty() ? std::to_string(k) : c.name);
      const std::string where = "URDF " + source_name + ", link '" + link->name + "', collision '" + name + "'";
      if (!c.geometry) throw CollisionModelError(where + ": no geometry");
      CollisionGeometry g;
      g.name = name;
      g.link = link->name;
      g.link_placement = fromPose(c.origin);
      try {
        switch (c.geometry->type) {
          case urdf::Geometry::BOX: {
            const auto& box = static_cast<const urdf::Box&>(*c.geometry);
            g.shape = Shape::box(box.dim.x, box.dim.y, box.dim.z);
            break;
          }
          case urdf::Geometry::CYLINDER: {
            const auto& cyl = static_cast<const urdf::Cylinder&>(*c.geometry);
            g.shape = Shape::cylinder(cyl.radius, cyl.length);
            break;
          }
          case urdf::Geometry::SPHERE: {
            g.shape = Shape::sphere(static_cast<const urdf::Sphere&>(*c.geometry).radius);
            break;
          }
          case urdf::Geometry::MESH: {
            const auto& mesh = static_cast<const urdf::Mesh&>(*c.geometry);
            const Vec3<double> scale(mesh.scale.x, mesh.scale.y, mesh.scale.z);
            const auto key = std::make_tuple(mesh.filename, scale.x(), scale.y(), scale.z());
            auto it = meshes.find(key);
            if (it == meshes.end()) it = meshes.emplace(key, meshShape(mesh.filename, scale, options)).first;
            if (it->second.error.empty()) {
              g.shape = it->second.shape;
              break;
            }
            const std::string text = where + ": mesh '" + mesh.filename + "' " + it->second.error;
            if (options.strict) throw CollisionModelError(text + " (strict mode)");
            warnings.push_back(text + "; skipped");
            continue;
          }
        }
      } catch (const std::invalid_argument& e) {
        throw CollisionModelError(where + ": " + e.what());
      }
      geometries.push_back(std::move(g));
    }
  }
  for (const std::string& w : warnings) {
    if (options.on_warning)
      options.on_warning(w);
    else
      std::cerr << "marmot warning: " << w << "\n";
  }
  CollisionModel result(std::move(model), std::move(geometries), options);
  result.warnings_ = std::move(warnings);
  return result;
}

CollisionModel CollisionModel::fromUrdfFile(const std::string& path, Model model, const CollisionOptions& options) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CollisionModelError("collision model: URDF file '" + path + "' cannot be opened (missing or unreadable)");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  CollisionOptions with_directory = options;
  if (with_directory.mesh_base_directory.empty()) {
    const std::filesystem::path directory = std::filesystem::path(path).parent_path();
    with_directory.mesh_base_directory = directory.empty() ? "." : directory.string();
  }
  return fromUrdfString(buffer.str(), std::move(model), with_directory, "file '" + path + "'");
}

std::vector<std::pair<std::string, std::string>> CollisionModel::activePairLinks() const {
  std::vector<std::pair<std::string, std::string>> out;
  out.reserve(pairs_.size());
  for (const CollisionPair& p : pairs_) out.emplace_back(geometries_[p.first].link, geometries_[p.second].link);
  return out;
}

std::string CollisionModel::describePair(int k) const {
  if (k < 0 || k >= numPairs())
    throw std::out_of_range("CollisionModel::describePair: pair " + std::to_string(k) + " of " +
                            std::to_string(numPairs()));
  return geometries_[pairs_[k].first].name + " <-> " + geometries_[pairs_[k].second].name;
}

// --- CollisionData -------------------------------------------------------------------------------

CollisionData::CollisionData(const CollisionModel& model)
    : data(model.model()),
      oMg(model.geometries().size()),
      distances(model.pairs().size()),
      fcl_(std::make_unique<FclObjects>()) {
  fcl_->objects.reserve(model.geometries().size());
  for (const auto& shape : model.fclShapes().shapes) fcl_->objects.emplace_back(shape);
}

CollisionData::~CollisionData() = default;
CollisionData::CollisionData(CollisionData&&) noexcept = default;
CollisionData& CollisionData::operator=(CollisionData&&) noexcept = default;

namespace {
/// True if two geometries are provably at least `cap` apart: their bounding spheres, then their
/// bounding capsules (elongated links: a sphere about a 0.55 m tube reaches 0.28 m sideways).
bool farApart(const CollisionModel& model, int a, const SE3<double>& oMa, int b, const SE3<double>& oMb, double cap) {
  if ((oMa.p - oMb.p).norm() - model.boundingRadius(a) - model.boundingRadius(b) >= cap) return true;
  const BoundingCapsule &ca = model.boundingCapsule(a), &cb = model.boundingCapsule(b);
  const Vec3<double> ha = oMa.R * ca.half_axis, hb = oMb.R * cb.half_axis;
  // Primitives' capsules are centred on the origin: oMa.act(0) is oMa.p to the bit.
  const Vec3<double> pa = oMa.act(ca.centre), pb = oMb.act(cb.centre);
  return detail::segmentDistance(pa - ha, pa + ha, pb - hb, pb + hb) - ca.radius - cb.radius >= cap;
}
}  // namespace

void computeDistances(const CollisionModel& model, CollisionData& data, ConstVecRef<double> q) {
  const Model& m = model.model();
  if (q.size() != m.nq)
    throw std::invalid_argument("computeDistances: q has size " + std::to_string(q.size()) + ", model '" + m.name +
                                "' has nq = " + std::to_string(m.nq));
  const auto& geometries = model.geometries();
  auto& objects = data.fclObjects().objects;
  if (objects.size() != geometries.size() || data.distances.size() != model.pairs().size())
    throw std::invalid_argument("computeDistances: the CollisionData was made for another CollisionModel");
  forwardKinematics(m, data.data, q);
  for (std::size_t g = 0; g < geometries.size(); ++g) {
    data.oMg[g] = data.data.oMi[geometries[g].joint] * geometries[g].joint_placement;
    objects[g].setTransform(toFcl(data.oMg[g]));
    objects[g].computeAABB();
  }
  const double cap = model.activationDistance();
  for (std::size_t k = 0; k < model.pairs().size(); ++k) {
    const CollisionPair& p = model.pairs()[k];
    const CollisionGeometry& a = geometries[p.first];
    const CollisionGeometry& b = geometries[p.second];
    SignedDistance& d = data.distances[k];
    if (std::isfinite(cap) && farApart(model, p.first, data.oMg[p.first], p.second, data.oMg[p.second], cap)) {
      d = SignedDistance{cap, data.oMg[p.first].p, data.oMg[p.second].p, Vec3<double>::Zero()};
      continue;
    }
    d = pairDistance(a.shape, data.oMg[p.first], objects[p.first], b.shape, data.oMg[p.second], objects[p.second],
                     model.distanceTolerance(), model.penetrationTolerance(), model.exactNearestPoints());
    if (d.distance > cap) d.distance = cap, d.normal.setZero();
  }
}

}  // namespace marmot::constraints
