#pragma once
// The value of a one-argument term at x (tests of the collision terms).
#include <vector>

#include "marmot/ocp/term.hpp"

namespace marmot::constraints::test {

inline VecX<double> evaluateTerm(const ocp::TermFunction& term, const VecX<double>& x) {
  std::vector<VecX<double>> values = {x};
  ocp::TermArgs<double> args;
  args.values = values;
  VecX<double> out = VecX<double>::Zero(term.outputSize());
  term.evaluate(args, out);
  return out;
}

}  // namespace marmot::constraints::test
