#pragma once
// Finite-difference check of every term's Jacobians, as Ceres' GradientChecker does for cost
// functions: run it on a new term before trusting a solver with it.
//
//   const marmot::ocp::Transcription nlp(problem);
//   const auto report = marmot::ocp::checkDerivatives(nlp, nlp.initialPoint());
//   if (!report.ok) std::cerr << report.summary();

#include <string>
#include <vector>

#include "marmot/ocp/transcription.hpp"

namespace marmot::ocp {

struct DerivativeCheckOptions {
  double step = 1e-6;            ///< central-difference step in each tangent direction
  double tolerance = 1e-6;       ///< accepted error, relative to 1 + max |finite difference|
  std::vector<std::string> terms;  ///< only these terms (all when empty)
};

struct DerivativeMismatch {
  std::string term;
  int node = 0;
  int argument = 0;      ///< position in the term's argument list
  int tangent_index = 0;  ///< column in that argument's tangent
  double error = 0.0;    ///< relative error of that column
};

struct DerivativeCheckReport {
  bool ok = true;
  double worst_error = 0.0;
  int columns_checked = 0;
  std::vector<DerivativeMismatch> mismatches;  ///< columns above the tolerance, worst first
  std::string summary() const;
};

/// Compares each instance's Jacobian (analytic or Jet) with central differences along each
/// argument block's tangent, at x.
DerivativeCheckReport checkDerivatives(const Transcription& nlp, const Transcription::Point& x,
                                       const DerivativeCheckOptions& options = {});

}  // namespace marmot::ocp
