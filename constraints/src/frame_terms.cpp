#include "marmot/constraints/frame_terms.hpp"

#include <algorithm>
#include <cmath>

#include "marmot/dynamics/kinematics.hpp"

namespace marmot::constraints {

int targetOutputSize(TargetMode mode) {
  switch (mode) {
    case TargetMode::Pose: return 6;
    case TargetMode::Position: return 3;
    case TargetMode::PositionAxis: return 5;
    case TargetMode::Axis: return 2;
    case TargetMode::Orientation: return 3;
  }
  return 0;
}

namespace {
// 1 + cos(theta) is floored here: an exact flip (theta = pi, where the direction of the error is
// undefined) gives a finite value instead of 0 / 0.
constexpr double kFlipGuard = 1e-12;
}  // namespace

template <class Derived>
FramePlacementTerm<Derived>::FramePlacementTerm(std::shared_ptr<const Model> model, StateLayout layout,
                                                const std::string& frame, const char* term_name)
    : ModelTerm(std::move(model), layout), frame_(model_->frameIndex(frame)), term_name_(term_name) {}

template <class Derived>
template <class S>
void FramePlacementTerm<Derived>::eval(const ocp::TermArgs<S>& in, Eigen::Ref<VecX<S>> out) const {
  auto data = this->template pool<S>().acquire();
  forwardKinematics<S>(*model_, *data, configurationOf(in[0], term_name_));
  static_cast<const Derived&>(*this).fromPlacement(framePlacement<S>(*model_, *data, frame_), out);
}

template <class Derived>
void FramePlacementTerm<Derived>::evaluate(const ocp::TermArgs<double>& in, Eigen::Ref<VecX<double>> out) const {
  eval(in, out);
}
template <class Derived>
void FramePlacementTerm<Derived>::evaluate(const ocp::TermArgs<Jet>& in, Eigen::Ref<VecX<Jet>> out) const {
  eval(in, out);
}

FrameTarget::FrameTarget(std::shared_ptr<const Model> model, StateLayout layout, const std::string& frame,
                         const SE3<double>& target, TargetMode mode)
    : FramePlacementTerm(std::move(model), layout, frame, "FrameTarget"), target_(target), mode_(mode) {
  // A sheared or scaled "rotation" would be met by a different orientation than the one meant.
  const double orthogonality = (target.R.transpose() * target.R - Mat3<double>::Identity()).cwiseAbs().maxCoeff();
  if (!target.R.allFinite() || !target.p.allFinite() || orthogonality > 1e-9 || target.R.determinant() < 0.0)
    throw std::invalid_argument("FrameTarget '" + frame + "': the target is not a rigid placement (|RᵀR - I| = " +
                                std::to_string(orthogonality) + ", det R = " + std::to_string(target.R.determinant()) +
                                ", or a non-finite entry)");
}

template <class S>
void FrameTarget::fromPlacement(const SE3<S>& oMf, Eigen::Ref<VecX<S>> out) const {
  const SE3<S> target = target_.cast<S>();
  int row = 0;
  if (mode_ == TargetMode::Pose || mode_ == TargetMode::Position || mode_ == TargetMode::PositionAxis) {
    out.template segment<3>(0) = oMf.p - target.p;
    row = 3;
  }
  const Mat3<S> Rerr = target.R.transpose() * oMf.R;
  // sin(theta) alone also vanishes at theta = pi (a flipped frame, an axis pointing the wrong way);
  // the factor 2 / (1 + cos theta) makes the error 2 tan(theta / 2): zero only at the target,
  // unchanged to first order there, growing without bound towards the flip.
  if (mode_ == TargetMode::Pose || mode_ == TargetMode::Orientation) {
    const S k = S(1) / std::max(S(0.5) * (Rerr(0, 0) + Rerr(1, 1) + Rerr(2, 2) - S(1)) + S(1), S(kFlipGuard));
    out[row + 0] = k * (Rerr(2, 1) - Rerr(1, 2));
    out[row + 1] = k * (Rerr(0, 2) - Rerr(2, 0));
    out[row + 2] = k * (Rerr(1, 0) - Rerr(0, 1));
  } else if (mode_ == TargetMode::PositionAxis || mode_ == TargetMode::Axis) {
    const S k = S(2) / std::max(S(1) + Rerr(2, 2), S(kFlipGuard));
    out[row + 0] = k * Rerr(0, 2);
    out[row + 1] = k * Rerr(1, 2);
  }
}

FrameHeight::FrameHeight(std::shared_ptr<const Model> model, StateLayout layout, const std::string& frame)
    : FramePlacementTerm(std::move(model), layout, frame, "FrameHeight") {}

template <class S>
void FrameHeight::fromPlacement(const SE3<S>& oMf, Eigen::Ref<VecX<S>> out) const {
  out[0] = oMf.p.z();
}

FrameTilt::FrameTilt(std::shared_ptr<const Model> model, StateLayout layout, const std::string& frame)
    : FramePlacementTerm(std::move(model), layout, frame, "FrameTilt") {}

template <class S>
void FrameTilt::fromPlacement(const SE3<S>& oMf, Eigen::Ref<VecX<S>> out) const {
  out[0] = oMf.R(2, 2);
}

VecX<double> FrameTilt::lowerBounds(double max_tilt) {
  if (!(max_tilt >= 0.0) || max_tilt > M_PI)
    throw std::invalid_argument("FrameTilt: max_tilt must be in [0, pi] rad, got " + std::to_string(max_tilt));
  return VecX<double>::Constant(1, std::cos(max_tilt));
}
VecX<double> FrameTilt::upperBounds() { return VecX<double>::Constant(1, 1.0); }

FrameLevel::FrameLevel(std::shared_ptr<const Model> model, StateLayout layout, const std::string& frame)
    : FramePlacementTerm(std::move(model), layout, frame, "FrameLevel") {}

template <class S>
void FrameLevel::fromPlacement(const SE3<S>& oMf, Eigen::Ref<VecX<S>> out) const {
  out[0] = oMf.R(0, 2);
  out[1] = oMf.R(1, 2);
}

template class FramePlacementTerm<FrameTarget>;
template class FramePlacementTerm<FrameHeight>;
template class FramePlacementTerm<FrameTilt>;
template class FramePlacementTerm<FrameLevel>;

}  // namespace marmot::constraints
