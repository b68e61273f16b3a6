// The MARM URDF: the pelvis, three limbs built by limbSegments(), the optional tile.
//
// Frames (docs/marm-model.md): every link frame of limb i has, at q = 0, the axes of the limb
// frame L_i = base rotated by Rz(yaw_i): x radially outward, z up, y = z x x (tangential). At q = 0
// each limb hangs straight down (the 1.47 m "fully extended" pose). Pitch joints turn about +y
// (hip, wrist) or -y (knee: its module is mounted flipped), so that negative hip pitch swings the
// thigh outward and up and negative knee pitch swings the shin back down: the MARM team's start
// posture (hip -1.9, knee -2.3, wrist -0.4) is then a stance with the SIROM axis exactly vertical
// (-1.9 - (-2.3) + (-0.4) = 0). Yaw joints turn about +z of their link frame, the limb's
// longitudinal axis at q = 0.
#include "marmot/problems/marm/marm_urdf.hpp"

#include <cmath>
#include <numbers>
#include <stdexcept>

#include "marmot/dynamics/urdf.hpp"
#include "urdf_writer.hpp"

namespace marmot::marm {
namespace {

using detail::JointSpec;
using detail::LinkSpec;
using detail::Solid;
constexpr int X = 0, Y = 1, Z = 2;

void requireArm(int arm) {
  if (arm < 1 || arm > kMarmArms)
    throw std::invalid_argument("MARM arm number must be 1, 2 or 3, got " + std::to_string(arm));
}

struct Segment {
  JointSpec joint;
  LinkSpec link;
};

JointSpec revolute(MarmJointRole role, const MarmParameters& p, const Vec3<double>& xyz, const Vec3<double>& axis) {
  JointSpec j;
  j.type = "revolute";
  j.xyz = xyz;
  j.axis = axis;
  const bool large = role == MarmJointRole::HipYaw || role == MarmJointRole::HipPitch ||
                     role == MarmJointRole::ThighYaw || role == MarmJointRole::Knee;
  j.effort = large ? p.large_effort : p.small_effort;
  j.velocity = large ? p.large_velocity : p.small_velocity;
  double limit = 0.0;
  switch (role) {
    case MarmJointRole::HipYaw: limit = p.hip_yaw_limit; break;
    case MarmJointRole::HipPitch: break;
    case MarmJointRole::ThighYaw: limit = p.thigh_yaw_limit; break;
    case MarmJointRole::Knee: limit = p.knee_limit; break;
    case MarmJointRole::WristYaw: limit = p.wrist_yaw_limit; break;
    case MarmJointRole::WristPitch:
      limit = p.variant == MarmVariant::SixDofInline ? p.wrist_pitch_limit_inline : p.wrist_pitch_limit_offset;
      break;
    case MarmJointRole::DistalYaw: limit = p.distal_yaw_limit; break;
  }
  j.lower = role == MarmJointRole::HipPitch ? p.hip_pitch_lower : -limit;
  j.upper = role == MarmJointRole::HipPitch ? p.hip_pitch_upper : limit;
  return j;
}

/// The moving segments of one limb, joint 1 first; joint origins are in the parent link frame
/// (joint 1's in the limb frame L_i, placed by the caller).
std::vector<Segment> limbSegments(const MarmParameters& p) {
  const double w = p.pitch_offset, w5 = p.wristPitchOffset();
  const double hy = p.hip_yaw_length, L1 = p.thigh_length, L2 = p.shin_length;
  const double lw = p.wrist_yaw_length, la = p.ankle_length, ld = p.distal_length, ts = p.sirom_thickness;
  const double RL = p.large_module_radius, RS = p.small_module_radius;
  const double rl = p.large_link_radius, rs = p.small_link_radius;
  const MarmLimbMassShares& share = p.limb_mass_shares;
  const double m = p.limb_mass;
  const bool seven = p.variant == MarmVariant::SevenDofOffset;
  using R = MarmJointRole;
  std::vector<Segment> segments;

  // Joint 1, hip yaw; link: the hip yaw module below the pelvis and the (offset) hip pitch actuator.
  segments.push_back({revolute(R::HipYaw, p, Vec3<double>::Zero(), Vec3<double>::UnitZ()),
                      {"", m * share.hip_yaw,
                       {Solid::cylinder(Z, RL, hy, {0, 0, -hy / 2}), Solid::cylinder(Y, RL, w, {0, w / 2, -hy})},
                       "marm_dark", {}}});
  // Hip pitch; the thigh runs at y = w (the pitch module's offset output).
  const Vec3<double> hip_pitch_origin(0, 0, -hy);
  if (!seven) {
    // Thigh: tube and the flipped knee actuator, whose output (the shin) is back at y = 0.
    segments.push_back({revolute(R::HipPitch, p, hip_pitch_origin, Vec3<double>::UnitY()),
                        {"", m * share.thigh,
                         {Solid::cylinder(Z, rl, L1, {0, w, -L1 / 2}), Solid::cylinder(Y, RL, w, {0, w / 2, -L1})},
                         "marm_grey", {}}});
    segments.push_back({revolute(R::Knee, p, {0, 0, -L1}, -Vec3<double>::UnitY()), {}});
  } else {
    // Upper thigh with the thigh yaw actuator; the thigh yaw turns about the thigh's own axis (y = w).
    const double pt = p.thigh_yaw_position;
    segments.push_back({revolute(R::HipPitch, p, hip_pitch_origin, Vec3<double>::UnitY()),
                        {"", p.thigh_yaw_module_mass,
                         {Solid::cylinder(Z, rl, pt, {0, w, -pt / 2}), Solid::cylinder(Z, RL, 2 * RL, {0, w, -pt + RL})},
                         "marm_grey", {}}});
    // Lower thigh (frame on the thigh axis) with the knee actuator; the shin is back at y = 0.
    segments.push_back({revolute(R::ThighYaw, p, {0, w, -pt}, Vec3<double>::UnitZ()),
                        {"", m * share.thigh,
                         {Solid::cylinder(Z, rl, L1 - pt, {0, 0, -(L1 - pt) / 2}),
                          Solid::cylinder(Y, RL, w, {0, -w / 2, -(L1 - pt)})},
                         "marm_dark", {}}});
    segments.push_back({revolute(R::Knee, p, {0, -w, -(L1 - pt)}, -Vec3<double>::UnitY()), {}});
  }
  // Shin: tube to the wrist yaw joint and the wrist yaw actuator.
  segments.back().link = {"", m * share.shin,
                          {Solid::cylinder(Z, rs, L2 - lw, {0, 0, -(L2 - lw) / 2}),
                           Solid::cylinder(Z, RS, 2 * RS, {0, 0, -(L2 - lw) + RS})},
                          "marm_grey", {}};
  // Wrist yaw (about the shin axis); link: its output and the wrist pitch actuator, offset by w5
  // (in line: an actuator as wide as it is round, centred on the shin axis).
  const double wrist_pitch_width = w5 > 0 ? w5 : 2 * RS;
  segments.push_back({revolute(R::WristYaw, p, {0, 0, -(L2 - lw)}, Vec3<double>::UnitZ()),
                      {"", m * share.wrist_yaw,
                       {Solid::cylinder(Z, rs, lw, {0, 0, -lw / 2}),
                        Solid::cylinder(Y, RS, wrist_pitch_width, {0, w5 / 2, -lw})},
                       "marm_dark", {}}});
  // Wrist pitch; link: the ankle output at y = w5 and the distal yaw actuator.
  segments.push_back({revolute(R::WristPitch, p, {0, 0, -lw}, Vec3<double>::UnitY()),
                      {"", m * share.wrist_pitch,
                       {Solid::cylinder(Z, rs, la, {0, w5, -la / 2}), Solid::cylinder(Z, RS, 2 * RS, {0, w5, -la + RS})},
                       "marm_grey", {}}});
  // Distal yaw, about the SIROM axis; link: its output up to the SIROM's back face.
  const double distal_tube = ld - la - ts;
  segments.push_back({revolute(R::DistalYaw, p, {0, w5, -la}, Vec3<double>::UnitZ()),
                      {"", m * share.distal_yaw, {Solid::cylinder(Z, rs, distal_tube, {0, 0, -distal_tube / 2})},
                       "marm_dark", {}}});
  return segments;
}

}  // namespace

std::string marmJointName(int arm, int joint) {
  requireArm(arm);
  if (joint < 1) throw std::invalid_argument("MARM joint numbers start at 1, got " + std::to_string(joint));
  return "arm_" + std::to_string(arm) + "_joint_" + std::to_string(joint);
}

std::string marmLinkName(int arm, int link) {
  requireArm(arm);
  if (link < 1) throw std::invalid_argument("MARM link numbers start at 1, got " + std::to_string(link));
  return "arm_" + std::to_string(arm) + "_link_" + std::to_string(link);
}

std::string marmTcpFrame(int arm) {
  requireArm(arm);
  return "arm_" + std::to_string(arm) + "_TCP";
}

double marmLimbYaw(int arm) {
  requireArm(arm);
  return 2.0 * std::numbers::pi * (arm - 1) / 3.0;
}

std::string marmUrdf(const MarmParameters& p) {
  p.validate();
  std::vector<LinkSpec> links;
  std::vector<JointSpec> joints;
  links.push_back({kMarmBaseLink, p.pelvis_mass, {Solid::cylinder(Z, p.pelvis_radius, p.pelvis_height, {0, 0, 0})},
                   "marm_grey", {}});

  for (int arm = 1; arm <= kMarmArms; ++arm) {
    std::vector<Segment> segments = limbSegments(p);
    const double yaw = marmLimbYaw(arm);
    std::string parent = kMarmBaseLink;
    for (std::size_t k = 0; k < segments.size(); ++k) {
      Segment& s = segments[k];
      const int number = static_cast<int>(k) + 1;
      s.joint.name = marmJointName(arm, number);
      s.joint.parent = parent;
      s.joint.child = s.link.name = marmLinkName(arm, number);
      if (number == 1) {  // the limb frame L_i: on the pelvis underside, yawed by 120 deg (i - 1)
        s.joint.xyz = {p.hip_mount_radius * std::cos(yaw), p.hip_mount_radius * std::sin(yaw), -p.pelvis_height / 2};
        s.joint.rpy = {0, 0, yaw};
      }
      parent = s.link.name;
      links.push_back(std::move(s.link));
      joints.push_back(std::move(s.joint));
    }
    // The SIROM interface: its face is the TCP; z (the approach axis) points out of the limb, which
    // at q = 0 is down: Rx(pi) from the distal link frame (x stays radially outward).
    JointSpec tcp;
    tcp.name = marmTcpFrame(arm) + "_joint";
    tcp.type = "fixed";
    tcp.parent = parent;
    tcp.child = marmTcpFrame(arm);
    tcp.xyz = {0, 0, -(p.distal_length - p.ankle_length)};
    tcp.rpy = {std::numbers::pi, 0, 0};
    joints.push_back(tcp);
    links.push_back({marmTcpFrame(arm), p.limb_mass * p.limb_mass_shares.sirom,
                     {Solid::cylinder(Z, p.sirom_radius, p.sirom_thickness, {0, 0, -p.sirom_thickness / 2})},
                     "marm_sirom", {}});
  }

  if (p.tile_on_arm) {
    // The tile latched face to face on the SIROM: its centre is half a thickness along the TCP z.
    // Collision and visual: the circumscribed cylinder (radius = hexagon side), a conservative
    // stand-in for the prism; the inertia is the prism's.
    const double a = hexagonSide(p.tile.across_flats);
    MassProperties prism;
    prism.mass = p.tile.mass;
    prism.inertia = hexagonalPrismInertia(p.tile.mass, p.tile.across_flats, p.tile.thickness).asDiagonal();
    JointSpec attach;
    attach.name = kMarmTileJoint;
    attach.type = "fixed";
    attach.parent = marmTcpFrame(*p.tile_on_arm);
    attach.child = kMarmTileLink;
    attach.xyz = {0, 0, p.tile.thickness / 2};
    joints.push_back(attach);
    links.push_back({kMarmTileLink, p.tile.mass, {Solid::cylinder(Z, a, p.tile.thickness, {0, 0, 0})}, "marm_tile", prism});
  }
  return detail::writeUrdf("marm", links, joints);
}

Model marmModel(const MarmParameters& parameters, bool floating_base) {
  UrdfOptions options;
  options.floating_base = floating_base;
  options.strict = true;
  return buildModelFromUrdfString(marmUrdf(parameters), options,
                                  std::string("MARM ") + toString(parameters.variant) + " (generated)");
}

}  // namespace marmot::marm
