#pragma once
// The robots the dynamics benchmarks run on, and the pool of seeded random states every library is
// timed on (the same states, cycled through, for marmot in double, marmot on Jets and MuJoCo).
#include <optional>
#include <string>
#include <vector>

#include "marmot/dynamics/dynamics.hpp"

namespace marmot::bench {

struct BenchRobot {
  std::string name;       ///< short name used in benchmark names ("ur5_robot")
  std::string urdf_file;  ///< file in the shared robots folder
  bool floating_base;     ///< free-flyer root (legged robots and humanoid)
};

/// ur5_robot, panda (fixed base); solo12, anymal, talos_reduced (floating base).
const std::vector<BenchRobot>& benchRobots();

/// Path of a shared robot URDF, or nullopt when ../shared/robots is absent (a user's clone).
std::optional<std::string> sharedRobotPath(const std::string& file);

/// Number of states in a pool; the kernels cycle through them so that no single state is cached.
inline constexpr int kPoolSize = 64;

/// Seeded random states: q within the limits (quaternions uniform), v, a ~ N(0, 1), and
/// tau = rnea(q, v, a) so that forward dynamics on (q, v, tau) gives back a.
struct StatePool {
  std::vector<VecX<double>> q, v, a, tau;
};
StatePool makeStatePool(const Model& model, unsigned seed);

/// The same states as Jets, each coordinate carrying kJetStride seeded random derivative directions.
struct JetStatePool {
  std::vector<VecX<Jet>> q, v, a, tau;
};
JetStatePool makeJetStatePool(const StatePool& pool, unsigned seed);

}  // namespace marmot::bench
