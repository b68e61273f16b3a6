// ocp::pathBounds: the weakest bound over a variable's nodes for each state and input component,
// by trajectory column name; pinned values, singles, parameters and unbounded components left out.
#include <gtest/gtest.h>

#include <limits>

#include "marmot/ocp/path_bounds.hpp"

namespace marmot::ocp {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(PathBounds, TheWeakestBoundOverTheNodesOfEachStateAndInputComponent) {
  Problem p(4);
  p.setTimeStep(0.25);
  const auto x = p.addState("x", 2, {"pos", "vel"});
  const auto u = p.addInput("u", 1, {"acc"});
  const auto T = p.addSingle("T", 1);
  p.addParameter("gain", VecX<double>::Constant(1, 3.0));
  p.setBounds(x, NodeSet::all(), Eigen::Vector2d(-2.0, -kInf), Eigen::Vector2d(2.0, kInf));
  // A tighter bound on the last nodes and a looser one on node 1: the path bound is the loosest.
  p.setBounds(x, NodeSet::range(3, 4), Eigen::Vector2d(-0.5, -kInf), Eigen::Vector2d(0.5, kInf));
  p.setBounds(x, NodeSet::list({1}), Eigen::Vector2d(-2.0, -kInf), Eigen::Vector2d(2.5, kInf));
  // Pinned (the transcription fixes node 0 there, beyond the bound): a boundary condition, not a limit.
  p.setInitialState(x, Eigen::Vector2d(-3.0, 0.0));
  p.setBounds(u, NodeSet::inputs(), VecX<double>::Constant(1, 0.0), VecX<double>::Constant(1, kInf));
  p.setBounds(T, NodeSet::all(), VecX<double>::Constant(1, 0.1), VecX<double>::Constant(1, 9.0));

  const auto b = pathBounds(p);
  ASSERT_EQ(b.size(), 2u) << "x.pos and u.acc only";
  EXPECT_EQ(b.at("x.pos").lower, -2.0);
  EXPECT_EQ(b.at("x.pos").upper, 2.5);
  EXPECT_EQ(b.at("u.acc").lower, 0.0);
  EXPECT_EQ(b.at("u.acc").upper, kInf);
  EXPECT_EQ(b.count("x.vel"), 0u) << "unbounded";
  EXPECT_EQ(b.count("T.0"), 0u) << "a single has no time axis";
}

}  // namespace
}  // namespace marmot::ocp
