// min-time-double-integrator: x'' = u, |u| <= 1, from (0, 0) to (1, 0) in minimum time T.
// Optimum: bang-bang, u = +1 then -1, switching at T/2, T* = 2. With an even number of intervals
// the switch falls on a node and the discrete optimum is exactly T = 2 for RK4, explicit and
// semi-implicit Euler (the final position is T²/4 in all three).
#include "builders.hpp"
#include "marmot/dynamics/ode.hpp"

namespace marmot::problems::detail {

BuiltProblem buildMinTimeWithLimit(const std::string& problem, const ProblemSettings& settings, double max_final_time,
                                   double final_time_guess) {
  const int N = settings.nodes;
  checkNodes(problem, N, 2);
  auto space = std::make_shared<EuclideanSpace>(EuclideanSpace::secondOrder(1));
  auto ode = makeOde(space, 1, 0, [](const auto& x, const auto& u, const auto&, auto& xdot) {
    xdot[0] = x[1];
    xdot[1] = u[0];
  });

  auto p = std::make_shared<ocp::Problem>(N);
  const auto x = p->addState("x", space, {"pos", "vel"});
  const auto u = p->addInput("u", 1, {"acc"});
  const auto T = p->setFreeFinalTime(final_time_guess, 0.1, max_final_time);
  p->setDynamics(x, u, ode, makeIntegrator(settings.integrator, *space));
  p->setInitialState(x, Eigen::Vector2d(0, 0));
  p->setFinalState(x, Eigen::Vector2d(1, 0));
  p->setBounds(u, ocp::NodeSet::inputs(), VecX<double>::Constant(1, -1.0), VecX<double>::Constant(1, 1.0));
  // T >= 0.1 > 0, so 0 is a lower bound of the cost (least-squares backends need one).
  p->addCost("time", ocp::NodeSet::final(), {T}, ocp::makeTerm(1, [](const auto& in, auto r) { r[0] = in[0][0]; }),
             0.0);
  for (int k = 0; k <= N; ++k)
    p->setInitialGuess(x, ocp::NodeSet::list({k}), Eigen::Vector2d(double(k) / N, 0.5));

  BuiltProblem b;
  b.problem = p;
  b.outputs = [](const ocp::Solution& s) {
    return Outputs{{"final_time", s.times.back()}, {"final_position", s["x"].back()[0]}};
  };
  b.units = {{"time", "s"}, {"x.pos", "m"}, {"x.vel", "m/s"}, {"u.acc", "m/s^2"}, {"final_time.final_time", "s"},
             {"final_time", "s"}, {"final_position", "m"}};
  return b;
}

BuiltProblem buildMinTimeDoubleIntegrator(const ProblemSettings& settings) {
  BuiltProblem b = buildMinTimeWithLimit("min-time-double-integrator", settings, 10.0, 1.5);
  b.reference = Reference{"final_time", 2.0, 1e-2, false, "analytic: bang-bang, T* = 2"};
  return b;
}

}  // namespace marmot::problems::detail
