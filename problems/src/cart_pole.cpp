// cart-pole: the swing-up of Kelly, "An Introduction to Trajectory Optimization: How to Do Your Own
// Direct Collocation", SIAM Review 59(4), 2017, section 6 and appendix E. Cart m1 = 1 kg, pole
// m2 = 0.3 kg, pole length l = 0.5 m, g = 9.81 m/s². State (x, θ, ẋ, θ̇), θ = 0 hanging down,
// θ = π upright; force F on the cart. Kelly's equations of motion:
//
//   ẍ = (l m2 sin θ θ̇² + F + m2 g cos θ sin θ) / (m1 + m2 (1 - cos² θ))
//   θ̈ = -(l m2 cos θ sin θ θ̇² + F cos θ + (m1 + m2) g sin θ) / (l m1 + l m2 (1 - cos² θ))
//
// From rest at (0, 0) to rest at (x = 1 m, θ = π) in T = 2 s, |F| <= 20 N, |x| <= 2 m, minimise
// ∫ F² dt. Reference 58.8392 (within 1 %).
//
// The condition F(T) = 0. Kelly's trapezoidal collocation has F on every node 0..N, linear in
// between, and the problem asks for F(T) = 0. Marmot's inputs live on nodes 0..N-1, so the force is
// made a state instead (the fifth state component, on every node 0..N) driven by its rate
// w = dF/dt, a piecewise-constant input: F is then piecewise linear, continuous, and exactly Kelly's
// control parametrisation. F(T) = 0 is part of the final state, F(0) is free. Because F is linear
// on each interval, the node bounds |F_k| <= 20 bound it everywhere, and the cost is integrated
// exactly: ∫_k F² dt = dt (a² + a b + b²)/3 = dt [((a + b)/2)² + (a - b)²/12], a = F_k, b = F_{k+1},
// a sum of two squares (a least-squares residual). The price: the state is first order (5
// coordinates), so semi-implicit Euler is refused for this problem.
#include "builders.hpp"
#include "marmot/dynamics/ode.hpp"

namespace marmot::problems::detail {
namespace {

constexpr double kCartMass = 1.0, kPoleMass = 0.3, kLength = 0.5, kGravity = 9.81;
constexpr double kDuration = 2.0, kMaxForce = 20.0, kMaxPosition = 2.0, kDistance = 1.0;

/// x = (x, θ, ẋ, θ̇, F), u = (w = dF/dt).
struct CartPoleDynamics {
  template <class V, class W>
  void operator()(const V& x, const V& u, const V&, W& xdot) const {
    using S = ScalarOf<V>;
    using std::cos;
    using std::sin;
    const S m1(kCartMass), m2(kPoleMass), l(kLength), g(kGravity);
    const S s = sin(x[1]), c = cos(x[1]);
    const S dtheta = x[3], F = x[4];
    xdot[0] = x[2];
    xdot[1] = x[3];
    xdot[2] = (l * m2 * s * dtheta * dtheta + F + m2 * g * c * s) / (m1 + m2 * (S(1) - c * c));
    xdot[3] = -(l * m2 * c * s * dtheta * dtheta + F * c + (m1 + m2) * g * s) / (l * m1 + l * m2 * (S(1) - c * c));
    xdot[4] = u[0];
  }
};

}  // namespace

BuiltProblem buildCartPole(const ProblemSettings& settings) {
  const int N = settings.nodes;
  checkNodes("cart-pole", N);
  auto space = std::make_shared<EuclideanSpace>(5);
  auto ode = makeOde(space, 1, 0, CartPoleDynamics{});

  auto p = std::make_shared<ocp::Problem>(N);
  const auto x = p->addState("x", space, {"x", "theta", "dx", "dtheta", "force"});
  const auto w = p->addInput("w", 1, {"force_rate"});
  p->setTimeStep(kDuration / N);
  p->setDynamics(x, w, ode, makeIntegrator(settings.integrator, *space));
  VecX<double> goal(5);
  goal << kDistance, M_PI, 0, 0, 0;
  p->setFinalState(x, goal);
  const double inf = std::numeric_limits<double>::infinity();
  VecX<double> lower(5), upper(5);
  lower << -kMaxPosition, -inf, -inf, -inf, -kMaxForce;
  upper << kMaxPosition, inf, inf, inf, kMaxForce;
  p->setBounds(x, ocp::NodeSet::all(), lower, upper);
  // Start at rest at the origin (fixed coordinates, not constraint rows), the force free there;
  // end at rest upright at x = 1 with F(T) = 0 (setFinalState above).
  VecX<double> start_lower = lower, start_upper = upper;
  start_lower.head<4>().setZero();
  start_upper.head<4>().setZero();
  p->setBounds(x, ocp::NodeSet::initial(), start_lower, start_upper);
  p->addResidual("effort", ocp::NodeSet::inputs(), {x, x.next()}, ocp::makeTerm(2, [](const auto& in, auto r) {
                   using S = ScalarOf<decltype(in[0])>;
                   const S a = in[0][4], b = in[1][4];
                   const double h = std::sqrt(in.dt);
                   r[0] = S(h) * (a + b) * S(0.5);
                   r[1] = S(h / std::sqrt(12.0)) * (a - b);
                 }));
  // Kelly's guess: the states interpolated linearly from start to goal, no force.
  for (int k = 0; k <= N; ++k) {
    const double s = double(k) / N;
    VecX<double> guess = VecX<double>::Zero(5);
    guess[0] = s * kDistance;
    guess[1] = s * M_PI;
    p->setInitialGuess(x, ocp::NodeSet::list({k}), guess);
  }

  BuiltProblem b;
  b.problem = p;
  b.outputs = [](const ocp::Solution& s) {
    double peak = 0.0, farthest = 0.0;
    for (const auto& xk : s["x"]) {
      peak = std::max(peak, std::abs(xk[4]));
      farthest = std::max(farthest, std::abs(xk[0]));
    }
    return Outputs{{"final_time", s.times.back()},
                   {"final_position", s["x"].back()[0]},
                   {"final_angle", s["x"].back()[1]},
                   {"peak_force", peak},
                   {"farthest_position", farthest}};
  };
  b.reference = Reference{"cost", 58.8392, 1e-2, true, "Kelly 2017, SIAM Review 59(4), cart-pole swing-up"};
  b.units = {{"time", "s"}, {"x.x", "m"}, {"x.theta", "rad"}, {"x.dx", "m/s"}, {"x.dtheta", "rad/s"},
             {"x.force", "N"}, {"w.force_rate", "N/s"}, {"final_time", "s"}, {"final_position", "m"},
             {"final_angle", "rad"}, {"peak_force", "N"}, {"farthest_position", "m"}};
  return b;
}

}  // namespace marmot::problems::detail
