#pragma once
// Contact wrenches that balance a floating base: inverse dynamics with contacts.
//
// For a floating-base robot in contact at frames c = 1..n (wrench w_c applied by the environment,
// expressed in frame c: LOCAL), the equations of motion are
//
//   tau = RNEA(q, v, a) - sum_c J_c(q)^T w_c,   tau_base = 0 (no actuator on the free flyer).
//
// balanceContactWrenches returns the wrenches closest to a prior (least-norm correction, in N and
// N m) for which the base rows vanish: w = w_prior + A^T (A A^T)^+ (b - A w_prior), with A the
// base columns of the stacked J_c^T and b = RNEA_base. With one contact A is 6 x 6 and the wrench
// is unique (single stance); with several the prior picks the distribution (the wrenches an
// optimiser found for the static problem, corrected for the dynamic terms).

#include <string>
#include <vector>

#include "marmot/dynamics/data.hpp"

namespace marmot {

struct ContactDynamics {
  std::vector<VecX<double>> wrenches;  ///< per contact, (f, n) in the contact frame
  VecX<double> tau;                    ///< RNEA(q, v, a) - sum J_c^T w_c (dim nv)
  double base_residual = 0.0;          ///< max |tau| over the free-flyer rows (0 up to round-off)
};

/// Throws std::invalid_argument when the model has no free-flyer root, for sizes that do not match
/// (q: nq, v and a: nv, one 6-vector prior per contact, or empty priors meaning zero) and
/// std::out_of_range naming an unknown frame.
ContactDynamics balanceContactWrenches(const Model& model, Data<double>& data, const VecX<double>& q,
                                       const VecX<double>& v, const VecX<double>& a,
                                       const std::vector<std::string>& contact_frames,
                                       const std::vector<VecX<double>>& prior = {});

}  // namespace marmot
