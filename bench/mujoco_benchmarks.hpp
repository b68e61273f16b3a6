#pragma once
// Registers MuJoCo's counterparts of the marmot kernels, on the same model and the same states.
#include <algorithm>
#include <memory>
#include <string>

#include "bench_robots.hpp"
#include "support/mujoco_model.hpp"

namespace marmot::bench {

/// Benchmarks "<kernel>/<library>/<robot>" for fk, jacobians, rnea, crba, aba (the table's
/// columns) and the variants jacobians_jacbody, crba_sparse and aba_mj_forward (docs/benchmarks.md
/// says what each includes), on the MuJoCo model `m` (kept alive by `keep_alive`). `mujoco` gives
/// the coordinate maps: its joint and dof layout must be that of `m`. The pool is converted once.
void registerMujocoBenchmarks(const std::string& robot, const std::string& library, const mjModel_* m,
                              std::shared_ptr<const void> keep_alive, const test::MujocoModel& mujoco,
                              const StatePool& pool);

/// Largest relative differences between MuJoCo's and marmot's answers over a state pool.
struct Agreement {
  double rnea = 0.0;  ///< tau, relative to 1 + max |tau|
  double crba = 0.0;  ///< M, relative to 1 + max |M|
  double aba = 0.0;   ///< M (ddq_mujoco - ddq_marmot), relative to 1 + max |tau| (a backward error)
  double worst() const { return std::max({rnea, crba, aba}); }
};

/// Runs MuJoCo's (model `m`) rnea, crba, aba and aba_mj_forward kernels on every state of the pool and compares
/// their answers, mapped to marmot's coordinates, with marmot's: timings only compare like with
/// like if both libraries compute the same thing on the same model.
Agreement checkMujocoAgainstMarmot(const Model& model, const mjModel_* m, const test::MujocoModel& mujoco,
                                   const StatePool& pool);

}  // namespace marmot::bench
