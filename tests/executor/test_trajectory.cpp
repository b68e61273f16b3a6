// Trajectory validation (every violation listed) and interpolation (exact on polynomials of the
// interpolant's degree, q and v continuous at the knots, slow-down scaling).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "executor/executor_fixtures.hpp"
#include <filesystem>
#include <fstream>

#include "marmot/executor/interpolation.hpp"
#include "marmot/executor/trajectory_csv.hpp"
#include "marmot/executor/trajectory_validation.hpp"

namespace marmot::executor {
namespace {

const std::vector<std::string> kJoints = {"shoulder", "elbow", "wrist"};

JointTrajectory goodTrajectory() {
  return test::restToRest(kJoints, Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.5, -0.4, 0.3), 2.0, 11);
}

bool mentions(const std::vector<std::string>& v, const std::string& a, const std::string& b = "") {
  for (const auto& s : v)
    if (s.find(a) != std::string::npos && s.find(b) != std::string::npos) return true;
  return false;
}

TEST(TrajectoryValidation, AGoodTrajectoryPasses) {
  EXPECT_TRUE(trajectoryViolations(goodTrajectory(), test::planarArm()).empty());
  EXPECT_NO_THROW(requireValidTrajectory(goodTrajectory(), test::planarArm()));
}

TEST(TrajectoryValidation, EveryViolationIsListed) {
  JointTrajectory t = goodTrajectory();
  t.joint_names[2] = "wirst";                 // unknown joint
  t.times[5] = t.times[4];                    // not strictly increasing
  t.q[3][1] = std::nan("");                   // non-finite
  t.q[7][0] = 2.7;                            // shoulder above 2.6
  t.q[8][0] = 2.9;                            // ... worst at node 8
  t.v[6][1] = -3.0;                           // elbow velocity limit 2.5
  t.effort.assign(t.nodes(), Eigen::Vector3d(0, 0, 0));
  t.effort[2][0] = 41.0;                      // shoulder effort limit 40
  const auto v = trajectoryViolations(t, test::planarArm());
  for (const auto& s : v) std::cout << "  " << s << "\n";
  EXPECT_TRUE(mentions(v, "'wirst'", "not a joint of model"));
  EXPECT_TRUE(mentions(v, "not strictly increasing at node 5"));
  EXPECT_TRUE(mentions(v, "q of joint 'elbow' is not finite", "node 3"));
  EXPECT_TRUE(mentions(v, "'shoulder': upper position limit 2.6 broken at 2 node(s), first node 7", "worst 2.9 at node 8"));
  EXPECT_TRUE(mentions(v, "'elbow': velocity limit 2.5 broken at 1 node(s)"));
  EXPECT_TRUE(mentions(v, "'shoulder': effort limit 40 broken"));
  EXPECT_EQ(v.size(), 6u);
  try {
    requireValidTrajectory(t, test::planarArm());
    FAIL() << "not refused";
  } catch (const TrajectoryError& e) {
    EXPECT_EQ(e.violations().size(), 6u);
    EXPECT_NE(std::string(e.what()).find("6 problems"), std::string::npos) << e.what();
  }
}

TEST(TrajectoryValidation, ShapeProblemsAreListed) {
  JointTrajectory t = goodTrajectory();
  t.v.pop_back();
  t.q[2] = Eigen::Vector2d(0, 0);
  t.joint_names.push_back("shoulder");
  const auto v = trajectoryViolations(t, test::planarArm());
  EXPECT_TRUE(mentions(v, "v has 10 nodes, times has 11"));
  EXPECT_TRUE(mentions(v, "q at node 2 has 2 entries"));
  EXPECT_TRUE(mentions(v, "'shoulder' appears more than once"));
  EXPECT_TRUE(mentions(trajectoryViolations(JointTrajectory{}, test::planarArm()), "no node"));
}

/// A random polynomial of degree `deg` and its derivatives.
struct Poly {
  std::vector<double> c;
  double operator()(double t, int d = 0) const {
    double sum = 0;
    for (std::size_t i = d; i < c.size(); ++i) {
      double f = 1;
      for (int k = 0; k < d; ++k) f *= double(i - k);
      sum += f * c[i] * std::pow(t, double(i - d));
    }
    return sum;
  }
};

JointTrajectory sampledPolynomial(const Poly& p, const std::vector<double>& times, bool with_a) {
  JointTrajectory t;
  t.joint_names = {"elbow"};
  for (double time : times) {
    t.times.push_back(time);
    t.q.push_back(Eigen::VectorXd::Constant(1, p(time)));
    t.v.push_back(Eigen::VectorXd::Constant(1, p(time, 1)));
    if (with_a) t.a.push_back(Eigen::VectorXd::Constant(1, p(time, 2)));
  }
  return t;
}

TEST(Interpolation, CubicIsExactOnCubicsAndQuinticOnQuintics) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  const std::vector<double> times = {0.0, 0.13, 0.4, 0.41, 0.9, 1.5};  // uneven knots
  for (int deg : {3, 5}) {
    Poly p;
    for (int i = 0; i <= deg; ++i) p.c.push_back(u(rng));
    const TrajectoryInterpolator interp(sampledPolynomial(p, times, deg == 5));
    double worst_q = 0, worst_v = 0, worst_a = 0;
    for (double t = 0; t <= 1.5; t += 0.00037) {
      const TrajectorySample s = interp.sample(t);
      worst_q = std::max(worst_q, std::abs(s.q[0] - p(t)));
      worst_v = std::max(worst_v, std::abs(s.v[0] - p(t, 1)));
      worst_a = std::max(worst_a, std::abs(s.a[0] - p(t, 2)));
    }
    EXPECT_LT(worst_q, 1e-12) << "degree " << deg;
    EXPECT_LT(worst_v, 1e-10) << "degree " << deg;
    EXPECT_LT(worst_a, 1e-8) << "degree " << deg;
  }
  // A cubic interpolant is not exact on a quintic (the test above is not vacuous).
  Poly p{{0, 0, 0, 0, 0, 1}};
  const TrajectoryInterpolator cubic(sampledPolynomial(p, times, false));
  EXPECT_GT(std::abs(cubic.sample(0.7).q[0] - p(0.7)), 1e-4);
}

TEST(Interpolation, PositionAndVelocityAreContinuousAtTheKnots) {
  JointTrajectory t = goodTrajectory();
  t.a.clear();
  for (bool with_a : {false, true}) {
    JointTrajectory tr = with_a ? goodTrajectory() : t;
    const TrajectoryInterpolator interp(tr);
    for (int k = 1; k + 1 < tr.nodes(); ++k) {
      const double eps = 1e-9;
      const TrajectorySample before = interp.sample(tr.times[k] - eps), after = interp.sample(tr.times[k] + eps);
      EXPECT_LT((before.q - after.q).cwiseAbs().maxCoeff(), 1e-8);
      EXPECT_LT((before.v - after.v).cwiseAbs().maxCoeff(), 1e-7);
      EXPECT_LT((interp.sample(tr.times[k]).q - tr.q[k]).cwiseAbs().maxCoeff(), 1e-14);
    }
  }
}

TEST(Interpolation, SlowdownStretchesTimeAndScalesDerivatives) {
  const JointTrajectory t = goodTrajectory();
  const TrajectoryInterpolator normal(t), slow(t, 2.0);
  EXPECT_DOUBLE_EQ(slow.duration(), 2 * normal.duration());
  for (double time : {0.1, 0.77, 1.3}) {
    const auto a = normal.sample(time), b = slow.sample(2 * time);
    EXPECT_LT((a.q - b.q).norm(), 1e-14);
    EXPECT_LT((a.v - 2 * b.v).norm(), 1e-12);
    EXPECT_LT((a.a - 4 * b.a).norm(), 1e-11);
  }
  // After the end: the last pose, at rest.
  const auto end = slow.sample(100.0);
  EXPECT_LT((end.q - t.q.back()).norm(), 1e-15);
  EXPECT_EQ(end.v.norm(), 0.0);
  EXPECT_THROW(TrajectoryInterpolator(t, 0.0), std::invalid_argument);
}

TEST(Interpolation, EffortIsLinearBetweenNodes) {
  JointTrajectory t = goodTrajectory();
  for (int k = 0; k < t.nodes(); ++k) t.effort.push_back(Eigen::Vector3d(k, -2.0 * k, 0.5));
  const TrajectoryInterpolator interp(t);
  const double t_mid = 0.5 * (t.times[3] + t.times[4]);
  EXPECT_NEAR(interp.sample(t_mid).effort[0], 3.5, 1e-12);
  EXPECT_NEAR(interp.sample(t_mid).effort[1], -7.0, 1e-12);
}

std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string path = (std::filesystem::temp_directory_path() / name).string();
  std::ofstream(path) << text;
  return path;
}

TEST(TrajectoryCsv, ReadsJointColumnsAndIgnoresTheRest) {
  const std::string path = writeTemp("marmot_exec_ok.csv",
                                     "# comment\ntime,q.elbow,v.elbow,tau.elbow,q.shoulder,v.shoulder,tau.shoulder,f.z\n"
                                     "0,0.1,0,1.5,0.2,0,2.5,9\n"
                                     "0.5,0.3,0.1,1.0,0.4,0.2,2.0,9\n"
                                     "1.0,0.5,0,,0.6,0,,9\n");
  const LoadedTrajectory l = loadTrajectoryCsv(path, test::planarArm());
  EXPECT_EQ(l.trajectory.joint_names, (std::vector<std::string>{"shoulder", "elbow"}));  // model order
  ASSERT_EQ(l.trajectory.nodes(), 3);
  EXPECT_EQ(l.trajectory.q[1][0], 0.4);
  EXPECT_EQ(l.trajectory.effort[2][1], 1.0);  // empty input on the last node: the previous value
  EXPECT_EQ(l.ignored_columns, (std::vector<std::string>{"f.z"}));
  EXPECT_TRUE(trajectoryViolations(l.trajectory, test::planarArm()).empty());
  std::filesystem::remove(path);
}

TEST(TrajectoryCsv, ErrorsNameFileLineAndColumn) {
  const std::string path = writeTemp("marmot_exec_bad.csv", "time,q.elbow,v.elbow\n0,0.1,0\n0.5,abc,0\n");
  try {
    loadTrajectoryCsv(path, test::planarArm());
    FAIL();
  } catch (const TrajectoryCsvError& e) {
    EXPECT_NE(std::string(e.what()).find("marmot_exec_bad.csv:3:2: 'abc' is not a decimal number (column 'q.elbow')"),
              std::string::npos) << e.what();
  }
  const std::string no_v = writeTemp("marmot_exec_nov.csv", "time,q.elbow\n0,0.1\n");
  EXPECT_THROW(loadTrajectoryCsv(no_v, test::planarArm()), TrajectoryCsvError);
  std::filesystem::remove(path);
  std::filesystem::remove(no_v);
}

// strtod, which the reader used, also read hexadecimal: "0x1p1" was 2 rad.
TEST(TrajectoryCsv, NumbersAreDecimalOnly) {
  const std::string good = writeTemp("marmot_exec_signs.csv", "time,q.elbow,v.elbow\n0, +0.25 ,-1e-1\n0.5,2.5E0,0\n");
  const LoadedTrajectory l = loadTrajectoryCsv(good, test::planarArm());
  EXPECT_EQ(l.trajectory.q[0][0], 0.25);
  EXPECT_EQ(l.trajectory.v[0][0], -0.1);
  EXPECT_EQ(l.trajectory.q[1][0], 2.5);
  std::filesystem::remove(good);
  for (const std::string bad : {"0x1p1", "+-1", "++1", "1.0.0", "0x10", "1e"}) {
    const std::string path = writeTemp("marmot_exec_hex.csv", "time,q.elbow,v.elbow\n0,0,0\n0.5," + bad + ",0\n");
    try {
      loadTrajectoryCsv(path, test::planarArm());
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const TrajectoryCsvError& e) {
      EXPECT_NE(std::string(e.what()).find(":3:2: '" + bad + "' is not a decimal number"), std::string::npos) << e.what();
    }
    std::filesystem::remove(path);
  }
}

}  // namespace
}  // namespace marmot::executor
