#include "marmot/problems/marm/marm_parameters.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace marmot::marm {
namespace {

struct VariantName {
  MarmVariant variant;
  const char* name;
};
constexpr VariantName kVariantNames[] = {
    {MarmVariant::SixDofOffset, "6dof-offset"},
    {MarmVariant::SixDofInline, "6dof-inline"},
    {MarmVariant::SevenDofOffset, "7dof-offset"},
};

std::string number(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

void requirePositive(const char* name, double value) {
  if (!std::isfinite(value) || !(value > 0.0))
    throw std::invalid_argument("MARM parameter " + std::string(name) + " must be positive and finite, got " +
                                number(value));
}

/// Lengths and radii: positive, and at most 100 m (beyond, the generated inertias overflow: a
/// 1e300 m thigh gave "-nan" moments in the URDF).
void requireLength(const char* name, double value) {
  requirePositive(name, value);
  constexpr double kMaxLength = 100.0;
  if (value > kMaxLength)
    throw std::invalid_argument("MARM parameter " + std::string(name) + " must be at most " + number(kMaxLength) +
                                " m, got " + number(value));
}

void requireLess(const char* small_name, double small, const char* large_name, double large) {
  if (!(small < large))
    throw std::invalid_argument("MARM parameter " + std::string(small_name) + " (" + number(small) +
                                ") must be smaller than " + large_name + " (" + number(large) + ")");
}

}  // namespace

const char* toString(MarmVariant variant) {
  for (const VariantName& v : kVariantNames)
    if (v.variant == variant) return v.name;
  return "unknown";
}

MarmVariant parseMarmVariant(const std::string& name) {
  for (const VariantName& v : kVariantNames)
    if (name == v.name) return v.variant;
  throw std::invalid_argument("unknown MARM variant '" + name + "' (expected 6dof-offset, 6dof-inline or 7dof-offset)");
}

std::vector<MarmVariant> allMarmVariants() {
  return {MarmVariant::SixDofOffset, MarmVariant::SixDofInline, MarmVariant::SevenDofOffset};
}

const char* toString(MarmJointRole role) {
  switch (role) {
    case MarmJointRole::HipYaw: return "hip yaw";
    case MarmJointRole::HipPitch: return "hip pitch";
    case MarmJointRole::ThighYaw: return "thigh yaw";
    case MarmJointRole::Knee: return "knee pitch";
    case MarmJointRole::WristYaw: return "wrist yaw";
    case MarmJointRole::WristPitch: return "wrist pitch";
    case MarmJointRole::DistalYaw: return "distal yaw";
  }
  return "unknown";
}

std::vector<MarmJointRole> limbJointRoles(MarmVariant variant) {
  using R = MarmJointRole;
  if (variant == MarmVariant::SevenDofOffset)
    return {R::HipYaw, R::HipPitch, R::ThighYaw, R::Knee, R::WristYaw, R::WristPitch, R::DistalYaw};
  return {R::HipYaw, R::HipPitch, R::Knee, R::WristYaw, R::WristPitch, R::DistalYaw};
}

int jointsPerLimb(MarmVariant variant) { return static_cast<int>(limbJointRoles(variant).size()); }

int jointNumber(MarmVariant variant, MarmJointRole role) {
  const std::vector<MarmJointRole> roles = limbJointRoles(variant);
  for (std::size_t k = 0; k < roles.size(); ++k)
    if (roles[k] == role) return static_cast<int>(k) + 1;
  throw std::invalid_argument(std::string("the MARM variant ") + toString(variant) + " has no " + toString(role) +
                              " joint");
}

const char* toString(MarmPreset preset) { return preset == MarmPreset::Final ? "final" : "breadboard"; }

MarmPreset parseMarmPreset(const std::string& name) {
  if (name == "final") return MarmPreset::Final;
  if (name == "breadboard") return MarmPreset::Breadboard;
  throw std::invalid_argument("unknown MARM preset '" + name + "' (expected final or breadboard)");
}

MarmParameters MarmParameters::preset(MarmPreset preset, MarmVariant variant) {
  MarmParameters p;
  p.variant = variant;
  if (preset == MarmPreset::Breadboard) {  // paper section II: 15 kg base, 25 kg per limb
    p.pelvis_mass = 15.0;
    p.limb_mass = 25.0;
  }
  return p;
}

double MarmParameters::wristPitchOffset() const {
  return variant == MarmVariant::SixDofInline ? 0.0 : pitch_offset;
}

double MarmParameters::limbTotalMass() const {
  return limb_mass + (variant == MarmVariant::SevenDofOffset ? thigh_yaw_module_mass : 0.0);
}

double MarmParameters::totalMass() const {
  return pelvis_mass + 3.0 * limbTotalMass() + (tile_on_arm ? tile.mass : 0.0);
}

void MarmParameters::validate() const {
  requireLength("thigh_length", thigh_length);
  requireLength("shin_length", shin_length);
  requireLength("pelvis_radius", pelvis_radius);
  requireLength("pelvis_height", pelvis_height);
  requireLength("hip_mount_radius", hip_mount_radius);
  requireLength("hip_yaw_length", hip_yaw_length);
  requireLength("pitch_offset", pitch_offset);
  requireLength("wrist_yaw_length", wrist_yaw_length);
  requireLength("ankle_length", ankle_length);
  requireLength("distal_length", distal_length);
  requireLength("large_module_radius", large_module_radius);
  requireLength("small_module_radius", small_module_radius);
  requireLength("large_link_radius", large_link_radius);
  requireLength("small_link_radius", small_link_radius);
  requireLength("sirom_radius", sirom_radius);
  requireLength("sirom_thickness", sirom_thickness);
  requirePositive("pelvis_mass", pelvis_mass);
  requirePositive("limb_mass", limb_mass);
  const MarmLimbMassShares& s = limb_mass_shares;
  for (const auto& [name, share] : {std::pair{"limb_mass_shares.hip_yaw", s.hip_yaw}, {"limb_mass_shares.thigh", s.thigh},
                                    {"limb_mass_shares.shin", s.shin}, {"limb_mass_shares.wrist_yaw", s.wrist_yaw},
                                    {"limb_mass_shares.wrist_pitch", s.wrist_pitch},
                                    {"limb_mass_shares.distal_yaw", s.distal_yaw}, {"limb_mass_shares.sirom", s.sirom}})
    requirePositive(name, share);
  if (std::abs(s.sum() - 1.0) > 1e-9)
    throw std::invalid_argument("MARM parameter limb_mass_shares must sum to 1, they sum to " + number(s.sum()));
  requirePositive("large_effort", large_effort);
  requirePositive("small_effort", small_effort);
  requirePositive("large_velocity", large_velocity);
  requirePositive("small_velocity", small_velocity);
  for (const auto& [name, limit] :
       {std::pair{"hip_yaw_limit", hip_yaw_limit}, {"thigh_yaw_limit", thigh_yaw_limit}, {"knee_limit", knee_limit},
        {"wrist_yaw_limit", wrist_yaw_limit}, {"wrist_pitch_limit_offset", wrist_pitch_limit_offset},
        {"wrist_pitch_limit_inline", wrist_pitch_limit_inline}, {"distal_yaw_limit", distal_yaw_limit}})
    requirePositive(name, limit);
  if (!std::isfinite(hip_pitch_lower) || !std::isfinite(hip_pitch_upper))
    throw std::invalid_argument("MARM parameters hip_pitch_lower and hip_pitch_upper must be finite");
  requireLess("hip_pitch_lower", hip_pitch_lower, "hip_pitch_upper", hip_pitch_upper);

  // Geometry that must fit together.
  requireLess("hip_mount_radius", hip_mount_radius, "pelvis_radius", pelvis_radius);
  requireLess("wrist_yaw_length", wrist_yaw_length, "shin_length", shin_length);
  requireLess("ankle_length", ankle_length, "distal_length - sirom_thickness", distal_length - sirom_thickness);
  requireLess("large_link_radius", large_link_radius, "large_module_radius", large_module_radius + 1e-12);
  requireLess("small_link_radius", small_link_radius, "small_module_radius", small_module_radius + 1e-12);
  if (variant == MarmVariant::SevenDofOffset) {
    requirePositive("thigh_yaw_position", thigh_yaw_position);
    requireLess("thigh_yaw_position", thigh_yaw_position, "thigh_length", thigh_length);
    requirePositive("thigh_yaw_module_mass", thigh_yaw_module_mass);
  }
  if (tile_on_arm) {
    if (*tile_on_arm < 1 || *tile_on_arm > 3)
      throw std::invalid_argument("MARM tile_on_arm must be 1, 2 or 3, got " + std::to_string(*tile_on_arm));
    requireLength("tile.across_flats", tile.across_flats);
    requireLength("tile.thickness", tile.thickness);
    requirePositive("tile.mass", tile.mass);
  }
}

}  // namespace marmot::marm
