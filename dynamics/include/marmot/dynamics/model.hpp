#pragma once
// The robot model: the constant description of a kinematic tree (joints, bodies, frames, limits).
// Built once (from a URDF, see urdf.hpp), never changed by the algorithms; everything they compute
// goes into a Data (data.hpp). Conventions are those of docs/notation.md (Pinocchio's).

#include <limits>
#include <string>
#include <vector>

#include "marmot/dynamics/spatial.hpp"

namespace marmot {

using JointIndex = int;
using FrameIndex = int;

/// Joint kinds after parsing. URDF fixed joints are merged into their parent body (they remain as
/// frames); URDF continuous joints are revolute joints with `bounded == false`.
enum class JointType {
  Universe,   ///< joint 0: the world, no degree of freedom
  Revolute,   ///< nq = nv = 1, rotation about `axis`
  Prismatic,  ///< nq = nv = 1, translation along `axis`
  FreeFlyer,  ///< nq = 7 (x, y, z, qx, qy, qz, qw), nv = 6 (linear, angular) in the joint frame
};

const char* toString(JointType t);

struct Joint {
  std::string name;
  JointType type = JointType::Universe;
  JointIndex parent = -1;              ///< index of the parent joint (-1 for the universe)
  SE3<double> placement;               ///< parentMjoint at q = neutral
  Vec3<double> axis = Vec3<double>::UnitZ();  ///< unit axis in the joint frame (1-DoF joints)
  int idx_q = 0, idx_v = 0;            ///< first index in q and in v
  int nq = 0, nv = 0;
  bool bounded = true;                 ///< false for continuous joints and free-flyer translation
  double damping = 0.0, friction = 0.0;  ///< from URDF <dynamics>, kept for simulators
  /// Limits of a 1-DoF joint (URDF <limit>); infinite where absent. Copied into the model vectors.
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  double velocity = std::numeric_limits<double>::infinity();
  double effort = std::numeric_limits<double>::infinity();

  /// The unit twist of a 1-DoF joint in its own frame.
  Motion<double> subspace() const {
    return type == JointType::Prismatic ? Motion<double>(axis, Vec3<double>::Zero())
                                        : Motion<double>(Vec3<double>::Zero(), axis);
  }
};

enum class FrameType {
  Joint,       ///< the frame of a moving joint
  FixedJoint,  ///< the frame of a URDF fixed joint (merged)
  Body,        ///< a link frame
  Operational  ///< added by the user
};

struct Frame {
  std::string name;
  FrameType type = FrameType::Body;
  JointIndex parent_joint = 0;  ///< the joint whose motion carries this frame
  SE3<double> placement;        ///< jointMframe
};

/// Reference frame in which frame velocities, accelerations and Jacobians are expressed.
enum class ReferenceFrame {
  World,              ///< world axes, about the world origin (spatial velocity)
  Local,              ///< the frame's own axes, about its origin (body velocity)
  LocalWorldAligned,  ///< world axes, about the frame's origin (classical linear velocity)
};

struct Model {
  std::string name;
  int nq = 0, nv = 0;
  std::vector<Joint> joints;            ///< joints[0] is the universe; parent index < child index
  std::vector<Inertia<double>> bodies;  ///< body carried by each joint, in the joint frame
  std::vector<Frame> frames;
  /// Joint indices on the path from the root to joint i, root first, i last (not the universe).
  std::vector<std::vector<JointIndex>> supports;
  /// For each velocity index, the velocity index of its parent degree of freedom (-1 at a root).
  std::vector<int> parent_dof;

  VecX<double> lower_position, upper_position;  ///< size nq; +-inf where unbounded
  VecX<double> velocity_limit;                  ///< size nv; +inf where the URDF gives none
  VecX<double> effort_limit;                    ///< size nv; +inf where the URDF gives none (free-flyer)
  Vec3<double> gravity = Vec3<double>(0.0, 0.0, -9.81);

  /// Names of configuration and velocity coordinates, e.g. "root_joint/qw", "knee".
  std::vector<std::string> q_names, v_names;
  /// Warnings collected while building (massless links, inertias breaking the triangle inequality).
  std::vector<std::string> warnings;

  int njoints() const { return static_cast<int>(joints.size()); }
  int nframes() const { return static_cast<int>(frames.size()); }
  bool hasFreeFlyerRoot() const { return njoints() > 1 && joints[1].type == JointType::FreeFlyer; }

  /// Index of a joint / frame by name; throws std::out_of_range naming the missing name.
  JointIndex jointIndex(const std::string& name) const;
  FrameIndex frameIndex(const std::string& name) const;
  bool hasJoint(const std::string& name) const;
  bool hasFrame(const std::string& name) const;

  double totalMass() const;

  /// Adds a joint (with its body) below `parent`; computes its indices in q and v.
  JointIndex addJoint(Joint joint, const Inertia<double>& body);
  /// Adds a frame; throws if the name exists or the parent joint does not.
  FrameIndex addFrame(Frame frame);
  /// Fills supports, parent_dof and coordinate names; called once after the last addJoint.
  void finalize();
};

}  // namespace marmot
