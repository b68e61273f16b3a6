#pragma once
// Hand-solved problems of the KKT tests (test_kkt_newton, test_interior_point, test_first_order).
//
// min (x - 1)² + (y - 1)²  s.t.  x + y <= 3 (row 0 "sum"),  x <= 0.5 (row 1 "x_limit"),
// y <= y_max (a bound). Optimum: (0.5, min(1, y_max)); row 1 active with λ = -∂f/∂x = 1 (f = |r|²,
// weight 1); the bound, when active, takes -∂f/∂y = 2 (1 - y_max).
#include <cmath>
#include <limits>
#include <stdexcept>

#include "marmot/ocp/problem.hpp"
#include "marmot/ocp/transcription.hpp"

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

/// The point of a one-block problem (the single 2-vector of the problems here) at (x, y).
inline ocp::Transcription::Point pointAt(const ocp::Transcription& nlp, double x, double y) {
  ocp::Transcription::Point pt = nlp.initialPoint();
  pt[0] = Eigen::Vector2d(x, y);
  return pt;
}

/// min x - log x + y  s.t.  y = 1 (row "y_is_one"): x* = 1 (f' = 1 - 1/x), λ = -1. The cost throws
/// for x <= 0, as a failed integration or a negative mass would: Newton's step x (1 - x) from 3.5
/// lands on -5.25, and a final phase has to halve it back.
inline ocp::Problem logBarrierWithEquality() {
  using ocp::makeTerm;
  using ocp::NodeSet;
  ocp::Problem p(1);
  p.setTimeStep(1.0);
  auto x = p.addSingle("x", 2);
  p.addCost("barrier", NodeSet::initial(), {x}, makeTerm(1, [](const auto& in, auto c) {
              using std::log;
              if (!(in[0][0] > 0.0)) throw std::domain_error("log of a non-positive x");
              c[0] = in[0][0] - log(in[0][0]) + in[0][1];
            }));
  p.addEquality("y_is_one", NodeSet::initial(), {x}, makeTerm(1, [](const auto& in, auto g) { g[0] = in[0][1] - 1.0; }));
  return p;
}

}  // namespace marmot::solvers::test
