#pragma once
// Self-collision avoidance as a constraint term: the signed distance of every active pair of a
// CollisionModel, kept above a margin (distance >= margin).
//
// Output: one row per active pair, in CollisionModel::pairs() order (lexicographic in geometry
// indices; geometries in the model's depth-first frame order; describePair(k) names row k).
// Argument: one state, q (StateLayout::Configuration) or x = (q, v)
// (StateLayout::ConfigurationVelocity).
//
// Jacobian (analytic, w.r.t. the tangent): for pair (A on body a, B on body b) with world nearest
// points pA, pB and unit normal n (SignedDistance::normal: from A to B),
//   dd/dq = nᵀ (J_pB - J_pA),   J_p = J_v(f) - [p - p_f]× J_ω(f)
// with J(f) the LOCAL_WORLD_ALIGNED Jacobian of the body frame f carrying the point. It is exact
// where the nearest points are unique (smooth configurations) and for penetration (the witness
// points of the penetration depth). The v part of a (q, v) state has zero columns.
// FCL has no Jet support: the Jet evaluate() throws; solvers use jacobians().

#include <memory>
#include <string>

#include "marmot/constraints/collision_model.hpp"
#include "marmot/constraints/model_term.hpp"
#include "marmot/ocp/problem.hpp"

namespace marmot::constraints {

/// Signed distances (computeDistances) and their Jacobian w.r.t. the configuration tangent:
/// J is (numPairs x nv). Needs no previous call.
void computeDistanceJacobians(const CollisionModel& model, CollisionData& data, ConstVecRef<double> q,
                              Eigen::Ref<MatX<double>> J);

class SelfCollisionDistance final : public ocp::TermFunction {
 public:
  /// Throws std::invalid_argument for a null model or a model without active pairs.
  SelfCollisionDistance(std::shared_ptr<const CollisionModel> model, StateLayout layout);
  ~SelfCollisionDistance() override;

  int outputSize() const override { return model_->numPairs(); }
  void evaluate(const ocp::TermArgs<double>& in, Eigen::Ref<VecX<double>> out) const override;
  /// Throws std::logic_error: FCL is double-only (use jacobians()).
  void evaluate(const ocp::TermArgs<Jet>& in, Eigen::Ref<VecX<Jet>> out) const override;
  bool jacobians(const ocp::TermArgs<double>& in, Eigen::Ref<VecX<double>> out,
                 std::span<MatX<double>> jac) const override;
  /// The witness points jump between features: finite-difference curvature is noise.
  bool hasUsefulCurvature() const override { return false; }
  /// The distances are the cost; their Jacobian rows add ~16 % (bench_collision).
  bool jacobianComesWithValue() const override { return true; }

  const CollisionModel& collisionModel() const { return *model_; }
  StateLayout layout() const { return layout_; }

 private:
  class Pool;
  const VecX<double>& stateOf(const ocp::TermArgs<double>& in) const;
  std::shared_ptr<const CollisionModel> model_;
  StateLayout layout_;
  std::unique_ptr<Pool> pool_;  // CollisionData, one per concurrent evaluation
};

/// The layout of a state of size nx for `model`: nq -> Configuration, nq + nv -> ConfigurationVelocity;
/// throws std::invalid_argument otherwise.
StateLayout stateLayoutForSize(const Model& model, int nx);

/// Adds the constraint  distance_k(x) >= margin  for every active pair, on `nodes`, for the state
/// variable `state` (a ConfigurationSpace or MultibodyStateSpace of collision->model(): the layout
/// is detected from its size). Returns the term index.
int addSelfCollisionConstraint(ocp::Problem& problem, const std::string& name, const ocp::NodeSet& nodes,
                               ocp::VariableRef state, std::shared_ptr<const CollisionModel> collision,
                               double margin);

}  // namespace marmot::constraints
