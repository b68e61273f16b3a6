#pragma once
// Load limits of a SIROM latching interface, on the wrench w = (f, n) the environment applies to the
// robot at the interface, in the interface frame (z along the approach axis, pointing out of the
// limb towards the socket):
//
//   axial force      f_z          compression (f_z < 0: the socket pushes back) <= compression,
//                                 tension (f_z > 0) <= tension
//   radial force     |f_xy|       <= radial
//   axial torque     |n_z|        <= axial_torque
//   bending moment   |n_xy|       <= bending
//
// Output (normalised so that every row is within [-1, 1] or [0, 1] at the limits, and smooth):
//   r = ( f_z / compression-or-tension scale,  (f_x^2 + f_y^2) / radial^2,
//         n_z / axial_torque,                   (n_x^2 + n_y^2) / bending^2 )
// with bounds lowerBounds() <= r <= upperBounds(). Argument: (w) of size 6.

#include "marmot/ocp/term.hpp"

namespace marmot::constraints {

struct SiromLimits {
  double compression = 5000.0;  ///< N (paper)
  double tension = 5000.0;      ///< N (ours: the paper gives one axial figure)
  double radial = 5000.0;       ///< N (paper)
  double axial_torque = 420.0;  ///< N m (paper)
  double bending = 150.0;       ///< N m (paper)
  /// Every limit times `factor` (e.g. 0.97 keeps 3 % for loads the limits must also cover).
  SiromLimits scaled(double factor) const {
    return {compression * factor, tension * factor, radial * factor, axial_torque * factor, bending * factor};
  }
};

class SiromWrenchLimit final : public ocp::TermFunction {
 public:
  /// Throws std::invalid_argument if a limit is not positive.
  explicit SiromWrenchLimit(SiromLimits limits = {});
  int outputSize() const override { return 4; }
  void evaluate(const ocp::TermArgs<double>& in, Eigen::Ref<VecX<double>> out) const override;
  void evaluate(const ocp::TermArgs<Jet>& in, Eigen::Ref<VecX<Jet>> out) const override;
  VecX<double> lowerBounds() const;
  VecX<double> upperBounds() const;
  const SiromLimits& limits() const { return limits_; }
  /// Usage of each limit (1 = at the limit): axial, radial, axial torque, bending, for a wrench.
  Eigen::Vector4d usage(const Vec6<double>& w) const;

 private:
  template <class S>
  void eval(const ocp::TermArgs<S>& in, Eigen::Ref<VecX<S>> out) const;
  SiromLimits limits_;
  double axial_scale_;
};

}  // namespace marmot::constraints
