// RK4 (and the Euler variants) on MultibodyStateSpace: a torque-free rigid body with a floating
// base, an asymmetric inertia and an offset centre of mass, in zero gravity, under marmot::aba.
// Checks: unit quaternion, conservation of energy and world momentum, observed order against a
// fine-step reference, and step Jacobians against central differences in the tangent.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "integrators/ode_fixtures.hpp"
#include "marmot/dynamics/dynamics.hpp"
#include "marmot/dynamics/explicit_integrators.hpp"

namespace marmot {
namespace {

constexpr const char* kTumblingBody = R"(<robot name="tumbler">
  <link name="body"><inertial><origin xyz="0.05 -0.03 0.02" rpy="0.3 -0.2 0.1"/><mass value="3.0"/>
    <inertia ixx="0.4" ixy="0" ixz="0" iyy="0.3" iyz="0" izz="0.15"/></inertial></link>
</robot>)";

struct FreeBody {
  std::shared_ptr<MultibodyStateSpace> space;
  std::shared_ptr<OdeSystem> ode;
  VecX<double> x0;
  VecX<double> tau;  // zero

  FreeBody() {
    UrdfOptions opt;
    opt.floating_base = true;
    Model model = buildModelFromUrdfString(kTumblingBody, opt);
    model.gravity.setZero();
    space = std::make_shared<MultibodyStateSpace>(model);
    ode = makeForwardDynamicsOde(space);
    x0.resize(13);
    // position, quaternion (x, y, z, w) normalised, body linear velocity, body angular velocity
    // spinning mostly about the intermediate axis: the classic unstable tumble.
    Eigen::Quaterniond q(Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()));
    x0 << 0.1, 0.2, 0.3, q.x(), q.y(), q.z(), q.w(), 0.2, -0.1, 0.3, 0.1, 3.0, 0.2;
    tau = VecX<double>::Zero(6);
  }
  double energy(const VecX<double>& x) const {
    Data<double> data(space->model());
    const VecX<double> v = x.tail(6);
    return 0.5 * v.dot(crba<double>(space->model(), data, x.head(7)) * v);
  }
  Vec6<double> worldMomentum(const VecX<double>& x) const {
    Data<double> data(space->model());
    forwardKinematics<double>(space->model(), data, x.head(7));
    const Force<double> h = space->model().bodies[1] * Motion<double>::fromVector(x.tail(6));
    const Force<double> w = data.oMi[1].act(h);
    Vec6<double> out;
    out << w.f, w.n;
    return out;
  }
};

const VecX<double> kNone(0);

TEST(FreeFlyerRk4, KeepsUnitQuaternionAndConservesEnergyAndMomentum) {
  const FreeBody body;
  const RungeKutta4 rk4;
  const double dt = 0.01;
  VecX<double> x = body.x0;
  const double E0 = body.energy(x);
  const Vec6<double> h0 = body.worldMomentum(x);
  double worst_q = 0, worst_E = 0, worst_h = 0;
  for (int k = 0; k < 500; ++k) {  // 5 s
    rk4.step(*body.ode, x, body.tau, kNone, dt, x);
    worst_q = std::max(worst_q, std::abs(x.segment<4>(3).norm() - 1.0));
    worst_E = std::max(worst_E, std::abs(body.energy(x) - E0) / E0);
    worst_h = std::max(worst_h, (body.worldMomentum(x) - h0).norm() / h0.norm());
  }
  std::printf("[free-flyer] RK4 dt=%.3f over 5 s: max | |quat| - 1 | = %.1e, max rel energy error = %.2e, "
              "max rel momentum error = %.2e (E0 = %.4f)\n",
              dt, worst_q, worst_E, worst_h, E0);
  EXPECT_LT(worst_q, 1e-14);  // the SE(3) exponential keeps it unit up to rounding
  // Measured 8.1e-10 and 7.6e-5. RK4 on SE(3) is order 2
  // here (next test), and the momentum error shows it: it falls by 4 when dt is halved.
  EXPECT_LT(worst_E, 1e-7);
  EXPECT_LT(worst_h, 1e-3);
}

// Error at T = 1 against RK4 with dt = 5e-5 as the reference, in the tangent. Summing the stage
// velocities in the tangent at x ignores the dexp correction of SE(3), O(h^2) for a tumbling body:
// the observed order is 2, not 4 (it is 4 on vector spaces, test_explicit.cpp).
TEST(FreeFlyerRk4, ObservedOrderOnSE3) {
  const FreeBody body;
  const double T = 1.0;
  VecX<double> ref;
  RungeKutta4(20000).step(*body.ode, body.x0, body.tau, kNone, T, ref);
  double previous = 0;
  for (int n : {20, 40, 80}) {
    VecX<double> x;
    RungeKutta4(n).step(*body.ode, body.x0, body.tau, kNone, T, x);
    const double err = body.space->difference(ref, x).norm();
    if (previous > 0) {
      const double order = std::log2(previous / err);
      std::printf("[order] RungeKutta4 on SE(3) N=%d err=%.3e order=%.3f\n", n, err, order);
      EXPECT_NEAR(order, 2.0, 0.3);
    } else {
      std::printf("[order] RungeKutta4 on SE(3) N=%d err=%.3e\n", n, err);
    }
    previous = err;
  }
}

TEST(FreeFlyerJacobians, MatchCentralDifferencesInTheTangent) {
  const FreeBody body;
  VecX<double> tau(6);
  tau << 0.3, -0.2, 0.1, 0.05, -0.1, 0.2;
  for (int which = 0; which < 3; ++which) {
    std::unique_ptr<Integrator> integrator;
    if (which == 0) integrator = std::make_unique<RungeKutta4>(2);
    if (which == 1) integrator = std::make_unique<ExplicitEuler>();
    if (which == 2) integrator = std::make_unique<SemiImplicitEuler>();
    StepJacobians J;
    VecX<double> y;
    integrator->step(*body.ode, body.x0, tau, kNone, 0.05, y, &J);
    ASSERT_EQ(J.dx.rows(), 12);
    ASSERT_EQ(J.du.cols(), 6);
    const StepJacobians fd = test::finiteDifferenceJacobians(*integrator, *body.ode, body.x0, tau, kNone, 0.05, 1e-6);
    const double err = test::maxDifference(J, fd);
    std::printf("[jacobian] free-flyer %s |J - FD|max = %.2e (|J|max = %.2f)\n", integrator->name().c_str(), err,
                J.dx.cwiseAbs().maxCoeff());
    EXPECT_LT(err, 1e-7) << integrator->name();
  }
}

}  // namespace
}  // namespace marmot
