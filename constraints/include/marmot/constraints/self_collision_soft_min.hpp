#pragma once
// Self-collision avoidance as ONE row per node: a smooth lower bound of the smallest signed
// distance over every active pair of a CollisionModel, kept above a margin.
//
//   s(q) = -(1/β) log Σ_k exp(-β d_k(q))  <=  min_k d_k(q),    s >= margin  =>  every d_k >= margin
//
// (evaluated around d_min for stability). It is conservative by at most log(n)/β, n the number of
// pairs within a few 1/β of the closest one (1/β = 2.5 mm by default: 1.7 mm for two equally close
// pairs); pairs capped at the model's activation distance add ~exp(-β (cap - d_min)), nothing.
// Jacobian: ds/dq = Σ_k w_k dd_k/dq, w_k = exp(-β (d_k - s)), the pairwise Jacobians of
// SelfCollisionDistance (self_collision.hpp) weighted.
//
// Why: SelfCollisionDistance gives one dense row per pair and node (615 pairs for MARM: 615 rows
// x 24 tangent columns per node). An interior-point solver factorises them all every iteration;
// one row per node keeps the same guarantee (d_k >= margin) at a small conservatism, and the
// smooth minimum does not switch between pairs as the closest one changes.
//
// Measured on MARM (docs/benchmarks.md, 2026-12-17): Ipopt iterations 4x cheaper (50 vs 200 ms at
// N = 6), but neither the single nor the double stance converged with it (500-iteration limit,
// restoration phase, at β = 100, 400 and 2000), and in the posture searches it left 5 of 6 starts
// unconverged: the MARM scenarios keep the pairwise rows. Why is open.
#include <memory>

#include "marmot/constraints/self_collision.hpp"

namespace marmot::constraints {

class SelfCollisionSoftMin final : public ocp::TermFunction {
 public:
  /// `sharpness` β in 1/m, positive and finite. Throws std::invalid_argument otherwise, or as
  /// SelfCollisionDistance does for the model.
  SelfCollisionSoftMin(std::shared_ptr<const CollisionModel> model, StateLayout layout, double sharpness = 400.0);

  int outputSize() const override { return 1; }
  void evaluate(const ocp::TermArgs<double>& in, Eigen::Ref<VecX<double>> out) const override;
  /// Throws std::logic_error: FCL is double-only (use jacobians()).
  void evaluate(const ocp::TermArgs<Jet>& in, Eigen::Ref<VecX<Jet>> out) const override;
  bool jacobians(const ocp::TermArgs<double>& in, Eigen::Ref<VecX<double>> out,
                 std::span<MatX<double>> jac) const override;
  /// The pairwise witness points jump between features: finite-difference curvature is noise.
  bool hasUsefulCurvature() const override { return false; }
  bool jacobianComesWithValue() const override { return true; }  // the distances are the cost

  double sharpness() const { return sharpness_; }
  const SelfCollisionDistance& pairs() const { return pairs_; }

 private:
  SelfCollisionDistance pairs_;
  double sharpness_;
};

/// The smooth minimum of `distances` (see above) and, if `weights` is not null, the weights w_k
/// of its gradient (they sum to 1).
double softMinDistance(const VecX<double>& distances, double sharpness, VecX<double>* weights = nullptr);

/// Adds  s(x) >= margin  (one row) on `nodes` for the state variable `state` (layout detected from
/// its size, as addSelfCollisionConstraint). Returns the term index.
int addSelfCollisionSoftMinConstraint(ocp::Problem& problem, const std::string& name, const ocp::NodeSet& nodes,
                                      ocp::VariableRef state, std::shared_ptr<const CollisionModel> collision,
                                      double margin, double sharpness = 400.0);

}  // namespace marmot::constraints
