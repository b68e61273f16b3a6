// jetJacobian against central differences (across several Jet chunks), state spaces (⊕/⊖ round trips
// on a free-flyer), OdeSystem Jacobians (Jets, user-supplied, tangent fx) and argument checks.
#include <gtest/gtest.h>

#include <random>

#include "integrators/ode_fixtures.hpp"
#include "marmot/dynamics/dynamics.hpp"
#include "marmot/dynamics/ode.hpp"

namespace marmot {
namespace {

// f: R^19 -> R^5, smooth and coupled, so that every one of the 3 chunks of 8 directions matters.
struct Coupled {
  template <class S>
  void operator()(const VecX<S>& in, VecX<S>& out) const {
    using std::cos;
    using std::exp;
    using std::sin;
    for (int r = 0; r < out.size(); ++r) {
      S acc(0.0);
      for (int i = 0; i < in.size(); ++i) acc += sin(in[i] * double(r + 1)) * double(i + 1) / 10.0;
      out[r] = exp(acc / 5.0) + in[r] * in[in.size() - 1 - r] + cos(in[2 * r]);
    }
  }
};

TEST(JetJacobian, MatchesCentralDifferencesAcrossChunks) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  VecX<double> x(19);
  for (auto& xi : x) xi = d(rng);
  VecX<double> value;
  const MatX<double> J = jetJacobian(Coupled{}, x, 5, &value);
  ASSERT_EQ(J.rows(), 5);
  ASSERT_EQ(J.cols(), 19);
  VecX<double> y(5);
  Coupled{}(x, y);
  EXPECT_LT((value - y).cwiseAbs().maxCoeff(), 1e-15);
  const double h = 1e-6;
  MatX<double> fd(5, 19);
  for (int i = 0; i < 19; ++i) {
    VecX<double> yp(5), ym(5);
    Coupled{}(VecX<double>(x + h * VecX<double>::Unit(19, i)), yp);
    Coupled{}(VecX<double>(x - h * VecX<double>::Unit(19, i)), ym);
    fd.col(i) = (yp - ym) / (2 * h);
  }
  EXPECT_LT((J - fd).cwiseAbs().maxCoeff(), 1e-8);  // central differences: O(h^2) + rounding/h
}

TEST(JetJacobian, HandlesZeroInputsAndRejectsResizing) {
  VecX<double> value;
  const MatX<double> J = jetJacobian([](const auto&, auto& out) { out[0] = out[0] * 0.0 + 2.0; }, VecX<double>(0), 1, &value);
  EXPECT_EQ(J.cols(), 0);
  EXPECT_EQ(value[0], 2.0);
  EXPECT_THROW(jetJacobian([](const auto& in, auto& out) { out = in; }, VecX<double>::Ones(3), 2),
               std::invalid_argument);
}

constexpr const char* kFreeBodyUrdf = R"(<robot name="body">
  <link name="body"><inertial><origin xyz="0.1 -0.05 0.02"/><mass value="2.0"/>
    <inertia ixx="0.3" ixy="0.01" ixz="0" iyy="0.25" iyz="0.02" izz="0.1"/></inertial></link>
</robot>)";

Model freeBody() {
  UrdfOptions opt;
  opt.floating_base = true;
  return buildModelFromUrdfString(kFreeBodyUrdf, opt);
}

TEST(StateSpace, MultibodyIntegrateDifferenceRoundTrip) {
  const MultibodyStateSpace space(freeBody());
  ASSERT_EQ(space.nx(), 13);
  ASSERT_EQ(space.ndx(), 12);
  EXPECT_TRUE(space.isSecondOrder());
  EXPECT_FALSE(space.isEuclidean());
  EXPECT_EQ(space.nq(), 7);
  EXPECT_EQ(space.nv(), 6);
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    VecX<double> x(13), dx(12);
    x << randomConfiguration(space.model(), rng), VecX<double>::Random(6);
    for (auto& v : dx) v = n(rng);
    const VecX<double> y = space.integrate(x, dx);
    EXPECT_NEAR(y.segment<4>(3).norm(), 1.0, 1e-14);
    EXPECT_LT((space.difference(x, y) - dx).cwiseAbs().maxCoeff(), 1e-10);
  }
  const VecX<double> x0 = space.neutral();
  EXPECT_EQ(x0[6], 1.0);  // qw of the identity quaternion
  EXPECT_THROW(space.integrate(VecX<double>(x0.head(12)), VecX<double>::Zero(12)), std::invalid_argument);
  EXPECT_THROW(space.difference(x0, VecX<double>::Zero(12)), std::invalid_argument);
}

TEST(StateSpace, EuclideanSecondOrderSplitAndFirstOrderRefusal) {
  const EuclideanSpace first(3);
  EXPECT_FALSE(first.isSecondOrder());
  EXPECT_THROW(first.nq(), std::logic_error);
  const EuclideanSpace second = EuclideanSpace::secondOrder(2);
  EXPECT_EQ(second.nx(), 4);
  EXPECT_EQ(second.nq(), 2);
  EXPECT_EQ(second.nv(), 2);
  EXPECT_THROW(EuclideanSpace(-1), std::invalid_argument);
}

// fx is w.r.t. the tangent perturbation x ⊕ δ: check it against differences of f(x ⊕ ±h e_i).
TEST(OdeSystem, JetJacobiansAreTangentOnAFreeFlyer) {
  auto space = std::make_shared<MultibodyStateSpace>(freeBody());
  auto ode = makeForwardDynamicsOde(space);
  std::mt19937 rng(11);
  VecX<double> x(13), u(6);
  x << randomConfiguration(space->model(), rng), 0.3, -0.2, 0.5, 1.0, -2.0, 0.7;
  u << 0.5, -1.0, 2.0, 0.1, 0.3, -0.2;
  OdeJacobians J;
  ode->jacobians(x, u, VecX<double>(0), J);
  ASSERT_EQ(J.fx.rows(), 12);
  ASSERT_EQ(J.fx.cols(), 12);
  ASSERT_EQ(J.fu.cols(), 6);
  ASSERT_EQ(J.fp.cols(), 0);
  const double h = 1e-6;
  for (int i = 0; i < 12; ++i) {
    VecX<double> fp, fm;
    ode->rhs(space->integrate(x, h * VecX<double>::Unit(12, i)), u, VecX<double>(0), fp);
    ode->rhs(space->integrate(x, -h * VecX<double>::Unit(12, i)), u, VecX<double>(0), fm);
    EXPECT_LT((J.fx.col(i) - (fp - fm) / (2 * h)).cwiseAbs().maxCoeff(), 1e-7) << "column " << i;
  }
  for (int i = 0; i < 6; ++i) {
    VecX<double> fp, fm;
    ode->rhs(x, VecX<double>(u + h * VecX<double>::Unit(6, i)), VecX<double>(0), fp);
    ode->rhs(x, VecX<double>(u - h * VecX<double>::Unit(6, i)), VecX<double>(0), fm);
    EXPECT_LT((J.fu.col(i) - (fp - fm) / (2 * h)).cwiseAbs().maxCoeff(), 1e-7) << "column " << i;
  }
}

TEST(OdeSystem, UserJacobiansAreUsedAndSizeChecked) {
  auto f = [](const auto& x, const auto& u, const auto& p, auto& xd) {
    xd[0] = p[0] * x[0] * x[0] + u[0];
  };
  int calls = 0;
  auto ode = makeOde(std::make_shared<EuclideanSpace>(1), 1, 1, f,
                     [&calls](const VecX<double>& x, const VecX<double>&, const VecX<double>& p, OdeJacobians& J) {
                       ++calls;
                       J.fx(0, 0) = 2 * p[0] * x[0];
                       J.fu(0, 0) = 1.0;
                       J.fp(0, 0) = x[0] * x[0];
                     });
  EXPECT_TRUE(ode->hasUserJacobians());
  OdeJacobians J;
  const VecX<double> x = VecX<double>::Constant(1, 0.5), u = VecX<double>::Constant(1, 2.0),
                     p = VecX<double>::Constant(1, 3.0);
  ode->jacobians(x, u, p, J);
  EXPECT_EQ(calls, 1);
  EXPECT_DOUBLE_EQ(J.f[0], 3.0 * 0.25 + 2.0);
  EXPECT_DOUBLE_EQ(J.fx(0, 0), 3.0);
  EXPECT_DOUBLE_EQ(J.fp(0, 0), 0.25);
  auto jet_ode = makeOde(std::make_shared<EuclideanSpace>(1), 1, 1, f);
  OdeJacobians Jj;
  jet_ode->jacobians(x, u, p, Jj);
  EXPECT_DOUBLE_EQ(Jj.fx(0, 0), J.fx(0, 0));
  EXPECT_DOUBLE_EQ(Jj.fu(0, 0), J.fu(0, 0));
  EXPECT_DOUBLE_EQ(Jj.fp(0, 0), J.fp(0, 0));

  auto bad = makeOde(std::make_shared<EuclideanSpace>(1), 1, 1, f,
                     [](const VecX<double>&, const VecX<double>&, const VecX<double>&, OdeJacobians& J) {
                       J.fx.resize(2, 2);
                     });
  EXPECT_THROW(bad->jacobians(x, u, p, J), std::invalid_argument);
}

TEST(OdeSystem, BadInputGivesClearErrors) {
  auto ode = test::forcedPendulum();
  VecX<double> xd;
  const VecX<double> x = VecX<double>::Zero(2), u = VecX<double>::Zero(1), p = VecX<double>::Ones(2);
  try {
    ode->rhs(VecX<double>::Zero(3), u, p, xd);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("x has size 3, expected 2"), std::string::npos) << e.what();
  }
  VecX<double> nan_u = u;
  nan_u[0] = std::nan("");
  try {
    ode->rhs(x, nan_u, p, xd);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("u[0] is not finite"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ode->rhs(x, u, VecX<double>::Ones(3), xd), std::invalid_argument);
  auto log_ode = makeOde(std::make_shared<EuclideanSpace>(1), 0, 0, [](const auto& x, const auto&, const auto&, auto& xd) {
    using std::log;
    xd[0] = log(x[0]);
  });
  EXPECT_THROW(log_ode->rhs(VecX<double>::Constant(1, -1.0), VecX<double>(0), VecX<double>(0), xd), std::domain_error);
  EXPECT_THROW(makeOde(nullptr, 0, 0, [](const auto&, const auto&, const auto&, auto&) {}), std::invalid_argument);
}

}  // namespace
}  // namespace marmot
