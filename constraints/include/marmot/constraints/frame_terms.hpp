#pragma once
// Terms on the placement of a frame (forward kinematics), all with one state argument x (q or
// (q, v), see StateLayout):
//
//   FrameTarget     position p_f - p*, orientation, or approach axis of frame f against a target
//                   placement oM* (contact locks at a socket, end-effector targets).
//   FrameHeight     the world z of the frame origin (ground clearance: FrameHeight >= h).
//   FrameTilt       the world z component of the frame's z axis, cos(tilt) (base kept level:
//                   FrameTilt >= cos(theta_max)).
//   FrameLevel      the world x and y components of the frame's z axis (zero when level): the
//                   same tilt as a least-squares cost.
//
// Orientation errors use e = vee(R_err - R_err^T) / (1 + cos theta) with R_err = R*^T R_f, i.e.
// 2 tan(theta / 2) times the rotation axis in the target frame. Axis errors are the x and y
// components, in the target frame, of the frame's z axis, times 2 / (1 + z_z): 2 tan(theta / 2)
// along the tilt direction, theta the angle between the two z axes (the SIROM approach axis
// pointing into the socket). Both are smooth, equal to the first order to sin(theta) near the
// target, and zero ONLY there: sin(theta) alone also vanishes for a frame turned by pi (an
// approach axis pointing out of the socket), which let solvers end on flipped wrists.

#include <string>

#include "marmot/constraints/model_term.hpp"

namespace marmot::constraints {

enum class TargetMode {
  Pose,          ///< position (3) and orientation (3)
  Position,      ///< position (3)
  PositionAxis,  ///< position (3) and approach axis (2)
  Axis,          ///< approach axis (2)
  Orientation,   ///< orientation (3)
};
int targetOutputSize(TargetMode mode);

/// What the four terms share: forward kinematics at the configuration of the state argument, then
/// Derived::fromPlacement(oMf, out) on the frame's world placement (instantiated in the .cpp for
/// the terms below).
template <class Derived>
class FramePlacementTerm : public ModelTerm {
 public:
  /// Throws std::out_of_range naming an unknown frame.
  FramePlacementTerm(std::shared_ptr<const Model> model, StateLayout layout, const std::string& frame,
                     const char* term_name);
  void evaluate(const ocp::TermArgs<double>& in, Eigen::Ref<VecX<double>> out) const override;
  void evaluate(const ocp::TermArgs<Jet>& in, Eigen::Ref<VecX<Jet>> out) const override;

 protected:
  FrameIndex frame_;

 private:
  template <class S>
  void eval(const ocp::TermArgs<S>& in, Eigen::Ref<VecX<S>> out) const;
  const char* term_name_;
};

class FrameTarget final : public FramePlacementTerm<FrameTarget> {
 public:
  FrameTarget(std::shared_ptr<const Model> model, StateLayout layout, const std::string& frame, const SE3<double>& target,
              TargetMode mode);
  int outputSize() const override { return targetOutputSize(mode_); }
  const SE3<double>& target() const { return target_; }
  template <class S>
  void fromPlacement(const SE3<S>& oMf, Eigen::Ref<VecX<S>> out) const;

 private:
  SE3<double> target_;
  TargetMode mode_;
};

class FrameHeight final : public FramePlacementTerm<FrameHeight> {
 public:
  FrameHeight(std::shared_ptr<const Model> model, StateLayout layout, const std::string& frame);
  int outputSize() const override { return 1; }
  template <class S>
  void fromPlacement(const SE3<S>& oMf, Eigen::Ref<VecX<S>> out) const;
};

class FrameTilt final : public FramePlacementTerm<FrameTilt> {
 public:
  FrameTilt(std::shared_ptr<const Model> model, StateLayout layout, const std::string& frame);
  int outputSize() const override { return 1; }
  /// Bounds for tilt <= max_tilt (radians, in [0, pi]).
  static VecX<double> lowerBounds(double max_tilt);
  static VecX<double> upperBounds();
  template <class S>
  void fromPlacement(const SE3<S>& oMf, Eigen::Ref<VecX<S>> out) const;
};

class FrameLevel final : public FramePlacementTerm<FrameLevel> {
 public:
  FrameLevel(std::shared_ptr<const Model> model, StateLayout layout, const std::string& frame);
  int outputSize() const override { return 2; }
  template <class S>
  void fromPlacement(const SE3<S>& oMf, Eigen::Ref<VecX<S>> out) const;
};

extern template class FramePlacementTerm<FrameTarget>;
extern template class FramePlacementTerm<FrameHeight>;
extern template class FramePlacementTerm<FrameTilt>;
extern template class FramePlacementTerm<FrameLevel>;

}  // namespace marmot::constraints
