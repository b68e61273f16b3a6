#pragma once
// Problems with known answers, shared by the NLopt and Ipopt backend tests.
#include <Eigen/Dense>

#include <cmath>
#include <limits>
#include <memory>

#include "marmot/dynamics/explicit_integrators.hpp"
#include "marmot/dynamics/ode.hpp"
#include "marmot/dynamics/urdf.hpp"
#include "marmot/ocp/problem.hpp"

namespace marmot::test {

constexpr double kInf = std::numeric_limits<double>::infinity();

/// Hock–Schittkowski 71 as a Problem with one Single "x" of size 4:
///   min x0 x3 (x0 + x1 + x2) + x2   s.t.  x0 x1 x2 x3 >= 25,  |x|² = 40,  1 <= x <= 5,
/// from (1, 5, 5, 1); f* = 17.0140173 at (1, 4.7429994, 3.8211503, 1.3794082).
inline ocp::Problem hs071() {
  using namespace ocp;
  Problem p(1);
  p.setTimeStep(1.0);
  auto x = p.addSingle("x", 4);
  p.setBounds(x, NodeSet::all(), Eigen::Vector4d::Constant(1.0), Eigen::Vector4d::Constant(5.0));
  p.setInitialGuess(x, NodeSet::all(), Eigen::Vector4d(1, 5, 5, 1));
  p.addCost("f", NodeSet::initial(), {x}, makeTerm(1, [](const auto& in, auto r) {
              const auto& v = in[0];
              r[0] = v[0] * v[3] * (v[0] + v[1] + v[2]) + v[2];
            }));
  p.addConstraint("product", NodeSet::initial(), {x},
                  makeTerm(1, [](const auto& in, auto r) { r[0] = in[0][0] * in[0][1] * in[0][2] * in[0][3]; }),
                  VecX<double>::Constant(1, 25.0), VecX<double>::Constant(1, kInf));
  p.addEquality("sphere", NodeSet::initial(), {x},
                makeTerm(1, [](const auto& in, auto r) { r[0] = in[0].squaredNorm() - 40.0; }));
  return p;
}
inline constexpr double kHs071Optimum = 17.0140173;

inline std::shared_ptr<OdeSystem> doubleIntegratorOde() {
  return makeOde(std::make_shared<EuclideanSpace>(2), 1, 0, [](const auto& x, const auto& u, const auto&, auto& xdot) {
    xdot[0] = x[1];
    xdot[1] = u[0];
  });
}

/// Rest-to-rest double integrator: x = (pos, vel) from (0, 0) to (1, 0) in T = 1, RK4 on N
/// intervals, minimise Σ dt u_k². The continuous optimum u = 6 − 12 t costs 12.
inline ocp::Problem doubleIntegratorEnergy(int N) {
  using namespace ocp;
  Problem p(N);
  auto x = p.addState("x", 2, {"pos", "vel"});
  auto u = p.addInput("u", 1);
  p.setTimeStep(1.0 / N);
  p.setDynamics(x, u, doubleIntegratorOde(), std::make_shared<RungeKutta4>());
  p.setInitialState(x, Eigen::Vector2d(0, 0));
  p.setFinalState(x, Eigen::Vector2d(1, 0));
  p.addResidual("effort", NodeSet::inputs(), {u},
                makeTerm(1, [](const auto& in, auto r) { r[0] = in[0][0] * std::sqrt(in.dt); }));
  return p;
}

/// The exact optimum of doubleIntegratorEnergy(N), independently of any solver: with u constant
/// on each interval (RK4 is exact for it), x_N = Σ u_k b_k with b_k = (dt (T − t_k − dt/2), dt),
/// so min Σ dt u² subject to B u = (1, 0) is (1,0) (B D⁻¹ Bᵀ)⁻¹ (1,0)ᵀ with D = dt I. It works out
/// as 12 N² / (N² − 1): 12.030 at N = 20, 12.0048 at N = 50 (piecewise-constant u costs more).
/// The test of this function checks the closed form.
inline double doubleIntegratorEnergyOptimum(int N) {
  const double dt = 1.0 / N;
  Eigen::MatrixXd B(2, N);
  for (int k = 0; k < N; ++k) B.col(k) << dt * (1.0 - k * dt - dt / 2), dt;
  const Eigen::Matrix2d G = B * B.transpose() / dt;
  const Eigen::Vector2d target(1, 0);
  return target.dot(G.ldlt().solve(target));
}

/// Minimum time: double integrator, |u| <= 1, (0, 0) -> (1, 0), T free in [0.5, T_upper].
/// T* = 2 (bang-bang, switching at T/2: exact on a grid with N even). T_upper < 2 is infeasible.
inline ocp::Problem minimumTimeDoubleIntegrator(int N, double T_upper = 10.0, double T_guess = 3.0) {
  using namespace ocp;
  Problem p(N);
  auto x = p.addState("x", 2, {"pos", "vel"});
  auto u = p.addInput("u", 1);
  auto T = p.setFreeFinalTime(std::min(T_guess, T_upper), 0.5, T_upper);
  p.setDynamics(x, u, doubleIntegratorOde(), std::make_shared<RungeKutta4>());
  p.setBounds(u, NodeSet::inputs(), VecX<double>::Constant(1, -1.0), VecX<double>::Constant(1, 1.0));
  p.setInitialState(x, Eigen::Vector2d(0, 0));
  p.setFinalState(x, Eigen::Vector2d(1, 0));
  p.addCost("time", NodeSet::final(), {T}, makeTerm(1, [](const auto& in, auto r) { r[0] = in[0][0]; }), 0.0);
  return p;
}

inline constexpr const char* kFreeBodyUrdf = R"(<robot name="body"><link name="base"><inertial>
  <origin xyz="0.02 -0.01 0.03"/><mass value="2"/>
  <inertia ixx="0.1" iyy="0.2" izz="0.3" ixy="0" ixz="0" iyz="0"/></inertial></link></robot>)";

inline std::shared_ptr<MultibodyStateSpace> freeBodySpace() {
  UrdfOptions opt;
  opt.floating_base = true;
  return std::make_shared<MultibodyStateSpace>(buildModelFromUrdfString(kFreeBodyUrdf, opt));
}

/// A free-flying rigid body (x = (position, quaternion xyzw, body twist), nx = 13, ndx = 12) under a
/// body wrench, from rest at the origin to rest at `target` (a pose turned 90° about z and shifted)
/// in T = 1 under gravity, minimising Σ dt |wrench|².
inline ocp::Problem freeFlyerReorientation(int N, const std::shared_ptr<MultibodyStateSpace>& space,
                                           VecX<double>* target_out = nullptr) {
  using namespace ocp;
  Problem p(N);
  auto x = p.addState("x", space);
  auto u = p.addInput("wrench", 6);
  p.setTimeStep(1.0 / N);
  p.setDynamics(x, u, makeForwardDynamicsOde(space), std::make_shared<RungeKutta4>());
  VecX<double> start = space->neutral();
  VecX<double> target = space->neutral();
  const Eigen::Quaterniond q(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  target.head<3>() << 0.5, -0.2, 0.3;
  target.segment<4>(3) << q.x(), q.y(), q.z(), q.w();
  p.setInitialState(x, start);
  p.setFinalState(x, target);
  p.addResidual("effort", NodeSet::inputs(), {u},
                makeTerm(6, [](const auto& in, auto r) { r = in[0] * std::sqrt(in.dt); }));
  if (target_out) *target_out = target;
  return p;
}

}  // namespace marmot::test
