#pragma once
// Multiple-shooting transcription: a Problem as a nonlinear program over blocks (one per decision
// variable and node), with term instances (one per term and node). Solvers work on this view.
//
// Points are stored in ambient coordinates (a Point holds one vector per block); steps and
// Jacobians live in the tangent: the flat tangent vector z stacks every block's tangent
// (Block::tangent_offset), so a manifold state is never updated on its raw quaternion.

#include <vector>

#include "marmot/ocp/problem.hpp"
#include "marmot/ocp/solution.hpp"

namespace marmot::ocp {

class Transcription {
 public:
  struct Block {
    int variable = 0;
    int node = 0;
    int nx = 0, ndx = 0;
    const StateSpace* space = nullptr;
    bool euclidean = true;
    int tangent_offset = 0;
    VecX<double> lower, upper;  ///< ambient bounds, +-inf where none
    std::vector<int> linear;    ///< per ambient coordinate: its tangent index, or -1 (see linearCoordinates)
  };
  struct Instance {
    int term = 0;
    int node = 0;
    std::vector<int> blocks;                      ///< per argument: block index, -1 for a parameter
    std::vector<const VecX<double>*> constants;  ///< per argument: parameter value (block == -1)
    int m = 0;                                    ///< output size
    int row = 0;  ///< first row among the instances of the same kind (residual/cost/constraint)
  };
  using Point = std::vector<VecX<double>>;

  /// Validates the problem: every variable used, guesses finite, N consistent. Keeps a reference
  /// to `problem`, which must outlive the transcription.
  explicit Transcription(const Problem& problem);

  const Problem& problem() const { return problem_; }
  const std::vector<Block>& blocks() const { return blocks_; }
  const std::vector<Instance>& instances() const { return instances_; }
  const Term& termOf(const Instance& i) const { return problem_.terms()[i.term]; }
  int tangentSize() const { return tangent_size_; }
  int rows(TermKind kind) const { return rows_[static_cast<int>(kind)]; }
  /// Block index of a variable at a node (-1 if none).
  int blockOf(int variable, int node) const;

  /// The initial guess, with Euclidean coordinates clamped into their bounds.
  Point initialPoint() const;
  /// A warm start: values of `s` for every variable and node it has (by name), the guess elsewhere.
  Point pointFrom(const Solution& s) const;

  /// value = term(args at the instance's node); jac (if not null) resized to one matrix per argument
  /// (m x ndx of that block; empty for parameters), Jacobians in the tangent.
  void evaluate(const Instance& inst, const Point& x, VecX<double>& value, std::vector<MatX<double>>* jac) const;

  /// weight |r|^2 for residuals, r for costs, 0 for constraints.
  double instanceCost(const Instance& inst, const VecX<double>& value) const;
  /// max(lower - g, g - upper, 0) for constraints, 0 otherwise.
  double instanceViolation(const Instance& inst, const VecX<double>& value) const;
  double cost(const Point& x) const;
  /// Largest violation of constraints and of bounds.
  double maxViolation(const Point& x) const;

  /// x ⊕ dz blockwise (dz: tangentSize()); x1 ⊖ x0 blockwise.
  Point integrate(const Point& x, const VecX<double>& dz) const;
  VecX<double> difference(const Point& x0, const Point& x1) const;

  /// Node times at x (the final time read from x when it is free).
  std::vector<double> nodeTimes(const Point& x) const;
  /// Everything at x: variable values, times, cost, violation, per-term reports.
  Solution solution(const Point& x) const;

 private:
  /// evaluate() without the term's name on errors.
  void evaluateUnnamed(const Instance& inst, const Point& x, VecX<double>& value, std::vector<MatX<double>>* jac) const;
  TermArgs<double> argsAt(const Instance& inst, const Point& x, std::vector<VecX<double>>& storage) const;

  const Problem& problem_;
  std::vector<Block> blocks_;
  std::vector<std::vector<int>> block_index_;  ///< [variable][node] -> block or -1
  std::vector<Instance> instances_;
  int tangent_size_ = 0;
  int rows_[3] = {0, 0, 0};
  std::vector<double> fixed_times_;
};

}  // namespace marmot::ocp
