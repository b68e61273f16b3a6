#include "dynamics_defect.hpp"

#include "marmot/dynamics/autodiff.hpp"

namespace marmot::ocp::detail {

ShootingDefect::ShootingDefect(std::shared_ptr<const OdeSystem> ode, std::shared_ptr<const Integrator> integrator,
                               bool has_p, bool free_time, std::vector<double> fractions)
    : ode_(std::move(ode)), integrator_(std::move(integrator)), has_p_(has_p), free_time_(free_time),
      fractions_(std::move(fractions)) {}

double ShootingDefect::stepOf(const TermArgs<double>& in) const {
  if (!free_time_) return in.dt;
  return in[in.size() - 1][0] * fractions_.at(in.node);
}

void ShootingDefect::evaluate(const TermArgs<double>& in, Eigen::Ref<VecX<double>> out) const {
  const VecX<double> p = has_p_ ? in[3] : VecX<double>();
  VecX<double> x_next;
  integrator_->step(*ode_, in[0], in[1], p, stepOf(in), x_next);
  out = ode_->space().difference(x_next, in[2]);
}

bool ShootingDefect::jacobians(const TermArgs<double>& in, Eigen::Ref<VecX<double>> out,
                               std::span<MatX<double>> jac) const {
  const StateSpace& space = ode_->space();
  const VecX<double> p = has_p_ ? in[3] : VecX<double>();
  VecX<double> x_next;
  StepJacobians sj;
  const double dt = stepOf(in);
  integrator_->step(*ode_, in[0], in[1], p, dt, x_next, &sj);
  out = space.difference(x_next, in[2]);
  const int n = space.ndx();
  MatX<double> A, B;  // d/da and d/db of (x1 ⊕ b) ⊖ (x_next ⊕ a) at 0
  if (space.isEuclidean()) {
    A = -MatX<double>::Identity(n, n);
    B = MatX<double>::Identity(n, n);
  } else {
    VecX<double> ab = VecX<double>::Zero(2 * n);
    const VecX<Jet> xn = x_next.cast<Jet>(), x1 = in[2].cast<Jet>();
    const MatX<double> G = jetJacobian(
        [&](const VecX<Jet>& d, VecX<Jet>& r) {
          r = space.difference(space.integrate(xn, d.head(n)), space.integrate(x1, d.tail(n)));
        },
        ab, n);
    A = G.leftCols(n);
    B = G.rightCols(n);
  }
  jac[0] = A * sj.dx;
  jac[1] = A * sj.du;
  jac[2] = B;
  std::size_t next = 3;
  if (has_p_) jac[next++] = A * sj.dp;
  if (free_time_) jac[next] = A * sj.ddt * fractions_.at(in.node);
  return true;
}

DiscreteDefect::DiscreteDefect(std::shared_ptr<const StateSpace> space, std::shared_ptr<const TermFunction> F)
    : space_(std::move(space)), F_(std::move(F)) {}

template <class S>
void DiscreteDefect::eval(const TermArgs<S>& in, Eigen::Ref<VecX<S>> out) const {
  VecX<S> predicted = VecX<S>::Zero(space_->nx());
  TermArgs<S> inner{in.values.subspan(1), in.node, in.time, in.dt};
  F_->evaluate(inner, predicted);
  out = space_->difference(predicted, in[0]);
}

void DiscreteDefect::evaluate(const TermArgs<double>& in, Eigen::Ref<VecX<double>> out) const { eval(in, out); }
void DiscreteDefect::evaluate(const TermArgs<Jet>& in, Eigen::Ref<VecX<Jet>> out) const { eval(in, out); }

StatePin::StatePin(std::shared_ptr<const StateSpace> space, VecX<double> target)
    : space_(std::move(space)), target_(std::move(target)) {}

void StatePin::evaluate(const TermArgs<double>& in, Eigen::Ref<VecX<double>> out) const {
  out = space_->difference(target_, in[0]);
}
void StatePin::evaluate(const TermArgs<Jet>& in, Eigen::Ref<VecX<Jet>> out) const {
  out = space_->difference(target_.cast<Jet>(), in[0]);
}

}  // namespace marmot::ocp::detail
