#include "marmot/ocp/derivative_check.hpp"

#include <algorithm>
#include <sstream>
#include <stdexcept>

namespace marmot::ocp {

std::string DerivativeCheckReport::summary() const {
  std::ostringstream os;
  os << (ok ? "derivatives agree" : "derivatives disagree") << " with finite differences: " << columns_checked
     << " columns, worst relative error " << worst_error;
  for (std::size_t i = 0; i < std::min<std::size_t>(mismatches.size(), 10); ++i) {
    const DerivativeMismatch& m = mismatches[i];
    os << "\n  term '" << m.term << "' node " << m.node << " argument " << m.argument << " tangent " << m.tangent_index
       << ": error " << m.error;
  }
  if (mismatches.size() > 10) os << "\n  ... and " << mismatches.size() - 10 << " more";
  return os.str();
}

DerivativeCheckReport checkDerivatives(const Transcription& nlp, const Transcription::Point& x,
                                       const DerivativeCheckOptions& options) {
  DerivativeCheckReport report;
  // A misspelt name would check nothing and pass.
  for (const std::string& name : options.terms) {
    const auto& terms = nlp.problem().terms();
    if (std::none_of(terms.begin(), terms.end(), [&](const Term& t) { return t.name == name; }))
      throw std::invalid_argument("checkDerivatives: the problem has no term named '" + name + "'");
  }
  VecX<double> r0, rp, rm;
  std::vector<MatX<double>> J;
  for (const auto& inst : nlp.instances()) {
    const Term& term = nlp.termOf(inst);
    if (!options.terms.empty() && std::find(options.terms.begin(), options.terms.end(), term.name) == options.terms.end())
      continue;
    nlp.evaluate(inst, x, r0, &J);
    // An argument list may read one block twice (x_k and x_{k+1} at a boundary): finite
    // differences move the block, so compare with the sum of those arguments' Jacobians.
    for (std::size_t a = 0; a < inst.blocks.size(); ++a) {
      if (inst.blocks[a] < 0) continue;
      bool seen = false;
      for (std::size_t e = 0; e < a; ++e) seen = seen || inst.blocks[e] == inst.blocks[a];
      if (seen) continue;
      MatX<double> Jb = J[a];
      for (std::size_t e = a + 1; e < inst.blocks.size(); ++e)
        if (inst.blocks[e] == inst.blocks[a]) Jb += J[e];
      const auto& b = nlp.blocks()[inst.blocks[a]];
      for (int j = 0; j < b.ndx; ++j) {
        VecX<double> dz = VecX<double>::Zero(nlp.tangentSize());
        dz[b.tangent_offset + j] = options.step;
        nlp.evaluate(inst, nlp.integrate(x, dz), rp, nullptr);
        nlp.evaluate(inst, nlp.integrate(x, -dz), rm, nullptr);
        const VecX<double> fd = (rp - rm) / (2 * options.step);
        const double err = (fd - Jb.col(j)).cwiseAbs().maxCoeff() / (1.0 + fd.cwiseAbs().maxCoeff());
        ++report.columns_checked;
        report.worst_error = std::max(report.worst_error, err);
        if (err > options.tolerance)
          report.mismatches.push_back({term.name, inst.node, static_cast<int>(a), j, err});
      }
    }
  }
  std::sort(report.mismatches.begin(), report.mismatches.end(),
            [](const DerivativeMismatch& l, const DerivativeMismatch& r) { return l.error > r.error; });
  report.ok = report.mismatches.empty();
  return report;
}

}  // namespace marmot::ocp
