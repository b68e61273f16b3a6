#include "bench_robots.hpp"

#include <filesystem>
#include <random>

namespace marmot::bench {

const std::vector<BenchRobot>& benchRobots() {
  static const std::vector<BenchRobot> robots = {
      {"ur5_robot", "ur5_robot.urdf", false},
      {"panda", "panda.urdf", false},
      {"solo12", "solo12.urdf", true},
      {"anymal", "anymal.urdf", true},
      {"talos_reduced", "talos_reduced.urdf", true},
  };
  return robots;
}

std::optional<std::string> sharedRobotPath(const std::string& file) {
  const std::filesystem::path path = std::filesystem::path(MARMOT_BENCH_ROBOTS_DIR) / file;
  if (!std::filesystem::exists(path)) return std::nullopt;
  return path.string();
}

StatePool makeStatePool(const Model& model, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  auto randomVector = [&](int n) {
    VecX<double> x(n);
    for (int i = 0; i < n; ++i) x[i] = normal(rng);
    return x;
  };
  StatePool pool;
  Data<double> data(model);
  for (int k = 0; k < kPoolSize; ++k) {
    pool.q.push_back(randomConfiguration(model, rng));
    pool.v.push_back(randomVector(model.nv));
    pool.a.push_back(randomVector(model.nv));
    pool.tau.push_back(rnea(model, data, pool.q.back(), pool.v.back(), pool.a.back()));
  }
  return pool;
}

JetStatePool makeJetStatePool(const StatePool& pool, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  auto toJets = [&](const std::vector<VecX<double>>& values) {
    std::vector<VecX<Jet>> jets;
    for (const VecX<double>& x : values) {
      VecX<Jet> j(x.size());
      for (int i = 0; i < x.size(); ++i) {
        j[i].a = x[i];
        for (int d = 0; d < kJetStride; ++d) j[i].v[d] = normal(rng);
      }
      jets.push_back(std::move(j));
    }
    return jets;
  };
  JetStatePool jets;
  jets.q = toJets(pool.q);
  jets.v = toJets(pool.v);
  jets.a = toJets(pool.a);
  jets.tau = toJets(pool.tau);
  return jets;
}

}  // namespace marmot::bench
