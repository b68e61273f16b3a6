#pragma once
// ODEs with closed-form solutions, and central finite differences of step maps in the tangent.
#include <algorithm>
#include <cmath>
#include <memory>

#include "marmot/dynamics/integrator.hpp"

namespace marmot::test {

/// x' = A x, A = [[-0.1, 1], [-1, -0.1]]: x(t) = e^{-0.1 t} [[cos t, sin t], [-sin t, cos t]] x0.
inline std::shared_ptr<OdeSystem> dampedRotation() {
  return makeOde(std::make_shared<EuclideanSpace>(2), 0, 0, [](const auto& x, const auto&, const auto&, auto& xd) {
    xd[0] = -0.1 * x[0] + x[1];
    xd[1] = -x[0] - 0.1 * x[1];
  });
}
inline VecX<double> dampedRotationSolution(const VecX<double>& x0, double t) {
  Eigen::Matrix2d E;
  E << std::cos(t), std::sin(t), -std::sin(t), std::cos(t);
  return std::exp(-0.1 * t) * E * x0;
}

/// x' = -x^2: x(t) = x0 / (1 + x0 t).
inline std::shared_ptr<OdeSystem> riccati() {
  return makeOde(std::make_shared<EuclideanSpace>(1), 0, 0,
                 [](const auto& x, const auto&, const auto&, auto& xd) { xd[0] = -x[0] * x[0]; });
}

/// Harmonic oscillator as a second-order Euclidean system x = (q, v), q'' = -q.
inline std::shared_ptr<OdeSystem> harmonicOscillator() {
  return makeOde(std::make_shared<EuclideanSpace>(EuclideanSpace::secondOrder(1)), 0, 0,
                 [](const auto& x, const auto&, const auto&, auto& xd) {
                   xd[0] = x[1];
                   xd[1] = -x[0];
                 });
}

/// Forced damped pendulum with every kind of input, x = (θ, ω), u = (torque), p = (g/l, damping):
/// θ' = ω, ω' = -p0 sin θ - p1 ω + u0 (second-order Euclidean space).
inline std::shared_ptr<OdeSystem> forcedPendulum() {
  return makeOde(std::make_shared<EuclideanSpace>(EuclideanSpace::secondOrder(1)), 1, 2,
                 [](const auto& x, const auto& u, const auto& p, auto& xd) {
                   using std::sin;
                   xd[0] = x[1];
                   xd[1] = -p[0] * sin(x[0]) - p[1] * x[1] + u[0];
                 });
}

/// Step Jacobians by central differences of h in every input, in the tangent at x_next.
inline StepJacobians finiteDifferenceJacobians(const Integrator& integrator, const OdeSystem& ode,
                                               const VecX<double>& x, const VecX<double>& u, const VecX<double>& p,
                                               double dt, double h) {
  const StateSpace& space = ode.space();
  VecX<double> x0;
  integrator.step(ode, x, u, p, dt, x0);
  const auto tangentOf = [&](const VecX<double>& xi, const VecX<double>& ui, const VecX<double>& pi, double dti) {
    VecX<double> y;
    integrator.step(ode, xi, ui, pi, dti, y);
    return space.difference(x0, y);
  };
  StepJacobians J;
  const int n = ode.ndx(), nu = ode.nu(), np = ode.np();
  J.dx.resize(n, n);
  J.du.resize(n, nu);
  J.dp.resize(n, np);
  for (int i = 0; i < n; ++i) {
    const VecX<double> e = h * VecX<double>::Unit(n, i);
    J.dx.col(i) = (tangentOf(space.integrate(x, e), u, p, dt) - tangentOf(space.integrate(x, -e), u, p, dt)) / (2 * h);
  }
  for (int i = 0; i < nu; ++i) {
    const VecX<double> e = h * VecX<double>::Unit(nu, i);
    J.du.col(i) = (tangentOf(x, u + e, p, dt) - tangentOf(x, u - e, p, dt)) / (2 * h);
  }
  for (int i = 0; i < np; ++i) {
    const VecX<double> e = h * VecX<double>::Unit(np, i);
    J.dp.col(i) = (tangentOf(x, u, p + e, dt) - tangentOf(x, u, p - e, dt)) / (2 * h);
  }
  J.ddt = (tangentOf(x, u, p, dt + h) - tangentOf(x, u, p, dt - h)) / (2 * h);
  return J;
}

/// Largest absolute difference over all four blocks.
inline double maxDifference(const StepJacobians& a, const StepJacobians& b) {
  return std::max({(a.dx - b.dx).cwiseAbs().maxCoeff(), a.du.size() ? (a.du - b.du).cwiseAbs().maxCoeff() : 0.0,
                   a.dp.size() ? (a.dp - b.dp).cwiseAbs().maxCoeff() : 0.0, (a.ddt - b.ddt).cwiseAbs().maxCoeff()});
}

}  // namespace marmot::test
