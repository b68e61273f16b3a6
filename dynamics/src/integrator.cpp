#include "marmot/dynamics/integrator.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace marmot {
namespace {

void checkArgument(const std::string& who, const char* argument, const VecX<double>& x, int expected,
                   const char* what) {
  if (x.size() != expected) {
    std::ostringstream os;
    os << who << "::step: " << argument << " has size " << x.size() << ", expected " << expected << " (" << what
       << ")";
    throw std::invalid_argument(os.str());
  }
  for (Eigen::Index i = 0; i < x.size(); ++i)
    if (!std::isfinite(x[i])) {
      std::ostringstream os;
      os << who << "::step: " << argument << "[" << i << "] is not finite";
      throw std::invalid_argument(os.str());
    }
}

}  // namespace

void Integrator::step(const OdeSystem& ode, const VecX<double>& x, const VecX<double>& u, const VecX<double>& p,
                      double dt, VecX<double>& x_next, StepJacobians* jac) const {
  const std::string who = name();
  checkArgument(who, "x", x, ode.nx(), "ode nx");
  checkArgument(who, "u", u, ode.nu(), "ode nu");
  checkArgument(who, "p", p, ode.np(), "ode np");
  if (!std::isfinite(dt)) throw std::invalid_argument(who + "::step: dt is not finite");
  if (jac != nullptr) {
    jac->dx.setZero(ode.ndx(), ode.ndx());
    jac->du.setZero(ode.ndx(), ode.nu());
    jac->dp.setZero(ode.ndx(), ode.np());
    jac->ddt.setZero(ode.ndx());
  }
  doStep(ode, x, u, p, dt, x_next, jac);
}

}  // namespace marmot
