#pragma once
// Joint torques through inverse dynamics with contact wrenches, for torque limits and static or
// dynamic equilibrium of a floating base:
//
//   tau = RNEA(q, v, a) - sum_c J_c(q)^T w_c        (dim nv)
//
// where w_c = (f, n) is the wrench the environment applies to the robot at contact frame c — for
// MARM the SIROM interface frame `arm_i_TCP`, a 6D wrench in that frame (Local: its axes, moment
// about its origin); for a point foot a 3D force f through the frame's origin (w_c = (f, 0)),
// in the frame's axes (Local) or the world's (LocalWorldAligned, as friction cones on flat ground
// want it). See Contact. The floating-base rows of tau (a free-flyer root) are the wrench no
// actuator can produce: they must vanish (underactuation), the other rows stay within the URDF
// effort limits. Units: N and N m.
//
// Arguments, in order:
//   Quasi-static:  (x, w_1, ..., w_nc)       v = a = 0
//   Dynamic:       (x, a, w_1, ..., w_nc)    v from x = (q, v), a of size nv
// with w_c of size 6 (ContactType::Wrench) or 3 (ContactType::Force).
// x is q (StateLayout::Configuration) or (q, v) (StateLayout::ConfigurationVelocity).

#include <string>
#include <vector>

#include "marmot/constraints/model_term.hpp"

namespace marmot::constraints {

enum class TorqueMode { QuasiStatic, Dynamic };

/// What a contact transmits.
enum class ContactType {
  Wrench,  ///< a 6D wrench (f, n): a latched interface, a flat foot; argument of size 6
  Force,   ///< a 3D force through the frame's origin: a point foot, a fingertip; argument of size 3
};

/// A contact of JointTorque: its frame, what it transmits, and the axes its argument is expressed
/// in: ReferenceFrame::Local (the frame's) or LocalWorldAligned (the world's; the moment of a
/// wrench still about the frame's origin). World (about the world origin) is accepted for a
/// wrench only.
struct Contact {
  std::string frame;
  ContactType type = ContactType::Wrench;
  ReferenceFrame reference = ReferenceFrame::Local;
};

class JointTorque final : public ModelTerm {
 public:
  /// Throws std::out_of_range naming an unknown contact frame.
  JointTorque(std::shared_ptr<const Model> model, StateLayout layout, TorqueMode mode,
              const std::vector<Contact>& contacts);
  /// 6D wrenches in the frames' own axes (Local) at `contact_frames`.
  JointTorque(std::shared_ptr<const Model> model, StateLayout layout, TorqueMode mode,
              const std::vector<std::string>& contact_frames);

  int outputSize() const override { return model_->nv; }
  void evaluate(const ocp::TermArgs<double>& in, Eigen::Ref<VecX<double>> out) const override;
  void evaluate(const ocp::TermArgs<Jet>& in, Eigen::Ref<VecX<Jet>> out) const override;

  int numArguments() const { return 1 + (mode_ == TorqueMode::Dynamic ? 1 : 0) + static_cast<int>(contacts_.size()); }
  /// Size of contact c's argument: 6 for a wrench, 3 for a force.
  int contactSize(std::size_t c) const { return types_.at(c) == ContactType::Wrench ? 6 : 3; }
  /// Bounds for a torque-limit constraint: 0 on free-flyer rows, -+effort on the others (a joint
  /// without an effort limit is unbounded). `scale` multiplies the efforts (1 = URDF limits).
  VecX<double> lowerBounds(double scale = 1.0) const;
  VecX<double> upperBounds(double scale = 1.0) const;
  /// Rows of the free-flyer (unactuated) degrees of freedom.
  std::vector<int> unactuatedRows() const;

 private:
  template <class S>
  void eval(const ocp::TermArgs<S>& in, Eigen::Ref<VecX<S>> out) const;
  TorqueMode mode_;
  std::vector<FrameIndex> contacts_;
  std::vector<ContactType> types_;
  std::vector<ReferenceFrame> references_;
};

}  // namespace marmot::constraints
