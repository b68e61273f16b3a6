#include <stdexcept>

#include "marmot/solvers/backends.hpp"

namespace marmot::solvers {

std::vector<std::string> solverNames() {
  std::vector<std::string> names;
#ifdef MARMOT_HAVE_CERES_BACKEND
  names.push_back("ceres");
#endif
#ifdef MARMOT_HAVE_NLOPT_BACKEND
  for (const char* a : {"nlopt", "nlopt-slsqp", "nlopt-auglag-lbfgs", "nlopt-auglag-slsqp", "nlopt-mma", "nlopt-ccsaq",
                        "nlopt-cobyla"})
    names.push_back(a);
#endif
#ifdef MARMOT_HAVE_IPOPT_BACKEND
  names.push_back("ipopt");
  names.push_back("ipopt-lbfgs");
#endif
  return names;
}

std::unique_ptr<Solver> makeSolver(const std::string& name) {
#ifdef MARMOT_HAVE_CERES_BACKEND
  if (name == "ceres") return makeCeresSolver();
#endif
#ifdef MARMOT_HAVE_NLOPT_BACKEND
  if (name == "nlopt") return makeNloptSolver("slsqp");
  if (name.rfind("nlopt-", 0) == 0) return makeNloptSolver(name.substr(6));
#endif
#ifdef MARMOT_HAVE_IPOPT_BACKEND
  if (name == "ipopt") return makeIpoptSolver();
  if (name == "ipopt-lbfgs") return makeIpoptSolver("limited-memory");
#endif
  std::string known;
  for (const std::string& n : solverNames()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown solver '" + name + "' (known: " + known + ")");
}

}  // namespace marmot::solvers
