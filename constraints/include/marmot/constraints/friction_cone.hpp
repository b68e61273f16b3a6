#pragma once
// Coulomb friction and unilateral contact on a contact force f (a point foot on the ground, a hand
// pressing on a surface), the force the environment applies to the robot:
//
//   unilateral     n·f >= f_min                              (the surface can only push)
//   friction       |f_t| <= mu n·f,   f_t = f - (n·f) n      (no slip)
//
// n is the unit surface normal pointing into the robot, in the same axes as f: world axes for a
// JointTorque contact in ReferenceFrame::LocalWorldAligned (flat ground: n = (0, 0, 1)), the
// frame's axes for a Local one. Argument: (f) of size 3, or a 6D wrench whose first three
// components are the force (its moment is left to other terms). Units: N.
//
// Output (constrain with lowerBounds() <= r <= upperBounds()):
//   Pyramid (default): r = (n·f, mu_i n·f - t_k·f for k = 1..facets), every row >= (f_min, 0).
//     The facets are the planes through the cone's apex whose outward normals are t_k = cos(θ_k) e1
//     + sin(θ_k) e2, θ_k = 2πk / facets, with mu_i = mu cos(π / facets): the pyramid INSCRIBED in
//     the cone, so a force it accepts never slips (Crocoddyl's and Horizon's linearised cone).
//     Linear in f: exact derivatives, no curvature.
//   Quadratic: r = (n·f, mu² (n·f)² - |f_t|²) >= (f_min, 0): the exact cone (with the first row
//     keeping its upper half), smooth, but with a vanishing gradient at f = 0.

#include <vector>

#include "marmot/ocp/term.hpp"

namespace marmot::constraints {

enum class FrictionConeForm { Pyramid, Quadratic };

class FrictionCone final : public ocp::TermFunction {
 public:
  /// Throws std::invalid_argument unless mu > 0 and finite, the normal is finite and nonzero
  /// (it is normalised), and a pyramid has at least 3 facets.
  explicit FrictionCone(double mu, const Vec3<double>& normal = Vec3<double>::UnitZ(),
                        FrictionConeForm form = FrictionConeForm::Pyramid, int facets = 4);
  int outputSize() const override { return form_ == FrictionConeForm::Pyramid ? 1 + facets_ : 2; }
  void evaluate(const ocp::TermArgs<double>& in, Eigen::Ref<VecX<double>> out) const override;
  void evaluate(const ocp::TermArgs<Jet>& in, Eigen::Ref<VecX<Jet>> out) const override;
  /// (min_normal_force, 0, ..., 0); min_normal_force >= 0 (a contact that must stay loaded).
  VecX<double> lowerBounds(double min_normal_force = 0.0) const;
  /// +infinity on every row.
  VecX<double> upperBounds() const;

  double mu() const { return mu_; }
  const Vec3<double>& normal() const { return normal_; }
  /// The friction coefficient of the inscribed pyramid's facets, mu cos(π / facets).
  double pyramidMu() const;

 private:
  template <class S>
  void eval(const ocp::TermArgs<S>& in, Eigen::Ref<VecX<S>> out) const;
  double mu_;
  Vec3<double> normal_;
  FrictionConeForm form_;
  int facets_;
  std::vector<Vec3<double>> facet_tangents_;  // t_k of the pyramid, built once
};

}  // namespace marmot::constraints
