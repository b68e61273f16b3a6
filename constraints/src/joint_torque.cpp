#include "marmot/constraints/joint_torque.hpp"

#include <limits>
#include <stdexcept>

#include "marmot/dynamics/rnea.hpp"

namespace marmot::constraints {

namespace {

std::vector<Contact> localWrenches(const std::vector<std::string>& frames) {
  std::vector<Contact> out;
  for (const std::string& f : frames) out.push_back({f, ContactType::Wrench, ReferenceFrame::Local});
  return out;
}

}  // namespace

JointTorque::JointTorque(std::shared_ptr<const Model> model, StateLayout layout, TorqueMode mode,
                         const std::vector<Contact>& contacts)
    : ModelTerm(std::move(model), layout), mode_(mode) {
  for (const Contact& c : contacts) {
    contacts_.push_back(model_->frameIndex(c.frame));
    if (c.type == ContactType::Force && c.reference == ReferenceFrame::World)
      throw std::invalid_argument("JointTorque: the force at '" + c.frame +
                                  "' acts through the frame's origin: give it in Local or LocalWorldAligned axes "
                                  "(World means a wrench about the world origin)");
    types_.push_back(c.type);
    references_.push_back(c.reference);
  }
  if (mode == TorqueMode::Dynamic && layout == StateLayout::Configuration)
    throw std::invalid_argument("JointTorque: the dynamic mode needs a (q, v) state (StateLayout::ConfigurationVelocity)");
}

JointTorque::JointTorque(std::shared_ptr<const Model> model, StateLayout layout, TorqueMode mode,
                         const std::vector<std::string>& contact_frames)
    : JointTorque(std::move(model), layout, mode, localWrenches(contact_frames)) {}

template <class S>
void JointTorque::eval(const ocp::TermArgs<S>& in, Eigen::Ref<VecX<S>> out) const {
  if (static_cast<int>(in.size()) != numArguments())
    throw std::invalid_argument("JointTorque: " + std::to_string(in.size()) + " arguments, expected " +
                                std::to_string(numArguments()));
  const VecX<S> q = configurationOf(in[0], "JointTorque");
  const VecX<S> v = velocityOf(in[0], "JointTorque");
  int next = 1;
  VecX<S> a = VecX<S>::Zero(model_->nv);
  if (mode_ == TorqueMode::Dynamic) {
    if (in[1].size() != model_->nv)
      throw std::invalid_argument("JointTorque: acceleration argument has size " + std::to_string(in[1].size()) +
                                  ", expected nv = " + std::to_string(model_->nv));
    a = in[1];
    next = 2;
  }
  std::vector<FrameWrench<S>> wrenches(contacts_.size());
  for (std::size_t c = 0; c < contacts_.size(); ++c) {
    const VecX<S>& w = in[next + c];
    const bool wrench = types_[c] == ContactType::Wrench;
    if (w.size() != contactSize(c))
      throw std::invalid_argument(std::string("JointTorque: ") + (wrench ? "wrench" : "force") + " at '" +
                                  model_->frames[contacts_[c]].name + "' has size " + std::to_string(w.size()) +
                                  ", expected " + std::to_string(contactSize(c)));
    const Vec3<S> moment = wrench ? Vec3<S>(w.template tail<3>()) : Vec3<S>::Zero();
    wrenches[c] = FrameWrench<S>{contacts_[c], Force<S>(w.template head<3>(), moment), references_[c]};
  }
  auto data = pool<S>().acquire();
  out = rnea<S>(*model_, *data, q, v, a, wrenches);
}

void JointTorque::evaluate(const ocp::TermArgs<double>& in, Eigen::Ref<VecX<double>> out) const { eval(in, out); }
void JointTorque::evaluate(const ocp::TermArgs<Jet>& in, Eigen::Ref<VecX<Jet>> out) const { eval(in, out); }

std::vector<int> JointTorque::unactuatedRows() const {
  std::vector<int> rows;
  for (const Joint& j : model_->joints)
    if (j.type == JointType::FreeFlyer)
      for (int k = 0; k < 6; ++k) rows.push_back(j.idx_v + k);
  return rows;
}

VecX<double> JointTorque::upperBounds(double scale) const {
  VecX<double> ub = model_->effort_limit * scale;
  for (int r : unactuatedRows()) ub[r] = 0.0;
  return ub;
}

VecX<double> JointTorque::lowerBounds(double scale) const { return -upperBounds(scale); }

}  // namespace marmot::constraints
