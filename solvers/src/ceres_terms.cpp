#include "ceres_terms.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace marmot::solvers::detail {

namespace {
using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

/// Per-thread point holding the blocks an instance reads: Transcription::evaluate takes a whole
/// Point but reads only the instance's blocks, so only those are written here (no O(N) copy).
ocp::Transcription::Point& scratchPoint(std::size_t blocks) {
  thread_local ocp::Transcription::Point scratch;
  if (scratch.size() < blocks) scratch.resize(blocks);
  return scratch;
}
}  // namespace

void EvaluationErrors::record(const std::string& what) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (first_.empty()) first_ = what;
}

std::string EvaluationErrors::take() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::string out;
  std::swap(out, first_);
  return out;
}

std::vector<int> distinctBlocks(const ocp::Transcription::Instance& inst) {
  std::vector<int> out;
  for (int b : inst.blocks)
    if (b >= 0 && std::find(out.begin(), out.end(), b) == out.end()) out.push_back(b);
  return out;
}

InstanceCostFunction::InstanceCostFunction(const ocp::Transcription& nlp, const ocp::Transcription::Instance& inst,
                                           std::vector<int> params,
                                           const std::vector<const StateSpaceManifold*>& manifolds,
                                           const MultiplierState* multipliers, double cost_epsilon,
                                           EvaluationErrors* errors, EvaluationCounts* counts)
    : nlp_(nlp), inst_(inst), term_(nlp.termOf(inst)), params_(std::move(params)), multipliers_(multipliers),
      cost_epsilon_(cost_epsilon), errors_(errors), counts_(counts) {
  set_num_residuals(inst.m);
  for (int b : params_) {
    mutable_parameter_block_sizes()->push_back(nlp.blocks()[b].nx);
    manifolds_.push_back(manifolds[b]);
  }
  for (int b : inst.blocks)
    param_of_argument_.push_back(b < 0 ? -1
                                       : static_cast<int>(std::find(params_.begin(), params_.end(), b) - params_.begin()));
}

bool InstanceCostFunction::Evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  try {
    return evaluate(parameters, residuals, jacobians);
  } catch (const std::exception& e) {
    errors_->record(e.what());
    return false;
  }
}

bool InstanceCostFunction::evaluate(double const* const* parameters, double* residuals, double** jacobians) const {
  ocp::Transcription::Point& x = scratchPoint(nlp_.blocks().size());
  for (std::size_t p = 0; p < params_.size(); ++p) {
    const int nx = nlp_.blocks()[params_[p]].nx;
    x[params_[p]] = Eigen::Map<const VecX<double>>(parameters[p], nx);
  }
  bool want_jacobians = false;
  if (jacobians != nullptr)
    for (std::size_t p = 0; p < params_.size(); ++p) want_jacobians = want_jacobians || jacobians[p] != nullptr;
  // Ceres asks for the value at a trial point and, if it accepts the step, the Jacobian there: for
  // a term whose Jacobian costs little more than its value, compute (and cache) both at once.
  const bool compute_jacobians = want_jacobians || term_.function->jacobianComesWithValue();

  std::vector<double> point;
  for (std::size_t p = 0; p < params_.size(); ++p)
    point.insert(point.end(), parameters[p], parameters[p] + nlp_.blocks()[params_[p]].nx);
  VecX<double> value;
  std::vector<MatX<double>> J;
  bool cached = false, cached_jacobians = false;
  {
    std::lock_guard<std::mutex> lock(cache_mutex_);
    cached = point == cached_point_;
    if (cached) value = cached_value_;
    cached_jacobians = cached && !cached_jacobians_.empty();
    if (want_jacobians && cached_jacobians) J = cached_jacobians_;
  }
  if (compute_jacobians && !cached_jacobians) {
    VecX<double> with_jacobians;
    nlp_.evaluate(inst_, x, with_jacobians, &J);
    ++counts_->jacobians;
    if (!cached) value = with_jacobians;
  } else if (!compute_jacobians && !cached) {
    nlp_.evaluate(inst_, x, value, nullptr);
    ++counts_->values;
  }
  if (!cached || (compute_jacobians && !cached_jacobians)) {
    std::lock_guard<std::mutex> lock(cache_mutex_);
    if (!cached) cached_jacobians_.clear();
    cached_point_ = std::move(point);
    cached_value_ = value;
    if (compute_jacobians) cached_jacobians_ = J;
  }

  // rho = transformed value; row_scale(i) = d rho_i / d value_i.
  const int m = inst_.m;
  Eigen::Map<VecX<double>> rho(residuals, m);
  VecX<double> row_scale(m);
  switch (term_.kind) {
    case ocp::TermKind::Residual: {
      const double s = std::sqrt(2.0 * term_.weight);
      rho = s * value;
      row_scale.setConstant(s);
      break;
    }
    case ocp::TermKind::Cost: {
      const double d = value[0] - term_.cost_lower_bound;
      if (!(d >= 0.0)) {
        std::ostringstream msg;
        msg << "cost term '" << term_.name << "' at node " << inst_.node << " is " << value[0]
            << ", below its declared lower bound " << term_.cost_lower_bound
            << " (the Ceres backend writes c - lower_bound as a square; pass a valid lower_bound to addCost)";
        errors_->record(msg.str());
        return false;
      }
      rho[0] = std::sqrt(2.0 * (d + cost_epsilon_));
      row_scale[0] = 1.0 / rho[0];
      break;
    }
    case ocp::TermKind::Constraint: {
      for (int i = 0; i < m; ++i) {
        const int row = inst_.row + i;
        const double mu = multipliers_->mu[row], lambda = multipliers_->lambda[row];
        const double lo = term_.lower[i], hi = term_.upper[i];
        const double s = value[i] + lambda / mu;
        const double projected = std::clamp(s, lo, hi);
        const double sq = std::sqrt(mu);
        rho[i] = sq * (s - projected);
        // Inside [lo, hi] the residual is flat; an equality row (lo == hi) is always active.
        row_scale[i] = (lo < hi && s >= lo && s <= hi) ? 0.0 : sq;
      }
      break;
    }
  }
  if (!rho.allFinite()) {
    errors_->record("term '" + term_.name + "' gave a non-finite residual at node " + std::to_string(inst_.node));
    return false;
  }
  if (!want_jacobians) return true;

  for (std::size_t p = 0; p < params_.size(); ++p)
    if (jacobians[p] != nullptr) Eigen::Map<RowMajor>(jacobians[p], m, nlp_.blocks()[params_[p]].nx).setZero();
  std::vector<MatX<double>> minus(params_.size());  // MinusJacobian per manifold parameter, computed once
  for (std::size_t a = 0; a < inst_.blocks.size(); ++a) {
    const int p = param_of_argument_[a];
    if (p < 0 || jacobians[p] == nullptr) continue;
    const int nx = nlp_.blocks()[params_[p]].nx;
    Eigen::Map<RowMajor> out(jacobians[p], m, nx);
    const MatX<double> tangent = row_scale.asDiagonal() * J[a];
    if (manifolds_[p] == nullptr) {
      out += tangent;
    } else {
      // Ceres multiplies the ambient Jacobian by PlusJacobian(x); J_tan MinusJacobian(x) gives back
      // J_tan because MinusJacobian(x) PlusJacobian(x) = I.
      if (minus[p].size() == 0) minus[p] = manifolds_[p]->minusJacobian(parameters[p]);
      out += tangent * minus[p];
    }
  }
  for (std::size_t p = 0; p < params_.size(); ++p)
    if (jacobians[p] != nullptr &&
        !Eigen::Map<RowMajor>(jacobians[p], m, nlp_.blocks()[params_[p]].nx).allFinite()) {
      errors_->record("term '" + term_.name + "' gave a non-finite Jacobian at node " + std::to_string(inst_.node));
      return false;
    }
  return true;
}

}  // namespace marmot::solvers::detail
