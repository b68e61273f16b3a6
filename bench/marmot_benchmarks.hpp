#pragma once
// Registers the marmot kernels of one robot with Google Benchmark, in double and on Jets.
#include <memory>
#include <string>

#include "bench_robots.hpp"

namespace marmot::bench {

/// Benchmarks "<kernel>/marmot/<robot>" (fk, jacobians, rnea, crba, aba) and
/// "<kernel>/marmot_jet/<robot>" (rnea, crba, aba). The model and pools are shared, not copied.
void registerMarmotBenchmarks(const std::string& robot, std::shared_ptr<const Model> model,
                              std::shared_ptr<const StatePool> pool,
                              std::shared_ptr<const JetStatePool> jet_pool);

}  // namespace marmot::bench
