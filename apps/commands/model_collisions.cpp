// `marmot model collisions <urdf> [--package-dir DIR]... [--q ...] [--nearest K]`: the
// self-collision model a URDF becomes (constraints/collision_model.hpp) — every geometry with its
// shape (meshes as convex hulls, docs/collision.md), the active pairs, the warnings (unresolved or
// degenerate meshes) — and the K nearest pairs at a configuration (default: the neutral one), so
// that a user sees what addSelfCollisionConstraint would check before writing a problem.
#include <algorithm>
#include <memory>
#include <numeric>
#include <optional>

#include "commands/model_command.hpp"
#include "common/json_output.hpp"
#include "common/model_loading.hpp"
#include "common/number_list.hpp"
#include "common/usage_error.hpp"
#include "marmot/constraints/collision_model.hpp"
#include "marmot/dynamics/configuration.hpp"

namespace marmot::cli {
namespace {

struct CollisionsRequest {
  ModelSource source;
  std::vector<std::string> package_directories;
  std::optional<std::string> q;
  int nearest = 10;
};

json shapeToJson(const constraints::Shape& s) {
  using constraints::ShapeType;
  switch (s.type) {
    case ShapeType::Box: return {{"type", "box"}, {"size", vectorToJson("box size", s.size)}};
    case ShapeType::Cylinder: return {{"type", "cylinder"}, {"radius", s.size.x()}, {"length", s.size.y()}};
    case ShapeType::Sphere: return {{"type", "sphere"}, {"radius", s.size.x()}};
    case ShapeType::ConvexHull:
      return {{"type", "convex-hull"},
              {"vertices", s.hull ? s.hull->vertices.size() : 0},
              {"faces", s.hull ? s.hull->faces.size() : 0},
              {"bounding_box", vectorToJson("hull bounding box", s.size)}};
  }
  return {{"type", constraints::toString(s.type)}};
}

void runCollisions(const CollisionsRequest& req) {
  if (req.nearest < 0) throw UsageError("--nearest " + std::to_string(req.nearest) + ": must be >= 0");
  Model model = loadModel(req.source);
  VecX<double> q = neutralConfiguration(model);
  if (req.q) {
    q = parseSizedNumberList("--q", *req.q, model.nq, "model nq");
    checkQuaternions(model, q);
  }
  constraints::CollisionOptions options;
  options.strict = req.source.strict;
  options.package_directories = req.package_directories;
  options.on_warning = printWarning;
  const constraints::CollisionModel collision =
      constraints::CollisionModel::fromUrdfFile(req.source.urdf_path, std::move(model), options);

  json geometries = json::array();
  for (const constraints::CollisionGeometry& g : collision.geometries()) {
    json shape = shapeToJson(g.shape);
    geometries.push_back({{"name", g.name}, {"link", g.link}, {"shape", shape}});
  }
  constraints::CollisionData data(collision);
  computeDistances(collision, data, q);
  std::vector<int> order(collision.numPairs());
  std::iota(order.begin(), order.end(), 0);
  std::sort(order.begin(), order.end(),
            [&](int a, int b) { return data.distances[a].distance < data.distances[b].distance; });
  json nearest = json::array();
  for (int i = 0; i < std::min<int>(req.nearest, collision.numPairs()); ++i) {
    const int k = order[i];
    const constraints::CollisionPair& p = collision.pairs()[k];
    nearest.push_back({{"pair", {collision.geometries()[p.first].name, collision.geometries()[p.second].name}},
                       {"distance", data.distances[k].distance}});
  }
  printJson({{"name", collision.model().name},
             {"geometries", geometries},
             {"pairs", collision.numPairs()},
             {"nearest", nearest},
             {"warnings", collision.warnings()}});
}

}  // namespace

void addModelCollisionsCommand(CLI::App& model) {
  auto req = std::make_shared<CollisionsRequest>();
  CLI::App* cmd = model.add_subcommand("collisions", "Print the self-collision model a URDF becomes and its nearest pairs");
  cmd->footer(
      "Prints JSON: name, geometries (name, link, shape: box size / cylinder radius, length / sphere radius /\n"
      "convex-hull vertices, faces, bounding_box), pairs (the active pairs: adjacent links skipped), nearest\n"
      "(the --nearest closest pairs at --q, default the neutral configuration: pair, signed distance in m),\n"
      "warnings (meshes skipped: unresolved, unreadable, degenerate; also on stderr). Meshes become convex\n"
      "hulls (docs/collision.md); package://PKG/... is looked up as DIR/PKG/... for each --package-dir.");
  addModelSourceOptions(*cmd, req->source);
  cmd->add_option("--package-dir", req->package_directories, "A directory holding ROS packages (repeatable)")
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--q", req->q, "Configuration (nq comma-separated numbers; quaternions x,y,z,w)");
  cmd->add_option("--nearest", req->nearest, "How many of the closest pairs to list (default 10)");
  cmd->callback([req] { runCollisions(*req); });
}

}  // namespace marmot::cli
