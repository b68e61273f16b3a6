#include "marmot/dynamics/cvodes_integrator.hpp"

#include <cvodes/cvodes.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunmatrix/sunmatrix_dense.h>

#include <cmath>
#include <sstream>

#include "sundials_support.hpp"

namespace marmot {
namespace {

using detail::StepProblem;
using detail::view;

// dy/dτ = dt f(y, u, p)
int cvodesRhs(sunrealtype, N_Vector y, N_Vector ydot, void* user_data) {
  auto* pb = static_cast<StepProblem*>(user_data);
  const int status = pb->evaluate(y, false);
  if (status == 0) view(ydot) = pb->dt * pb->f;
  return status;
}

// Newton matrix: ∂(dt f)/∂y = dt fx (Euclidean space, so fx is the ordinary Jacobian).
int cvodesJacobian(sunrealtype, N_Vector y, N_Vector, SUNMatrix Jmat, void* user_data, N_Vector, N_Vector,
                   N_Vector) {
  auto* pb = static_cast<StepProblem*>(user_data);
  const int status = pb->evaluate(y, true);
  if (status != 0) return status;
  const long n = SUNDenseMatrix_Rows(Jmat);
  Eigen::Map<MatX<double>>(SUNDenseMatrix_Data(Jmat), n, n) = pb->dt * pb->J.fx;
  return 0;
}

// ds_j/dτ = dt fx s_j + b_j, b = [0 | dt fu | dt fp | f].
int cvodesSensitivityRhs(int Ns, sunrealtype, N_Vector y, N_Vector, N_Vector* yS, N_Vector* ySdot, void* user_data,
                         N_Vector, N_Vector) {
  auto* pb = static_cast<StepProblem*>(user_data);
  const int status = pb->evaluate(y, true);
  if (status != 0) return status;
  const OdeJacobians& J = pb->J;
  const int n = static_cast<int>(J.fx.rows()), nu = pb->ode.nu(), np = pb->ode.np();
  for (int j = 0; j < Ns; ++j) {
    auto out = view(ySdot[j]);
    out.noalias() = pb->dt * (J.fx * view(yS[j]));
    if (j >= n && j < n + nu) out += pb->dt * J.fu.col(j - n);
    else if (j >= n + nu && j < n + nu + np) out += pb->dt * J.fp.col(j - n - nu);
    else if (j == n + nu + np) out += J.f;
  }
  return 0;
}

void check(int flag, const char* call) { detail::throwOnFailure(flag, "CvodesIntegrator", call, CVodeGetReturnFlagName); }

}  // namespace

CvodesIntegrator::CvodesIntegrator(CvodesOptions options) : options_(options) {
  detail::checkSundialsOptions("CvodesIntegrator", options_.rtol, options_.atol, options_.max_steps);
}

std::string CvodesIntegrator::name() const {
  return options_.method == CvodesOptions::Method::Bdf ? "CvodesIntegrator(BDF)" : "CvodesIntegrator(Adams)";
}

void CvodesIntegrator::doStep(const OdeSystem& ode, const VecX<double>& x, const VecX<double>& u,
                              const VecX<double>& p, double dt, VecX<double>& x_next, StepJacobians* jac) const {
  if (!ode.space().isEuclidean())
    throw std::invalid_argument(name() +
                                ": the ODE's state space is not Euclidean (x ⊕ dx != x + dx, e.g. a free-flyer); "
                                "use RungeKutta4 or another explicit integrator on manifolds");
  const int n = ode.nx(), nu = ode.nu(), np = ode.np();
  StepProblem pb{ode, u, p, dt, {}, {}, {}, {}, {}, {}};

  detail::SundialsContext ctx;
  detail::NVectorPtr y = detail::makeVector(n, ctx);
  view(y.get()) = x;
  const int Ns = jac != nullptr ? n + nu + np + 1 : 0;
  detail::NVectorArray yS(Ns, y.get());
  for (int j = 0; j < Ns; ++j) {
    view(yS[j]).setZero();
    if (j < n) view(yS[j])[j] = 1.0;
  }
  detail::MatrixPtr A(SUNDenseMatrix(n, n, ctx));
  detail::LinearSolverPtr LS(SUNLinSol_Dense(y.get(), A.get(), ctx));
  if (!A || !LS) throw std::runtime_error("CvodesIntegrator: creating the dense linear solver failed");
  detail::SolverMemory<CVodeFree> mem(
      CVodeCreate(options_.method == CvodesOptions::Method::Bdf ? CV_BDF : CV_ADAMS, ctx));
  void* cv = mem.get();
  check(CVodeSetErrHandlerFn(cv, detail::recordSolverMessage, &pb), "CVodeSetErrHandlerFn");
  check(CVodeInit(cv, cvodesRhs, 0.0, y.get()), "CVodeInit");
  check(CVodeSetUserData(cv, &pb), "CVodeSetUserData");
  check(CVodeSStolerances(cv, options_.rtol, options_.atol), "CVodeSStolerances");
  check(CVodeSetMaxNumSteps(cv, options_.max_steps), "CVodeSetMaxNumSteps");
  check(CVodeSetStopTime(cv, 1.0), "CVodeSetStopTime");
  check(CVodeSetLinearSolver(cv, LS.get(), A.get()), "CVodeSetLinearSolver");
  check(CVodeSetJacFn(cv, cvodesJacobian), "CVodeSetJacFn");
  if (Ns > 0) {
    check(CVodeSensInit(cv, Ns, CV_STAGGERED, cvodesSensitivityRhs, yS.data()), "CVodeSensInit");
    check(CVodeSensEEtolerances(cv), "CVodeSensEEtolerances");
    check(CVodeSetSensErrCon(cv, options_.sensitivity_error_control ? SUNTRUE : SUNFALSE), "CVodeSetSensErrCon");
  }

  sunrealtype tau = 0.0;
  const int flag = CVode(cv, 1.0, y.get(), &tau, CV_NORMAL);
  if (pb.fatal) std::rethrow_exception(pb.fatal);
  if (flag < 0) {
    sunrealtype reached = 0.0;
    CVodeGetCurrentTime(cv, &reached);
    std::ostringstream os;
    os << name() << ": CVode failed with " << detail::takeFlagName(CVodeGetReturnFlagName(flag))
       << " at t = " << reached * dt << " of dt = " << dt << " (tau = " << reached << ", max_steps "
       << options_.max_steps << ", rtol " << options_.rtol << ", atol " << options_.atol << ")";
    if (!pb.solver_message.empty()) os << ": " << pb.solver_message;
    if (!pb.recoverable_note.empty()) os << " [last right-hand side failure: " << pb.recoverable_note << "]";
    throw IntegrationError(os.str());
  }
  x_next = view(y.get());
  if (Ns == 0) return;
  check(CVodeGetSens(cv, &tau, yS.data()), "CVodeGetSens");
  for (int j = 0; j < n; ++j) jac->dx.col(j) = view(yS[j]);
  for (int j = 0; j < nu; ++j) jac->du.col(j) = view(yS[n + j]);
  for (int j = 0; j < np; ++j) jac->dp.col(j) = view(yS[n + nu + j]);
  jac->ddt = view(yS[n + nu + np]);
}

}  // namespace marmot
