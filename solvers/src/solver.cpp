#include "marmot/solvers/solver.hpp"

#include "kkt_multipliers.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <stdexcept>

namespace marmot::solvers {

const char* toString(Status s) {
  switch (s) {
    case Status::Converged: return "converged";
    case Status::Infeasible: return "infeasible";
    case Status::IterationLimit: return "iteration_limit";
    case Status::TimeLimit: return "time_limit";
    case Status::NumericalFailure: return "numerical_failure";
    case Status::InvalidProblem: return "invalid_problem";
    case Status::NotConverged: return "not_converged";
  }
  return "unknown";
}

bool isUsable(Status s) { return s == Status::Converged; }

double FirstOrderMeasure::relative() const {
  return std::max(stationarity, complementarity) / std::max(1.0, cost_gradient);
}

namespace {

/// The same first-order measure for every backend's answer; NaN when the point cannot be evaluated
/// (a numerical failure may leave non-finite values).
FirstOrderMeasure measureFirstOrder(const ocp::Transcription& nlp, const ocp::Transcription::Point& x,
                                    const Options& options) {
  FirstOrderMeasure out;
  try {
    const detail::Stationarity st = detail::projectedStationarity(nlp, x, detail::constraintBounds(nlp),
                                                                  detail::firstOrderCandidateTolerance(options.constraint_tolerance));
    out.stationarity = st.value;
    out.complementarity = st.complementarity;
    out.cost_gradient = st.gradient;
  } catch (const std::exception&) {
  }
  return out;
}

}  // namespace

void printIteration(std::ostream& os, const IterationRecord& r) {
  char line[160];
  if (r.iteration == 0) os << " iter        cost          viol        step      penalty    time[s]\n";
  std::snprintf(line, sizeof line, "%5d  %14.7e  %10.3e  %10.3e  %9.2e  %9.3f\n", r.iteration, r.cost, r.violation, r.step,
                r.penalty, r.time_s);
  os << line;
}

Result Solver::solve(const ocp::Problem& problem, const Options& options, const ocp::Solution* warm_start) {
  const auto start = std::chrono::steady_clock::now();
  Result result;
  result.solver = name();
  try {
    auto refuse = [](const char* what, double value, const char* rule) {
      throw std::invalid_argument(std::string("solver options: ") + what + " = " + std::to_string(value) + " " + rule);
    };
    if (!(options.constraint_tolerance > 0.0)) refuse("constraint_tolerance", options.constraint_tolerance, "is not positive");
    if (!(options.max_time_s > 0.0)) refuse("max_time_s", options.max_time_s, "is not positive");
    if (options.max_iterations < 0) refuse("max_iterations", options.max_iterations, "is negative");
    if (options.threads < 1)
      throw std::invalid_argument("solver options: threads must be >= 1, got " + std::to_string(options.threads));
    const ocp::Transcription nlp(problem);
    ocp::Transcription::Point x = warm_start ? nlp.pointFrom(*warm_start) : nlp.initialPoint();
    {
      // Reject a problem that cannot even be evaluated at its starting point.
      VecX<double> r;
      for (const auto& inst : nlp.instances()) nlp.evaluate(inst, x, r, nullptr);
    }
    Result r = doSolve(nlp, x, options);
    r.solver = name();
    r.solution = nlp.solution(x);
    r.cost = r.solution.cost;
    r.max_violation = r.solution.max_violation;
    r.first_order = measureFirstOrder(nlp, x, options);
    // Nor is a stop that is not a first-order point an answer, whatever the backend's own test
    // said (each backend measures optimality in its own scaling; this one is the same for all).
    const double kkt_error = std::max(r.first_order.stationarity, r.first_order.complementarity);
    const double kkt_limit = detail::firstOrderLimit(r.first_order.cost_gradient, options.optimality_tolerance);
    if (r.status == Status::Converged && !(kkt_error <= kkt_limit)) {
      r.status = Status::NotConverged;
      char why[200];
      std::snprintf(why, sizeof why, " (but the first-order KKT error %.3g of the point exceeds %.3g: not a local optimum)",
                    kkt_error, kkt_limit);
      r.message += why;
    }
    // A backend may think it converged while the point is infeasible by our measure: say so.
    if (r.status == Status::Converged && r.max_violation > options.constraint_tolerance) {
      r.status = Status::NotConverged;
      char why[160];
      std::snprintf(why, sizeof why, " (but the maximum constraint violation %.3g exceeds the tolerance %.3g)",
                    r.max_violation, options.constraint_tolerance);
      r.message += why;
    }
    result = std::move(r);
  } catch (const std::invalid_argument& e) {
    result.status = Status::InvalidProblem;
    result.message = e.what();
  } catch (const std::out_of_range& e) {
    result.status = Status::InvalidProblem;
    result.message = e.what();
  } catch (const std::logic_error& e) {
    result.status = Status::InvalidProblem;
    result.message = e.what();
  } catch (const std::exception& e) {
    result.status = Status::NumericalFailure;
    result.message = e.what();
  }
  result.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace marmot::solvers
