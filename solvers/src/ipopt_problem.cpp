#include "ipopt_problem.hpp"

#include <algorithm>
#include <iostream>

#include <IpIpoptCalculatedQuantities.hpp>

namespace marmot::solvers::detail {

IpoptProblem::IpoptProblem(FlatNlp& flat, const Options& options, bool exact_hessian)
    : flat_(flat), options_(options), exact_hessian_(exact_hessian), start_(std::chrono::steady_clock::now()) {}

// An exception must not cross Ipopt's C++ frames: an evaluation that throws (a term not finite at a
// trial point) returns false, which makes Ipopt shorten the step; the first message is kept.
template <class F>
bool IpoptProblem::guarded(F&& f) {
  try {
    f();
    return true;
  } catch (const std::exception& e) {
    if (evaluation_error_.empty()) evaluation_error_ = e.what();
    return false;
  }
}

bool IpoptProblem::get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g, Ipopt::Index& nnz_h_lag,
                                IndexStyleEnum& index_style) {
  n = flat_.numVariables();
  m = flat_.numConstraints();
  nnz_jac_g = flat_.numJacobianEntries();
  nnz_h_lag = exact_hessian_ ? flat_.numHessianEntries() : 0;
  index_style = C_STYLE;
  return true;
}

bool IpoptProblem::get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m,
                                   Ipopt::Number* g_l, Ipopt::Number* g_u) {
  // Infinite bounds stay infinite: Ipopt reads anything beyond ±1e19 as none.
  std::copy_n(flat_.variableLower().data(), n, x_l);
  std::copy_n(flat_.variableUpper().data(), n, x_u);
  std::copy_n(flat_.rowLower().data(), m, g_l);
  std::copy_n(flat_.rowUpper().data(), m, g_u);
  return true;
}

bool IpoptProblem::get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z, Ipopt::Number*,
                                      Ipopt::Number*, Ipopt::Index, bool init_lambda, Ipopt::Number*) {
  if (init_z || init_lambda) return false;  // no multipliers to offer
  if (init_x) std::fill_n(x, n, 0.0);        // z = 0 is the starting point x̄
  return true;
}

bool IpoptProblem::eval_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number& obj_value) {
  return guarded([&] { obj_value = flat_.objective(x, nullptr); });
}

bool IpoptProblem::eval_grad_f(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number* grad_f) {
  return guarded([&] { flat_.objective(x, grad_f); });
}

bool IpoptProblem::eval_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Number* g) {
  return guarded([&] { flat_.constraints(x, g); });
}

bool IpoptProblem::eval_jac_g(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Index, Ipopt::Index nele_jac,
                              Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) {
  if (values == nullptr) {
    std::copy_n(flat_.jacobianRows().data(), nele_jac, iRow);
    std::copy_n(flat_.jacobianCols().data(), nele_jac, jCol);
    return true;
  }
  return guarded([&] { flat_.jacobianValues(x, values); });
}

bool IpoptProblem::eval_h(Ipopt::Index, const Ipopt::Number* x, bool, Ipopt::Number obj_factor, Ipopt::Index,
                          const Ipopt::Number* lambda, bool, Ipopt::Index nele_hess, Ipopt::Index* iRow,
                          Ipopt::Index* jCol, Ipopt::Number* values) {
  if (!exact_hessian_) return false;  // hessian_approximation = limited-memory
  if (values == nullptr) {
    std::copy_n(flat_.hessianRows().data(), nele_hess, iRow);
    std::copy_n(flat_.hessianCols().data(), nele_hess, jCol);
    return true;
  }
  return guarded([&] { flat_.hessianValues(x, obj_factor, lambda, values); });
}

bool IpoptProblem::intermediate_callback(Ipopt::AlgorithmMode mode, Ipopt::Index iter, Ipopt::Number obj_value,
                                         Ipopt::Number inf_pr, Ipopt::Number, Ipopt::Number mu, Ipopt::Number d_norm,
                                         Ipopt::Number, Ipopt::Number, Ipopt::Number, Ipopt::Index,
                                         const Ipopt::IpoptData*, Ipopt::IpoptCalculatedQuantities*) {
  IterationRecord rec;
  rec.iteration = iter;
  rec.cost = obj_value;
  rec.violation = inf_pr;  // Ipopt's max-norm primal infeasibility (of the restoration problem there)
  rec.step = d_norm;       // max-norm of the primal step
  rec.penalty = mu;        // barrier parameter
  rec.time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  iterations_ = iter;
  if (mode == Ipopt::RestorationPhaseMode) restoration_seen_ = true;
  log_.push_back(rec);
  if (options_.verbosity >= 1) printIteration(options_.log ? *options_.log : std::cout, rec);
  // max_cpu_time counts CPU seconds; Options::max_time_s is wall-clock time.
  if (rec.time_s > options_.max_time_s) {
    stopped_for_time_ = true;
    return false;
  }
  return true;
}

void IpoptProblem::finalize_solution(Ipopt::SolverReturn, Ipopt::Index n, const Ipopt::Number* x,
                                     const Ipopt::Number*, const Ipopt::Number*, Ipopt::Index, const Ipopt::Number*,
                                     const Ipopt::Number*, Ipopt::Number, const Ipopt::IpoptData*,
                                     Ipopt::IpoptCalculatedQuantities* ip_cq) {
  if (x != nullptr) z_final_.assign(x, x + n);
  if (ip_cq != nullptr) {
    // Complementarity against mu = 0: the true KKT residual, not the barrier problem's.
    try {
      final_.dual_infeasibility = ip_cq->unscaled_curr_dual_infeasibility(Ipopt::NORM_MAX);
      final_.complementarity = ip_cq->unscaled_curr_complementarity(0.0, Ipopt::NORM_MAX);
      final_.constraint_violation = ip_cq->unscaled_curr_nlp_constraint_violation(Ipopt::NORM_MAX);
    } catch (...) {  // Ipopt's own exceptions are not std::exception; the measures stay NaN
    }
  }
}

}  // namespace marmot::solvers::detail
