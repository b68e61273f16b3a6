// bench_collision: per-call time of the self-collision distances and their Jacobians on the
// registry's MARM robot (the single stance's: tile on limb 3, the scenarios' activation distance),
// with FCL's GJK points alone and with the certified Newton refinement
// (CollisionOptions::exact_nearest_points), on a seeded pool of postures near standing.
#include <benchmark/benchmark.h>

#include <memory>
#include <random>
#include <vector>

#include "marmot/constraints/collision_model.hpp"
#include "marmot/constraints/self_collision.hpp"
#include "marmot/dynamics/urdf.hpp"
#include "marmot/problems/marm/marm_posture.hpp"
#include "marmot/problems/marm/marm_scenarios.hpp"
#include "marmot/problems/marm/marm_urdf.hpp"

namespace {

using marmot::VecX;

struct Fixture {
  std::string urdf;
  std::shared_ptr<marmot::Model> model;
  std::vector<VecX<double>> postures;

  Fixture() {
    marmot::marm::MarmParameters p = marmot::marm::singleStanceParameters();
    p.tile_on_arm = 3;
    urdf = marmot::marm::marmUrdf(p);
    marmot::UrdfOptions options;
    options.floating_base = true;
    model = std::make_shared<marmot::Model>(marmot::buildModelFromUrdfString(urdf, options, "MARM"));
    const VecX<double> standing = marmot::marm::standingConfiguration(
        *model, p.variant, marmot::marm::standingBaseHeight(*model, p.variant));
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> U(-0.4, 0.4);
    for (int i = 0; i < 16; ++i) {
      VecX<double> q = standing;
      for (int j = 7; j < q.size(); ++j) q[j] += U(rng);
      postures.push_back(q);
    }
  }
  marmot::constraints::CollisionModel collision(bool exact) const {
    marmot::constraints::CollisionOptions o;
    o.strict = true;
    o.activation_distance = 0.02 + 0.15;  // as the scenarios (margin + 0.15 m)
    o.exact_nearest_points = exact;
    return marmot::constraints::CollisionModel::fromUrdfString(urdf, *model, o, "MARM");
  }
};

const Fixture& fixture() {
  static const Fixture f;
  return f;
}

void Distances(benchmark::State& state) {
  const Fixture& f = fixture();
  const auto cm = f.collision(state.range(0) != 0);
  marmot::constraints::CollisionData data(cm);
  std::size_t i = 0;
  for (auto _ : state) {
    marmot::constraints::computeDistances(cm, data, f.postures[i++ % f.postures.size()]);
    benchmark::DoNotOptimize(data.distances.data());
  }
  state.counters["pairs"] = cm.numPairs();
  // Pairs closer than the activation distance: FCL's share, which no far-field cull can remove.
  double near = 0;
  for (const auto& q : f.postures) {
    marmot::constraints::computeDistances(cm, data, q);
    for (const auto& d : data.distances) near += d.distance < cm.activationDistance();
  }
  state.counters["near_field"] = near / f.postures.size();
  state.SetLabel(state.range(0) ? "exact nearest points" : "GJK points");
}

void DistanceJacobians(benchmark::State& state) {
  const Fixture& f = fixture();
  const auto cm = f.collision(state.range(0) != 0);
  marmot::constraints::CollisionData data(cm);
  marmot::MatX<double> J(cm.numPairs(), f.model->nv);
  std::size_t i = 0;
  for (auto _ : state) {
    marmot::constraints::computeDistanceJacobians(cm, data, f.postures[i++ % f.postures.size()], J);
    benchmark::DoNotOptimize(J.data());
  }
  state.SetLabel(state.range(0) ? "exact nearest points" : "GJK points");
}

BENCHMARK(Distances)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);
BENCHMARK(DistanceJacobians)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
