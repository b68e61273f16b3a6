#pragma once
// Parameters of the MARM robot model (docs/marm-model.md): the Multi-Arm Relocatable Manipulator
// of seed/marm-paper.tex, a central body (pelvis) with three identical limbs at 120 degrees.
// Lengths in metres, masses in kg, angles in rad, torques in N m. The defaults are the final
// prototype (94.4 kg, 1.47 m tall with the limbs fully extended, base 0.72 m high in the MARM
// team's start posture); docs/marm-model.md explains how each default was chosen.

#include <numbers>
#include <optional>
#include <string>
#include <vector>

namespace marmot::marm {

/// The limb designs the paper compares.
enum class MarmVariant {
  SixDofOffset,    ///< "6dof-offset": yaw-pitch-pitch-yaw-pitch-yaw, offset ankle pitch (the prototype)
  SixDofInline,    ///< "6dof-inline": the same with an in-line ankle pitch (no sideways offset)
  SevenDofOffset,  ///< "7dof-offset": an extra yaw about the thigh after the hip pitch
};
const char* toString(MarmVariant variant);
/// Parses "6dof-offset", "6dof-inline" or "7dof-offset"; throws std::invalid_argument listing them.
MarmVariant parseMarmVariant(const std::string& name);
/// Every variant, in the order above.
std::vector<MarmVariant> allMarmVariants();

/// What each joint of a limb does, in kinematic order (joint numbers start at 1).
enum class MarmJointRole { HipYaw, HipPitch, ThighYaw, Knee, WristYaw, WristPitch, DistalYaw };
const char* toString(MarmJointRole role);
/// The roles of joints 1..n of a limb: 6 for the 6-DoF variants, 7 (with ThighYaw as joint 3) for 7dof.
std::vector<MarmJointRole> limbJointRoles(MarmVariant variant);
int jointsPerLimb(MarmVariant variant);
/// The 1-based number of the joint with `role`; throws std::invalid_argument if the variant has none.
int jointNumber(MarmVariant variant, MarmJointRole role);

/// Mass presets from the paper.
enum class MarmPreset {
  Final,       ///< "final": pelvis 25.1 kg + 3 x 23.1 kg = 94.4 kg
  Breadboard,  ///< "breadboard": base 15 kg + 3 x 25 kg = 90 kg (same geometry)
};
const char* toString(MarmPreset preset);
MarmPreset parseMarmPreset(const std::string& name);

/// How a limb's mass is shared among its links (fractions, summing to 1). The 7-DoF thigh yaw
/// module comes on top (MarmParameters::thigh_yaw_module_mass).
struct MarmLimbMassShares {
  double hip_yaw = 4.6 / 23.1;      ///< link 1: hip yaw output and the hip pitch actuator
  double thigh = 5.4 / 23.1;        ///< thigh tube and the knee actuator
  double shin = 4.6 / 23.1;         ///< shin tube and the wrist yaw actuator
  double wrist_yaw = 3.0 / 23.1;    ///< wrist yaw output and the ankle pitch actuator
  double wrist_pitch = 2.9 / 23.1;  ///< ankle output link and the distal yaw actuator
  double distal_yaw = 1.4 / 23.1;   ///< distal yaw output
  double sirom = 1.2 / 23.1;        ///< the SIROM interface (link arm_<i>_TCP)
  double sum() const { return hip_yaw + thigh + shin + wrist_yaw + wrist_pitch + distal_yaw + sirom; }
};

/// The hexagonal tile payload (a regular hexagonal prism).
struct MarmTile {
  double across_flats = 1.2;  ///< side-to-side width
  double thickness = 0.2;
  double mass = 12.0;
};

struct MarmParameters {
  MarmVariant variant = MarmVariant::SixDofOffset;

  // The two design variables (axis to axis).
  double thigh_length = 0.464;  ///< hip pitch axis to knee pitch axis
  double shin_length = 0.456;   ///< knee pitch axis to wrist (ankle) pitch axis

  // Central body: a cylinder about the base z axis, base frame at its centre.
  double pelvis_radius = 0.30;
  double pelvis_height = 0.20;
  double hip_mount_radius = 0.26;  ///< hip yaw axes: this far from the base z axis, on the underside

  // Modules.
  double hip_yaw_length = 0.10;     ///< pelvis underside to the hip pitch axis, along the hip yaw axis
  double pitch_offset = 0.10;       ///< sideways offset of an offset pitch module's output link (= D_min)
  double wrist_yaw_length = 0.12;   ///< wrist yaw joint to the wrist pitch axis (the joint sits on the shin)
  double ankle_length = 0.10;       ///< wrist pitch axis to the distal yaw joint
  double distal_length = 0.25;      ///< wrist pitch axis to the SIROM face (the TCP)
  double thigh_yaw_position = 0.15; ///< 7dof: the thigh yaw joint, this far down the thigh
  double large_module_radius = 0.065;  ///< hip and knee actuators (200 N m class)
  double small_module_radius = 0.05;   ///< wrist actuators (100 N m class)
  double large_link_radius = 0.045;    ///< thigh tube
  double small_link_radius = 0.035;    ///< shin and wrist tubes
  double sirom_radius = 0.075;
  double sirom_thickness = 0.04;

  // Masses.
  double pelvis_mass = 25.1;
  double limb_mass = 23.1;  ///< per limb, shared by limb_mass_shares
  MarmLimbMassShares limb_mass_shares;
  double thigh_yaw_module_mass = 3.0;  ///< 7dof only: the extra module, added to each limb

  // Limits (ours: effort from the paper's results, velocity and position from the module design).
  double large_effort = 200.0;  ///< hip yaw, hip pitch, thigh yaw, knee
  double small_effort = 100.0;  ///< wrist yaw, wrist pitch, distal yaw
  double large_velocity = 3.0;  ///< rad/s
  double small_velocity = 5.0;  ///< rad/s
  double hip_yaw_limit = 2.0;              ///< +-
  double hip_pitch_lower = -3.0, hip_pitch_upper = 1.2;
  double thigh_yaw_limit = std::numbers::pi;  ///< +-
  double knee_limit = 2.9;                 ///< +- (the offset modules fold both ways)
  double wrist_yaw_limit = std::numbers::pi;  ///< +-
  double wrist_pitch_limit_offset = 2.6;   ///< +-, offset ankle (folds past the shin)
  double wrist_pitch_limit_inline = 1.8;   ///< +-, in-line ankle (less foldable)
  double distal_yaw_limit = std::numbers::pi;  ///< +-

  /// The tile, rigidly attached to arm_<tile_on_arm>_TCP (1..3); none when empty.
  std::optional<int> tile_on_arm;
  MarmTile tile;

  /// The final prototype (the defaults) / the breadboard masses, for a variant.
  static MarmParameters preset(MarmPreset preset, MarmVariant variant = MarmVariant::SixDofOffset);

  /// The sideways offset of the wrist pitch module: pitch_offset, or 0 for the in-line ankle.
  double wristPitchOffset() const;
  /// Mass of one limb (limb_mass, plus the thigh yaw module for 7dof).
  double limbTotalMass() const;
  /// Mass of the whole robot, tile included.
  double totalMass() const;

  /// Throws std::invalid_argument naming the first parameter at fault (non-positive or non-finite
  /// lengths and masses, shares not summing to 1, geometry that does not fit, tile arm not 1..3).
  void validate() const;
};

}  // namespace marmot::marm
