// The transcription of a Problem: block layout, term instances, costs, violations, and every
// instance's tangent Jacobian against central finite differences (Euclidean and manifold states).
#include <gtest/gtest.h>

#include <algorithm>

#include "marmot/dynamics/explicit_integrators.hpp"
#include "marmot/dynamics/urdf.hpp"
#include "marmot/ocp/derivative_check.hpp"
#include "marmot/ocp/transcription.hpp"

namespace marmot::ocp {
namespace {

std::shared_ptr<OdeSystem> doubleIntegrator() {
  return makeOde(std::make_shared<EuclideanSpace>(2), 1, 0, [](const auto& x, const auto& u, const auto&, auto& xdot) {
    xdot[0] = x[1];
    xdot[1] = u[0];
  });
}

/// Central differences of every instance along each block's tangent, compared to evaluate().
void expectJacobiansMatchFiniteDifferences(const Transcription& nlp, const Transcription::Point& x, double tol) {
  for (const auto& inst : nlp.instances()) {
    VecX<double> r0;
    std::vector<MatX<double>> J;
    nlp.evaluate(inst, x, r0, &J);
    for (std::size_t a = 0; a < inst.blocks.size(); ++a) {
      if (inst.blocks[a] < 0) continue;
      const auto& b = nlp.blocks()[inst.blocks[a]];
      for (int j = 0; j < b.ndx; ++j) {
        const double h = 1e-6;
        VecX<double> dz = VecX<double>::Zero(nlp.tangentSize());
        dz[b.tangent_offset + j] = h;
        VecX<double> rp, rm;
        nlp.evaluate(inst, nlp.integrate(x, dz), rp, nullptr);
        nlp.evaluate(inst, nlp.integrate(x, -dz), rm, nullptr);
        const VecX<double> fd = (rp - rm) / (2 * h);
        EXPECT_LT((fd - J[a].col(j)).cwiseAbs().maxCoeff(), tol * (1.0 + fd.cwiseAbs().maxCoeff()))
            << "term " << nlp.termOf(inst).name << " node " << inst.node << " argument " << a << " column " << j;
      }
    }
  }
}

/// x = (pos, vel), u: a double integrator on N intervals of dt, from `start` to (1, 0).
Problem restToRest(int N, double dt, const Eigen::Vector2d& start) {
  Problem p(N);
  auto x = p.addState("x", 2, {"pos", "vel"});
  auto u = p.addInput("u", 1);
  p.setTimeStep(dt);
  p.setDynamics(x, u, doubleIntegrator(), std::make_shared<RungeKutta4>());
  p.setInitialState(x, start);
  p.setFinalState(x, Eigen::Vector2d(1, 0));
  return p;
}

TEST(Transcription, LaysOutBlocksAndInstancesOfADoubleIntegrator) {
  Problem p = restToRest(10, 0.1, Eigen::Vector2d(0, 0));
  const auto u = p.variableByName("u");
  p.addResidual("effort", NodeSet::inputs(), {u},
                makeTerm(1, [](const auto& in, auto r) { r[0] = in[0][0] * std::sqrt(in.dt); }));
  const Transcription nlp(p);
  EXPECT_EQ(nlp.blocks().size(), 11u + 10u);
  EXPECT_EQ(nlp.tangentSize(), 11 * 2 + 10);
  EXPECT_EQ(nlp.rows(TermKind::Constraint), 10 * 2);  // the end states are fixed coordinates, not rows
  EXPECT_EQ(nlp.rows(TermKind::Residual), 10);

  Transcription::Point x0 = nlp.initialPoint();
  // Guess: u = 1 everywhere, states zero: defects are the exact RK4 motion under u = 1.
  for (const auto& b : nlp.blocks())
    if (b.variable == u.index) x0[&b - nlp.blocks().data()] = VecX<double>::Constant(1, 1.0);
  EXPECT_NEAR(nlp.cost(x0), 10 * 0.1 * 1.0, 1e-14);
  // x_{k+1} ⊖ Φ(x_k): Φ of (0,0) under u=1 for 0.1 s is (0.005, 0.1) exactly (RK4 is exact here).
  // setFinalState also sets the guess of x_N to (1, 0): the worst defect is the last, 1 - 0.005.
  EXPECT_NEAR(nlp.maxViolation(x0), 0.995, 1e-14);
  const Solution s = nlp.solution(x0);
  const TermReport& dyn = s.term("dynamics");
  ASSERT_EQ(dyn.nodes.size(), 10u);
  EXPECT_NEAR(dyn.values[0][0], -0.005, 1e-15);
  EXPECT_NEAR(dyn.values[0][1], -0.1, 1e-15);
  EXPECT_NEAR(s.times.back(), 1.0, 1e-14);
  expectJacobiansMatchFiniteDifferences(nlp, x0, 1e-7);
}

// setInitialState / setFinalState on a Euclidean state fix coordinates (lower == upper), whatever
// order the bounds come in; a pin outside the bounds is refused by name; calling again replaces the
// value; a warm start from an earlier solution starts on the new value.
TEST(Transcription, EuclideanEndStatesAreFixedCoordinates) {
  Problem p = restToRest(4, 0.25, Eigen::Vector2d(0.5, 0));
  const auto x = p.variableByName("x"), u = p.variableByName("u");
  // Bounds set afterwards on every node do not undo the pins.
  p.setBounds(x, NodeSet::all(), Eigen::Vector2d(-2, -3), Eigen::Vector2d(2, 3));
  p.setInitialState(x, Eigen::Vector2d(0.25, -0.5));  // replaces the first value
  const Transcription nlp(p);
  EXPECT_EQ(nlp.rows(TermKind::Constraint), 4 * 2);
  const auto& first = nlp.blocks()[nlp.blockOf(x.index, 0)];
  const auto& last = nlp.blocks()[nlp.blockOf(x.index, 4)];
  const auto& middle = nlp.blocks()[nlp.blockOf(x.index, 2)];
  EXPECT_EQ(first.lower, Eigen::Vector2d(0.25, -0.5));
  EXPECT_EQ(first.upper, Eigen::Vector2d(0.25, -0.5));
  EXPECT_EQ(last.lower, Eigen::Vector2d(1, 0));
  EXPECT_EQ(last.upper, Eigen::Vector2d(1, 0));
  EXPECT_EQ(middle.lower, Eigen::Vector2d(-2, -3));
  EXPECT_EQ(middle.upper, Eigen::Vector2d(2, 3));
  const Transcription::Point x0 = nlp.initialPoint();
  EXPECT_EQ(x0[nlp.blockOf(x.index, 0)], Eigen::Vector2d(0.25, -0.5));

  // Receding-horizon style: the old solution warm-starts a problem with a new initial state.
  const Solution old = nlp.solution(x0);
  p.setInitialState(x, Eigen::Vector2d(-0.75, 1));
  const Transcription next(p);
  EXPECT_EQ(next.pointFrom(old)[next.blockOf(x.index, 0)], Eigen::Vector2d(-0.75, 1));
  EXPECT_EQ(next.pointFrom(old)[next.blockOf(x.index, 2)], x0[nlp.blockOf(x.index, 2)]);

  p.setBounds(x, NodeSet::initial(), Eigen::Vector2d(-0.5, -3), Eigen::Vector2d(2, 3));
  try {
    const Transcription bad(p);
    ADD_FAILURE() << "a fixed state outside its bounds was accepted";
  } catch (const std::invalid_argument& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("'x'"), std::string::npos) << what;
    EXPECT_NE(what.find("node 0"), std::string::npos) << what;
    EXPECT_NE(what.find("pos = -0.75"), std::string::npos) << what;
  }
  EXPECT_THROW(p.setFinalState(u, Eigen::VectorXd::Zero(1)), std::invalid_argument);  // not a state
  EXPECT_THROW(p.setFinalState(x, Eigen::Vector2d(1, NAN)), std::invalid_argument);
}

TEST(Transcription, FreeFinalTimeScalesStepsAndDifferentiatesThroughT) {
  Problem p(8);
  auto x = p.addState("x", 2);
  auto u = p.addInput("u", 1);
  auto T = p.setFreeFinalTime(2.0, 0.5, 5.0);
  p.setDynamics(x, u, doubleIntegrator(), std::make_shared<RungeKutta4>());
  p.addCost("time", NodeSet::final(), {T}, makeTerm(1, [](const auto& in, auto r) { r[0] = in[0][0]; }), 0.0);
  const Transcription nlp(p);
  Transcription::Point x0 = nlp.initialPoint();
  for (std::size_t i = 0; i < x0.size(); ++i) x0[i].setConstant(0.3 + 0.1 * i);
  x0[nlp.blockOf(T.index, 0)][0] = 2.0;
  EXPECT_NEAR(nlp.nodeTimes(x0).back(), 2.0, 1e-14);
  EXPECT_NEAR(nlp.cost(x0), 2.0, 1e-14);
  expectJacobiansMatchFiniteDifferences(nlp, x0, 1e-7);
}

TEST(Transcription, ManifoldStatesDifferentiateInTheTangent) {
  const char* urdf = R"(<robot name="body"><link name="base"><inertial><mass value="2"/>
      <inertia ixx="0.1" iyy="0.2" izz="0.3" ixy="0" ixz="0" iyz="0"/></inertial></link></robot>)";
  UrdfOptions opt;
  opt.floating_base = true;
  auto space = std::make_shared<MultibodyStateSpace>(buildModelFromUrdfString(urdf, opt));
  Problem p(4);
  auto x = p.addState("x", space);
  auto u = p.addInput("tau", 6);
  p.setTimeStep(0.05);
  p.setDynamics(x, u, makeForwardDynamicsOde(space), std::make_shared<RungeKutta4>());
  p.addResidual("reach", NodeSet::final(), {x},
                makeTerm(3, [](const auto& in, auto r) { r = in[0].template head<3>() - Eigen::Vector3d(1, 2, 3).cast<typename std::decay_t<decltype(in[0])>::Scalar>(); }));
  EXPECT_THROW(p.setBounds(x, NodeSet::all(), VecX<double>::Constant(13, -1), VecX<double>::Constant(13, 1)),
               std::invalid_argument);  // quaternion and free-flyer positions are not linear coordinates
  // On a manifold the initial state is a constraint in the tangent (6 + 6 rows), not fixed bounds.
  p.setInitialState(x, space->neutral());
  const Transcription nlp(p);
  EXPECT_EQ(nlp.rows(TermKind::Constraint), 4 * 12 + 12);
  EXPECT_EQ(nlp.termOf(nlp.instances().back()).name, "x_initial");
  Transcription::Point x0 = nlp.initialPoint();
  for (auto& b : nlp.blocks()) {
    VecX<double> dz = VecX<double>::Random(b.ndx) * 0.5;
    x0[&b - nlp.blocks().data()] = b.euclidean ? VecX<double>(x0[&b - nlp.blocks().data()] + dz)
                                                : b.space->integrate(x0[&b - nlp.blocks().data()], dz);
  }
  expectJacobiansMatchFiniteDifferences(nlp, x0, 1e-6);
}

/// A term whose hand-written Jacobian is wrong: the public checker must name it.
class WrongJacobianTerm final : public TermFunction {
 public:
  int outputSize() const override { return 1; }
  void evaluate(const TermArgs<double>& in, Eigen::Ref<VecX<double>> out) const override { out[0] = in[0][0] * in[0][0]; }
  bool jacobians(const TermArgs<double>& in, Eigen::Ref<VecX<double>> out, std::span<MatX<double>> jac) const override {
    out[0] = in[0][0] * in[0][0];
    jac[0](0, 0) = 3.0 * in[0][0];  // should be 2 x
    return true;
  }
};

TEST(DerivativeCheck, AcceptsJetTermsAndNamesAWrongHandWrittenJacobian) {
  Problem p(3);
  auto x = p.addState("x", 1);
  p.addResidual("good", NodeSet::all(), {x, x.next().atNode(3)},
                makeTerm(1, [](const auto& in, auto r) { r[0] = sin(in[0][0]) * in[1][0]; }));
  p.addResidual("bad", NodeSet::all(), {x}, std::make_shared<WrongJacobianTerm>());
  const Transcription nlp(p);
  Transcription::Point pt = nlp.initialPoint();
  for (std::size_t i = 0; i < pt.size(); ++i) pt[i][0] = 0.5 + 0.25 * i;
  const DerivativeCheckReport all = checkDerivatives(nlp, pt);
  EXPECT_FALSE(all.ok);
  ASSERT_EQ(all.mismatches.size(), 4u);  // the bad term on nodes 0..3
  for (const auto& m : all.mismatches) EXPECT_EQ(m.term, "bad");
  EXPECT_NE(all.summary().find("term 'bad'"), std::string::npos);
  DerivativeCheckOptions only_good;
  only_good.terms = {"good"};
  const DerivativeCheckReport good = checkDerivatives(nlp, pt, only_good);
  EXPECT_TRUE(good.ok) << good.summary();
  EXPECT_EQ(good.columns_checked, 7);  // node 3 reads x_3 twice: one block
  EXPECT_LT(good.worst_error, 1e-8);
}

TEST(Transcription, RejectsTermsReadingMissingNodes) {
  Problem p(5);
  auto x = p.addState("x", 1);
  auto u = p.addInput("u", 1);
  EXPECT_THROW(p.addResidual("bad", NodeSet::all(), {u}, makeTerm(1, [](const auto& in, auto r) { r = in[0]; })),
               std::out_of_range);
  EXPECT_THROW(p.addResidual("bad2", NodeSet::final(), {x.next()}, makeTerm(1, [](const auto& in, auto r) { r = in[0]; })),
               std::out_of_range);
  EXPECT_THROW(p.setBounds(x, NodeSet::all(), VecX<double>::Constant(1, 1), VecX<double>::Constant(1, 0)),
               std::invalid_argument);
  EXPECT_THROW(NodeSet::range(0, 9).resolve(5), std::out_of_range);
}

// Mistakes a user makes while writing a problem, each refused by name instead of a crash, a check
// that checks nothing, or a solve from the wrong start.
TEST(Transcription, RefusesCommonProblemMistakesByName) {
  Problem p = restToRest(4, 0.25, Eigen::Vector2d(0, 0));
  const auto u = p.variableByName("u");
  // A term reading an argument it was not given (it read past the span: SIGSEGV).
  Problem bad = p;
  bad.addResidual("reads_two", NodeSet::inputs(), {u}, makeTerm(1, [](const auto& in, auto r) { r[0] = in[1][0]; }));
  {
    const Transcription nlp(bad);
    VecX<double> r;
    try {
      nlp.evaluate(nlp.instances().back(), nlp.initialPoint(), r, nullptr);
      ADD_FAILURE() << "no exception";
    } catch (const std::out_of_range& e) {
      EXPECT_NE(std::string(e.what()).find("term 'reads_two'"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("argument 1"), std::string::npos) << e.what();
    }
  }
  {
    const Transcription nlp(p);
    // A misspelt term name for the derivative check: it would check nothing and pass.
    DerivativeCheckOptions typo;
    typo.terms = {"dynamic"};
    EXPECT_THROW(checkDerivatives(nlp, nlp.initialPoint(), typo), std::invalid_argument);
    // A warm start whose variable has another size than the problem's.
    Solution other = nlp.solution(nlp.initialPoint());
    const auto at = std::find(other.variable_names.begin(), other.variable_names.end(), "x") - other.variable_names.begin();
    for (auto& v : other.values[at]) v = VecX<double>::Zero(3);
    EXPECT_THROW(nlp.pointFrom(other), std::invalid_argument);
  }
  p.addResidual("effort", NodeSet::inputs(), {u}, makeTerm(1, [](const auto& in, auto r) { r = in[0]; }));
  // A NaN in a guess: the component is named.
  try {
    p.setInitialGuess(p.variableByName("x"), NodeSet::all(), Eigen::Vector2d(0.0, NAN));
    ADD_FAILURE() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("component vel"), std::string::npos) << e.what();
  }
  // Two terms of one name: Solution::term could not tell them apart.
  EXPECT_THROW(p.addResidual("effort", NodeSet::inputs(), {u}, makeTerm(1, [](const auto& in, auto r) { r = in[0]; })),
               std::invalid_argument);
  // The shooting defects are built on the time they see: a free final time after them is refused.
  EXPECT_THROW(p.setFreeFinalTime(1.0, 0.5, 2.0), std::logic_error);
  // A second state's dynamics are named after it.
  auto y = p.addState("y", 2);
  p.setDynamics(y, u, doubleIntegrator(), std::make_shared<RungeKutta4>());
  EXPECT_EQ(p.terms().back().name, "dynamics_y");
}

}  // namespace
}  // namespace marmot::ocp
