#include "marmot_benchmarks.hpp"

#include <benchmark/benchmark.h>

namespace marmot::bench {
namespace {

/// Times `kernel(model, data, k)` with k cycling through the state pool.
template <class S, class Kernel>
void registerKernel(const std::string& name, std::shared_ptr<const Model> model,
                    std::shared_ptr<const void> keep_alive, Kernel kernel) {
  benchmark::RegisterBenchmark(name.c_str(), [model, keep_alive, kernel](benchmark::State& state) {
    Data<S> data(*model);
    int k = 0;
    for (auto _ : state) {
      kernel(*model, data, k);
      benchmark::ClobberMemory();
      k = (k + 1) % kPoolSize;
    }
    state.counters["nv"] = model->nv;
  })->Unit(benchmark::kMicrosecond);
}

}  // namespace

void registerMarmotBenchmarks(const std::string& robot, std::shared_ptr<const Model> model,
                              std::shared_ptr<const StatePool> pool,
                              std::shared_ptr<const JetStatePool> jet_pool) {
  const StatePool& p = *pool;
  const JetStatePool& jp = *jet_pool;
  const std::string suffix = "/marmot/" + robot, jet_suffix = "/marmot_jet/" + robot;

  registerKernel<double>("fk" + suffix, model, pool, [&p](const Model& m, Data<double>& d, int k) {
    forwardKinematics<double>(m, d, p.q[k]);
    benchmark::DoNotOptimize(d.oMi.back());
  });
  registerKernel<double>("jacobians" + suffix, model, pool, [&p](const Model& m, Data<double>& d, int k) {
    computeJointJacobians<double>(m, d, p.q[k]);
    benchmark::DoNotOptimize(d.J.data());
  });
  registerKernel<double>("rnea" + suffix, model, pool, [&p](const Model& m, Data<double>& d, int k) {
    benchmark::DoNotOptimize(rnea<double>(m, d, p.q[k], p.v[k], p.a[k]).data());
  });
  registerKernel<double>("crba" + suffix, model, pool, [&p](const Model& m, Data<double>& d, int k) {
    benchmark::DoNotOptimize(crba<double>(m, d, p.q[k]).data());
  });
  registerKernel<double>("aba" + suffix, model, pool, [&p](const Model& m, Data<double>& d, int k) {
    benchmark::DoNotOptimize(aba<double>(m, d, p.q[k], p.v[k], p.tau[k]).data());
  });

  registerKernel<Jet>("rnea" + jet_suffix, model, jet_pool, [&jp](const Model& m, Data<Jet>& d, int k) {
    benchmark::DoNotOptimize(rnea<Jet>(m, d, jp.q[k], jp.v[k], jp.a[k]).data());
  });
  registerKernel<Jet>("crba" + jet_suffix, model, jet_pool, [&jp](const Model& m, Data<Jet>& d, int k) {
    benchmark::DoNotOptimize(crba<Jet>(m, d, jp.q[k]).data());
  });
  registerKernel<Jet>("aba" + jet_suffix, model, jet_pool, [&jp](const Model& m, Data<Jet>& d, int k) {
    benchmark::DoNotOptimize(aba<Jet>(m, d, jp.q[k], jp.v[k], jp.tau[k]).data());
  });
}

}  // namespace marmot::bench
