#pragma once
// Ipopt's TNLP over the flat view of a transcription (flat_nlp.hpp): sparse constraint Jacobian
// with its fixed triplet structure, no Hessian (the solver runs with a limited-memory
// approximation), an iteration log from intermediate_callback that also enforces the wall-clock
// limit. Private to solvers/src: Ipopt headers never reach a public header.
#include <IpTNLP.hpp>

#include <chrono>
#include <limits>
#include <string>
#include <vector>

#include "flat_nlp.hpp"
#include "marmot/solvers/solver.hpp"

namespace marmot::solvers::detail {

class IpoptProblem final : public Ipopt::TNLP {
 public:
  /// exact_hessian: eval_h gives FlatNlp::hessianValues (finite differences of the instance
  /// gradients); otherwise Ipopt runs with hessian_approximation = limited-memory.
  IpoptProblem(FlatNlp& flat, const Options& options, bool exact_hessian);

  bool get_nlp_info(Ipopt::Index& n, Ipopt::Index& m, Ipopt::Index& nnz_jac_g, Ipopt::Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override;
  bool get_bounds_info(Ipopt::Index n, Ipopt::Number* x_l, Ipopt::Number* x_u, Ipopt::Index m, Ipopt::Number* g_l,
                       Ipopt::Number* g_u) override;
  bool get_starting_point(Ipopt::Index n, bool init_x, Ipopt::Number* x, bool init_z, Ipopt::Number* z_L,
                          Ipopt::Number* z_U, Ipopt::Index m, bool init_lambda, Ipopt::Number* lambda) override;
  bool eval_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number& obj_value) override;
  bool eval_grad_f(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number* grad_f) override;
  bool eval_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Index m, Ipopt::Number* g) override;
  bool eval_jac_g(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Index m, Ipopt::Index nele_jac,
                  Ipopt::Index* iRow, Ipopt::Index* jCol, Ipopt::Number* values) override;
  bool eval_h(Ipopt::Index n, const Ipopt::Number* x, bool new_x, Ipopt::Number obj_factor, Ipopt::Index m,
              const Ipopt::Number* lambda, bool new_lambda, Ipopt::Index nele_hess, Ipopt::Index* iRow,
              Ipopt::Index* jCol, Ipopt::Number* values) override;
  bool intermediate_callback(Ipopt::AlgorithmMode mode, Ipopt::Index iter, Ipopt::Number obj_value,
                             Ipopt::Number inf_pr, Ipopt::Number inf_du, Ipopt::Number mu, Ipopt::Number d_norm,
                             Ipopt::Number regularization_size, Ipopt::Number alpha_du, Ipopt::Number alpha_pr,
                             Ipopt::Index ls_trials, const Ipopt::IpoptData* ip_data,
                             Ipopt::IpoptCalculatedQuantities* ip_cq) override;
  void finalize_solution(Ipopt::SolverReturn status, Ipopt::Index n, const Ipopt::Number* x, const Ipopt::Number* z_L,
                         const Ipopt::Number* z_U, Ipopt::Index m, const Ipopt::Number* g,
                         const Ipopt::Number* lambda, Ipopt::Number obj_value, const Ipopt::IpoptData* ip_data,
                         Ipopt::IpoptCalculatedQuantities* ip_cq) override;
  /// The final z (empty if Ipopt never called finalize_solution).
  const std::vector<double>& solution() const { return z_final_; }
  std::vector<IterationRecord>& log() { return log_; }
  /// Iterations Ipopt reported through the callback (the last `iter`).
  int iterations() const { return iterations_; }
  bool stoppedForTime() const { return stopped_for_time_; }
  bool restorationSeen() const { return restoration_seen_; }
  /// Ipopt's unscaled optimality measures at the final point (max norms; NaN if not reported):
  /// stationarity of the Lagrangian, complementarity, constraint violation.
  struct FinalMeasures {
    double dual_infeasibility = std::numeric_limits<double>::quiet_NaN();
    double complementarity = std::numeric_limits<double>::quiet_NaN();
    double constraint_violation = std::numeric_limits<double>::quiet_NaN();
  };
  const FinalMeasures& finalMeasures() const { return final_; }
  /// The first evaluation error (a non-finite term...), empty if none.
  const std::string& evaluationError() const { return evaluation_error_; }

 private:
  template <class F>
  bool guarded(F&& f);

  FlatNlp& flat_;
  const Options& options_;
  bool exact_hessian_ = false;
  std::chrono::steady_clock::time_point start_;
  std::vector<double> z_final_;
  std::vector<IterationRecord> log_;
  int iterations_ = 0;
  bool stopped_for_time_ = false;
  bool restoration_seen_ = false;
  std::string evaluation_error_;
  FinalMeasures final_;
};

}  // namespace marmot::solvers::detail
