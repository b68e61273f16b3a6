// balanceContactWrenches (dynamics/contact_balance.hpp) on the floating branched arm: with one
// contact the balancing wrench is unique and the base rows vanish; with two, the answer is the
// least-norm correction of the prior (any other balancing pair is farther from it); bad input.
#include <gtest/gtest.h>

#include "marmot/dynamics/configuration.hpp"
#include "marmot/dynamics/contact_balance.hpp"
#include "marmot/dynamics/rnea.hpp"
#include "marmot/dynamics/urdf.hpp"
#include "support/test_models.hpp"

namespace marmot {
namespace {

Model floatingArm() {
  UrdfOptions opt;
  opt.floating_base = true;
  opt.on_warning = [](const std::string&) {};
  return buildModelFromUrdfFile(test::projectModel("branched_arm.urdf"), opt);
}

TEST(ContactBalance, OneContactGivesTheUniqueWrenchThatZeroesTheBaseRows) {
  const Model m = floatingArm();
  Data<double> data(m);
  std::srand(3);
  const VecX<double> q = integrate(m, neutralConfiguration(m), VecX<double>(VecX<double>::Random(m.nv) * 0.5));
  const VecX<double> v = VecX<double>::Random(m.nv), a = VecX<double>::Random(m.nv);
  const ContactDynamics cd = balanceContactWrenches(m, data, q, v, a, {"finger"});
  ASSERT_EQ(cd.wrenches.size(), 1u);
  EXPECT_LT(cd.base_residual, 1e-9);
  // tau is RNEA with that wrench applied, recomputed here.
  const std::vector<FrameWrench<double>> fext = {
      {m.frameIndex("finger"), Force<double>(cd.wrenches[0].head<3>(), cd.wrenches[0].tail<3>()), ReferenceFrame::Local}};
  EXPECT_LT((rnea<double>(m, data, q, v, a, fext) - cd.tau).cwiseAbs().maxCoeff(), 1e-10);
  // Unique: any prior gives the same wrench.
  const ContactDynamics other = balanceContactWrenches(m, data, q, v, a, {"finger"}, {VecX<double>::Random(6) * 100});
  EXPECT_LT((other.wrenches[0] - cd.wrenches[0]).cwiseAbs().maxCoeff(), 1e-8 * (1 + cd.wrenches[0].norm()));
}

TEST(ContactBalance, TwoContactsCorrectThePriorByTheLeastNorm) {
  const Model m = floatingArm();
  Data<double> data(m);
  std::srand(5);
  const VecX<double> q = integrate(m, neutralConfiguration(m), VecX<double>(VecX<double>::Random(m.nv) * 0.5));
  const VecX<double> zero = VecX<double>::Zero(m.nv);
  const std::vector<VecX<double>> prior = {VecX<double>::Random(6) * 10, VecX<double>::Random(6) * 10};
  const ContactDynamics cd = balanceContactWrenches(m, data, q, zero, zero, {"finger", "side_arm"}, prior);
  EXPECT_LT(cd.base_residual, 1e-9);
  VecX<double> delta(12);
  delta << cd.wrenches[0] - prior[0], cd.wrenches[1] - prior[1];
  std::srand(9);
  for (int trial = 0; trial < 5; ++trial) {
    // Any balancing pair is prior + delta with A delta = r; the answer's delta has the least norm.
    const std::vector<VecX<double>> p2 = {VecX<double>::Random(6) * 10, VecX<double>::Random(6) * 10};
    const ContactDynamics alt = balanceContactWrenches(m, data, q, zero, zero, {"finger", "side_arm"}, p2);
    VecX<double> alt_delta(12);
    alt_delta << alt.wrenches[0] - prior[0], alt.wrenches[1] - prior[1];
    EXPECT_LE(delta.norm(), alt_delta.norm() + 1e-9);
  }
}

TEST(ContactBalance, RefusesBadInputNamingIt) {
  const Model m = floatingArm();
  Data<double> data(m);
  const VecX<double> q = neutralConfiguration(m), zero = VecX<double>::Zero(m.nv);
  EXPECT_THROW(balanceContactWrenches(m, data, q, zero, zero, {"no_such_frame"}), std::out_of_range);
  EXPECT_THROW(balanceContactWrenches(m, data, q.head(3), zero, zero, {"finger"}), std::invalid_argument);
  EXPECT_THROW(balanceContactWrenches(m, data, q, zero, zero, {"finger"}, {VecX<double>::Zero(5)}), std::invalid_argument);
  UrdfOptions fixed;
  fixed.on_warning = [](const std::string&) {};
  const Model f = buildModelFromUrdfFile(test::projectModel("branched_arm.urdf"), fixed);
  Data<double> fd(f);
  try {
    balanceContactWrenches(f, fd, neutralConfiguration(f), VecX<double>::Zero(f.nv), VecX<double>::Zero(f.nv), {"finger"});
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("free-flyer"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace marmot
