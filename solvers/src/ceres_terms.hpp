#pragma once
// One ceres::CostFunction per term instance of a Transcription: least-squares residuals, general
// costs written as squares, and constraint rows as PHR augmented-Lagrangian residuals (the
// formulas are in marmot/solvers/ceres_solver.hpp). Private to the Ceres backend.

#include <ceres/cost_function.h>

#include <atomic>
#include <mutex>
#include <string>
#include <vector>

#include "ceres_manifold.hpp"
#include "marmot/ocp/transcription.hpp"

namespace marmot::solvers::detail {

/// Multipliers λ and penalties μ of every constraint row (Transcription rows of kind Constraint).
/// The outer loop writes them between inner solves; cost functions only read them.
struct MultiplierState {
  VecX<double> lambda, mu;
};

/// The first evaluation error seen during a solve (cost functions run on several threads).
class EvaluationErrors {
 public:
  void record(const std::string& what);
  std::string take();

 private:
  std::mutex mutex_;
  std::string first_;
};

/// How often the instances were evaluated (the cost of a solve with expensive terms such as
/// CVODES shooting is in these counts, not in the iterations).
struct EvaluationCounts {
  std::atomic<long> values{0};     ///< evaluations without Jacobians
  std::atomic<long> jacobians{0};  ///< evaluations with Jacobians
};

class InstanceCostFunction final : public ceres::CostFunction {
 public:
  /// `params`: the distinct blocks of the instance, in Ceres parameter order; `manifolds[b]` is the
  /// manifold of block b, or null for a Euclidean block. Everything referenced must outlive this.
  InstanceCostFunction(const ocp::Transcription& nlp, const ocp::Transcription::Instance& inst,
                       std::vector<int> params, const std::vector<const StateSpaceManifold*>& manifolds,
                       const MultiplierState* multipliers, double cost_epsilon, EvaluationErrors* errors,
                       EvaluationCounts* counts);

  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override;

 private:
  bool evaluate(double const* const* parameters, double* residuals, double** jacobians) const;

  const ocp::Transcription& nlp_;
  const ocp::Transcription::Instance& inst_;
  const ocp::Term& term_;
  std::vector<int> params_;            ///< block of each Ceres parameter
  std::vector<int> param_of_argument_;  ///< per term argument: Ceres parameter index, -1 for constants
  std::vector<const StateSpaceManifold*> manifolds_;  ///< per Ceres parameter
  const MultiplierState* multipliers_;
  double cost_epsilon_;
  EvaluationErrors* errors_;
  EvaluationCounts* counts_;
  /// The term value at the last point evaluated. An adaptive integrator (CVODES with sensitivity
  /// error control) gives values that differ within its tolerance with and without Jacobians; Ceres
  /// asks for Jacobians at the point it has just accepted from a value-only evaluation, and that
  /// value is reused there, so that the residual does not jump between two functions of x
  /// (integrator noise in the trust-region ratio) and a repeated point is not integrated again.
  mutable std::mutex cache_mutex_;
  mutable std::vector<double> cached_point_;
  mutable VecX<double> cached_value_;
  /// The term Jacobians at cached_point_ when computed there (empty otherwise): with bounds, Ceres'
  /// projected line search asks for the gradient at the candidate, and again after accepting it.
  mutable std::vector<MatX<double>> cached_jacobians_;
};

/// The distinct decision blocks an instance reads (an argument may repeat a block).
std::vector<int> distinctBlocks(const ocp::Transcription::Instance& inst);

}  // namespace marmot::solvers::detail
