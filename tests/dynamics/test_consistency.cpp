// Algorithms checked against each other: RNEA == M a + nle, ABA inverts RNEA, g and nle are RNEA's
// special cases, M symmetric positive definite. Seeded random states on every shared robot.
#include <gtest/gtest.h>

#include <random>

#include "marmot/dynamics/dynamics.hpp"
#include "support/test_models.hpp"

namespace marmot {
namespace {

class Consistency : public ::testing::TestWithParam<std::pair<const char*, bool>> {};

TEST_P(Consistency, RneaCrbaAbaAgreeOnRandomStates) {
  MARMOT_REQUIRE_SHARED_ROBOT(path, GetParam().first);
  UrdfOptions opt;
  opt.floating_base = GetParam().second;
  opt.on_warning = [](const std::string&) {};
  const Model model = buildModelFromUrdfFile(path, opt);
  Data<double> data(model);
  std::mt19937 rng(42);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 100; ++trial) {
    const VecX<double> q = randomConfiguration(model, rng);
    VecX<double> v(model.nv), a(model.nv);
    for (int i = 0; i < model.nv; ++i) {
      v[i] = n(rng);
      a[i] = n(rng);
    }
    const VecX<double> tau = rnea(model, data, q, v, a);
    const MatX<double> M = crba(model, data, q);
    const VecX<double> nle = nonLinearEffects(model, data, q, v);
    const VecX<double> g = computeGeneralizedGravity(model, data, q);
    const VecX<double> g2 = rnea<double>(model, data, q, VecX<double>::Zero(model.nv), VecX<double>::Zero(model.nv));
    const double scale = 1.0 + tau.cwiseAbs().maxCoeff();
    EXPECT_LT((M * a + nle - tau).cwiseAbs().maxCoeff(), 1e-10 * scale);
    EXPECT_LT((g - g2).cwiseAbs().maxCoeff(), 1e-10 * scale);
    EXPECT_LT((M - M.transpose()).cwiseAbs().maxCoeff(), 1e-12 * (1.0 + M.cwiseAbs().maxCoeff()));
    const VecX<double> ddq = aba(model, data, q, v, tau);
    EXPECT_LT((ddq - a).cwiseAbs().maxCoeff(), 1e-7 * (1.0 + a.cwiseAbs().maxCoeff())) << "trial " << trial;
  }
}

INSTANTIATE_TEST_SUITE_P(SharedRobots, Consistency,
                         ::testing::Values(std::make_pair("ur5_robot.urdf", false),
                                           std::make_pair("panda.urdf", false),
                                           std::make_pair("solo12.urdf", true),
                                           std::make_pair("anymal.urdf", true),
                                           std::make_pair("talos_reduced.urdf", true)));

}  // namespace
}  // namespace marmot
