// min-time-infeasible: the minimum-time double integrator (T* = 2) with T <= 1.5 forced. No
// trajectory reaches (1, 0) from rest with |u| <= 1 in 1.5 s (the farthest reachable rest-to-rest
// distance in time T is T²/4 = 0.5625), so a solver must report infeasible or not converged.
#include "builders.hpp"

namespace marmot::problems::detail {

BuiltProblem buildMinTimeInfeasible(const ProblemSettings& settings) {
  BuiltProblem b = buildMinTimeWithLimit("min-time-infeasible", settings, 1.5, 1.0);
  b.feasible = false;
  return b;
}

}  // namespace marmot::problems::detail
