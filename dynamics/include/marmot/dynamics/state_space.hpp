#pragma once
// State spaces of ODEs: a manifold X (points x, dim nx) with its tangent (vectors dx, dim ndx) and
// the retraction pair used everywhere in marmot's integrators and shooting defects:
//   integrate(x, dx)   = x ⊕ dx      (X × R^ndx -> X)
//   difference(x0, x1) = x1 ⊖ x0     (X × X -> R^ndx), with x0 ⊕ (x1 ⊖ x0) = x1.
// Both exist for double and for marmot::Jet, so that whole integration steps can be differentiated.
//
// A space may be second order: x = (q, v) with q a configuration (dim nq) of tangent dim nv and
// v a velocity (dim nv), dx = (dq, dv), nx = nq + nv, ndx = 2 nv. Semi-implicit Euler needs this
// split; integrateConfiguration(q, dq) = q ⊕ dq on the configuration part alone.

#include <memory>

#include "marmot/dynamics/model.hpp"
#include "marmot/dynamics/scalar.hpp"

namespace marmot {

template <class S>
using ConstVec = Eigen::Ref<const VecX<S>>;

class StateSpace {
 public:
  virtual ~StateSpace() = default;

  virtual int nx() const = 0;   ///< size of a point x
  virtual int ndx() const = 0;  ///< size of a tangent vector dx
  /// True when x ⊕ dx = x + dx (so nx == ndx); CVODES and ARKODE integrators require it.
  virtual bool isEuclidean() const = 0;
  /// True for x = (q, v), dx = (dq, dv) as described above.
  virtual bool isSecondOrder() const { return false; }
  /// Configuration size and velocity size of a second-order space; throw std::logic_error otherwise.
  int nq() const;
  int nv() const;
  /// A reference point (zero, identity rotations).
  virtual VecX<double> neutral() const = 0;

  /// x ⊕ dx and x1 ⊖ x0; sizes are checked (std::invalid_argument naming the argument).
  VecX<double> integrate(const ConstVec<double>& x, const ConstVec<double>& dx) const;
  VecX<Jet> integrate(const ConstVec<Jet>& x, const ConstVec<Jet>& dx) const;
  VecX<double> difference(const ConstVec<double>& x0, const ConstVec<double>& x1) const;
  VecX<Jet> difference(const ConstVec<Jet>& x0, const ConstVec<Jet>& x1) const;
  /// q ⊕ dq on the configuration of a second-order space (q: nq, dq: nv).
  VecX<double> integrateConfiguration(const ConstVec<double>& q, const ConstVec<double>& dq) const;
  VecX<Jet> integrateConfiguration(const ConstVec<Jet>& q, const ConstVec<Jet>& dq) const;

 protected:
  virtual int configurationSize() const;  // nq of a second-order space
  virtual VecX<double> doIntegrate(const ConstVec<double>& x, const ConstVec<double>& dx) const = 0;
  virtual VecX<Jet> doIntegrate(const ConstVec<Jet>& x, const ConstVec<Jet>& dx) const = 0;
  virtual VecX<double> doDifference(const ConstVec<double>& x0, const ConstVec<double>& x1) const = 0;
  virtual VecX<Jet> doDifference(const ConstVec<Jet>& x0, const ConstVec<Jet>& x1) const = 0;
  virtual VecX<double> doIntegrateConfiguration(const ConstVec<double>& q, const ConstVec<double>& dq) const;
  virtual VecX<Jet> doIntegrateConfiguration(const ConstVec<Jet>& q, const ConstVec<Jet>& dq) const;
};

/// R^n. `EuclideanSpace(n)` is first order; `EuclideanSpace::secondOrder(nq)` is R^(2 nq) read as
/// x = (q, v), q and v of size nq (e.g. a cart-pole in joint coordinates).
class EuclideanSpace final : public StateSpace {
 public:
  explicit EuclideanSpace(int n);
  static EuclideanSpace secondOrder(int nq);

  int nx() const override { return n_; }
  int ndx() const override { return n_; }
  bool isEuclidean() const override { return true; }
  bool isSecondOrder() const override { return second_order_; }
  VecX<double> neutral() const override { return VecX<double>::Zero(n_); }

 private:
  int configurationSize() const override { return n_ / 2; }
  VecX<double> doIntegrate(const ConstVec<double>& x, const ConstVec<double>& dx) const override;
  VecX<Jet> doIntegrate(const ConstVec<Jet>& x, const ConstVec<Jet>& dx) const override;
  VecX<double> doDifference(const ConstVec<double>& x0, const ConstVec<double>& x1) const override;
  VecX<Jet> doDifference(const ConstVec<Jet>& x0, const ConstVec<Jet>& x1) const override;
  VecX<double> doIntegrateConfiguration(const ConstVec<double>& q, const ConstVec<double>& dq) const override;
  VecX<Jet> doIntegrateConfiguration(const ConstVec<Jet>& q, const ConstVec<Jet>& dq) const override;

  int n_;
  bool second_order_ = false;
};

/// The state space of a rigid-body tree: x = (q, v), q a configuration (model.nq, quaternions for
/// free-flyers), v the joint velocity (model.nv); dx = (dq, dv) with dq in the configuration
/// tangent (model.nv). q ⊕ dq and q1 ⊖ q0 are marmot::integrate / marmot::difference (SE(3)
/// exponential for free-flyers); the velocity part is Euclidean. Second order: nq = model.nq,
/// nv = model.nv, nx = nq + nv, ndx = 2 nv. Holds its own copy of the model.
class MultibodyStateSpace final : public StateSpace {
 public:
  explicit MultibodyStateSpace(Model model);

  const Model& model() const { return model_; }
  int nx() const override { return model_.nq + model_.nv; }
  int ndx() const override { return 2 * model_.nv; }
  /// True only for models without free-flyers (then q ⊕ dq = q + dq).
  bool isEuclidean() const override { return model_.nq == model_.nv; }
  bool isSecondOrder() const override { return true; }
  /// (neutralConfiguration(model), 0).
  VecX<double> neutral() const override;

 private:
  int configurationSize() const override { return model_.nq; }
  VecX<double> doIntegrate(const ConstVec<double>& x, const ConstVec<double>& dx) const override;
  VecX<Jet> doIntegrate(const ConstVec<Jet>& x, const ConstVec<Jet>& dx) const override;
  VecX<double> doDifference(const ConstVec<double>& x0, const ConstVec<double>& x1) const override;
  VecX<Jet> doDifference(const ConstVec<Jet>& x0, const ConstVec<Jet>& x1) const override;
  VecX<double> doIntegrateConfiguration(const ConstVec<double>& q, const ConstVec<double>& dq) const override;
  VecX<Jet> doIntegrateConfiguration(const ConstVec<Jet>& q, const ConstVec<Jet>& dq) const override;

  Model model_;
};

/// The configuration space of a rigid-body tree alone: x = q (model.nq), dx = dq (model.nv), with
/// marmot::integrate / marmot::difference. For quasi-static problems, whose states are postures.
/// First order; Euclidean only for models without free-flyers. Holds its own copy of the model.
class ConfigurationSpace final : public StateSpace {
 public:
  explicit ConfigurationSpace(Model model);

  const Model& model() const { return model_; }
  int nx() const override { return model_.nq; }
  int ndx() const override { return model_.nv; }
  bool isEuclidean() const override { return model_.nq == model_.nv; }
  /// neutralConfiguration(model).
  VecX<double> neutral() const override;

 private:
  VecX<double> doIntegrate(const ConstVec<double>& x, const ConstVec<double>& dx) const override;
  VecX<Jet> doIntegrate(const ConstVec<Jet>& x, const ConstVec<Jet>& dx) const override;
  VecX<double> doDifference(const ConstVec<double>& x0, const ConstVec<double>& x1) const override;
  VecX<Jet> doDifference(const ConstVec<Jet>& x0, const ConstVec<Jet>& x1) const override;

  Model model_;
};

}  // namespace marmot
