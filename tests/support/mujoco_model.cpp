// The MuJoCo oracle: makeOracleUrdf (the URDF corrections that let MuJoCo and marmot model the same
// rigid bodies) and MujocoModel (loading into MuJoCo, coordinate maps between marmot and MuJoCo).
#include "support/mujoco_model.hpp"

#include <mujoco/mujoco.h>
#include <tinyxml.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>

namespace marmot::test {
namespace {

// ---- makeOracleUrdf: URDF corrections (TinyXML v1 edits the document) -------------------------

constexpr double kTinyMass = 1e-6;     // kg
constexpr double kTinyInertia = 1e-9;  // kg m^2 (radius of gyration ~3 cm)
constexpr double kTriangleMargin = 1e-10;  // relative slack above A + B = C for MuJoCo's check

std::string number(double x) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", x);
  return buf;
}

std::string attr(const TiXmlElement* e, const char* name) {
  const char* v = e ? e->Attribute(name) : nullptr;
  return v ? v : "";
}

double numberAttr(const TiXmlElement* e, const char* name, double fallback) {
  const std::string s = attr(e, name);
  if (s.empty()) return fallback;
  try {
    return std::stod(s);
  } catch (const std::exception&) {
    throw std::runtime_error("makeOracleUrdf: attribute " + std::string(name) + "=\"" + s + "\" is not a number");
  }
}

/// Removes every child element called `tag` of `parent`; returns how many.
int removeChildren(TiXmlElement* parent, const char* tag) {
  int n = 0;
  for (TiXmlElement* c = parent->FirstChildElement(tag); c;) {
    TiXmlElement* next = c->NextSiblingElement(tag);
    parent->RemoveChild(c);
    c = next;
    ++n;
  }
  return n;
}

void setTinyInertial(TiXmlElement* link) {
  removeChildren(link, "inertial");
  TiXmlElement inertial("inertial");
  TiXmlElement origin("origin");
  origin.SetAttribute("xyz", "0 0 0");
  origin.SetAttribute("rpy", "0 0 0");
  inertial.InsertEndChild(origin);
  TiXmlElement mass("mass");
  mass.SetAttribute("value", number(kTinyMass));
  inertial.InsertEndChild(mass);
  TiXmlElement inertia("inertia");
  for (const char* k : {"ixx", "iyy", "izz"}) inertia.SetAttribute(k, number(kTinyInertia));
  for (const char* k : {"ixy", "ixz", "iyz"}) inertia.SetAttribute(k, "0");
  inertial.InsertEndChild(inertia);
  link->InsertEndChild(inertial);
}

/// Adds the smallest δ to the diagonal that makes the principal moments satisfy A + B >= C.
void fixTriangleInequality(TiXmlElement* link, std::vector<std::string>& fixes) {
  TiXmlElement* inertia = link->FirstChildElement("inertial") ? link->FirstChildElement("inertial")->FirstChildElement("inertia") : nullptr;
  if (!inertia) return;
  Eigen::Matrix3d I;
  const double ixx = numberAttr(inertia, "ixx", 0), iyy = numberAttr(inertia, "iyy", 0), izz = numberAttr(inertia, "izz", 0);
  const double ixy = numberAttr(inertia, "ixy", 0), ixz = numberAttr(inertia, "ixz", 0), iyz = numberAttr(inertia, "iyz", 0);
  I << ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz;
  const Eigen::Vector3d e = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(I).eigenvalues();  // ascending
  if (e[0] + e[1] >= e[2] * (1.0 + kTriangleMargin)) return;
  // Adding δ I shifts every principal moment by δ: (A+δ) + (B+δ) >= C+δ  <=>  δ >= C - A - B.
  const double delta = e[2] - e[0] - e[1] + kTriangleMargin * e[2];
  inertia->SetAttribute("ixx", number(ixx + delta));
  inertia->SetAttribute("iyy", number(iyy + delta));
  inertia->SetAttribute("izz", number(izz + delta));
  std::ostringstream os;
  os << "link '" << attr(link, "name") << "': principal moments (" << number(e[0]) << ", " << number(e[1]) << ", "
     << number(e[2]) << ") break A + B >= C; added " << number(delta) << " kg m^2 to ixx, iyy, izz";
  fixes.push_back(os.str());
}

/// URDF rpy (R = Rz(yaw) Ry(pitch) Rx(roll)) of a rotation matrix.
Eigen::Vector3d rpyOf(const Eigen::Matrix3d& R) {
  const double pitch = std::atan2(-R(2, 0), std::hypot(R(0, 0), R(1, 0)));
  return {std::atan2(R(2, 1), R(2, 2)), pitch, std::atan2(R(1, 0), R(0, 0))};
}

Eigen::Matrix3d rotationOfRpy(const Eigen::Vector3d& rpy) {
  return (Eigen::AngleAxisd(rpy[2], Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(rpy[1], Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(rpy[0], Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Vector3d vectorAttr(const TiXmlElement* e, const char* name) {
  Eigen::Vector3d x = Eigen::Vector3d::Zero();
  std::istringstream in(attr(e, name));
  for (int i = 0; i < 3 && (in >> x[i]); ++i) {
  }
  return x;
}

/// Rewrites a full inertia as principal moments on rotated inertial axes. MuJoCo 2.2.2 diagonalises
/// a full inertia itself by a Jacobi iteration that stops early (errors up to ~1e-7 relative were
/// seen); a diagonal one it takes exactly. Eigen's decomposition is accurate to ~1e-16.
void diagonalizeInertia(TiXmlElement* link, std::vector<std::string>& fixes) {
  TiXmlElement* inertial = link->FirstChildElement("inertial");
  TiXmlElement* inertia = inertial ? inertial->FirstChildElement("inertia") : nullptr;
  if (!inertia) return;
  const double ixy = numberAttr(inertia, "ixy", 0), ixz = numberAttr(inertia, "ixz", 0), iyz = numberAttr(inertia, "iyz", 0);
  if (ixy == 0.0 && ixz == 0.0 && iyz == 0.0) return;
  Eigen::Matrix3d I;
  I << numberAttr(inertia, "ixx", 0), ixy, ixz, ixy, numberAttr(inertia, "iyy", 0), iyz, ixz, iyz,
      numberAttr(inertia, "izz", 0);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(I);
  // Largest moment first (MuJoCo's order, so it permutes nothing), right-handed axes.
  Eigen::Matrix3d V = eig.eigenvectors().rowwise().reverse();
  const Eigen::Vector3d moments = eig.eigenvalues().reverse();
  if (V.determinant() < 0) V.col(2) = -V.col(2);
  TiXmlElement* origin = inertial->FirstChildElement("origin");
  if (!origin) {
    TiXmlElement fresh("origin");
    fresh.SetAttribute("xyz", "0 0 0");
    origin = inertial->InsertBeforeChild(inertial->FirstChild(), fresh)->ToElement();
  }
  const Eigen::Vector3d rpy = rpyOf(rotationOfRpy(vectorAttr(origin, "rpy")) * V);
  origin->SetAttribute("rpy", number(rpy[0]) + " " + number(rpy[1]) + " " + number(rpy[2]));
  inertia->SetAttribute("ixx", number(moments[0]));
  inertia->SetAttribute("iyy", number(moments[1]));
  inertia->SetAttribute("izz", number(moments[2]));
  for (const char* k : {"ixy", "ixz", "iyz"}) inertia->SetAttribute(k, "0");
  fixes.push_back("link '" + attr(link, "name") + "': full inertia rewritten as principal moments on rotated axes");
}

}  // namespace

OracleUrdf makeOracleUrdf(const std::string& urdf_xml, bool floating_base) {
  TiXmlDocument doc;
  doc.Parse(urdf_xml.c_str());
  if (doc.Error())
    throw std::runtime_error("makeOracleUrdf: XML error at line " + std::to_string(doc.ErrorRow()) + ": " +
                             doc.ErrorDesc());
  TiXmlElement* robot = doc.RootElement();
  if (!robot || std::string(robot->Value()) != "robot")
    throw std::runtime_error("makeOracleUrdf: the root element is not <robot>: not a URDF");

  OracleUrdf out;
  if (removeChildren(robot, "mujoco") > 0) out.fixes.push_back("replaced the existing <mujoco> element");

  // Which links move: children of non-fixed joints (and the root when it becomes floating).
  std::map<std::string, std::string> parent_joint_of;  // child link -> joint name
  std::set<std::string> moving;
  std::set<std::string> joint_names;
  for (TiXmlElement* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint")) {
    const std::string child = attr(j->FirstChildElement("child"), "link");
    joint_names.insert(attr(j, "name"));
    parent_joint_of[child] = attr(j, "name");
    if (attr(j, "type") != "fixed") moving.insert(child);
  }
  std::vector<std::string> roots;
  int visuals = 0, collisions = 0;
  for (TiXmlElement* l = robot->FirstChildElement("link"); l; l = l->NextSiblingElement("link")) {
    const std::string name = attr(l, "name");
    if (!parent_joint_of.count(name)) roots.push_back(name);
    visuals += removeChildren(l, "visual");
    collisions += removeChildren(l, "collision");
  }
  if (visuals + collisions > 0)
    out.fixes.push_back("removed " + std::to_string(visuals) + " <visual> and " + std::to_string(collisions) +
                        " <collision> elements");
  // Joint damping and friction: passive forces, disabled in the oracle and left out by marmot's
  // rigid-body algorithms (which warn about them).
  int dynamics = 0;
  for (TiXmlElement* j = robot->FirstChildElement("joint"); j; j = j->NextSiblingElement("joint"))
    dynamics += removeChildren(j, "dynamics");
  if (dynamics > 0) out.fixes.push_back("removed " + std::to_string(dynamics) + " joint <dynamics> elements");
  if (roots.size() != 1)
    throw std::runtime_error("makeOracleUrdf: expected one root link, found " + std::to_string(roots.size()));

  if (floating_base) {
    const std::string root = roots.front();
    if (root == kOracleWorldLink)
      throw std::runtime_error("makeOracleUrdf: the root link is already 'world'; it cannot get a floating base");
    if (joint_names.count(kOracleRootJoint))
      throw std::runtime_error(std::string("makeOracleUrdf: the URDF already has a joint '") + kOracleRootJoint + "'");
    TiXmlElement world("link");
    world.SetAttribute("name", kOracleWorldLink);
    robot->InsertEndChild(world);
    TiXmlElement joint("joint");
    joint.SetAttribute("name", kOracleRootJoint);
    joint.SetAttribute("type", "floating");
    TiXmlElement parent("parent"), child("child");
    parent.SetAttribute("link", kOracleWorldLink);
    child.SetAttribute("link", root);
    joint.InsertEndChild(parent);
    joint.InsertEndChild(child);
    robot->InsertEndChild(joint);
    moving.insert(root);
    out.fixes.push_back(std::string("added root link '") + kOracleWorldLink + "' and floating joint '" +
                        kOracleRootJoint + "' to '" + root + "'");
  }

  for (TiXmlElement* l = robot->FirstChildElement("link"); l; l = l->NextSiblingElement("link")) {
    const std::string name = attr(l, "name");
    const TiXmlElement* inertial = l->FirstChildElement("inertial");
    const double mass = inertial ? numberAttr(inertial->FirstChildElement("mass"), "value", 0.0) : 0.0;
    if (moving.count(name) && !(mass > 0.0)) {
      setTinyInertial(l);
      out.fixes.push_back("link '" + name + "' moves but has no mass: gave it " + number(kTinyMass) + " kg and " +
                          number(kTinyInertia) + " kg m^2");
      continue;
    }
    fixTriangleInequality(l, out.fixes);
    diagonalizeInertia(l, out.fixes);
  }

  // Compiler settings that keep the URDF's dynamics (MuJoCo's URDF defaults fuse fixed joints).
  TiXmlElement mujoco("mujoco");
  TiXmlElement compiler("compiler");
  compiler.SetAttribute("fusestatic", "false");
  compiler.SetAttribute("discardvisual", "true");
  compiler.SetAttribute("inertiafromgeom", "false");
  compiler.SetAttribute("balanceinertia", "false");
  compiler.SetAttribute("strippath", "false");
  compiler.SetAttribute("boundmass", "0");
  compiler.SetAttribute("boundinertia", "0");
  compiler.SetAttribute("settotalmass", "-1");
  mujoco.InsertEndChild(compiler);
  if (robot->FirstChild())
    robot->InsertBeforeChild(robot->FirstChild(), mujoco);
  else
    robot->InsertEndChild(mujoco);

  TiXmlPrinter printer;
  doc.Accept(&printer);
  out.xml = printer.CStr();
  return out;
}

// ---- MujocoModel -----------------------------------------------------------------------------

namespace {

/// Rotation (body to world) of the free-flyer whose block of q starts at idx_q (x, y, z, qx, qy, qz, qw).
Mat3<double> freeFlyerRotation(const VecX<double>& q, int idx_q) {
  const Eigen::Quaterniond quat(q[idx_q + 6], q[idx_q + 3], q[idx_q + 4], q[idx_q + 5]);
  return quat.normalized().toRotationMatrix();
}

mjtJoint expectedJointType(JointType t) {
  switch (t) {
    case JointType::Revolute: return mjJNT_HINGE;
    case JointType::Prismatic: return mjJNT_SLIDE;
    case JointType::FreeFlyer: return mjJNT_FREE;
    default: throw std::logic_error("no MuJoCo joint type for the universe");
  }
}

mjModel* loadFromString(const std::string& xml) {
  // A URDF from memory: MuJoCo reads it through a one-file virtual file system.
  static const char* kName = "marmot_oracle.urdf";
  auto vfs = std::make_unique<mjVFS>();  // ~2 MB: not on the stack
  mj_defaultVFS(vfs.get());
  if (mj_makeEmptyFileVFS(vfs.get(), kName, static_cast<int>(xml.size())) != 0)
    throw std::runtime_error("MuJoCo: cannot create the virtual file for the model");
  const int slot = mj_findFileVFS(vfs.get(), kName);
  std::memcpy(vfs->filedata[slot], xml.data(), xml.size());
  char error[1024] = "";
  mjModel* m = mj_loadXML(kName, vfs.get(), error, sizeof error);
  mj_deleteVFS(vfs.get());
  if (!m) throw std::runtime_error(std::string("MuJoCo refused the model: ") + error);
  return m;
}

}  // namespace

MujocoModel::MujocoModel(const std::string& xml, const Model& model) : model_(&model) {
  m_ = loadFromString(xml);
  try {
    m_->opt.disableflags |= mjDSBL_CONSTRAINT | mjDSBL_EQUALITY | mjDSBL_FRICTIONLOSS | mjDSBL_LIMIT |
                            mjDSBL_CONTACT | mjDSBL_PASSIVE | mjDSBL_ACTUATION;
    for (int k = 0; k < 3; ++k) m_->opt.gravity[k] = model.gravity[k];
    d_ = mj_makeData(m_);
    if (m_->nq != model.nq || m_->nv != model.nv)
      throw std::runtime_error("MuJoCo model has nq = " + std::to_string(m_->nq) + ", nv = " + std::to_string(m_->nv) +
                               " but marmot's has nq = " + std::to_string(model.nq) + ", nv = " +
                               std::to_string(model.nv) + " (was it built from the same makeOracleUrdf string?)");
    dof_of_v_.assign(model.nv, -1);
    qpos_of_joint_.assign(model.njoints(), -1);
    for (JointIndex j = 1; j < model.njoints(); ++j) {
      const Joint& joint = model.joints[j];
      const int id = mj_name2id(m_, mjOBJ_JOINT, joint.name.c_str());
      if (id < 0) throw std::runtime_error("MuJoCo model has no joint '" + joint.name + "'");
      if (m_->jnt_type[id] != expectedJointType(joint.type))
        throw std::runtime_error("MuJoCo models joint '" + joint.name + "' with another type than marmot's " +
                                 toString(joint.type));
      if (joint.nv == 1) {
        const Vec3<double> axis(m_->jnt_axis + 3 * id);
        if ((axis - joint.axis).norm() > 1e-12)
          throw std::runtime_error("MuJoCo and marmot disagree on the axis of joint '" + joint.name + "'");
      }
      qpos_of_joint_[j] = m_->jnt_qposadr[id];
      for (int k = 0; k < joint.nv; ++k) dof_of_v_[joint.idx_v + k] = m_->jnt_dofadr[id] + k;
    }
    body_of_frame_.assign(model.nframes(), -1);
    for (FrameIndex f = 0; f < model.nframes(); ++f) {
      if (model.frames[f].type != FrameType::Body) continue;
      const int id = mj_name2id(m_, mjOBJ_BODY, model.frames[f].name.c_str());
      if (id < 0) throw std::runtime_error("MuJoCo model has no body for link '" + model.frames[f].name + "'");
      body_of_frame_[f] = id;
    }
  } catch (...) {
    release();
    throw;
  }
}

MujocoModel::~MujocoModel() { release(); }

void MujocoModel::release() {
  if (d_) mj_deleteData(d_);
  if (m_) mj_deleteModel(m_);
  d_ = nullptr;
  m_ = nullptr;
}

MujocoModel::MujocoModel(MujocoModel&& o) noexcept
    : model_(o.model_), m_(o.m_), d_(o.d_), dof_of_v_(std::move(o.dof_of_v_)),
      qpos_of_joint_(std::move(o.qpos_of_joint_)), body_of_frame_(std::move(o.body_of_frame_)) {
  o.m_ = nullptr;
  o.d_ = nullptr;
}

MujocoModel& MujocoModel::operator=(MujocoModel&& o) noexcept {
  if (this != &o) {
    release();
    model_ = o.model_;
    m_ = o.m_;
    d_ = o.d_;
    dof_of_v_ = std::move(o.dof_of_v_);
    qpos_of_joint_ = std::move(o.qpos_of_joint_);
    body_of_frame_ = std::move(o.body_of_frame_);
    o.m_ = nullptr;
    o.d_ = nullptr;
  }
  return *this;
}

// ---- coordinate maps -------------------------------------------------------------------------

VecX<double> MujocoModel::toQpos(const VecX<double>& q) const {
  VecX<double> qpos(m_->nq);
  for (JointIndex j = 1; j < model_->njoints(); ++j) {
    const Joint& joint = model_->joints[j];
    const int a = qpos_of_joint_[j];
    if (joint.type == JointType::FreeFlyer) {
      qpos.segment<3>(a) = q.segment<3>(joint.idx_q);
      qpos[a + 3] = q[joint.idx_q + 6];                         // w
      qpos.segment<3>(a + 4) = q.segment<3>(joint.idx_q + 3);  // x, y, z
    } else {
      qpos[a] = q[joint.idx_q];
    }
  }
  return qpos;
}

MatX<double> MujocoModel::velocityMap(const VecX<double>& q) const {
  MatX<double> T = MatX<double>::Zero(m_->nv, model_->nv);
  for (const Joint& joint : model_->joints) {
    if (joint.nv == 0) continue;
    const int d = dof_of_v_[joint.idx_v];
    if (joint.type == JointType::FreeFlyer) {
      T.block<3, 3>(d, joint.idx_v) = freeFlyerRotation(q, joint.idx_q);  // p' = R v_lin
      T.block<3, 3>(d + 3, joint.idx_v + 3).setIdentity();                // body angular velocity
    } else {
      T(d, joint.idx_v) = 1.0;
    }
  }
  return T;
}

VecX<double> MujocoModel::toQvel(const VecX<double>& q, const VecX<double>& v) const {
  return velocityMap(q) * v;
}

VecX<double> MujocoModel::toQacc(const VecX<double>& q, const VecX<double>& v, const VecX<double>& a) const {
  VecX<double> qacc = velocityMap(q) * a;
  // d/dt (R v_lin) = R (a_lin + w x v_lin): the T' v term of a free joint.
  for (const Joint& joint : model_->joints) {
    if (joint.type != JointType::FreeFlyer) continue;
    const Vec3<double> w = v.segment<3>(joint.idx_v + 3);
    qacc.segment<3>(dof_of_v_[joint.idx_v]) += freeFlyerRotation(q, joint.idx_q) * w.cross(v.segment<3>(joint.idx_v));
  }
  return qacc;
}

VecX<double> MujocoModel::fromQacc(const VecX<double>& q, const VecX<double>& v, const VecX<double>& qacc) const {
  VecX<double> a(model_->nv);
  for (const Joint& joint : model_->joints) {
    if (joint.nv == 0) continue;
    const int d = dof_of_v_[joint.idx_v];
    if (joint.type == JointType::FreeFlyer) {
      const Mat3<double> R = freeFlyerRotation(q, joint.idx_q);
      const Vec3<double> w = v.segment<3>(joint.idx_v + 3);
      a.segment<3>(joint.idx_v) = R.transpose() * qacc.segment<3>(d) - w.cross(v.segment<3>(joint.idx_v));
      a.segment<3>(joint.idx_v + 3) = qacc.segment<3>(d + 3);
    } else {
      a[joint.idx_v] = qacc[d];
    }
  }
  return a;
}

VecX<double> MujocoModel::toQfrc(const VecX<double>& q, const VecX<double>& tau) const {
  // tau = T^T qfrc and T is orthogonal per block, so qfrc = T tau.
  return velocityMap(q) * tau;
}

VecX<double> MujocoModel::fromQfrc(const VecX<double>& q, const VecX<double>& qfrc) const {
  return velocityMap(q).transpose() * qfrc;
}

void MujocoModel::setState(const VecX<double>& q, const VecX<double>& v, const VecX<double>& a) const {
  const VecX<double> qpos = toQpos(q), qvel = toQvel(q, v), qacc = toQacc(q, v, a);
  mju_copy(d_->qpos, qpos.data(), m_->nq);
  mju_copy(d_->qvel, qvel.data(), m_->nv);
  mju_copy(d_->qacc, qacc.data(), m_->nv);
}

// ---- MuJoCo's answers in marmot's coordinates ------------------------------------------------

VecX<double> MujocoModel::inverseDynamics(const VecX<double>& q, const VecX<double>& v, const VecX<double>& a) const {
  setState(q, v, a);
  mj_kinematics(m_, d_);
  mj_comPos(m_, d_);
  mj_comVel(m_, d_);
  VecX<double> qfrc(m_->nv);
  mj_rne(m_, d_, 1, qfrc.data());
  return fromQfrc(q, qfrc);
}

MatX<double> MujocoModel::massMatrix(const VecX<double>& q) const {
  const VecX<double> zero = VecX<double>::Zero(model_->nv);
  setState(q, zero, zero);
  mj_kinematics(m_, d_);
  mj_comPos(m_, d_);
  mj_crb(m_, d_);
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> M(m_->nv, m_->nv);
  mj_fullM(m_, M.data(), d_->qM);
  const MatX<double> T = velocityMap(q);
  return T.transpose() * M * T;
}

VecX<double> MujocoModel::gravity(const VecX<double>& q) const {
  const VecX<double> zero = VecX<double>::Zero(model_->nv);
  return inverseDynamics(q, zero, zero);
}

VecX<double> MujocoModel::nonLinearEffects(const VecX<double>& q, const VecX<double>& v) const {
  return inverseDynamics(q, v, VecX<double>::Zero(model_->nv));
}

VecX<double> MujocoModel::forwardDynamics(const VecX<double>& q, const VecX<double>& v, const VecX<double>& tau) const {
  setState(q, v, VecX<double>::Zero(model_->nv));
  const VecX<double> qfrc = toQfrc(q, tau);
  mju_copy(d_->qfrc_applied, qfrc.data(), m_->nv);
  mju_zero(d_->xfrc_applied, 6 * m_->nbody);
  if (m_->nu > 0) mju_zero(d_->ctrl, m_->nu);
  mj_forward(m_, d_);
  return fromQacc(q, v, Eigen::Map<const VecX<double>>(d_->qacc, m_->nv));
}

SE3<double> MujocoModel::bodyPlacement(const VecX<double>& q, FrameIndex frame) const {
  const int b = body_of_frame_.at(frame);
  if (b < 0) throw std::invalid_argument("frame '" + model_->frames[frame].name + "' is not a Body frame");
  const VecX<double> zero = VecX<double>::Zero(model_->nv);
  setState(q, zero, zero);
  mj_kinematics(m_, d_);
  const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R(d_->xmat + 9 * b);
  return SE3<double>(R, Vec3<double>(d_->xpos + 3 * b));
}

Mat6X<double> MujocoModel::frameJacobian(const VecX<double>& q, FrameIndex frame, ReferenceFrame rf) const {
  const int b = body_of_frame_.at(frame);
  if (b < 0) throw std::invalid_argument("frame '" + model_->frames[frame].name + "' is not a Body frame");
  if (rf == ReferenceFrame::Local) throw std::invalid_argument("MujocoModel::frameJacobian: LOCAL is not provided");
  const VecX<double> zero = VecX<double>::Zero(model_->nv);
  setState(q, zero, zero);
  mj_kinematics(m_, d_);
  mj_comPos(m_, d_);
  using RowMajor3X = Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor>;
  RowMajor3X jacp(3, m_->nv), jacr(3, m_->nv);
  mj_jacBody(m_, d_, jacp.data(), jacr.data(), b);
  Mat6X<double> J(6, m_->nv);
  J.topRows<3>() = jacp;  // velocity of the body origin, world axes
  J.bottomRows<3>() = jacr;
  if (rf == ReferenceFrame::World) {
    // Spatial twist: the velocity of the point at the world origin, p' + p x w.
    const Vec3<double> p(d_->xpos + 3 * b);
    J.topRows<3>() += skew<double>(p) * jacr;
  }
  return J * velocityMap(q);
}

}  // namespace marmot::test
