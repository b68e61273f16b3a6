// The generated MARM model in MuJoCo 2.2.2: it loads, and marmot's inverse dynamics (RNEA), mass
// matrix (CRBA) and link placements agree with MuJoCo's on random states within 1e-9 relative
// (the criterion of tests/oracle, docs/dynamics-oracle.md), for every variant, with and without the
// tile; MuJoCo's total mass is the model's.
#include <gtest/gtest.h>

#include <mujoco/mujoco.h>

#include <iostream>
#include <random>

#include "marmot/dynamics/dynamics.hpp"
#include "marmot/problems/marm/marm_urdf.hpp"
#include "support/mujoco_model.hpp"

namespace marmot::marm {
namespace {

constexpr double kRelTol = 1e-9;
constexpr double kAbsFloor = 1e-3;  // entries below are compared at kRelTol * kAbsFloor (as tests/oracle)
constexpr int kStates = 50;

struct OracleCase {
  MarmVariant variant;
  std::optional<int> tile_on_arm;
};

/// Worst |a - b| / max(|b|, floor) over all entries.
template <class A, class B>
double worstRelativeError(const A& a, const B& b) {
  EXPECT_EQ(a.rows(), b.rows());
  EXPECT_EQ(a.cols(), b.cols());
  double worst = 0.0;
  for (Eigen::Index c = 0; c < b.cols(); ++c)
    for (Eigen::Index r = 0; r < b.rows(); ++r)
      worst = std::max(worst, std::abs(a(r, c) - b(r, c)) / std::max(std::abs(b(r, c)), kAbsFloor));
  return worst;
}

class MarmMujocoOracle : public ::testing::TestWithParam<OracleCase> {};

TEST_P(MarmMujocoOracle, RneaMassMatrixAndPlacementsMatchMujoco) {
  MarmParameters p = MarmParameters::preset(MarmPreset::Final, GetParam().variant);
  p.tile_on_arm = GetParam().tile_on_arm;
  const test::OracleUrdf oracle = test::makeOracleUrdf(marmUrdf(p), /*floating_base=*/true);
  UrdfOptions options;
  options.strict = true;  // the free-flyer comes from the oracle URDF's floating joint
  // The only changes allowed: full inertias rewritten on principal axes (MuJoCo diagonalises them
  // only to ~1e-7); never an inertia or mass correction, which would mean a non-physical link.
  for (const std::string& fix : oracle.fixes) {
    EXPECT_EQ(fix.find("A + B >= C"), std::string::npos) << fix;
    EXPECT_EQ(fix.find("has no mass"), std::string::npos) << fix;
  }
  const Model model = buildModelFromUrdfString(oracle.xml, options, "marm oracle");
  Data<double> data(model);
  const test::MujocoModel mujoco(oracle.xml, model);
  ASSERT_EQ(model.nv, 6 + 3 * jointsPerLimb(p.variant));

  const mjModel* m = mujoco.mujocoModel();
  double mujoco_mass = 0.0;
  for (int b = 0; b < m->nbody; ++b) mujoco_mass += m->body_mass[b];
  EXPECT_NEAR(mujoco_mass, p.totalMass(), 1e-9);

  std::mt19937 rng(20240607);
  std::normal_distribution<double> normal(0.0, 1.0);
  double worst_tau = 0.0, worst_M = 0.0, worst_pose = 0.0;
  for (int t = 0; t < kStates; ++t) {
    const VecX<double> q = randomConfiguration(model, rng);
    VecX<double> v(model.nv), a(model.nv);
    for (int i = 0; i < model.nv; ++i) {
      v[i] = normal(rng);
      a[i] = normal(rng);
    }
    worst_tau = std::max(worst_tau, worstRelativeError(rnea(model, data, q, v, a), mujoco.inverseDynamics(q, v, a)));
    worst_M = std::max(worst_M, worstRelativeError(crba(model, data, q), mujoco.massMatrix(q)));
    forwardKinematics(model, data, q);
    updateFramePlacements(model, data);
    for (int arm = 1; arm <= 3; ++arm) {
      const FrameIndex f = model.frameIndex(marmTcpFrame(arm));
      const SE3<double> oracle_tcp = mujoco.bodyPlacement(q, f);
      worst_pose = std::max({worst_pose, worstRelativeError(data.oMf[f].p, oracle_tcp.p),
                             worstRelativeError(data.oMf[f].R, oracle_tcp.R)});
    }
  }
  EXPECT_LT(worst_tau, kRelTol);
  EXPECT_LT(worst_M, kRelTol);
  EXPECT_LT(worst_pose, kRelTol);
  std::cout << "[marm oracle] " << toString(p.variant) << (p.tile_on_arm ? " + tile" : "") << ", " << kStates
            << " states: worst relative error RNEA " << worst_tau << ", M " << worst_M << ", TCP placement "
            << worst_pose << "; makeOracleUrdf made " << oracle.fixes.size() << " fixes, e.g. "
            << (oracle.fixes.empty() ? "-" : oracle.fixes.front()) << "\n";
}

INSTANTIATE_TEST_SUITE_P(Marm, MarmMujocoOracle,
                         ::testing::Values(OracleCase{MarmVariant::SixDofOffset, {}},
                                           OracleCase{MarmVariant::SixDofInline, {}},
                                           OracleCase{MarmVariant::SevenDofOffset, {}},
                                           OracleCase{MarmVariant::SixDofOffset, 2}),
                         [](const auto& info) {
                           std::string name = toString(info.param.variant);
                           for (char& c : name)
                             if (c == '-') c = '_';
                           return "v" + name + (info.param.tile_on_arm ? "_tile" : "");
                         });

}  // namespace
}  // namespace marmot::marm
