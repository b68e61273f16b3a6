#pragma once
// The MARM robot as a URDF, generated from MarmParameters (docs/marm-model.md has the full
// description: frames, zero configuration, joint signs, limits, geometry and masses).
//
//   marmot::marm::MarmParameters p = marmot::marm::MarmParameters::preset(MarmPreset::Final);
//   p.thigh_length = 0.5;
//   std::string xml = marmot::marm::marmUrdf(p);        // write it, or
//   marmot::Model model = marmot::marm::marmModel(p);  // build it (floating base)
//
// Names: base link "pelvis"; limb i = 1, 2, 3 is mounted at yaw 120 deg * (i - 1) about the base
// z axis; its joints are arm_<i>_joint_<k> and links arm_<i>_link_<k>, k = 1..6 (1..7 for
// 7dof-offset), in kinematic order; arm_<i>_TCP is the SIROM interface face, z along the
// approach axis pointing out of the limb. The optional tile is link "tile" on joint "tile_joint".

#include <string>

#include "marmot/dynamics/model.hpp"
#include "marmot/problems/marm/marm_parameters.hpp"

namespace marmot::marm {

inline constexpr int kMarmArms = 3;
inline constexpr const char* kMarmBaseLink = "pelvis";
inline constexpr const char* kMarmTileLink = "tile";
inline constexpr const char* kMarmTileJoint = "tile_joint";

/// "arm_<arm>_joint_<joint>", "arm_<arm>_link_<link>", "arm_<arm>_TCP". Throw std::invalid_argument
/// for an arm outside 1..3 or a non-positive joint/link number.
std::string marmJointName(int arm, int joint);
std::string marmLinkName(int arm, int link);
std::string marmTcpFrame(int arm);
/// The yaw of limb `arm` about the base z axis: 2 pi (arm - 1) / 3.
double marmLimbYaw(int arm);

/// The URDF text (robot name "marm"). Validates `parameters` first (std::invalid_argument).
/// Numbers are written in their shortest round-trip form: parsing gives back the same doubles.
std::string marmUrdf(const MarmParameters& parameters);

/// marmUrdf built into a Model (strict: any warning is an error). With floating_base, a free-flyer
/// "root_joint" carries the pelvis (q = x, y, z, qx, qy, qz, qw, then the limb joints).
Model marmModel(const MarmParameters& parameters, bool floating_base = true);

}  // namespace marmot::marm
