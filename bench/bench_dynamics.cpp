// bench_dynamics: per-call time of the rigid-body kernels of marmot (double and Jet) and of MuJoCo
// on the same models and the same seeded random states. bench/run_dynamics_bench.sh turns the
// output into a table; docs/benchmarks.md states what each MuJoCo kernel includes.
//
// Both libraries load the same corrected URDF (test::makeOracleUrdf: meshes stripped, massless
// links given a tiny mass, inertias made physical, floating base as a URDF floating joint). Before
// anything is timed, MuJoCo's answers are checked against marmot's on every state of the pool.
#include <benchmark/benchmark.h>

#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <stdexcept>

#include <mujoco/mujoco.h>

#include "bench_robots.hpp"
#include "fused_mujoco_model.hpp"
#include "marmot_benchmarks.hpp"
#include "mujoco_benchmarks.hpp"

namespace {

std::string readText(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("bench_dynamics: cannot read " + path);
  std::ostringstream os;
  os << in.rdbuf();
  return os.str();
}

/// Largest relative difference between MuJoCo's and marmot's RNEA, CRBA and ABA accepted before
/// timing. Observed: ~1e-15 on the oracle model, up to ~3e-10 with fixed links fused (MuJoCo
/// recombines the fused inertias); a wrong model or a missing term shows as 1e-3 or more.
constexpr double kAgreementTolerance = 1e-6;

}  // namespace

int main(int argc, char** argv) {
  using namespace marmot::bench;
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;

  int registered = 0;
  for (const BenchRobot& robot : benchRobots()) {
    const auto path = sharedRobotPath(robot.urdf_file);
    if (!path) {
      std::cerr << "bench_dynamics: " << MARMOT_BENCH_ROBOTS_DIR << "/" << robot.urdf_file
                << " is absent; robot " << robot.name << " skipped\n";
      continue;
    }
    const marmot::test::OracleUrdf urdf = marmot::test::makeOracleUrdf(readText(*path), robot.floating_base);
    marmot::UrdfOptions options;  // no floating_base: the oracle URDF has its own floating joint
    options.on_warning = [](const std::string&) {};
    auto model = std::make_shared<const marmot::Model>(
        marmot::buildModelFromUrdfString(urdf.xml, options, robot.urdf_file + " (oracle copy)"));
    auto mujoco = std::make_shared<const marmot::test::MujocoModel>(urdf.xml, *model);
    auto pool = std::make_shared<const StatePool>(makeStatePool(*model, 42));
    auto jet_pool = std::make_shared<const JetStatePool>(makeJetStatePool(*pool, 43));

    auto fused = std::make_shared<const FusedMujocoModel>(urdf.xml, *mujoco);

    // Timings only compare like with like if both libraries compute the same thing on the same model.
    struct Variant {
      const char* library;
      const mjModel* m;
      std::shared_ptr<const void> keep_alive;
    };
    const Variant variants[] = {{"mujoco", mujoco->mujocoModel(), mujoco},
                                {"mujoco_fused", fused->mujocoModel(), fused}};
    for (const Variant& variant : variants) {
      const Agreement agreement = checkMujocoAgainstMarmot(*model, variant.m, *mujoco, *pool);
      std::cerr << "bench_dynamics: " << robot.name << " (nv = " << model->nv << ", " << variant.library
                << ", " << variant.m->nbody << " bodies; marmot " << model->njoints()
                << " joints): largest relative difference to marmot over " << kPoolSize << " states: rnea "
                << agreement.rnea << ", crba " << agreement.crba << ", aba " << agreement.aba << "\n";
      if (!(agreement.worst() < kAgreementTolerance)) {
        std::cerr << "bench_dynamics: " << robot.name << ": " << variant.library << " and marmot disagree beyond "
                  << kAgreementTolerance << "; the timings would not compare the same computation\n";
        return 2;
      }
    }
    registerMarmotBenchmarks(robot.name, model, pool, jet_pool);
    for (const Variant& variant : variants)
      registerMujocoBenchmarks(robot.name, variant.library, variant.m, variant.keep_alive, *mujoco, *pool);
    ++registered;
  }
  if (registered == 0) {
    std::cerr << "bench_dynamics: no robot found in " << MARMOT_BENCH_ROBOTS_DIR << "; nothing to run\n";
    return 0;
  }
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
