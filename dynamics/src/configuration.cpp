#include "marmot/dynamics/configuration.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

namespace marmot {

VecX<double> neutralConfiguration(const Model& model) {
  VecX<double> q = VecX<double>::Zero(model.nq);
  for (JointIndex i = 1; i < model.njoints(); ++i) {
    const Joint& j = model.joints[i];
    if (j.type == JointType::FreeFlyer) {
      q[j.idx_q + 6] = 1.0;
    } else if (j.nq == 1) {
      const double lo = model.lower_position[j.idx_q], hi = model.upper_position[j.idx_q];
      if (lo > 0.0 || hi < 0.0) q[j.idx_q] = 0.5 * (lo + hi);
    }
  }
  return q;
}

VecX<double> randomConfiguration(const Model& model, std::mt19937& rng) {
  VecX<double> q(model.nq);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (JointIndex i = 1; i < model.njoints(); ++i) {
    const Joint& j = model.joints[i];
    if (j.type == JointType::FreeFlyer) {
      for (int k = 0; k < 3; ++k) q[j.idx_q + k] = -1.0 + 2.0 * unit(rng);
      Eigen::Vector4d quat;
      do {
        for (int k = 0; k < 4; ++k) quat[k] = normal(rng);
      } while (quat.norm() < 1e-6);
      q.segment<4>(j.idx_q + 3) = quat.normalized();
    } else if (j.nq == 1) {
      double lo = model.lower_position[j.idx_q], hi = model.upper_position[j.idx_q];
      const double span = j.type == JointType::Revolute ? std::numbers::pi : 1.0;
      if (!std::isfinite(lo)) lo = std::isfinite(hi) ? hi - 2.0 * span : -span;
      if (!std::isfinite(hi)) hi = lo + 2.0 * span;
      q[j.idx_q] = lo + (hi - lo) * unit(rng);
    }
  }
  return q;
}

void normalizeConfiguration(const Model& model, Eigen::Ref<VecX<double>> q) {
  if (q.size() != model.nq)
    throw std::invalid_argument("normalizeConfiguration: q has size " + std::to_string(q.size()) +
                                ", expected " + std::to_string(model.nq) + " (model.nq)");
  for (const Joint& j : model.joints) {
    if (j.type != JointType::FreeFlyer) continue;
    const double n = q.segment<4>(j.idx_q + 3).norm();
    if (!(n > 1e-12) || !std::isfinite(n))
      throw std::invalid_argument("normalizeConfiguration: the quaternion of joint '" + j.name +
                                  "' has norm " + std::to_string(n));
    q.segment<4>(j.idx_q + 3) /= n;
  }
}

}  // namespace marmot
