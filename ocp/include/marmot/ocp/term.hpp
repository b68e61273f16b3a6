#pragma once
// Terms: vector functions of variables at a node, used as least-squares residuals, general costs
// and constraints. A term is written once as a functor templated on the scalar and differentiated
// with Jets, or supplies its own Jacobians.

#include <limits>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>

#include "marmot/dynamics/scalar.hpp"
#include "marmot/dynamics/spatial.hpp"

namespace marmot::ocp {

/// What a term sees at one node: the values of its arguments (in the order they were given, in
/// ambient coordinates: a floating-base configuration holds its quaternion), the node index, the
/// node's time and the interval's time step. With a free final time, `time` and `dt` are NaN: read
/// the final-time variable as an argument instead, so that its derivative is carried.
template <class S>
struct TermArgs {
  std::span<const VecX<S>> values;
  int node = 0;
  double time = 0.0;
  double dt = 0.0;

  /// Throws std::out_of_range when the term reads an argument it was not given (the transcription
  /// adds the term's name): a lambda reading in[1] on one argument must not read past the span.
  const VecX<S>& operator[](std::size_t i) const {
    if (i >= values.size())
      throw std::out_of_range("the term reads argument " + std::to_string(i) + " but has " +
                              std::to_string(values.size()) + " argument(s)");
    return values[i];
  }
  std::size_t size() const { return values.size(); }
};

/// The maths of one term. Jacobians are with respect to the TANGENT of each argument (for a
/// manifold variable, d/dδ of the term at x ⊕ δ), never its raw ambient coordinates.
class TermFunction {
 public:
  virtual ~TermFunction() = default;
  virtual int outputSize() const = 0;
  virtual void evaluate(const TermArgs<double>& in, Eigen::Ref<VecX<double>> out) const = 0;
  /// Jet evaluation used for automatic Jacobians. A term that only supplies analytic Jacobians
  /// may leave the default, which throws.
  virtual void evaluate(const TermArgs<Jet>& in, Eigen::Ref<VecX<Jet>> out) const;
  /// Analytic value and Jacobians: jac[i] arrives sized (outputSize x tangent size of argument i)
  /// and zeroed. Return false (the default) to have them computed with Jets.
  virtual bool jacobians(const TermArgs<double>& in, Eigen::Ref<VecX<double>> out,
                         std::span<MatX<double>> jac) const;
  /// False when second derivatives carry no useful information (a distance between convex shapes,
  /// whose nearest points jump): solvers that build a Hessian leave this term's curvature out.
  virtual bool hasUsefulCurvature() const { return true; }
  /// True when the value is most of the work of the Jacobian (a collision distance: FCL's nearest
  /// points; the frame Jacobians after them are cheap): a solver that asks for the value at a trial
  /// point, and for the Jacobian there if it accepts the point, may then compute both at once.
  virtual bool jacobianComesWithValue() const { return false; }
  /// Relative accuracy of the Jacobians as functions of the arguments: machine epsilon for Jets
  /// and exact analytic Jacobians, an adaptive integrator's tolerance for shooting defects it
  /// integrates (its step sequence moves with the inputs). Solvers that difference the Jacobians
  /// for a Hessian step by about its square root, where truncation and noise errors balance.
  virtual double jacobianNoise() const { return std::numeric_limits<double>::epsilon(); }
};

namespace detail {
template <class F>
class FunctorTerm final : public TermFunction {
 public:
  FunctorTerm(int m, F f) : m_(m), f_(std::move(f)) {}
  int outputSize() const override { return m_; }
  void evaluate(const TermArgs<double>& in, Eigen::Ref<VecX<double>> out) const override { f_(in, out); }
  void evaluate(const TermArgs<Jet>& in, Eigen::Ref<VecX<Jet>> out) const override { f_(in, out); }

 private:
  int m_;
  F f_;
};
}  // namespace detail

/// A term from a functor callable for S = double and S = marmot::Jet as
///   f(const TermArgs<S>& in, Eigen::Ref<VecX<S>> out)
/// (a generic lambda `[](const auto& in, auto out) {...}` or a templated operator() const);
/// `out` has `output_size` entries and arrives zeroed.
template <class F>
std::shared_ptr<TermFunction> makeTerm(int output_size, F f) {
  if (output_size <= 0) throw std::invalid_argument("makeTerm: output size must be positive, got " + std::to_string(output_size));
  return std::make_shared<detail::FunctorTerm<F>>(output_size, std::move(f));
}

}  // namespace marmot::ocp
