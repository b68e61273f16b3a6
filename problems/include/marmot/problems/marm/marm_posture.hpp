#pragma once
// Named MARM configurations: the MARM team's start posture (their Horizon scripts: hip pitch -1.9,
// knee -2.3, wrist pitch -0.4 rad on every limb, base 0.72 m above the ground) and the fully
// extended pose. With marmot's joint signs (docs/marm-model.md) the start posture has every SIROM
// axis exactly vertical, pointing down.

#include "marmot/dynamics/model.hpp"
#include "marmot/problems/marm/marm_parameters.hpp"

namespace marmot::marm {

inline constexpr double kStandingHipPitch = -1.9;
inline constexpr double kStandingKnee = -2.3;
inline constexpr double kStandingWristPitch = -0.4;
/// The base height of the MARM team's start posture.
inline constexpr double kNominalBaseHeight = 0.72;

/// q of `model` (built by marmModel for `variant`) with every limb in the start posture, the other
/// limb joints at 0. With a free-flyer root the base is level at (0, 0, base_height); without one,
/// base_height is ignored. Throws std::out_of_range if `model` lacks a MARM joint.
VecX<double> standingConfiguration(const Model& model, MarmVariant variant, double base_height);

/// The base height at which the start posture puts the TCPs on z = 0 (forward kinematics).
double standingBaseHeight(const Model& model, MarmVariant variant);

/// q with every joint at 0 (every limb hanging straight down) and the base at `base_height`.
VecX<double> extendedConfiguration(const Model& model, double base_height);

}  // namespace marmot::marm
