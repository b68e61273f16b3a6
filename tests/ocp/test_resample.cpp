// setGuessFromSolution: a coarse solution interpolated onto a finer grid (states on their space,
// inputs piecewise linear and held, singles copied), checked against hand values; a free-flyer
// state interpolated on SE(3) (unit quaternion, the geodesic midpoint); mismatches refused.
#include <gtest/gtest.h>

#include "marmot/dynamics/urdf.hpp"
#include "marmot/ocp/resample.hpp"
#include "marmot/ocp/transcription.hpp"

namespace marmot::ocp {
namespace {

/// The guess of `p` as a Solution (what a solver would start from).
Solution guessOf(const Problem& p) {
  const Transcription nlp(p);
  return nlp.solution(nlp.initialPoint());
}

TEST(Resample, InterpolatesStatesInputsAndSinglesAtTheSameFractionOfTheHorizon) {
  Problem coarse(2);
  coarse.setTimeStep(0.5);
  auto x = coarse.addState("x", 2);
  auto u = coarse.addInput("u", 1);
  auto d = coarse.addSingle("d", 1);
  coarse.setInitialGuess(x, NodeSet::list({0}), Eigen::Vector2d(0, 10));
  coarse.setInitialGuess(x, NodeSet::list({1}), Eigen::Vector2d(1, 20));
  coarse.setInitialGuess(x, NodeSet::list({2}), Eigen::Vector2d(3, 40));
  coarse.setInitialGuess(u, NodeSet::list({0}), VecX<double>::Constant(1, 2.0));
  coarse.setInitialGuess(u, NodeSet::list({1}), VecX<double>::Constant(1, 4.0));
  coarse.setInitialGuess(d, NodeSet::all(), VecX<double>::Constant(1, 7.0));
  const Solution source = guessOf(coarse);

  Problem fine(4);
  fine.setTimeStep(3.0);  // another duration: only the fractions of the horizon matter
  fine.addState("x", 2);
  fine.addInput("u", 1);
  fine.addSingle("d", 1);
  auto extra = fine.addState("not_in_source", 1);
  fine.setInitialGuess(extra, NodeSet::all(), VecX<double>::Constant(1, -5.0));
  setGuessFromSolution(fine, source);
  const Solution g = guessOf(fine);
  const std::vector<Eigen::Vector2d> x_expected = {{0, 10}, {0.5, 15}, {1, 20}, {2, 30}, {3, 40}};
  for (int k = 0; k <= 4; ++k) EXPECT_LT((g["x"][k] - x_expected[k]).norm(), 1e-14) << "node " << k;
  // Inputs at fractions 0, 1/4, 1/2, 3/4 over the coarse input nodes at 0 and 1/2 (held after).
  const std::vector<double> u_expected = {2.0, 3.0, 4.0, 4.0};
  for (int k = 0; k < 4; ++k) EXPECT_NEAR(g["u"][k][0], u_expected[k], 1e-14) << "node " << k;
  EXPECT_EQ(g["d"].front()[0], 7.0);
  EXPECT_EQ(g["not_in_source"][2][0], -5.0);
}

TEST(Resample, FreeFlyerStatesFollowTheGeodesic) {
  const char* urdf = R"(<robot name="body"><link name="base"><inertial><mass value="2"/>
      <inertia ixx="0.1" iyy="0.2" izz="0.3" ixy="0" ixz="0" iyz="0"/></inertial></link></robot>)";
  UrdfOptions opt;
  opt.floating_base = true;
  const Model model = buildModelFromUrdfString(urdf, opt);
  auto space = std::make_shared<ConfigurationSpace>(model);
  Problem coarse(1);
  coarse.setTimeStep(1.0);
  auto q = coarse.addState("q", space);
  VecX<double> q0 = space->neutral(), q1 = space->neutral();
  q1.head<3>() << 2, 0, 0;
  const Eigen::Quaterniond half_turn(Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()));
  q1.segment<4>(3) << half_turn.x(), half_turn.y(), half_turn.z(), half_turn.w();
  coarse.setInitialGuess(q, NodeSet::list({0}), q0);
  coarse.setInitialGuess(q, NodeSet::list({1}), q1);
  Problem fine(2);
  fine.setTimeStep(0.5);
  fine.addState("q", space);
  setGuessFromSolution(fine, guessOf(coarse));
  const VecX<double> mid = guessOf(fine)["q"][1];
  const Eigen::Quaterniond quarter(Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitZ()));
  EXPECT_NEAR(mid.segment<4>(3).norm(), 1.0, 1e-14);
  EXPECT_NEAR(std::abs(Eigen::Quaterniond(mid[6], mid[3], mid[4], mid[5]).dot(quarter)), 1.0, 1e-14);
  EXPECT_LT((guessOf(fine)["q"][2] - q1).norm(), 1e-14);
}

TEST(Resample, RefusesAVariableOfAnotherKindOrSize) {
  Problem coarse(2);
  coarse.setTimeStep(0.5);
  coarse.addState("x", 2);
  coarse.addInput("u", 1);
  const Solution source = guessOf(coarse);
  Problem wrong_size(3);
  wrong_size.setTimeStep(0.1);
  wrong_size.addState("x", 3);
  try {
    setGuessFromSolution(wrong_size, source);
    FAIL() << "a size mismatch was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'x' has size 2 in the source, 3 in the target"), std::string::npos) << e.what();
  }
  Problem wrong_kind(3);
  wrong_kind.setTimeStep(0.1);
  wrong_kind.addState("u", 1);
  EXPECT_THROW(setGuessFromSolution(wrong_kind, source), std::invalid_argument);
  EXPECT_THROW(setGuessFromSolution(wrong_kind, Solution{}), std::invalid_argument);
}

}  // namespace
}  // namespace marmot::ocp
