// goddard: the Goddard rocket of COPS 3.0 (Dolan, Moré, Munson, "Benchmarking optimization software
// with COPS 3.0", ANL/MCS-TM-273, 2004, problem "Goddard rocket"), in its normalised units:
//
//   h' = v,  v' = (T - D(h, v)) / m - g(h),  m' = -T / c,
//   D = D_c v² exp(-h_c (h - h0) / h0),  g = g0 (h0 / h)²,
//   h0 = 1, v0 = 0, m0 = 1, g0 = 1, m_c = 0.6, T_c = 3.5, h_c = 500, v_c = 620,
//   D_c = 0.5 v_c m0 / g0, c = 0.5 sqrt(g0 h0), m_f = m_c m0, T_max = T_c m0 g0,
//
// h(0) = 1, v(0) = 0, m(0) = 1, m(T) = m_f, h >= h0, v >= 0, m_f <= m <= m0, 0 <= T <= T_max, free
// final time; maximise h(T). Reference 1.01283 (COPS), within 1e-3.
//
// Solved as: minimise -h(T), the cost reported. Least-squares backends need a lower bound of a
// general cost, so h is also bounded above by 2 (far from the optimum, never active): the cost is
// then >= -2. The thrust is piecewise constant (COPS uses the trapezoidal rule on nodal thrusts).
// COPS's guess is used: h = 1, v = t(1 - t), m linear from m0 to m_f, T = T_max/2 with t = k/N,
// and final time 1 (COPS's step = 1/nh; the optimum is about 0.2). From this guess NLopt's SLSQP
// stops infeasible and reaches the optimum only after its backend's feasibility phase (see
// tests/problems/test_solve.cpp).
#include "builders.hpp"
#include "marmot/dynamics/ode.hpp"

namespace marmot::problems::detail {
namespace {

constexpr double h0 = 1.0, v0 = 0.0, m0 = 1.0, g0 = 1.0, mc = 0.6, Tc = 3.5, hc = 500.0, vc = 620.0;
const double Dc = 0.5 * vc * m0 / g0;
const double c = 0.5 * std::sqrt(g0 * h0);
constexpr double mf = mc * m0;
constexpr double Tmax = Tc * m0 * g0;
constexpr double kMaxHeight = 2.0;

struct GoddardDynamics {
  template <class V, class W>
  void operator()(const V& x, const V& u, const V&, W& xdot) const {
    using S = ScalarOf<V>;
    using std::exp;
    const S h = x[0], v = x[1], m = x[2], T = u[0];
    const S D = S(Dc) * v * v * exp(S(-hc) * (h - S(h0)) / S(h0));
    const S g = S(g0) * (S(h0) / h) * (S(h0) / h);
    xdot[0] = v;
    xdot[1] = (T - D) / m - g;
    xdot[2] = -T / S(c);
  }
};

}  // namespace

BuiltProblem buildGoddard(const ProblemSettings& settings) {
  const int N = settings.nodes;
  checkNodes("goddard", N);
  auto space = std::make_shared<EuclideanSpace>(3);
  auto ode = makeOde(space, 1, 0, GoddardDynamics{});

  auto p = std::make_shared<ocp::Problem>(N);
  const auto x = p->addState("x", space, {"h", "v", "m"});
  const auto u = p->addInput("thrust", 1, {"T"});
  p->setFreeFinalTime(1.0, 1e-3, 10.0);
  p->setDynamics(x, u, ode, makeIntegrator(settings.integrator, *space));
  p->setInitialState(x, Eigen::Vector3d(h0, v0, m0));
  const double inf = std::numeric_limits<double>::infinity();
  p->setBounds(x, ocp::NodeSet::all(), Eigen::Vector3d(h0, 0.0, mf), Eigen::Vector3d(kMaxHeight, inf, m0));
  // Burnout: m(T) = m_f, a fixed coordinate (lower == upper) rather than a constraint row.
  p->setBounds(x, ocp::NodeSet::final(), Eigen::Vector3d(h0, 0.0, mf), Eigen::Vector3d(kMaxHeight, inf, mf));
  p->setBounds(u, ocp::NodeSet::inputs(), VecX<double>::Constant(1, 0.0), VecX<double>::Constant(1, Tmax));
  p->addCost("negative_final_height", ocp::NodeSet::final(), {x},
             ocp::makeTerm(1, [](const auto& in, auto r) { r[0] = -in[0][0]; }), -kMaxHeight);
  for (int k = 0; k <= N; ++k) {
    const double t = double(k) / N;
    p->setInitialGuess(x, ocp::NodeSet::list({k}), Eigen::Vector3d(1.0, t * (1.0 - t), (mf - m0) * t + m0));
  }
  p->setInitialGuess(u, ocp::NodeSet::inputs(), VecX<double>::Constant(1, Tmax / 2));

  BuiltProblem b;
  b.problem = p;
  b.maximisation = true;
  b.outputs = [](const ocp::Solution& s) {
    const auto& xN = s["x"].back();
    return Outputs{{"final_height", xN[0]}, {"final_time", s.times.back()}, {"final_mass", xN[2]}};
  };
  b.reference = Reference{"final_height", 1.01283, 1e-3, false, "COPS 3.0 (Dolan, More, Munson 2004), Goddard rocket"};
  b.units = {{"time", "sqrt(h0/g0)"}, {"x.h", "h0"}, {"x.v", "sqrt(g0 h0)"}, {"x.m", "m0"}, {"thrust.T", "m0 g0"},
             {"final_time.final_time", "sqrt(h0/g0)"}, {"final_height", "h0"}, {"final_time", "sqrt(h0/g0)"},
             {"final_mass", "m0"}};
  return b;
}

}  // namespace marmot::problems::detail
