#include "marmot/executor/default_gains.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>
#include <stdexcept>

#include "marmot/dynamics/configuration.hpp"
#include "marmot/executor/reflected_inertia.hpp"

namespace marmot::executor {
namespace {

/// q of `model` at the trajectory's first sample: its joints by name, the rest neutral (a free
/// flyer at the identity).
Eigen::VectorXd firstConfiguration(const Model& model, const JointTrajectory& trajectory) {
  if (trajectory.q.empty() || trajectory.q.front().size() != trajectory.joints())
    throw std::invalid_argument("model gains: the trajectory has no first sample of every joint");
  Eigen::VectorXd q = neutralConfiguration(model);
  for (int c = 0; c < trajectory.joints(); ++c) {
    const std::string& name = trajectory.joint_names[c];
    if (!model.hasJoint(name))
      throw std::invalid_argument("model gains: model '" + model.name + "' has no joint '" + name +
                                  "' of the trajectory");
    q[model.joints[model.jointIndex(name)].idx_q] = trajectory.q.front()[c];
  }
  return q;
}

void checkOptions(const ModelGainOptions& o, int joints, const Eigen::VectorXd& k, const Eigen::VectorXd& d) {
  if (!(std::isfinite(o.saturation_angle) && o.saturation_angle > 0))
    throw std::invalid_argument("model gains: the saturation angle must be > 0");
  if (!(std::isfinite(o.damping_ratio) && o.damping_ratio >= 0))
    throw std::invalid_argument("model gains: the damping ratio must be >= 0");
  if (!(o.fallback_stiffness >= 0 && o.fallback_damping >= 0 && std::isfinite(o.fallback_stiffness) &&
        std::isfinite(o.fallback_damping)))
    throw std::invalid_argument("model gains: the fallback stiffness and damping must be >= 0");
  if ((k.size() != 0 && k.size() != joints) || (d.size() != 0 && d.size() != joints))
    throw std::invalid_argument("model gains: given stiffness and damping need one value per joint (or none)");
  if (o.floating_model && !o.floating_model->hasFreeFlyerRoot())
    throw std::invalid_argument("model gains: the floating model '" + o.floating_model->name +
                                "' has no free-flyer root");
  if (!o.welded_link.empty() && !o.floating_model)
    throw std::invalid_argument("model gains: a welded link ('" + o.welded_link + "') needs the floating model");
}

/// 3 significant digits, without an exponent for the usual range of gains (1634, not 1.63e+03).
std::string gainText(double x) {
  char text[32];
  std::snprintf(text, sizeof text, std::abs(x) >= 100 && std::abs(x) < 1e7 ? "%.0f" : "%.3g", x);
  return text;
}

}  // namespace

JointGains modelGains(const Model& model, const std::vector<std::string>& joints, const JointTrajectory& trajectory,
                      const Eigen::VectorXd& given_stiffness, const Eigen::VectorXd& given_damping,
                      const ModelGainOptions& options) {
  const int n = static_cast<int>(joints.size());
  checkOptions(options, n, given_stiffness, given_damping);
  JointGains g;
  g.stiffness.resize(n);
  g.damping.resize(n);
  g.inertia = Eigen::VectorXd::Zero(n);
  g.stiffness_source.assign(n, GainSource::Given);
  g.damping_source.assign(n, GainSource::Given);
  g.saturation_angle = options.saturation_angle;
  g.damping_ratio = options.damping_ratio;

  bool any_inertia = false;
  for (int j = 0; j < n; ++j) {
    if (!model.hasJoint(joints[j]))
      throw std::invalid_argument("model gains: model '" + model.name + "' has no joint '" + joints[j] + "'");
    const double effort = model.joints[model.jointIndex(joints[j])].effort;
    if (given_stiffness.size()) {
      g.stiffness[j] = given_stiffness[j];
    } else if (std::isfinite(effort)) {
      g.stiffness[j] = effort / options.saturation_angle;
      g.stiffness_source[j] = GainSource::EffortLimit;
    } else {
      g.stiffness[j] = options.fallback_stiffness;
      g.stiffness_source[j] = GainSource::Fallback;
    }
    if (given_damping.size()) {
      g.damping[j] = given_damping[j];
    } else if (g.stiffness_source[j] == GainSource::Fallback) {
      g.damping[j] = options.fallback_damping;
      g.damping_source[j] = GainSource::Fallback;
    } else {
      g.damping_source[j] = GainSource::ReflectedInertia;
      any_inertia = true;
    }
  }
  if (!any_inertia) return g;

  const Model& standing = options.floating_model ? *options.floating_model : model;
  const Eigen::VectorXd inertia =
      reflectedInertia(standing, firstConfiguration(standing, trajectory), options.welded_link);
  for (int j = 0; j < n; ++j) {
    if (g.damping_source[j] != GainSource::ReflectedInertia) continue;
    if (!standing.hasJoint(joints[j]))
      throw std::invalid_argument("model gains: model '" + standing.name + "' has no joint '" + joints[j] + "'");
    g.inertia[j] = inertia[standing.joints[standing.jointIndex(joints[j])].idx_v];
    g.damping[j] = 2.0 * options.damping_ratio * std::sqrt(g.stiffness[j] * g.inertia[j]);
  }
  return g;
}

std::string JointGains::summary() const {
  if (stiffness.size() == 0) return "no joints";
  const auto count = [](const std::vector<GainSource>& s, GainSource which) {
    int c = 0;
    for (GainSource x : s) c += x == which;
    return c;
  };
  std::ostringstream out;
  out << "stiffness " << gainText(stiffness.minCoeff()) << " to " << gainText(stiffness.maxCoeff())
      << " N m/rad, damping " << gainText(damping.minCoeff()) << " to " << gainText(damping.maxCoeff()) << " N m s/rad (";
  const int n = static_cast<int>(stiffness.size());
  const int k_given = count(stiffness_source, GainSource::Given), d_given = count(damping_source, GainSource::Given);
  const int k_effort = count(stiffness_source, GainSource::EffortLimit);
  const int d_inertia = count(damping_source, GainSource::ReflectedInertia);
  const int fallback = count(stiffness_source, GainSource::Fallback);
  std::string sep;
  if (k_given == n && d_given == n) {
    out << "given";
  } else {
    if (k_given) out << sep << "stiffness given for " << k_given, sep = "; ";
    if (k_effort) out << sep << "stiffness = effort / " << gainText(saturation_angle) << " rad for " << k_effort, sep = "; ";
    if (d_given) out << sep << "damping given for " << d_given, sep = "; ";
    if (d_inertia)
      out << sep << "damping ratio " << gainText(damping_ratio) << " on the reflected inertia for " << d_inertia, sep = "; ";
    if (fallback) out << sep << "fallback gains for " << fallback << " without an effort limit", sep = "; ";
    out << " of " << n << " joints";
  }
  out << ")";
  return out.str();
}

}  // namespace marmot::executor
