// `marmot model eval`: every output equals the library computed in-process on the same state
// (tau = rnea(q, v, a), g, nle, M, com, ddq = aba(q, v, tau)), on the example arm (fixed and
// floating base) and on shared robots with a floating base; exact key sets; defaults for --v/--a.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <random>
#include <set>

#include "cli_runner.hpp"
#include "marmot/dynamics/dynamics.hpp"
#include "support/test_models.hpp"

namespace marmot {
namespace {

using nlohmann::json;
using test::numberList;
using test::runMarmot;

std::set<std::string> keysOf(const json& object) {
  std::set<std::string> keys;
  for (const auto& [key, value] : object.items()) keys.insert(key);
  return keys;
}

VecX<double> toVector(const json& array) {
  const std::vector<double> values = array.get<std::vector<double>>();
  return Eigen::Map<const VecX<double>>(values.data(), static_cast<Eigen::Index>(values.size()));
}

MatX<double> toMatrix(const json& rows) {
  MatX<double> m(rows.size(), rows.empty() ? 0 : rows[0].size());
  for (std::size_t r = 0; r < rows.size(); ++r) {
    EXPECT_EQ(rows[r].size(), static_cast<std::size_t>(m.cols())) << "row " << r;
    for (std::size_t c = 0; c < rows[r].size(); ++c) m(r, c) = rows[r][c].get<double>();
  }
  return m;
}

/// max |a - b| / (1 + max |b|): relative to the size of the expected values.
double relativeError(const MatX<double>& a, const MatX<double>& b) {
  if (a.rows() != b.rows() || a.cols() != b.cols()) return INFINITY;
  if (a.size() == 0) return 0.0;
  return (a - b).cwiseAbs().maxCoeff() / (1.0 + b.cwiseAbs().maxCoeff());
}

struct State {
  VecX<double> q, v, a, tau;
};

State randomState(const Model& model, std::mt19937& rng) {
  std::normal_distribution<double> normal(0.0, 1.0);
  State s{randomConfiguration(model, rng), VecX<double>(model.nv), VecX<double>(model.nv), VecX<double>(model.nv)};
  for (int i = 0; i < model.nv; ++i) {
    s.v[i] = normal(rng);
    s.a[i] = normal(rng);
    s.tau[i] = normal(rng);
  }
  return s;
}

/// Runs eval on `state` and checks every output against the library to `tolerance` (relative).
void expectEvalMatchesLibrary(const std::string& path, bool floating_base, const Model& model, const State& s,
                              double tolerance) {
  std::vector<std::string> args{"model", "eval", path, "--q", numberList(s.q), "--v", numberList(s.v),
                                "--a", numberList(s.a), "--tau", numberList(s.tau)};
  if (floating_base) args.push_back("--floating-base");
  const test::CliResult run = runMarmot(args);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const json out = json::parse(run.out);
  EXPECT_EQ(keysOf(out), (std::set<std::string>{"tau", "g", "nle", "M", "com", "ddq"}));

  Data<double> data(model);
  EXPECT_LE(relativeError(toVector(out["tau"]), rnea(model, data, s.q, s.v, s.a)), tolerance) << "tau";
  EXPECT_LE(relativeError(toVector(out["g"]), computeGeneralizedGravity(model, data, s.q)), tolerance) << "g";
  EXPECT_LE(relativeError(toVector(out["nle"]), nonLinearEffects(model, data, s.q, s.v)), tolerance) << "nle";
  EXPECT_LE(relativeError(toMatrix(out["M"]), crba(model, data, s.q)), tolerance) << "M";
  EXPECT_LE(relativeError(toVector(out["com"]), centerOfMass(model, data, s.q)), tolerance) << "com";
  EXPECT_LE(relativeError(toVector(out["ddq"]), aba(model, data, s.q, s.v, s.tau)), tolerance) << "ddq";
}

Model loadQuietly(const std::string& path, bool floating_base) {
  UrdfOptions options;
  options.floating_base = floating_base;
  options.on_warning = [](const std::string&) {};
  return buildModelFromUrdfFile(path, options);
}

TEST(CliModelEval, ExampleArmMatchesLibraryOnRandomStates) {
  const std::string path = test::cliExample("planar_arm.urdf");
  const Model model = loadQuietly(path, false);
  std::mt19937 rng(7);
  for (int trial = 0; trial < 5; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    expectEvalMatchesLibrary(path, false, model, randomState(model, rng), 1e-12);
  }
}

TEST(CliModelEval, ExampleArmFloatingBaseMatchesLibrary) {
  const std::string path = test::cliExample("planar_arm.urdf");
  const Model model = loadQuietly(path, true);
  std::mt19937 rng(8);
  for (int trial = 0; trial < 3; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    expectEvalMatchesLibrary(path, true, model, randomState(model, rng), 1e-12);
  }
}

// The same binary code runs in both processes and the numbers cross as shortest round-trip decimal
// text both ways, so a fixed-base result comes back bit for bit (no quaternion to renormalise).
TEST(CliModelEval, NumbersRoundTripExactly) {
  const std::string path = test::cliExample("planar_arm.urdf");
  const Model model = loadQuietly(path, false);
  std::mt19937 rng(9);
  const State s = randomState(model, rng);
  const test::CliResult run = runMarmot({"model", "eval", path, "--q", numberList(s.q), "--v", numberList(s.v),
                                         "--a", numberList(s.a)});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const json out = json::parse(run.out);
  Data<double> data(model);
  const VecX<double> tau = rnea(model, data, s.q, s.v, s.a);
  const VecX<double> printed = toVector(out["tau"]);
  ASSERT_EQ(printed.size(), tau.size());
  for (int i = 0; i < tau.size(); ++i) EXPECT_EQ(printed[i], tau[i]) << "tau[" << i << "]";
}

TEST(CliModelEval, KeysWithoutTauAndMissingVelocitiesAreZeros) {
  const std::string path = test::cliExample("planar_arm.urdf");
  const test::CliResult run = runMarmot({"model", "eval", path, "--q", "0.3,-0.6,0.2"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_EQ(run.err, "");
  const json out = json::parse(run.out);
  EXPECT_EQ(keysOf(out), (std::set<std::string>{"tau", "g", "nle", "M", "com"})) << "no ddq without --tau";
  // v = a = 0: inverse dynamics, nonlinear effects and gravity are the same vector.
  EXPECT_EQ(out["tau"], out["g"]);
  EXPECT_EQ(out["nle"], out["g"]);
  const test::CliResult explicit_zeros =
      runMarmot({"model", "eval", path, "--q", "0.3,-0.6,0.2", "--v", "0,0,0", "--a", "0,0,0"});
  ASSERT_EQ(explicit_zeros.exit_code, 0) << explicit_zeros.err;
  EXPECT_EQ(json::parse(explicit_zeros.out), out);
}

// A value computed by hand: at q = 0 the arm is horizontal, so the shoulder holds the whole arm's
// weight at its centre of mass: g[0] = -9.81 * (2 * 0.2 + 1.5 * 0.55 + 0.5 * 0.75) = -15.696 N m
// (negative: +y rotation lowers the arm). The mass matrix is symmetric.
TEST(CliModelEval, ExampleArmGravityAtRestByHand) {
  const test::CliResult run = runMarmot({"model", "eval", test::cliExample("planar_arm.urdf"), "--q", "0,0,0"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const json out = json::parse(run.out);
  EXPECT_NEAR(out["g"][0].get<double>(), -9.81 * (2 * 0.2 + 1.5 * 0.55 + 0.5 * 0.75), 1e-12);
  EXPECT_NEAR(out["g"][1].get<double>(), -9.81 * (1.5 * 0.15 + 0.5 * 0.35), 1e-12);
  EXPECT_NEAR(out["g"][2].get<double>(), -9.81 * (0.5 * 0.05), 1e-12);
  EXPECT_NEAR(out["com"][0].get<double>(), 0.4, 1e-15);
  EXPECT_NEAR(out["com"][2].get<double>(), 0.1, 1e-15);
  const MatX<double> M = toMatrix(out["M"]);
  EXPECT_EQ(M, M.transpose());
}

TEST(CliModelEval, NegativeNumbersAndSpacesAreRead) {
  const std::string path = test::cliExample("planar_arm.urdf");
  const test::CliResult a = runMarmot({"model", "eval", path, "--q", "-0.5, +1 ,2e-1"});
  const test::CliResult b = runMarmot({"model", "eval", path, "--q=-.5,1,0.2"});
  ASSERT_EQ(a.exit_code, 0) << a.err;
  ASSERT_EQ(b.exit_code, 0) << b.err;
  EXPECT_EQ(json::parse(a.out), json::parse(b.out));
}

TEST(CliModelEval, OutsideLimitsWarnsOnStderrOnly) {
  const test::CliResult run = runMarmot({"model", "eval", test::cliExample("planar_arm.urdf"), "--q", "0,0,9"});
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_TRUE(json::accept(run.out)) << run.out;
  const std::vector<std::string> err = test::lines(run.err);
  ASSERT_EQ(err.size(), 1u) << run.err;
  EXPECT_EQ(err[0].rfind("marmot: warning: ", 0), 0u) << err[0];
  EXPECT_NE(err[0].find("wrist"), std::string::npos) << err[0];
}

TEST(CliModelEval, HandTypedQuaternionIsNormalised) {
  const std::string path = test::cliExample("planar_arm.urdf");
  // 0.7071068 is cos(pi/4) to 7 digits: norm 1 + 1e-7, accepted and normalised.
  const test::CliResult typed =
      runMarmot({"model", "eval", path, "--floating-base", "--q", "0,0,0,0,0,0.7071068,0.7071068,0.1,0.2,0.3"});
  ASSERT_EQ(typed.exit_code, 0) << typed.err;
  const Model model = loadQuietly(path, true);
  VecX<double> q(10);
  q << 0, 0, 0, 0, 0, std::sqrt(0.5), std::sqrt(0.5), 0.1, 0.2, 0.3;
  Data<double> data(model);
  const VecX<double> g = computeGeneralizedGravity(model, data, q);
  EXPECT_LE(relativeError(toVector(json::parse(typed.out)["g"]), g), 1e-12);
}

class CliModelEvalShared : public ::testing::TestWithParam<test::RobotCase> {};

TEST_P(CliModelEvalShared, MatchesLibraryOnRandomStates) {
  MARMOT_REQUIRE_SHARED_ROBOT(path, GetParam().first);
  const bool floating_base = GetParam().second;
  const Model model = loadQuietly(path, floating_base);
  std::mt19937 rng(11);
  for (int trial = 0; trial < 3; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    State s = randomState(model, rng);
    // The CLI renormalises free-flyer quaternions; do the same so both see the same q.
    normalizeConfiguration(model, s.q);
    expectEvalMatchesLibrary(path, floating_base, model, s, 1e-12);
  }
}

INSTANTIATE_TEST_SUITE_P(SharedRobots, CliModelEvalShared,
                         ::testing::Values(std::make_pair("ur5_robot.urdf", false),
                                           std::make_pair("panda.urdf", false),
                                           std::make_pair("solo12.urdf", true),
                                           std::make_pair("talos_reduced.urdf", true)),
                         test::robotCaseName);

}  // namespace
}  // namespace marmot
