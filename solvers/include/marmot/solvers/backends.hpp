#pragma once
// Factories of the backends compiled into marmot::solvers (each defined in its own source file;
// MARMOT_HAVE_<NAME>_BACKEND is set for the ones present). Prefer makeSolver(name).
#include <memory>
#include <string>

#include "marmot/solvers/solver.hpp"

namespace marmot::solvers {

/// Ceres trust-region least squares inside an augmented-Lagrangian loop (solvers/src/ceres_*.cpp).
std::unique_ptr<Solver> makeCeresSolver();
/// NLopt; algorithm "slsqp" (default), "auglag-lbfgs", "auglag-slsqp", "mma", "ccsaq", "cobyla".
std::unique_ptr<Solver> makeNloptSolver(const std::string& algorithm);
/// Ipopt with MUMPS, sparse Jacobians and the Lagrangian Hessian from finite differences of the
/// terms' gradients ("ipopt"); hessian "limited-memory" is L-BFGS ("ipopt-lbfgs").
std::unique_ptr<Solver> makeIpoptSolver();
std::unique_ptr<Solver> makeIpoptSolver(const std::string& hessian);

}  // namespace marmot::solvers
