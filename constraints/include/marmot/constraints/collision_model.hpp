#pragma once
// Collision geometry of a robot for self-collision distances, computed with FCL 0.7.
//
// Model/data split, as in dynamics/: a CollisionModel is constant (the robot Model, primitive
// shapes attached to link frames, the list of active pairs); a CollisionData holds what one
// evaluation updates (kinematics Data, FCL objects, distances). One CollisionData per thread.
//
//   Model model = buildModelFromUrdfFile(path);
//   CollisionModel collision = CollisionModel::fromUrdfFile(path, model);
//   CollisionData data(collision);
//   computeDistances(collision, data, q);   // data.distances[k] for active pair k
//
// Signed distances: positive when separated, minus the penetration depth when the shapes overlap.
// Pairs with a sphere in closed form; box/cylinder/convex-hull pairs with FCL's libccd solver (GJK,
// then EPA with enable_signed_distance for overlapping pairs; see CollisionOptions and
// /work/shared/FACTS.md).
//
// URDF <mesh> collision geometry becomes the convex hull of the mesh's (scaled) vertices
// (ShapeType::ConvexHull, an fcl::Convex): read with assimp (STL, OBJ, DAE, ...), hulled with qhull,
// once, in the CollisionModel. A concave part is thereby filled in: distances are those of the hull
// (conservative: never larger than the mesh's own). docs/collision.md gives the resolution rules.

#include <functional>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "marmot/dynamics/data.hpp"
#include "marmot/dynamics/model.hpp"
#include "marmot/dynamics/scalar.hpp"

namespace marmot::constraints {

/// Thrown for every collision description refused; what() names the source and the link at fault.
struct CollisionModelError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

enum class ShapeType { Box, Cylinder, Sphere, ConvexHull };
const char* toString(ShapeType t);

/// A convex polytope in its shape's frame: the convex hull of a point set (Shape::convexHull),
/// computed by qhull with its default merging of coplanar facets (a box has 6 faces, 8 vertices).
struct ConvexHull {
  std::vector<Vec3<double>> vertices;       ///< the extreme points of the input
  std::vector<std::vector<int>> faces;      ///< convex polygons, vertices counter-clockwise seen from outside
  std::vector<Vec3<double>> normals;        ///< outward unit normal of each face
  std::vector<double> offsets;              ///< normals[f]·x = offsets[f] on face f, below it inside
  std::vector<std::pair<int, int>> edges;   ///< every edge once, (a, b) with a < b
};

/// A convex shape on its own frame: a primitive centred on it (cylinders have their axis along z,
/// as in URDF), or a convex hull of points given in it.
struct Shape {
  ShapeType type = ShapeType::Sphere;
  /// Box: full side lengths (x, y, z). Cylinder: (radius, length, 0). Sphere: (radius, 0, 0).
  /// ConvexHull: the side lengths of its vertices' axis-aligned bounding box (informative).
  Vec3<double> size = Vec3<double>::Zero();
  /// ConvexHull only: the polytope, shared by copies of the shape (immutable).
  std::shared_ptr<const ConvexHull> hull;

  /// Throw std::invalid_argument unless every dimension is positive and finite.
  static Shape box(double x, double y, double z);
  static Shape cylinder(double radius, double length);
  static Shape sphere(double radius);
  /// The convex hull of `points` (shape frame). Throws std::invalid_argument, saying why, for
  /// non-finite points, fewer than 4 points, or points without volume (coplanar, collinear).
  static Shape convexHull(const std::vector<Vec3<double>>& points);
  /// The convex hull of every vertex of a mesh file (any format assimp reads: STL binary or ASCII,
  /// OBJ, DAE, ...; node transforms applied; a DAE's <unit> applied, its up axis not: URDF meshes
  /// are Z-up), each vertex scaled by `scale` per axis (URDF <mesh scale>). Throws
  /// std::invalid_argument naming the file and saying why: unreadable, no vertices, degenerate.
  static Shape convexHullOfMesh(const std::string& path, const Vec3<double>& scale = Vec3<double>::Ones());
};

/// The capsule (segment centre ± half_axis, radius) that contains a shape, in the shape's frame: a
/// cylinder's axis and radius; a box's longest axis and the half-diagonal of its cross-section; a
/// sphere's centre and radius (all centred on the origin); for a convex hull, the longest axis of
/// its vertices' bounding box through that box's centre, and the largest distance of a vertex from
/// it. The distance between two such capsules bounds that of the shapes from below, and is cheap
/// next to GJK.
struct BoundingCapsule {
  Vec3<double> half_axis = Vec3<double>::Zero();
  double radius = 0.0;
  Vec3<double> centre = Vec3<double>::Zero();
};

/// One collision geometry: a shape fixed to a link.
struct CollisionGeometry {
  std::string name;                 ///< "<link>/<collision name>", or "<link>/<index>" if unnamed
  std::string link;                 ///< the link (a Body frame of the model)
  Shape shape;
  SE3<double> link_placement;       ///< linkMgeometry (URDF <collision><origin>)
  // Filled by the CollisionModel constructor:
  FrameIndex frame = -1;            ///< the link's Body frame
  JointIndex joint = -1;            ///< frames[frame].parent_joint: the rigid body carrying it
  SE3<double> joint_placement;      ///< jointMgeometry
};

/// Geometry indices of an active pair, first < second.
struct CollisionPair {
  int first = -1, second = -1;
};

struct CollisionOptions {
  /// Refuse (CollisionModelError) what is otherwise skipped with a warning: mesh geometries that
  /// cannot be resolved, read, or hulled (degenerate).
  bool strict = false;
  /// Where a relative mesh filename (and one of a relative file:// URI) is looked up. Empty: the
  /// URDF file's directory for fromUrdfFile; for fromUrdfString, relative mesh paths are then not
  /// resolved (a warning). Never the working directory implicitly.
  std::string mesh_base_directory;
  /// Directories holding packages, for package://<package>/<path> mesh filenames:
  /// <dir>/<package>/<path> is tried for each dir in order, the first existing file wins. No
  /// environment variable (ROS_PACKAGE_PATH) is read.
  std::vector<std::string> package_directories;
  /// Skip pairs of links whose bodies are joined by one joint (parent / child bodies).
  bool exclude_adjacent = true;
  /// Further pairs of links never checked (order within a pair does not matter). Unknown link
  /// names are refused.
  std::vector<std::pair<std::string, std::string>> excluded_link_pairs;
  /// FCL GJK stopping threshold for separated box/cylinder/hull pairs (FCL's distance_tolerance). At
  /// FCL's default, 1e-6, distance errors of up to ~3e-5 m were measured on cylinders. The nearest
  /// points (hence the Jacobian) converge more slowly than the distance: on anymal, with GJK's
  /// points alone, the Jacobian's relative error against finite differences was 2e-5 at 1e-12,
  /// 9e-7 at 1e-14, 3e-7 at 1e-15, with about the same cost at 1e-12 and 1e-15: ~2.5 ms per
  /// evaluation of its 624 pairs. exact_nearest_points (below) removes that error where it certifies.
  double distance_tolerance = 1e-15;
  /// Refine GJK's nearest points of separated box/cylinder/hull pairs by Newton's method on the
  /// surface features they lie on, keeping the result only when each point is certified as the
  /// exact nearest point of its shape to the other. GJK's points carry errors that the normal
  /// (pB - pA) / d divides by d: on random cylinder pairs 1 mm to 0.1 m apart the distance
  /// gradient was wrong by up to 6e-4 without, 5e-10 with (tests/constraints/test_nearest_points).
  bool exact_nearest_points = true;
  /// FCL EPA threshold for overlapping box/cylinder/hull pairs: the penetration depth is accurate to
  /// about this much. Not below ~1e-7: FCL 0.7's EPA aborts the process (an assert compiled into
  /// libfcl.so) on curved shapes at tight tolerances.
  double penetration_tolerance = 1e-6;
  /// Distances are reported as min(d, activation_distance): a pair whose bounding spheres or
  /// bounding capsules are farther apart than this is not computed at all (its row is the constant
  /// cap, its Jacobian zero). The cap keeps the function continuous and d >= margin unchanged for
  /// any margin below it; only the inactive far field is flattened. Infinite (the default): exact
  /// everywhere.
  double activation_distance = std::numeric_limits<double>::infinity();
  /// Receives each warning (also kept in CollisionModel::warnings()). Default: print to stderr.
  std::function<void(const std::string&)> on_warning;
};

/// Signed distance between two shapes and the nearest points (world frame). For overlapping
/// shapes, point_a is the point of A deepest inside B and point_b that of B deepest inside A.
struct SignedDistance {
  double distance = 0.0;
  Vec3<double> point_a = Vec3<double>::Zero();
  Vec3<double> point_b = Vec3<double>::Zero();
  /// Unit vector along which moving B (relative to A) increases the distance fastest: (pB - pA) /
  /// distance. When the nearest points coincide (touching shapes), the direction between the shape
  /// centres; zero if those coincide too.
  Vec3<double> normal = Vec3<double>::Zero();
};

/// Signed distance between shape a at world placement oMa and shape b at oMb. Pairs with a sphere
/// are computed in closed form (exact, penetration included); box, cylinder and convex-hull pairs
/// with FCL (GJK at distance_tolerance when separated, then the certified Newton refinement of
/// CollisionOptions::exact_nearest_points; EPA at penetration_tolerance when overlapping). For a
/// separated pair with a hull, FCL's answer is checked against its duality gap and, where that is
/// open (FCL 0.7's GJK can stop early on hulls, docs/collision.md), redone by a GJK of marmot's. A
/// convex hull's FCL shape is built for each call here (CollisionModel builds it once).
SignedDistance signedDistance(const Shape& a, const SE3<double>& oMa, const Shape& b, const SE3<double>& oMb,
                              double distance_tolerance = 1e-15, double penetration_tolerance = 1e-6);

class CollisionModel {
 public:
  /// Attaches each geometry to the Body frame of its link (throws CollisionModelError naming an
  /// unknown link) and builds the active pairs: every pair of geometries on different links,
  /// minus pairs on the same rigid body (links merged by fixed joints), minus adjacent bodies
  /// (options.exclude_adjacent), minus options.excluded_link_pairs.
  /// Pair order: lexicographic in (first, second) geometry indices.
  CollisionModel(Model model, std::vector<CollisionGeometry> geometries, const CollisionOptions& options = {});

  /// The <collision> elements (box, cylinder, sphere, mesh) of every link of a URDF, in the
  /// model's frame order (depth-first), each link's elements in document order. A mesh becomes the
  /// convex hull of its scaled vertices (Shape::convexHullOfMesh; a file used twice with one scale
  /// is read once). Its filename is resolved as: an absolute path as is; file://<path> as <path>;
  /// package://<package>/<path> in options.package_directories; a relative path against
  /// options.mesh_base_directory. A mesh that cannot be resolved, read or hulled is skipped with a
  /// warning naming the URDF, link, collision and file and saying why, or refused in strict mode
  /// (CollisionModelError, same text). `model` must be built from the same URDF (with or without
  /// floating_base).
  static CollisionModel fromUrdfString(const std::string& xml, Model model, const CollisionOptions& options = {},
                                       const std::string& source_name = "<string>");
  /// As fromUrdfString; relative mesh paths are looked up in the URDF file's directory unless
  /// options.mesh_base_directory is set.
  static CollisionModel fromUrdfFile(const std::string& path, Model model, const CollisionOptions& options = {});

  const Model& model() const { return model_; }
  const std::vector<CollisionGeometry>& geometries() const { return geometries_; }
  const std::vector<CollisionPair>& pairs() const { return pairs_; }
  int numPairs() const { return static_cast<int>(pairs_.size()); }
  /// (link of first, link of second) for each active pair, in pair order.
  std::vector<std::pair<std::string, std::string>> activePairLinks() const;
  /// "geometry_a <-> geometry_b" for pair k.
  std::string describePair(int k) const;
  const std::vector<std::string>& warnings() const { return warnings_; }
  double distanceTolerance() const { return distance_tolerance_; }
  double penetrationTolerance() const { return penetration_tolerance_; }
  double activationDistance() const { return activation_distance_; }
  bool exactNearestPoints() const { return exact_nearest_points_; }
  /// Radius of a sphere about the geometry's origin that contains it.
  double boundingRadius(int geometry) const { return bounding_radius_[geometry]; }
  const BoundingCapsule& boundingCapsule(int geometry) const { return bounding_capsule_[geometry]; }

  /// FCL geometries, one per CollisionGeometry (defined in the source file: FCL stays private).
  struct FclShapes;
  const FclShapes& fclShapes() const { return *fcl_shapes_; }

 private:
  Model model_;
  std::vector<CollisionGeometry> geometries_;
  std::vector<CollisionPair> pairs_;
  std::vector<std::string> warnings_;
  double distance_tolerance_ = 1e-15;
  double penetration_tolerance_ = 1e-6;
  double activation_distance_ = std::numeric_limits<double>::infinity();
  bool exact_nearest_points_ = true;
  std::vector<double> bounding_radius_;
  std::vector<BoundingCapsule> bounding_capsule_;
  std::shared_ptr<const FclShapes> fcl_shapes_;
};

/// Per-evaluation state for one CollisionModel. Make CollisionData objects of one model from one
/// thread at a time (FCL writes the shared geometry's local bounding box when it makes an object);
/// using distinct ones concurrently is safe. SelfCollisionDistance keeps such a pool.
class CollisionData {
 public:
  explicit CollisionData(const CollisionModel& model);
  ~CollisionData();
  CollisionData(CollisionData&&) noexcept;
  CollisionData& operator=(CollisionData&&) noexcept;

  Data<double> data;                          ///< kinematics of model.model()
  std::vector<SE3<double>> oMg;               ///< world placement of each geometry
  std::vector<SignedDistance> distances;      ///< one per active pair, in pair order

  struct FclObjects;  // FCL collision objects (source file)
  FclObjects& fclObjects() { return *fcl_; }

 private:
  std::unique_ptr<FclObjects> fcl_;
};

/// Forward kinematics at q (size model.nq), geometry placements, then the signed distance and
/// nearest points of every active pair into data.distances: min(d, activation distance); a capped
/// pair has a zero normal (so a zero Jacobian row).
void computeDistances(const CollisionModel& model, CollisionData& data, ConstVecRef<double> q);

}  // namespace marmot::constraints
