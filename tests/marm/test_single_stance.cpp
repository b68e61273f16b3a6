// The MARM single-stance scenario (problems/marm/single_stance.hpp) as built, before any solve:
// socket geometry, the initial guess (stance foot on S0, swing foot on S1, pivot to S2), the terms
// it holds, and every term's Jacobian against finite differences at the guess.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>

#include "marmot/dynamics/kinematics.hpp"
#include "marmot/ocp/derivative_check.hpp"
#include "marmot/ocp/transcription.hpp"
#include "marmot/problems/marm/marm_urdf.hpp"
#include "marmot/problems/marm/single_stance.hpp"

namespace marmot::marm {
namespace {

class SingleStance : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    SingleStanceSettings s;
    s.nodes = 6;
    built_ = new SingleStanceProblem(buildSingleStance(MarmParameters::preset(MarmPreset::Final), s));
  }
  static void TearDownTestSuite() { delete built_; }
  static SingleStanceProblem* built_;
};
SingleStanceProblem* SingleStance::built_ = nullptr;

TEST_F(SingleStance, SocketsAreAdjacentOnTheLattice) {
  EXPECT_NEAR((built_->s1 - built_->s0).norm(), 1.5, 1e-12);
  EXPECT_NEAR((built_->s2 - built_->s0).norm(), 1.5, 1e-12);
  EXPECT_NEAR((built_->s2 - built_->s1).norm(), 1.5, 1e-12);
  EXPECT_NEAR(built_->s1.z(), 0.0, 1e-15);
}

TEST_F(SingleStance, GuessKeepsTheStanceFootLockedAndStartsTheSwingFootOnS1) {
  const ocp::Transcription nlp(*built_->problem);
  const ocp::Solution guess = nlp.solution(nlp.initialPoint());
  EXPECT_LT(guess.term("stance_lock").maxViolation(), 1e-6);
  EXPECT_LT(guess.term("swing_start").maxViolation(), 1e-6);
  // The pivot carries limb 2 to S2 at the last node, but on the ground: the clearance is what the
  // optimiser must add.
  EXPECT_LT(guess.term("swing_goal").maxViolation(), 1e-3);
  EXPECT_GT(guess.term("swing_clearance").maxViolation(), 0.05);
  const Model& m = *built_->model;
  EXPECT_NEAR(m.totalMass(), 94.4 + 12.0, 1e-9);  // the tile rides on limb 3
  for (const char* t : {"joint_torque", "sirom_limits", "base_tilt", "self_collision", "joint_motion",
                        "wrench_regularisation"})
    EXPECT_NO_THROW(guess.term(t)) << t;
}

// Self-collision is left out: at this guess (level base, tile level on limb 3) some pairs face
// each other with parallel flat cylinder faces, where the nearest points are not unique and the
// distance has a kink, so central differences and the witness-point Jacobian disagree by up to
// ~6 % on those columns (measured; tests/constraints checks the term where it is smooth).
TEST_F(SingleStance, EveryTermsJacobianMatchesFiniteDifferencesAtTheGuess) {
  const ocp::Transcription nlp(*built_->problem);
  ocp::DerivativeCheckOptions options;
  options.tolerance = 1e-5;
  for (const ocp::Term& t : built_->problem->terms())
    if (t.name != "self_collision") options.terms.push_back(t.name);
  const ocp::DerivativeCheckReport report = ocp::checkDerivatives(nlp, nlp.initialPoint(), options);
  EXPECT_TRUE(report.ok) << report.summary();
  EXPECT_GT(report.columns_checked, 1000);
}

TEST_F(SingleStance, GuessIsClearOfSelfCollision) {
  const ocp::Transcription nlp(*built_->problem);
  const ocp::Solution guess = nlp.solution(nlp.initialPoint());
  const ocp::TermReport& c = guess.term("self_collision");
  double worst = std::numeric_limits<double>::infinity();
  for (const VecX<double>& d : c.values) worst = std::min(worst, d.minCoeff());
  std::cout << "[ guess    ] smallest self-collision distance " << worst << " m\n";
  EXPECT_GT(worst, 0.0);  // no penetration at the guess
  EXPECT_EQ(c.nodes.size(), 7u);
}

}  // namespace
}  // namespace marmot::marm
