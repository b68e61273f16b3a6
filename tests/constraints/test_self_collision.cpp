// SelfCollisionDistance: values on the project's arm (tests/constraints/collision_arm.urdf) against
// hand-computed distances, including a penetrating pair; analytic Jacobians against central finite
// differences (fixed base, free-flyer, anymal); (q, v) states; the ocp::Problem helper; concurrent
// evaluation.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <thread>

#include "marmot/constraints/self_collision.hpp"
#include "marmot/dynamics/dynamics.hpp"
#include "constraints/collision_checks.hpp"
#include "constraints/evaluate_term.hpp"
#include "support/test_models.hpp"

namespace marmot::constraints {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kValueTol = 1e-9;     // m: closed forms for spheres, FCL GJK at 1e-15 otherwise
constexpr double kJacobianTol = 1e-6;  // relative to max(1, |J|_max)
constexpr double kStep = 1e-5;         // central-difference step (rad, m)

Model armModel(bool floating_base = false) {
  UrdfOptions opt;
  opt.floating_base = floating_base;
  return buildModelFromUrdfFile(MARMOT_COLLISION_ARM_URDF, opt);
}

std::shared_ptr<const CollisionModel> armCollision(bool floating_base = false) {
  return std::make_shared<const CollisionModel>(
      CollisionModel::fromUrdfFile(MARMOT_COLLISION_ARM_URDF, armModel(floating_base)));
}

using test::evaluateTerm;

MatX<double> termJacobian(const SelfCollisionDistance& term, const VecX<double>& x, int ndx, VecX<double>* value) {
  std::vector<VecX<double>> values = {x};
  ocp::TermArgs<double> args;
  args.values = values;
  VecX<double> out = VecX<double>::Zero(term.outputSize());
  std::vector<MatX<double>> jac = {MatX<double>::Zero(term.outputSize(), ndx)};
  EXPECT_TRUE(term.jacobians(args, out, jac));
  if (value) *value = out;
  return jac[0];
}

using test::finiteDifferenceJacobian;
using test::involvesSphere;
using test::jacobianError;

double jacobianError(const CollisionModel& cm, const VecX<double>& q, double clearance, int* rows_checked = nullptr) {
  return jacobianError(cm, q, clearance, rows_checked, kStep, [](int, double) { return true; });
}

// --- values ----------------------------------------------------------------------------------------

struct HandCase {
  const char* what;
  Eigen::Vector3d q;
  std::vector<double> distances;  // base-link2, base-ball, base-tool, column-ball, column-tool
};

TEST(SelfCollisionDistance, MatchesHandComputedDistances) {
  // base box top z = 0.1 (|x|, |y| <= 0.2); column r 0.05 up to z = 0.8; link2 box 0.06 thick from
  // the shoulder (0, 0, 0.6); ball r 0.05 at 0.2 and tool r 0.04 at 0.35 beyond the elbow.
  const std::vector<HandCase> cases = {
      {"q = 0", {0, 0, 0}, {0.47, std::hypot(0.4, 0.5) - 0.05, std::hypot(0.55, 0.5) - 0.04, 0.5, 0.66}},
      // Elbow folded back: ball at (0.2, 0, 0.6), tool centre on the column's surface (penetration 0.04).
      {"elbow folded", {0, 0, kPi}, {0.47, 0.45, 0.46, 0.1, -0.04}},
      // The same turned about z: the ball and tool stay above the base box.
      {"folded and turned", {0.7, 0, kPi}, {0.47, 0.45, 0.46, 0.1, -0.04}},
      // Arm straight up: link2 on z in [0.6, 1.0], ball at z 1.2, tool at z 1.35.
      {"arm up", {0, -kPi / 2, 0}, {0.5, 1.05, 1.21, 0.35, 0.51}},
  };
  const auto cm = armCollision();
  const SelfCollisionDistance term(cm, StateLayout::Configuration);
  ASSERT_EQ(term.outputSize(), 5);
  for (const HandCase& c : cases) {
    const VecX<double> d = evaluateTerm(term, c.q);
    for (int k = 0; k < 5; ++k) EXPECT_NEAR(d[k], c.distances[k], kValueTol) << c.what << ", " << cm->describePair(k);
  }
}

TEST(SelfCollisionDistance, FreeFlyerBaseMovesEverythingRigidly) {
  const auto fixed = armCollision(false);
  const auto ff = armCollision(true);
  const SelfCollisionDistance fixed_term(fixed, StateLayout::Configuration);
  const SelfCollisionDistance ff_term(ff, StateLayout::Configuration);
  VecX<double> q(10);
  const Eigen::Quaterniond quat = Eigen::Quaterniond(Eigen::AngleAxisd(0.8, Eigen::Vector3d(1, -2, 0.5).normalized()));
  q << 0.3, -1.2, 2.0, quat.x(), quat.y(), quat.z(), quat.w(), 0.4, -0.3, 2.9;
  const VecX<double> expected = evaluateTerm(fixed_term, q.tail(3));
  EXPECT_LT((evaluateTerm(ff_term, q) - expected).cwiseAbs().maxCoeff(), kValueTol);
}

// --- Jacobians -------------------------------------------------------------------------------------

TEST(SelfCollisionDistance, JacobianMatchesFiniteDifferencesOnTheArm) {
  const auto cm = armCollision();
  // Hand-picked: general, penetrating (elbow folded into the column), arm up.
  std::vector<VecX<double>> qs = {Eigen::Vector3d(0.3, -0.4, 1.2), Eigen::Vector3d(0.3, 0.1, 3.0),
                                  Eigen::Vector3d(-1.0, -1.3, 0.4)};
  std::mt19937 rng(7);
  for (int i = 0; i < 20; ++i) qs.push_back(randomConfiguration(cm->model(), rng));
  double worst = 0.0;
  int rows = 0;
  for (const VecX<double>& q : qs) {
    int r = 0;
    const double e = jacobianError(*cm, q, 1e-3, &r);
    EXPECT_LT(e, kJacobianTol) << "q = " << q.transpose();
    worst = std::max(worst, e);
    rows += r;
  }
  std::cout << "arm: " << rows << " rows checked, worst relative Jacobian error " << worst << "\n";
}

TEST(SelfCollisionDistance, JacobianOfPenetratingPairMatchesFiniteDifferences) {
  const auto cm = armCollision();
  CollisionData data(*cm);
  const Eigen::Vector3d q(0.3, 0.1, 3.0);
  computeDistances(*cm, data, q);
  ASSERT_LT(data.distances[4].distance, -0.01) << "the tool should be inside the column";
  MatX<double> J(5, 3);
  computeDistanceJacobians(*cm, data, q, J);
  const MatX<double> Jfd = finiteDifferenceJacobian(*cm, q);
  EXPECT_LT((J.row(4) - Jfd.row(4)).cwiseAbs().maxCoeff(), kJacobianTol * std::max(1.0, J.row(4).cwiseAbs().maxCoeff()));
  EXPECT_GT(J.row(4).cwiseAbs().maxCoeff(), 0.01);  // a real gradient, not zero
}

TEST(SelfCollisionDistance, JacobianMatchesFiniteDifferencesOnTheFreeFlyerArm) {
  const auto cm = armCollision(true);
  std::mt19937 rng(11);
  double worst = 0.0;
  for (int i = 0; i < 20; ++i) {
    VecX<double> q = randomConfiguration(cm->model(), rng);
    const double e = jacobianError(*cm, q, 1e-3);
    EXPECT_LT(e, kJacobianTol) << "q = " << q.transpose();
    worst = std::max(worst, e);
  }
  std::cout << "free-flyer arm: worst relative Jacobian error " << worst << "\n";
}

TEST(SelfCollisionDistance, StateWithVelocityHasZeroVelocityColumns) {
  const auto cm = armCollision(true);
  const Model& m = cm->model();
  const SelfCollisionDistance q_term(cm, StateLayout::Configuration);
  const SelfCollisionDistance x_term(cm, StateLayout::ConfigurationVelocity);
  std::mt19937 rng(3);
  const VecX<double> q = randomConfiguration(m, rng);
  VecX<double> x(m.nq + m.nv);
  x << q, VecX<double>::LinSpaced(m.nv, -1.0, 1.0);
  VecX<double> dq, dx;
  const MatX<double> Jq = termJacobian(q_term, q, m.nv, &dq);
  const MatX<double> Jx = termJacobian(x_term, x, 2 * m.nv, &dx);
  EXPECT_EQ(dq, dx);
  EXPECT_EQ(Jx.leftCols(m.nv), Jq);
  EXPECT_TRUE(Jx.rightCols(m.nv).isZero(0.0));
  EXPECT_EQ(evaluateTerm(x_term, x), dq);
  // Wrong sizes and Jets are refused with a clear message.
  EXPECT_THROW(evaluateTerm(x_term, q), std::invalid_argument);
  std::vector<VecX<Jet>> jets = {q.cast<Jet>()};
  ocp::TermArgs<Jet> jargs;
  jargs.values = jets;
  VecX<Jet> jout(q_term.outputSize());
  EXPECT_THROW(q_term.evaluate(jargs, jout), std::logic_error);
}

TEST(SelfCollisionDistance, RefusesAModelWithoutPairs) {
  CollisionOptions opt;
  opt.excluded_link_pairs = {{"base_link", "link2"}, {"base_link", "link3"}, {"base_link", "tool"},
                             {"link1", "link3"},     {"link1", "tool"}};
  const auto cm = std::make_shared<const CollisionModel>(
      CollisionModel::fromUrdfFile(MARMOT_COLLISION_ARM_URDF, armModel(), opt));
  EXPECT_THROW(SelfCollisionDistance(cm, StateLayout::Configuration), std::invalid_argument);
}

// --- the ocp helper ----------------------------------------------------------------------------------

TEST(SelfCollisionDistance, HelperAddsDistanceAboveMarginConstraint) {
  const auto cm = armCollision(true);
  const Model& m = cm->model();
  ocp::Problem problem(4);
  const auto x = problem.addState("x", std::make_shared<MultibodyStateSpace>(m));
  const auto q = problem.addState("q", std::make_shared<ConfigurationSpace>(m));
  const int ix = addSelfCollisionConstraint(problem, "self_collision", ocp::NodeSet::all(), x, cm, 0.02);
  const int iq = addSelfCollisionConstraint(problem, "posture_collision", ocp::NodeSet::final(), q, cm, 0.0);
  const ocp::Term& tx = problem.terms()[ix];
  EXPECT_EQ(tx.kind, ocp::TermKind::Constraint);
  EXPECT_EQ(tx.nodes.size(), 5u);
  EXPECT_TRUE(tx.lower.isConstant(0.02));
  EXPECT_TRUE((tx.upper.array() == std::numeric_limits<double>::infinity()).all());
  EXPECT_EQ(dynamic_cast<const SelfCollisionDistance&>(*tx.function).layout(), StateLayout::ConfigurationVelocity);
  EXPECT_EQ(dynamic_cast<const SelfCollisionDistance&>(*problem.terms()[iq].function).layout(),
            StateLayout::Configuration);
  const auto wrong = problem.addState("wrong", 5);
  try {
    addSelfCollisionConstraint(problem, "bad", ocp::NodeSet::all(), wrong, cm, 0.0);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'wrong'"), std::string::npos) << e.what();
  }
}

// --- concurrency -------------------------------------------------------------------------------

TEST(SelfCollisionDistance, ConcurrentEvaluationsAgreeWithSerialOnes) {
  const auto cm = armCollision(true);
  const SelfCollisionDistance term(cm, StateLayout::Configuration);
  std::mt19937 rng(5);
  std::vector<VecX<double>> qs, serial;
  for (int i = 0; i < 64; ++i) {
    qs.push_back(randomConfiguration(cm->model(), rng));
    serial.push_back(evaluateTerm(term, qs.back()));
  }
  std::vector<std::vector<VecX<double>>> results(2, std::vector<VecX<double>>(qs.size()));
  std::vector<std::thread> threads;
  for (int t = 0; t < 2; ++t)
    threads.emplace_back([&, t] {
      // Alternate plain evaluations and Jacobian evaluations (both take a CollisionData from the pool).
      for (int rep = 0; rep < 6; ++rep)
        for (std::size_t i = 0; i < qs.size(); ++i) {
          if ((rep + t) % 2 == 0)
            results[t][i] = evaluateTerm(term, qs[i]);
          else
            termJacobian(term, qs[i], cm->model().nv, &results[t][i]);
        }
    });
  for (auto& th : threads) th.join();
  for (int t = 0; t < 2; ++t)
    for (std::size_t i = 0; i < qs.size(); ++i) EXPECT_EQ(results[t][i], serial[i]) << "thread " << t << ", q " << i;
}

// --- shared robot ------------------------------------------------------------------------------

// The activation distance (CollisionOptions): every distance min(d, cap) and its Jacobian row that
// of the exact model, or zero where capped, whether the pair was culled (bounding spheres or
// capsules) or computed and clipped. `cm_exact` is the same robot without a cap.
void expectCappedMatchesExact(const CollisionModel& capped, const CollisionModel& exact, const VecX<double>& q,
                              int* culled_rows, int* clipped_rows) {
  const double cap = capped.activationDistance();
  CollisionData dc(capped), de(exact);
  MatX<double> Jc(capped.numPairs(), capped.model().nv), Je(exact.numPairs(), exact.model().nv);
  computeDistanceJacobians(capped, dc, q, Jc);
  computeDistanceJacobians(exact, de, q, Je);
  for (int k = 0; k < capped.numPairs(); ++k) {
    const double d = de.distances[k].distance;
    EXPECT_EQ(dc.distances[k].distance, std::min(d, cap)) << capped.describePair(k);
    if (d >= cap) {
      EXPECT_EQ(Jc.row(k).cwiseAbs().maxCoeff(), 0.0) << capped.describePair(k);
      // A culled pair keeps the geometries' origins as its points; a computed one its nearest points.
      if (dc.distances[k].point_a == (de.distances[k].point_a)) ++*clipped_rows; else ++*culled_rows;
    } else {
      EXPECT_EQ((Jc.row(k) - Je.row(k)).cwiseAbs().maxCoeff(), 0.0) << capped.describePair(k);
    }
  }
}

TEST(SelfCollisionDistance, ActivationDistanceCapsWithoutChangingTheNearField) {
  const Model model = armModel(true);
  const CollisionModel exact = CollisionModel::fromUrdfFile(MARMOT_COLLISION_ARM_URDF, model);
  std::mt19937 rng(21);
  int culled = 0, clipped = 0;
  for (double cap : {0.05, 0.2, 0.5}) {
    CollisionOptions o;
    o.activation_distance = cap;
    const CollisionModel capped = CollisionModel::fromUrdfFile(MARMOT_COLLISION_ARM_URDF, model, o);
    for (int i = 0; i < 40; ++i) expectCappedMatchesExact(capped, exact, randomConfiguration(model, rng), &culled, &clipped);
  }
  std::cout << "arm: " << culled << " capped rows culled, " << clipped << " computed and clipped\n";
  EXPECT_GT(culled, 0);
}

TEST(SelfCollisionDistance, AnymalActivationDistanceCapsWithoutChangingTheNearField) {
  MARMOT_REQUIRE_SHARED_ROBOT(path, "anymal.urdf");
  UrdfOptions uo;
  uo.floating_base = true;
  uo.on_warning = [](const std::string&) {};
  const Model model = buildModelFromUrdfFile(path, uo);
  const CollisionModel exact = CollisionModel::fromUrdfFile(path, model);
  CollisionOptions o;
  o.activation_distance = 0.1;
  const CollisionModel capped = CollisionModel::fromUrdfFile(path, model, o);
  std::mt19937 rng(23);
  int culled = 0, clipped = 0;
  for (int i = 0; i < 10; ++i) expectCappedMatchesExact(capped, exact, randomConfiguration(model, rng), &culled, &clipped);
  std::cout << "anymal: " << culled << " capped rows culled, " << clipped << " computed and clipped\n";
  EXPECT_GT(culled, 0);
}

TEST(SelfCollisionDistance, AnymalJacobianMatchesFiniteDifferences) {
  MARMOT_REQUIRE_SHARED_ROBOT(path, "anymal.urdf");
  UrdfOptions uo;
  uo.floating_base = true;
  uo.on_warning = [](const std::string&) {};
  const CollisionModel cm = CollisionModel::fromUrdfFile(path, buildModelFromUrdfFile(path, uo));
  std::mt19937 rng(13);
  // Rows with an exact distance: separated pairs (GJK at 1e-15) and every pair with a sphere.
  auto exact = [&](int k, double d) { return d > 0.0 || involvesSphere(cm, k); };
  // Overlapping box/cylinder pairs: EPA's depth is good to ~1e-6 m (penetration_tolerance), so the
  // finite differences need a larger step (1e-3) and the check is looser (2e-3, limited by EPA).
  auto epa = [&](int k, double d) { return d < 0.0 && !involvesSphere(cm, k); };
  double worst = 0.0, worst_epa = 0.0;
  int rows = 0, rows_epa = 0;
  for (int i = 0; i < 5; ++i) {
    const VecX<double> q = randomConfiguration(cm.model(), rng);
    int r = 0, r_epa = 0;
    const double e = jacobianError(cm, q, 1e-3, &r, kStep, exact);
    const double e_epa = jacobianError(cm, q, 1e-3, &r_epa, 1e-3, epa);
    EXPECT_LT(e, kJacobianTol) << "configuration " << i;
    EXPECT_LT(e_epa, 2e-3) << "configuration " << i;
    worst = std::max(worst, e);
    worst_epa = std::max(worst_epa, e_epa);
    rows += r;
    rows_epa += r_epa;
  }
  EXPECT_GT(rows_epa, 0);
  std::cout << "anymal: " << cm.numPairs() << " pairs; " << rows << " exact rows, worst relative error " << worst
            << "; " << rows_epa << " EPA rows, worst " << worst_epa << "\n";
}

}  // namespace
}  // namespace marmot::constraints
