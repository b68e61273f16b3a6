// Ipopt backend (3.11, MUMPS): interior point on the flat view of the transcription, sparse
// constraint Jacobian. Hessian of the Lagrangian (Options::algorithm): "exact" (the default) from
// forward differences of each term instance's analytic/Jet gradient (FlatNlp::hessianValues:
// block-sparse, 1 + instance tangent size Jacobian evaluations per instance, the step the square
// root of the term's Jacobian noise: 1.5e-8, or 1e-4 for CVODES at rtol 1e-8), or
// "limited-memory" (L-BFGS). With a limited-memory Hessian Ipopt needed 500+ iterations on
// problems with strongly curved constraints (the MARM torque limits); the exact one converges in
// tens.
//
// Converged means the requested tolerances hold at the answer, in Ipopt's unscaled measures:
//   |∇f + Jᵀλ - z|_inf <= optimality_tolerance   (dual_inf_tol; Ipopt's default is 1)
//   max complementarity <= optimality_tolerance  (compl_inf_tol; default 1e-4)
//   constraint violation <= constraint_tolerance (constr_viol_tol)
// on top of Ipopt's scaled test (tol = optimality_tolerance). The scaled test alone is not enough:
// Ipopt divides the dual infeasibility by the mean multiplier size / 100, and on problems with
// large or non-unique multipliers (goddard: h(0) = 1 both fixed and on its bound) that stops it at
// a dual infeasibility of 1.8e-4, h(T) 3.3e-3 short of the optimum. Ipopt's "acceptable level" stop
// (looser acceptable_* tolerances) is switched off (acceptable_iter = 0); if Ipopt still ends there
// (it falls back to its last acceptable point after a failure), the result is Converged only when
// the final point meets the three tolerances above, NotConverged otherwise.
#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "flat_nlp.hpp"
#include "ipopt_problem.hpp"
#include "marmot/solvers/backends.hpp"

namespace marmot::solvers {
namespace {

struct StatusMapping {
  Status status;
  const char* text;
};

StatusMapping mapStatus(Ipopt::ApplicationReturnStatus s) {
  using namespace Ipopt;
  switch (s) {
    case Solve_Succeeded: return {Status::Converged, "optimal solution found (tol)"};
    case Solved_To_Acceptable_Level:
      return {Status::NotConverged, "stopped at the acceptable level (acceptable_tol), not at the requested tolerances"};
    case Infeasible_Problem_Detected:
      return {Status::Infeasible, "converged to a point of local infeasibility: the problem may be infeasible"};
    case Search_Direction_Becomes_Too_Small:
      return {Status::NumericalFailure, "search direction becomes too small"};
    case Diverging_Iterates: return {Status::NumericalFailure, "iterates diverging"};
    case User_Requested_Stop: return {Status::NotConverged, "stopped by the intermediate callback"};
    case Feasible_Point_Found: return {Status::NotConverged, "feasible point found (square problem)"};
    case Maximum_Iterations_Exceeded: return {Status::IterationLimit, "maximum number of iterations exceeded"};
    case Restoration_Failed:
      return {Status::NotConverged, "restoration phase failed (often: the constraints cannot be met from here)"};
    case Error_In_Step_Computation: return {Status::NumericalFailure, "error in step computation"};
    case Maximum_CpuTime_Exceeded: return {Status::TimeLimit, "maximum CPU time exceeded"};
    case Not_Enough_Degrees_Of_Freedom:
      return {Status::InvalidProblem, "not enough degrees of freedom (more equalities than unknowns)"};
    case Invalid_Problem_Definition: return {Status::InvalidProblem, "invalid problem definition"};
    case Invalid_Option: return {Status::InvalidProblem, "invalid option"};
    case Invalid_Number_Detected: return {Status::NumericalFailure, "invalid number (NaN/Inf) in a function or derivative"};
    case Unrecoverable_Exception: return {Status::NumericalFailure, "unrecoverable exception inside Ipopt"};
    case NonIpopt_Exception_Thrown: return {Status::NumericalFailure, "an exception was thrown by a callback"};
    case Insufficient_Memory: return {Status::NumericalFailure, "insufficient memory"};
    case Internal_Error: return {Status::NumericalFailure, "internal error"};
  }
  return {Status::NumericalFailure, "unknown Ipopt return status"};
}

void setOption(Ipopt::IpoptApplication& app, const std::string& name, double value) {
  if (!app.Options()->SetNumericValue(name, value))
    throw std::logic_error("Ipopt rejected option " + name + " = " + std::to_string(value));
}
void setOption(Ipopt::IpoptApplication& app, const std::string& name, int value) {
  if (!app.Options()->SetIntegerValue(name, value))
    throw std::logic_error("Ipopt rejected option " + name + " = " + std::to_string(value));
}
void setOption(Ipopt::IpoptApplication& app, const std::string& name, const std::string& value) {
  if (!app.Options()->SetStringValue(name, value)) throw std::logic_error("Ipopt rejected option " + name + " = " + value);
}

class IpoptSolver final : public Solver {
 public:
  explicit IpoptSolver(std::string hessian) : hessian_(std::move(hessian)) {}
  std::string name() const override { return hessian_ == "exact" ? "ipopt" : "ipopt-lbfgs"; }

 protected:
  Result doSolve(const ocp::Transcription& nlp, ocp::Transcription::Point& x, const Options& options) override {
    detail::FlatNlp flat(nlp, x);
    flat.setThreads(options.threads);
    if (flat.numVariables() == 0) throw std::invalid_argument("Ipopt: the problem has no decision variables");

    Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
    setOption(*app, "print_level", options.verbosity >= 2 ? 5 : 0);
    setOption(*app, "sb", std::string("yes"));  // no banner
    std::string hessian = options.algorithm.empty() ? hessian_ : options.algorithm;
    if (hessian != "exact" && hessian != "limited-memory")
      throw std::invalid_argument("Ipopt: unknown algorithm '" + hessian + "' (known: exact, limited-memory)");
    // A Hessian without the dynamics' curvature is worse than L-BFGS: should the dynamics have
    // none to give, use L-BFGS for the problem. (An adaptive integrator's shooting defects do
    // give it: their Jacobians are differenced with a step matched to the integrator's tolerance.)
    bool flat_dynamics = false;
    for (const ocp::Term& t : nlp.problem().terms())
      if (t.is_dynamics && !t.function->hasUsefulCurvature()) flat_dynamics = true;
    const bool fell_back = hessian == "exact" && flat_dynamics;
    if (fell_back) hessian = "limited-memory";
    setOption(*app, "hessian_approximation", hessian);
    setOption(*app, "tol", options.optimality_tolerance);
    setOption(*app, "constr_viol_tol", options.constraint_tolerance);
    setOption(*app, "dual_inf_tol", options.optimality_tolerance);
    setOption(*app, "compl_inf_tol", options.optimality_tolerance);
    // No stop at the looser "acceptable" tolerances; should Ipopt still end there, the final
    // measures decide (see the top of this file).
    setOption(*app, "acceptable_iter", 0);
    setOption(*app, "acceptable_constr_viol_tol", options.constraint_tolerance);
    // Ipopt relaxes every bound by 1e-8 relative by default, which lands the answer outside the
    // bounds (and row bounds) by up to that much: keep them exact.
    setOption(*app, "bound_relax_factor", 0.0);
    setOption(*app, "max_iter", options.max_iterations);
    setOption(*app, "max_cpu_time", options.max_time_s);  // 3.11 has no max_wall_time: see intermediate_callback
    if (app->Initialize("") != Ipopt::Solve_Succeeded)  // "": do not read an ipopt.opt lying around
      throw std::logic_error("Ipopt: initialisation failed");

    Ipopt::SmartPtr<detail::IpoptProblem> problem = new detail::IpoptProblem(flat, options, hessian == "exact");
    const Ipopt::ApplicationReturnStatus code = app->OptimizeTNLP(problem);

    Result result;
    StatusMapping mapped = mapStatus(code);
    if (code == Ipopt::User_Requested_Stop && problem->stoppedForTime())
      mapped = {Status::TimeLimit, "stopped at max_time_s (wall clock)"};
    const detail::IpoptProblem::FinalMeasures& measures = problem->finalMeasures();
    const bool tolerances_met = measures.dual_infeasibility <= options.optimality_tolerance &&
                                measures.complementarity <= options.optimality_tolerance &&
                                measures.constraint_violation <= options.constraint_tolerance;  // false for NaN
    if (code == Ipopt::Solved_To_Acceptable_Level && tolerances_met)
      mapped = {Status::Converged, "stopped at the acceptable level, but the final point meets the requested tolerances"};
    result.status = mapped.status;
    result.message = std::string("Ipopt: ") + mapped.text;
    if (fell_back) result.message += " (limited-memory Hessian: the dynamics have no usable second derivatives)";
    char measured[200];
    std::snprintf(measured, sizeof measured,
                  "; final dual infeasibility %.3g, complementarity %.3g (tolerance %.3g), constraint violation %.3g "
                  "(tolerance %.3g), unscaled max norms",
                  measures.dual_infeasibility, measures.complementarity, options.optimality_tolerance,
                  measures.constraint_violation, options.constraint_tolerance);
    result.message += measured;
    if (!problem->evaluationError().empty())
      result.message += "; an evaluation failed at a trial point (step shortened): " + problem->evaluationError();
    if (problem->restorationSeen()) result.message += "; the restoration phase was entered";

    const std::vector<double>& z = problem->solution();
    if (!z.empty()) x = flat.point(z.data());
    // Statistics() is null after some failures (FACTS.md): the callback count is always there.
    Ipopt::SmartPtr<Ipopt::SolveStatistics> stats = app->Statistics();
    result.iterations = Ipopt::IsValid(stats) ? stats->IterationCount() : problem->iterations();
    result.log = std::move(problem->log());
    const auto& counts = flat.counts();
    result.message += "; " + std::to_string(counts.objective) + " objective, " + std::to_string(counts.gradient) +
                      " gradient, " + std::to_string(counts.constraints) + " constraint and " +
                      std::to_string(counts.jacobian) + " Jacobian evaluations";
    return result;
  }

 private:
  std::string hessian_;
};

}  // namespace

std::unique_ptr<Solver> makeIpoptSolver() { return std::make_unique<IpoptSolver>("exact"); }
std::unique_ptr<Solver> makeIpoptSolver(const std::string& hessian) {
  if (hessian != "exact" && hessian != "limited-memory")
    throw std::invalid_argument("Ipopt: unknown Hessian '" + hessian + "' (known: exact, limited-memory)");
  return std::make_unique<IpoptSolver>(hessian);
}

}  // namespace marmot::solvers
