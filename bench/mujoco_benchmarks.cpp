#include "mujoco_benchmarks.hpp"

#include <benchmark/benchmark.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <vector>

namespace marmot::bench {
namespace {

/// The state pool in MuJoCo's coordinates: qpos, qvel, qacc and the joint forces as qfrc_applied.
struct MujocoStatePool {
  std::vector<VecX<double>> qpos, qvel, qacc, qfrc;
};

MujocoStatePool convertPool(const test::MujocoModel& mujoco, const StatePool& pool) {
  MujocoStatePool out;
  for (int k = 0; k < kPoolSize; ++k) {
    out.qpos.push_back(mujoco.toQpos(pool.q[k]));
    out.qvel.push_back(mujoco.toQvel(pool.q[k], pool.v[k]));
    out.qacc.push_back(mujoco.toQacc(pool.q[k], pool.v[k], pool.a[k]));
    out.qfrc.push_back(mujoco.toQfrc(pool.q[k], pool.tau[k]));
  }
  return out;
}

void copyInto(mjtNum* dst, const VecX<double>& src) { std::copy(src.data(), src.data() + src.size(), dst); }

/// What each timed MuJoCo kernel does after the state of pool entry k is copied into mjData
/// (the copies are part of the timed call: MuJoCo only reads its inputs from mjData).
struct Scratch {
  std::vector<mjtNum> result, dense_M, jacp, jacr;
};
using Kernel = void (*)(const mjModel*, mjData*, const MujocoStatePool&, int, Scratch&);

void mujocoFk(const mjModel* m, mjData* d, const MujocoStatePool& p, int k, Scratch&) {
  copyInto(d->qpos, p.qpos[k]);
  mj_kinematics(m, d);
  benchmark::DoNotOptimize(d->xpos);
}

// cdof (6 x nv, world axes about the tree's centre of mass) holds every joint Jacobian column: the
// same information as marmot's data.J, so this is the honest counterpart of computeJointJacobians.
void mujocoJacobians(const mjModel* m, mjData* d, const MujocoStatePool& p, int k, Scratch&) {
  copyInto(d->qpos, p.qpos[k]);
  mj_kinematics(m, d);
  mj_comPos(m, d);
  benchmark::DoNotOptimize(d->cdof);
}

// Variant: a dense 6 x nv Jacobian of every body by mj_jacBody (more output than marmot's data.J).
void mujocoJacobiansJacBody(const mjModel* m, mjData* d, const MujocoStatePool& p, int k, Scratch& s) {
  copyInto(d->qpos, p.qpos[k]);
  mj_kinematics(m, d);
  mj_comPos(m, d);
  for (int b = 1; b < m->nbody; ++b) {
    mj_jacBody(m, d, s.jacp.data() + 3 * m->nv * b, s.jacr.data() + 3 * m->nv * b, b);
  }
  benchmark::DoNotOptimize(s.jacp.data());
}

void mujocoRnea(const mjModel* m, mjData* d, const MujocoStatePool& p, int k, Scratch& s) {
  copyInto(d->qpos, p.qpos[k]);
  copyInto(d->qvel, p.qvel[k]);
  copyInto(d->qacc, p.qacc[k]);
  mj_kinematics(m, d);
  mj_comPos(m, d);
  mj_comVel(m, d);
  mj_rne(m, d, 1, s.result.data());
  benchmark::DoNotOptimize(s.result.data());
}

// Dense M, as marmot's crba returns.
void mujocoCrba(const mjModel* m, mjData* d, const MujocoStatePool& p, int k, Scratch& s) {
  copyInto(d->qpos, p.qpos[k]);
  mj_kinematics(m, d);
  mj_comPos(m, d);
  mj_crb(m, d);
  mj_fullM(m, s.dense_M.data(), d->qM);
  benchmark::DoNotOptimize(s.dense_M.data());
}

// Variant: MuJoCo's sparse M only (no mj_fullM).
void mujocoCrbaSparse(const mjModel* m, mjData* d, const MujocoStatePool& p, int k, Scratch&) {
  copyInto(d->qpos, p.qpos[k]);
  mj_kinematics(m, d);
  mj_comPos(m, d);
  mj_crb(m, d);
  benchmark::DoNotOptimize(d->qM);
}

// (q, v, tau) -> ddq by the pieces mj_fwdPosition / mj_fwdVelocity / mj_fwdAcceleration run when
// constraints, passive forces, actuation and sensors are disabled: M, its sparse L^T D L factor,
// the bias c(q, v) + g(q) by mj_rne without acceleration, and ddq = M^-1 (tau - bias).
void mujocoAba(const mjModel* m, mjData* d, const MujocoStatePool& p, int k, Scratch&) {
  copyInto(d->qpos, p.qpos[k]);
  copyInto(d->qvel, p.qvel[k]);
  copyInto(d->qfrc_applied, p.qfrc[k]);
  mj_kinematics(m, d);
  mj_comPos(m, d);
  mj_crb(m, d);
  mj_factorM(m, d);
  mj_comVel(m, d);
  mj_rne(m, d, 0, d->qfrc_bias);
  for (int i = 0; i < m->nv; ++i) d->qfrc_smooth[i] = d->qfrc_applied[i] - d->qfrc_bias[i];
  mj_solveM(m, d, d->qacc, d->qfrc_smooth, 1);
  benchmark::DoNotOptimize(d->qacc);
}

// Variant: the whole mj_forward, with the disable flags the oracle model carries.
void mujocoAbaMjForward(const mjModel* m, mjData* d, const MujocoStatePool& p, int k, Scratch&) {
  copyInto(d->qpos, p.qpos[k]);
  copyInto(d->qvel, p.qvel[k]);
  copyInto(d->qfrc_applied, p.qfrc[k]);
  mj_forward(m, d);
  benchmark::DoNotOptimize(d->qacc);
}

void registerKernel(const std::string& name, const mjModel* m, std::shared_ptr<const void> keep_alive,
                    std::shared_ptr<const MujocoStatePool> pool, Kernel kernel) {
  benchmark::RegisterBenchmark(name.c_str(), [m, keep_alive, pool, kernel](benchmark::State& state) {
    mjData* d = mj_makeData(m);  // own mjData: the MujocoModel's is left untouched
    Scratch s;
    s.result.resize(m->nv);
    s.dense_M.resize(static_cast<size_t>(m->nv) * m->nv);
    s.jacp.resize(static_cast<size_t>(3) * m->nv * m->nbody);
    s.jacr.resize(s.jacp.size());
    int k = 0;
    for (auto _ : state) {
      kernel(m, d, *pool, k, s);
      benchmark::ClobberMemory();
      k = (k + 1) % kPoolSize;
    }
    mj_deleteData(d);
    state.counters["nv"] = m->nv;
  })->Unit(benchmark::kMicrosecond);
}

}  // namespace

Agreement checkMujocoAgainstMarmot(const Model& model, const mjModel* m, const test::MujocoModel& mujoco,
                                   const StatePool& pool) {
  const MujocoStatePool mj_pool = convertPool(mujoco, pool);
  mjData* d = mj_makeData(m);
  Scratch s;
  s.result.resize(m->nv);
  s.dense_M.resize(static_cast<size_t>(m->nv) * m->nv);
  Data<double> data(model);
  auto relative = [](const auto& x, const auto& ref) {
    return (x - ref).cwiseAbs().maxCoeff() / (1.0 + ref.cwiseAbs().maxCoeff());
  };
  using MapV = Eigen::Map<const VecX<double>>;
  Agreement out;
  for (int k = 0; k < kPoolSize; ++k) {
    const VecX<double>& q = pool.q[k];
    const VecX<double>& v = pool.v[k];
    const VecX<double>& tau = pool.tau[k];
    const MatX<double> M = marmot::crba<double>(model, data, q);

    mujocoRnea(m, d, mj_pool, k, s);
    out.rnea = std::max(out.rnea, relative(mujoco.fromQfrc(q, MapV(s.result.data(), m->nv)), tau));
    mujocoCrba(m, d, mj_pool, k, s);
    const MatX<double> T = mujoco.velocityMap(q);
    const MatX<double> M_mj = Eigen::Map<const MatX<double>>(s.dense_M.data(), m->nv, m->nv);
    out.crba = std::max(out.crba, relative(T.transpose() * M_mj * T, M));
    // Accelerations are compared through M: with the tiny masses of the oracle copy M is badly
    // conditioned, and M (ddq_mujoco - a) is what both libraries are accurate to.
    mujocoAba(m, d, mj_pool, k, s);
    const VecX<double> a_mj = mujoco.fromQacc(q, v, MapV(d->qacc, m->nv));
    out.aba = std::max(out.aba, relative(VecX<double>(tau + M * (a_mj - pool.a[k])), tau));
    mujocoAbaMjForward(m, d, mj_pool, k, s);
    const VecX<double> a_fwd = mujoco.fromQacc(q, v, MapV(d->qacc, m->nv));
    out.aba = std::max(out.aba, relative(VecX<double>(tau + M * (a_fwd - pool.a[k])), tau));
  }
  mj_deleteData(d);
  return out;
}

void registerMujocoBenchmarks(const std::string& robot, const std::string& library, const mjModel* m,
                              std::shared_ptr<const void> keep_alive, const test::MujocoModel& mujoco,
                              const StatePool& pool) {
  auto mj_pool = std::make_shared<const MujocoStatePool>(convertPool(mujoco, pool));
  const std::string suffix = "/" + library + "/" + robot;
  auto add = [&](const std::string& kernel, Kernel f) { registerKernel(kernel + suffix, m, keep_alive, mj_pool, f); };
  add("fk", mujocoFk);
  add("jacobians", mujocoJacobians);
  add("jacobians_jacbody", mujocoJacobiansJacBody);
  add("rnea", mujocoRnea);
  add("crba", mujocoCrba);
  add("crba_sparse", mujocoCrbaSparse);
  add("aba", mujocoAba);
  add("aba_mj_forward", mujocoAbaMjForward);
}

}  // namespace marmot::bench
