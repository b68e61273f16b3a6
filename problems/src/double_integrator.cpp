// double-integrator: x'' = u, rest to rest from x = 0 to x = 1 in T = 1 s, minimise ∫ u² dt written
// as Σ dt u_k² (u piecewise constant on each interval).
//
// Continuous optimum: u(t) = 6 - 12 t, cost 12. With piecewise-constant u the discrete problem is
// min Σ h u_k² s.t. Σ h u_k = 0, Σ a_k u_k = 1 (a_k the effect of u_k on the final position), whose
// optimum is exactly 12 N² / (N² - 1) for RK4 (exact on this ODE), explicit Euler and semi-implicit
// Euler alike (checked by solving the 2 x 2 Lagrange system by hand): 12.0048019... at N = 50. The
// reference is that value, so that a solver is held to its own tolerance, not the grid's.
#include "builders.hpp"
#include "marmot/dynamics/ode.hpp"

namespace marmot::problems::detail {

BuiltProblem buildDoubleIntegrator(const ProblemSettings& settings) {
  const int N = settings.nodes;
  checkNodes("double-integrator", N);
  auto space = std::make_shared<EuclideanSpace>(EuclideanSpace::secondOrder(1));
  auto ode = makeOde(space, 1, 0, [](const auto& x, const auto& u, const auto&, auto& xdot) {
    xdot[0] = x[1];
    xdot[1] = u[0];
  });

  auto p = std::make_shared<ocp::Problem>(N);
  const auto x = p->addState("x", space, {"pos", "vel"});
  const auto u = p->addInput("u", 1, {"acc"});
  p->setTimeStep(1.0 / N);
  p->setDynamics(x, u, ode, makeIntegrator(settings.integrator, *space));
  p->setInitialState(x, Eigen::Vector2d(0, 0));
  p->setFinalState(x, Eigen::Vector2d(1, 0));
  p->addResidual("effort", ocp::NodeSet::inputs(), {u},
                 ocp::makeTerm(1, [](const auto& in, auto r) { r[0] = in[0][0] * std::sqrt(in.dt); }));
  for (int k = 0; k <= N; ++k)
    p->setInitialGuess(x, ocp::NodeSet::list({k}), Eigen::Vector2d(double(k) / N, 1.0));

  BuiltProblem b;
  b.problem = p;
  b.outputs = [](const ocp::Solution& s) {
    const auto& xs = s["x"];
    double peak = 0.0;
    for (const auto& uk : s["u"]) peak = std::max(peak, std::abs(uk[0]));
    return Outputs{{"final_time", s.times.back()}, {"final_position", xs.back()[0]}, {"peak_acceleration", peak}};
  };
  const double n2 = double(N) * N;
  b.reference = Reference{"cost", 12.0 * n2 / (n2 - 1.0), 1e-5, true,
                          "exact optimum of the discretised problem, 12 N^2/(N^2-1) (continuous: 12)"};
  b.units = {{"time", "s"}, {"x.pos", "m"}, {"x.vel", "m/s"}, {"u.acc", "m/s^2"}, {"final_time", "s"},
             {"final_position", "m"}, {"peak_acceleration", "m/s^2"}};
  return b;
}

}  // namespace marmot::problems::detail
