#include "ceres_bounds.hpp"

#include <algorithm>
#include <cmath>

namespace marmot::solvers::detail {

BoundActiveSet::BoundActiveSet(const ocp::Transcription& nlp)
    : nlp_(nlp), locked_(nlp.blocks().size()), changed_(nlp.blocks().size(), 0), owned_(nlp.blocks().size()) {
  for (std::size_t i = 0; i < nlp.blocks().size(); ++i)
    for (int c = 0; c < nlp.blocks()[i].nx; ++c)
      if (fixed(static_cast<int>(i), c)) locked_[i].push_back(nlp.blocks()[i].linear[c]), changed_[i] = 1;
  for (auto& l : locked_) std::sort(l.begin(), l.end());
}

bool BoundActiveSet::fixed(int block, int c) const {
  const auto& b = nlp_.blocks()[block];
  return b.linear[c] >= 0 && b.lower[c] == b.upper[c];
}

int BoundActiveSet::side(const ocp::Transcription::Point& x, int block, int c) const {
  const auto& b = nlp_.blocks()[block];
  const double v = x[block][c];
  // Ceres clamps steps onto the bound exactly; the margin only absorbs a user's start on the bound.
  if (std::isfinite(b.lower[c]) && v <= b.lower[c] + 1e-12 * (1.0 + std::abs(b.lower[c]))) return -1;
  if (std::isfinite(b.upper[c]) && v >= b.upper[c] - 1e-12 * (1.0 + std::abs(b.upper[c]))) return +1;
  return 0;
}

bool BoundActiveSet::update(const ocp::Transcription::Point& x, const VecX<double>& g) {
  bool any = false;
  for (std::size_t i = 0; i < nlp_.blocks().size(); ++i) {
    const auto& b = nlp_.blocks()[i];
    std::vector<int> locked;
    for (int c = 0; c < b.nx; ++c) {
      const int j = b.linear[c];
      if (j < 0) continue;
      const double gj = g[b.tangent_offset + j];
      const int s = side(x, static_cast<int>(i), c);
      // Outward: at the lower bound the descent direction -g points down (g > 0), at the upper up.
      // A coordinate with lower == upper stays locked.
      if (fixed(static_cast<int>(i), c) || (s < 0 && gj > 0.0) || (s > 0 && gj < 0.0)) locked.push_back(j);
    }
    std::sort(locked.begin(), locked.end());
    if (locked != locked_[i]) {
      locked_[i] = std::move(locked);
      changed_[i] = 1;
      any = true;
    }
  }
  return any;
}

double BoundActiveSet::stationarity(const ocp::Transcription::Point& x, const VecX<double>& g) const {
  return projectedGradientNorm(nlp_, g, [&](int i, int c) {
    if (fixed(i, c)) return BoundSide::Held;
    const int s = side(x, i, c);
    return s < 0 ? BoundSide::Lower : s > 0 ? BoundSide::Upper : BoundSide::Inside;
  });
}

void BoundActiveSet::apply(ceres::Problem& problem, ocp::Transcription::Point& x,
                           const std::vector<const StateSpaceManifold*>& base, const std::vector<char>& in_problem) {
  for (std::size_t i = 0; i < nlp_.blocks().size(); ++i) {
    if (!changed_[i]) continue;
    changed_[i] = 0;
    if (!in_problem[i]) continue;
    const auto& b = nlp_.blocks()[i];
    double* values = x[i].data();
    if (static_cast<int>(locked_[i].size()) == b.ndx) {
      problem.SetParameterBlockConstant(values);
      continue;
    }
    if (problem.IsParameterBlockConstant(values)) problem.SetParameterBlockVariable(values);
    std::unique_ptr<StateSpaceManifold> next;
    if (!locked_[i].empty()) next = std::make_unique<StateSpaceManifold>(*b.space, locked_[i]);
    ceres::Manifold* m = next ? next.get() : const_cast<StateSpaceManifold*>(base[i]);
    problem.SetManifold(values, m);
    owned_[i] = std::move(next);  // the previous locked manifold is no longer referenced by Ceres
  }
}

int BoundActiveSet::lockedCount() const {
  int n = 0;
  for (const auto& l : locked_) n += static_cast<int>(l.size());
  return n;
}

}  // namespace marmot::solvers::detail
