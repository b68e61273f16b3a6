#pragma once
// min (x - 1)² + (y - 1)²  s.t.  x + y <= 3 (row 0 "sum"),  x <= 0.5 (row 1 "x_limit"),
// y <= y_max (a bound): the hand-solved problem of the KKT tests (test_kkt_newton,
// test_first_order). Optimum: (0.5, min(1, y_max)); row 1 active with λ = -∂f/∂x = 1 (f = |r|²,
// weight 1); the bound, when active, takes -∂f/∂y = 2 (1 - y_max).
#include <limits>

#include "marmot/ocp/problem.hpp"

namespace marmot::solvers::test {

inline ocp::Problem quadraticWithTwoRows(double y_max) {
  using ocp::makeTerm;
  using ocp::NodeSet;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  ocp::Problem p(1);
  p.setTimeStep(1.0);
  auto x = p.addSingle("x", 2);
  p.setBounds(x, NodeSet::all(), Eigen::Vector2d(-kInf, -kInf), Eigen::Vector2d(kInf, y_max));
  p.addResidual("distance", NodeSet::initial(), {x}, makeTerm(2, [](const auto& in, auto r) {
                  r[0] = in[0][0] - 1.0;
                  r[1] = in[0][1] - 1.0;
                }));
  p.addConstraint("sum", NodeSet::initial(), {x}, makeTerm(1, [](const auto& in, auto g) { g[0] = in[0][0] + in[0][1]; }),
                  Eigen::Matrix<double, 1, 1>(-kInf), Eigen::Matrix<double, 1, 1>(3.0));
  p.addConstraint("x_limit", NodeSet::initial(), {x}, makeTerm(1, [](const auto& in, auto g) { g[0] = in[0][0]; }),
                  Eigen::Matrix<double, 1, 1>(-kInf), Eigen::Matrix<double, 1, 1>(0.5));
  return p;
}

}  // namespace marmot::solvers::test
