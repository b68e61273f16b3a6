#include "marmot/dynamics/arkode_integrator.hpp"

#include <arkode/arkode_erkstep.h>

#include <cmath>
#include <sstream>

#include "sundials_support.hpp"

namespace marmot {
namespace {

using detail::StepProblem;
using detail::view;

struct ArkodeProblem {
  StepProblem step;
  int n = 0;        ///< state size
  int ns = 0;       ///< number of sensitivity columns (0 without Jacobians)
  double rtol = 0, atol = 0;
};

// z = (y, S): dy/dτ = dt f, dS/dτ = dt fx S + [0 | dt fu | dt fp | f].
int arkodeRhs(sunrealtype, N_Vector z, N_Vector zdot, void* user_data) {
  auto* pb = static_cast<ArkodeProblem*>(user_data);
  StepProblem& sp = pb->step;
  const int n = pb->n;
  auto zv = view(z);
  auto out = view(zdot);
  // evaluate() reads the first n entries of z through a state-sized view.
  const int status = [&] {
    sp.x = zv.head(n);
    if (!sp.x.allFinite()) {
      sp.recoverable_note = "the solver reached a non-finite state";
      return 1;
    }
    try {
      if (pb->ns > 0) sp.ode.jacobians(sp.x, sp.u, sp.p, sp.J);
      else sp.ode.rhs(sp.x, sp.u, sp.p, sp.f);
      return 0;
    } catch (const std::domain_error& e) {
      sp.recoverable_note = e.what();
      return 1;
    } catch (...) {
      sp.fatal = std::current_exception();
      return -1;
    }
  }();
  if (status != 0) return status;
  if (pb->ns == 0) {
    out = sp.dt * sp.f;
    return 0;
  }
  const OdeJacobians& J = sp.J;
  const int nu = sp.ode.nu(), np = sp.ode.np();
  out.head(n) = sp.dt * J.f;
  Eigen::Map<const MatX<double>> S(zv.data() + n, n, pb->ns);
  Eigen::Map<MatX<double>> Sdot(out.data() + n, n, pb->ns);
  Sdot.noalias() = sp.dt * (J.fx * S);
  Sdot.middleCols(n, nu) += sp.dt * J.fu;
  Sdot.middleCols(n + nu, np) += sp.dt * J.fp;
  Sdot.col(n + nu + np) += J.f;
  return 0;
}

// Error weights: the usual 1 / (rtol |y_i| + atol) on y, scaled by sqrt(N / n) so that the WRMS
// norm over all N entries of z equals the one over y alone; zero on the sensitivities.
int arkodeWeights(N_Vector z, N_Vector w, void* user_data) {
  auto* pb = static_cast<ArkodeProblem*>(user_data);
  auto zv = view(z);
  auto wv = view(w);
  const double scale = std::sqrt(double(zv.size()) / double(pb->n));
  wv.setZero();
  for (int i = 0; i < pb->n; ++i) wv[i] = scale / (pb->rtol * std::abs(zv[i]) + pb->atol);
  return 0;
}

void check(int flag, const char* call) { detail::throwOnFailure(flag, "ArkodeIntegrator", call, ERKStepGetReturnFlagName); }

}  // namespace

ArkodeIntegrator::ArkodeIntegrator(ArkodeOptions options) : options_(options) {
  detail::checkSundialsOptions("ArkodeIntegrator", options_.rtol, options_.atol, options_.max_steps);
}

void ArkodeIntegrator::doStep(const OdeSystem& ode, const VecX<double>& x, const VecX<double>& u,
                              const VecX<double>& p, double dt, VecX<double>& x_next, StepJacobians* jac) const {
  if (!ode.space().isEuclidean())
    throw std::invalid_argument(name() +
                                ": the ODE's state space is not Euclidean (x ⊕ dx != x + dx, e.g. a free-flyer); "
                                "use RungeKutta4 or another explicit integrator on manifolds");
  const int n = ode.nx(), nu = ode.nu(), np = ode.np();
  ArkodeProblem pb{StepProblem{ode, u, p, dt, {}, {}, {}, {}, {}, {}}, n, jac != nullptr ? n + nu + np + 1 : 0,
                   options_.rtol, options_.atol};

  detail::SundialsContext ctx;
  detail::NVectorPtr z = detail::makeVector(long(n) * (1 + pb.ns), ctx);
  auto zv = view(z.get());
  zv.setZero();
  zv.head(n) = x;
  for (int j = 0; j < n && pb.ns > 0; ++j) zv[n + long(j) * n + j] = 1.0;  // S(0) = [I | 0]

  detail::SolverMemory<ERKStepFree> mem(ERKStepCreate(arkodeRhs, 0.0, z.get(), ctx));
  void* ark = mem.get();
  check(ERKStepSetErrHandlerFn(ark, detail::recordSolverMessage, &pb.step), "ERKStepSetErrHandlerFn");
  check(ERKStepSetUserData(ark, &pb), "ERKStepSetUserData");
  check(ERKStepSetTableNum(ark, ARKODE_DORMAND_PRINCE_7_4_5), "ERKStepSetTableNum");
  if (pb.ns > 0) check(ERKStepWFtolerances(ark, arkodeWeights), "ERKStepWFtolerances");
  else check(ERKStepSStolerances(ark, options_.rtol, options_.atol), "ERKStepSStolerances");
  check(ERKStepSetMaxNumSteps(ark, options_.max_steps), "ERKStepSetMaxNumSteps");
  check(ERKStepSetStopTime(ark, 1.0), "ERKStepSetStopTime");

  sunrealtype tau = 0.0;
  const int flag = ERKStepEvolve(ark, 1.0, z.get(), &tau, ARK_NORMAL);
  if (pb.step.fatal) std::rethrow_exception(pb.step.fatal);
  if (flag < 0) {
    sunrealtype reached = 0.0;
    ERKStepGetCurrentTime(ark, &reached);
    std::ostringstream os;
    os << name() << ": ERKStepEvolve failed with " << detail::takeFlagName(ERKStepGetReturnFlagName(flag))
       << " at t = " << reached * dt << " of dt = " << dt << " (tau = " << reached << ", max_steps "
       << options_.max_steps << ", rtol " << options_.rtol << ", atol " << options_.atol << ")";
    if (!pb.step.solver_message.empty()) os << ": " << pb.step.solver_message;
    if (!pb.step.recoverable_note.empty()) os << " [last right-hand side failure: " << pb.step.recoverable_note << "]";
    throw IntegrationError(os.str());
  }
  x_next = zv.head(n);
  if (pb.ns == 0) return;
  Eigen::Map<const MatX<double>> S(zv.data() + n, n, pb.ns);
  jac->dx = S.leftCols(n);
  jac->du = S.middleCols(n, nu);
  jac->dp = S.middleCols(n + nu, np);
  jac->ddt = S.col(n + nu + np);
}

}  // namespace marmot
