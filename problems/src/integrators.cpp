// The integrator names of ProblemSettings and the objects they stand for.
#include <stdexcept>

#include "marmot/dynamics/arkode_integrator.hpp"
#include "marmot/dynamics/cvodes_integrator.hpp"
#include "marmot/dynamics/explicit_integrators.hpp"
#include "marmot/problems/problem_spec.hpp"

namespace marmot::problems {

const std::vector<std::string>& integratorNames() {
  static const std::vector<std::string> names = {"rk4", "euler", "semi-implicit-euler", "cvodes", "cvodes-adams",
                                                 "arkode"};
  return names;
}

std::shared_ptr<const Integrator> makeIntegrator(const std::string& name, const StateSpace& space) {
  const bool sundials = name == "cvodes" || name == "cvodes-adams" || name == "arkode";
  if (sundials && !space.isEuclidean())
    throw std::invalid_argument("integrator '" + name + "' needs a Euclidean state space");
  if (name == "rk4") return std::make_shared<RungeKutta4>();
  if (name == "euler") return std::make_shared<ExplicitEuler>();
  if (name == "semi-implicit-euler") {
    if (!space.isSecondOrder())
      throw std::invalid_argument("integrator 'semi-implicit-euler' needs a second-order state x = (q, v); this "
                                  "problem's state is first order (use rk4, euler, cvodes or arkode)");
    return std::make_shared<SemiImplicitEuler>();
  }
  if (name == "cvodes") return std::make_shared<CvodesIntegrator>();
  if (name == "cvodes-adams") {
    CvodesOptions o;
    o.method = CvodesOptions::Method::Adams;
    return std::make_shared<CvodesIntegrator>(o);
  }
  if (name == "arkode") return std::make_shared<ArkodeIntegrator>();
  std::string known;
  for (const std::string& n : integratorNames()) known += (known.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown integrator '" + name + "' (known: " + known + ")");
}

}  // namespace marmot::problems
