#include "marmot/dynamics/model.hpp"

#include <stdexcept>

namespace marmot {

const char* toString(JointType t) {
  switch (t) {
    case JointType::Universe: return "universe";
    case JointType::Revolute: return "revolute";
    case JointType::Prismatic: return "prismatic";
    case JointType::FreeFlyer: return "free-flyer";
  }
  return "unknown";
}

JointIndex Model::jointIndex(const std::string& name) const {
  for (JointIndex i = 0; i < njoints(); ++i)
    if (joints[i].name == name) return i;
  throw std::out_of_range("model '" + this->name + "' has no joint named '" + name + "'");
}

FrameIndex Model::frameIndex(const std::string& name) const {
  for (FrameIndex i = 0; i < nframes(); ++i)
    if (frames[i].name == name) return i;
  throw std::out_of_range("model '" + this->name + "' has no frame named '" + name + "'");
}

bool Model::hasJoint(const std::string& n) const {
  for (const Joint& j : joints)
    if (j.name == n) return true;
  return false;
}

bool Model::hasFrame(const std::string& n) const {
  for (const Frame& f : frames)
    if (f.name == n) return true;
  return false;
}

double Model::totalMass() const {
  double m = 0.0;
  for (std::size_t i = 1; i < bodies.size(); ++i) m += bodies[i].mass;
  return m;
}

JointIndex Model::addJoint(Joint joint, const Inertia<double>& body) {
  if (joints.empty() && joint.type != JointType::Universe)
    throw std::logic_error("Model::addJoint: the first joint must be the universe");
  if (!joints.empty() && (joint.parent < 0 || joint.parent >= njoints()))
    throw std::out_of_range("Model::addJoint: joint '" + joint.name + "' has parent index " +
                            std::to_string(joint.parent) + ", not an existing joint");
  if (hasJoint(joint.name)) throw std::invalid_argument("Model::addJoint: duplicate joint name '" + joint.name + "'");
  constexpr double inf = std::numeric_limits<double>::infinity();
  switch (joint.type) {
    case JointType::Universe: joint.nq = joint.nv = 0; break;
    case JointType::Revolute:
    case JointType::Prismatic: joint.nq = joint.nv = 1; break;
    case JointType::FreeFlyer: joint.nq = 7; joint.nv = 6; break;
  }
  joint.idx_q = nq;
  joint.idx_v = nv;
  nq += joint.nq;
  nv += joint.nv;
  lower_position.conservativeResize(nq);
  upper_position.conservativeResize(nq);
  velocity_limit.conservativeResize(nv);
  effort_limit.conservativeResize(nv);
  if (joint.type == JointType::FreeFlyer) {
    lower_position.segment<3>(joint.idx_q).setConstant(-inf);
    upper_position.segment<3>(joint.idx_q).setConstant(inf);
    lower_position.segment<4>(joint.idx_q + 3).setConstant(-1.0);
    upper_position.segment<4>(joint.idx_q + 3).setConstant(1.0);
    velocity_limit.segment<6>(joint.idx_v).setConstant(inf);
    effort_limit.segment<6>(joint.idx_v).setConstant(inf);
  } else if (joint.nq == 1) {
    lower_position[joint.idx_q] = joint.bounded ? joint.lower : -inf;
    upper_position[joint.idx_q] = joint.bounded ? joint.upper : inf;
    velocity_limit[joint.idx_v] = joint.velocity;
    effort_limit[joint.idx_v] = joint.effort;
  }
  joints.push_back(std::move(joint));
  bodies.push_back(body);
  return njoints() - 1;
}

FrameIndex Model::addFrame(Frame frame) {
  if (frame.parent_joint < 0 || frame.parent_joint >= njoints())
    throw std::out_of_range("Model::addFrame: frame '" + frame.name + "' has parent joint index " +
                            std::to_string(frame.parent_joint) + ", not an existing joint");
  for (const Frame& f : frames)
    if (f.name == frame.name && f.type == frame.type)
      throw std::invalid_argument("Model::addFrame: duplicate frame name '" + frame.name + "'");
  frames.push_back(std::move(frame));
  return nframes() - 1;
}

void Model::finalize() {
  supports.assign(njoints(), {});
  parent_dof.assign(nv, -1);
  q_names.clear();
  v_names.clear();
  for (JointIndex i = 1; i < njoints(); ++i) {
    const Joint& j = joints[i];
    if (j.parent > 0) supports[i] = supports[j.parent];
    supports[i].push_back(i);
    // Nearest ancestor with degrees of freedom.
    int up = -1;
    for (JointIndex p = j.parent; p > 0; p = joints[p].parent)
      if (joints[p].nv > 0) {
        up = joints[p].idx_v + joints[p].nv - 1;
        break;
      }
    for (int k = 0; k < j.nv; ++k) parent_dof[j.idx_v + k] = k == 0 ? up : j.idx_v + k - 1;
    if (j.type == JointType::FreeFlyer) {
      for (const char* c : {"x", "y", "z", "qx", "qy", "qz", "qw"}) q_names.push_back(j.name + "/" + c);
      for (const char* c : {"vx", "vy", "vz", "wx", "wy", "wz"}) v_names.push_back(j.name + "/" + c);
    } else if (j.nq == 1) {
      q_names.push_back(j.name);
      v_names.push_back(j.name);
    }
  }
}

}  // namespace marmot
