#include "marmot/executor/mujoco_simulation.hpp"

#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <unistd.h>

namespace marmot::executor {
namespace {

std::string readText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read URDF '" + path + "'");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Removes every <tag ...>...</tag> and <tag .../> element.
void stripElements(std::string& xml, const std::string& tag) {
  std::size_t pos = 0;
  const std::string open = "<" + tag, close = "</" + tag + ">";
  while ((pos = xml.find(open, pos)) != std::string::npos) {
    const char after = pos + open.size() < xml.size() ? xml[pos + open.size()] : '\0';
    if (after != '>' && after != '/' && !std::isspace(static_cast<unsigned char>(after))) {
      pos += open.size();
      continue;
    }
    const std::size_t gt = xml.find('>', pos);
    if (gt == std::string::npos) return;
    std::size_t end;
    if (xml[gt - 1] == '/') {
      end = gt + 1;
    } else {
      const std::size_t c = xml.find(close, gt);
      if (c == std::string::npos) return;
      end = c + close.size();
    }
    xml.erase(pos, end - pos);
  }
}

/// The URDF as MuJoCo should read it to keep its dynamics (see the header).
std::string mujocoReadyUrdf(std::string xml, const std::string& path) {
  stripElements(xml, "visual");
  stripElements(xml, "collision");
  const std::size_t robot = xml.find("<robot");
  const std::size_t gt = robot == std::string::npos ? robot : xml.find('>', robot);
  if (gt == std::string::npos) throw std::runtime_error("'" + path + "' is not a URDF (no <robot> element)");
  xml.insert(gt + 1,
             "\n<mujoco><compiler fusestatic=\"false\" discardvisual=\"true\" inertiafromgeom=\"false\" "
             "balanceinertia=\"false\" strippath=\"false\" boundmass=\"0\" boundinertia=\"0\" "
             "settotalmass=\"-1\"/></mujoco>\n");
  return xml;
}

/// MuJoCo's own warnings ("XML contains a 'NaN'", unstable simulation) go to stderr as marmot
/// warnings, not to stdout (where marmot commands print their JSON) and MUJOCO_LOG.TXT.
extern "C" void warnOnStderr(const char* message) { std::fprintf(stderr, "marmot: warning: MuJoCo: %s\n", message); }

void routeMujocoWarnings() {
  static std::once_flag once;
  std::call_once(once, [] { mju_user_warning = warnOnStderr; });
}

mjModel* loadFromString(const std::string& xml, const std::string& what) {
  routeMujocoWarnings();
  constexpr const char* kName = "model.xml";
  auto vfs = std::make_unique<mjVFS>();  // large: not on the stack
  mj_defaultVFS(vfs.get());
  if (mj_makeEmptyFileVFS(vfs.get(), kName, static_cast<int>(xml.size())) != 0)
    throw std::runtime_error("MuJoCo: cannot create a virtual file for " + what);
  const int slot = mj_findFileVFS(vfs.get(), kName);
  std::copy(xml.begin(), xml.end(), static_cast<char*>(vfs->filedata[slot]));
  char error[1024] = "";
  mjModel* m = mj_loadXML(kName, vfs.get(), error, sizeof error);
  mj_deleteVFS(vfs.get());
  if (!m) throw std::runtime_error("MuJoCo refuses " + what + ": " + error);
  return m;
}

}  // namespace

struct MujocoSimulation::Impl {
  mjModel* m = nullptr;
  mjData* d = nullptr;
  mjData* scratch = nullptr;
  std::vector<int> qpos, dof;
  std::vector<double> urdf_damping;  // MuJoCo dof_damping as loaded (the URDF's <dynamics damping>)
  Eigen::VectorXd effort_limit;
  MujocoSimulationOptions options;
  ~Impl() {
    if (scratch) mj_deleteData(scratch);
    if (d) mj_deleteData(d);
    if (m) mj_deleteModel(m);
  }
};

MujocoSimulation::MujocoSimulation(const std::string& urdf_path, std::vector<std::string> joint_names,
                                   MujocoSimulationOptions options)
    : impl_(std::make_unique<Impl>()), names_(std::move(joint_names)) {
  Impl& s = *impl_;
  s.options = options;
  if (!(options.timestep > 0 && options.timestep <= 0.01))
    throw std::invalid_argument("simulation time step must be in (0, 0.01] s");
  s.m = loadFromString(mujocoReadyUrdf(readText(urdf_path), urdf_path), "'" + urdf_path + "'");

  if (options.floating_base || !options.weld_link.empty()) {
    if (!options.weld_link.empty() && mj_name2id(s.m, mjOBJ_BODY, options.weld_link.c_str()) < 0)
      throw std::runtime_error("cannot weld link '" + options.weld_link + "': MuJoCo has no body of that name in '" +
                               urdf_path + "'");
    // URDF has no equality constraints and no free root: save the loaded model as MJCF, add a
    // free joint to the root body and/or a weld, reload.
    char tmp[] = "/tmp/marmot_weld_XXXXXX";
    const int fd = mkstemp(tmp);
    if (fd < 0) throw std::runtime_error("cannot create a temporary file for the weld");
    close(fd);
    char error[1024] = "";
    const int ok = mj_saveLastXML(tmp, s.m, error, sizeof error);
    std::string mjcf = ok ? readText(tmp) : std::string();
    std::remove(tmp);
    if (!ok) throw std::runtime_error(std::string("MuJoCo cannot save the model for the weld: ") + error);
    if (options.floating_base) {
      // The first <body> of <worldbody> is the root link: a free joint as its first child.
      const std::size_t world = mjcf.find("<worldbody");
      const std::size_t body = world == std::string::npos ? world : mjcf.find("<body", world);
      const std::size_t open_end = body == std::string::npos ? body : mjcf.find('>', body);
      if (open_end == std::string::npos || mjcf[open_end - 1] == '/')
        throw std::runtime_error("MuJoCo saved an MJCF without a root body to make floating ('" + urdf_path + "')");
      mjcf.insert(open_end + 1, "\n<freejoint name=\"marmot_floating_base\"/>\n");
    }
    const std::size_t end = mjcf.rfind("</mujoco>");
    if (end == std::string::npos) throw std::runtime_error("MuJoCo saved an unexpected MJCF (no </mujoco>)");
    if (!options.weld_link.empty()) {
      char weld[256];
      std::snprintf(weld, sizeof weld, "<equality><weld name=\"marmot_weld\" body1=\"%s\" solref=\"%g 1\"/></equality>\n",
                    options.weld_link.c_str(), options.weld_time_constant);
      mjcf.insert(end, weld);
    }
    mj_deleteModel(s.m);
    s.m = nullptr;
    s.m = loadFromString(mjcf, "the welded model of '" + urdf_path + "'");
  }
  s.m->opt.timestep = options.timestep;
  s.m->opt.disableflags |= mjDSBL_CONTACT;  // no collision geometry is loaded
  if (!options.gravity) s.m->opt.gravity[0] = s.m->opt.gravity[1] = s.m->opt.gravity[2] = 0;
  s.d = mj_makeData(s.m);
  s.scratch = mj_makeData(s.m);

  for (const std::string& name : names_) {
    const int id = mj_name2id(s.m, mjOBJ_JOINT, name.c_str());
    if (id < 0) throw std::runtime_error("MuJoCo has no joint '" + name + "' in '" + urdf_path + "'");
    if (s.m->jnt_type[id] != mjJNT_HINGE && s.m->jnt_type[id] != mjJNT_SLIDE)
      throw std::runtime_error("joint '" + name + "' is not a hinge or slide joint in MuJoCo");
    s.qpos.push_back(s.m->jnt_qposadr[id]);
    s.dof.push_back(s.m->jnt_dofadr[id]);
    s.urdf_damping.push_back(s.m->dof_damping[s.m->jnt_dofadr[id]]);
  }
  s.effort_limit = Eigen::VectorXd::Constant(joints(), INFINITY);
  effort_.setZero(joints());
  Eigen::VectorXd q0 = Eigen::VectorXd::Zero(joints());
  for (const auto& [name, value] : options.initial_positions) {
    const auto it = std::find(names_.begin(), names_.end(), name);
    if (it == names_.end()) throw std::invalid_argument("initial position for unknown joint '" + name + "'");
    q0[it - names_.begin()] = value;
  }
  setState(q0, Eigen::VectorXd::Zero(joints()));
  if (options.floating_base) {
    const int free = mj_name2id(s.m, mjOBJ_JOINT, "marmot_floating_base");
    if (free < 0) throw std::runtime_error("MuJoCo lost the floating base joint of '" + urdf_path + "'");
    const auto& p = options.base_pose;
    const double n = std::sqrt(p[3] * p[3] + p[4] * p[4] + p[5] * p[5] + p[6] * p[6]);
    if (!(n > 0.5 && n < 2.0)) throw std::invalid_argument("floating base pose: the quaternion is not a rotation");
    mjtNum* qpos = s.d->qpos + s.m->jnt_qposadr[free];
    qpos[0] = p[0], qpos[1] = p[1], qpos[2] = p[2];
    qpos[3] = p[6] / n, qpos[4] = p[3] / n, qpos[5] = p[4] / n, qpos[6] = p[5] / n;  // MuJoCo: (w, x, y, z)
    mj_forward(s.m, s.d);
  }

  if (!options.weld_link.empty()) {
    // Latch the link where it is now. A weld's eq_data in MuJoCo 2.2.2: [0..2] the point of body2
    // (here the world) that [3..5], a point of body1, must stay on; [6..9] the orientation of body2
    // relative to body1; [10] torquescale. So: world point = body1 origin now, relative orientation =
    // conjugate of body1's world orientation now (checked by tests/executor/test_mujoco_backend).
    const int body = mj_name2id(s.m, mjOBJ_BODY, options.weld_link.c_str());
    mj_kinematics(s.m, s.d);
    mjtNum* data = s.m->eq_data;  // the only equality
    for (int i = 0; i < 3; ++i) data[i] = s.d->xpos[3 * body + i];
    for (int i = 0; i < 3; ++i) data[3 + i] = 0;
    mju_negQuat(data + 6, s.d->xquat + 4 * body);
    mj_forward(s.m, s.d);
  }
}

MujocoSimulation::~MujocoSimulation() = default;

void MujocoSimulation::setEffortLimits(const Eigen::VectorXd& limits) {
  if (limits.size() != joints()) throw std::invalid_argument("one effort limit per joint expected");
  impl_->effort_limit = limits;
}

double MujocoSimulation::time() const { return impl_->d->time; }

Eigen::VectorXd MujocoSimulation::q() const {
  Eigen::VectorXd out(joints());
  for (int j = 0; j < joints(); ++j) out[j] = impl_->d->qpos[impl_->qpos[j]];
  return out;
}

Eigen::VectorXd MujocoSimulation::v() const {
  Eigen::VectorXd out(joints());
  for (int j = 0; j < joints(); ++j) out[j] = impl_->d->qvel[impl_->dof[j]];
  return out;
}

void MujocoSimulation::setState(const Eigen::VectorXd& q, const Eigen::VectorXd& v) {
  for (int j = 0; j < joints(); ++j) {
    impl_->d->qpos[impl_->qpos[j]] = q[j];
    impl_->d->qvel[impl_->dof[j]] = v[j];
  }
  mj_forward(impl_->m, impl_->d);
}

void MujocoSimulation::step(const std::vector<JointCommand>& command, double duration) {
  Impl& s = *impl_;
  if (static_cast<int>(command.size()) != joints())
    throw std::invalid_argument("command for " + std::to_string(command.size()) + " joints, the simulation has " +
                                std::to_string(joints()));
  const int steps = std::max(1, static_cast<int>(std::lround(duration / s.m->opt.timestep)));
  for (int k = 0; k < steps; ++k) {
    bool saturated = false;
    for (int j = 0; j < joints(); ++j) {
      const JointCommand& c = command[j];
      const double q = s.d->qpos[s.qpos[j]], v = s.d->qvel[s.dof[j]];
      const bool own = c.mode & kModeImpedance;
      const double K = own ? c.stiffness : s.options.default_stiffness;
      const double D = own ? c.damping : s.options.default_damping;
      // The -D v part of the law goes through MuJoCo's joint damping, which its Euler integrator
      // treats implicitly: stable for any D on light links (explicit, D dt / inertia must stay < 2).
      double tau = 0, damping = 0;
      if (c.mode & kModeEffort) tau += c.effort;
      if (c.mode & kModePosition) tau += K * (c.position - q);
      if (c.mode & kModeVelocity) {
        tau += D * c.velocity;
        damping = D;
      }
      if (!std::isfinite(tau) || !std::isfinite(damping) || damping < 0) tau = damping = 0;  // never feed NaN
      const double limit = s.effort_limit[j];
      if (std::abs(tau - damping * v) > limit) {  // saturate the whole law at the effort limit
        tau = std::copysign(limit, tau - damping * v) + damping * v;
        saturated = true;
      }
      s.d->qfrc_applied[s.dof[j]] = tau;
      s.m->dof_damping[s.dof[j]] = s.urdf_damping[j] + damping;
      effort_[j] = tau - damping * v;
    }
    if (saturated) ++saturated_steps_;
    mj_step(s.m, s.d);
  }
}

std::vector<JointCommand> MujocoSimulation::holdCommand(const Eigen::VectorXd& q_hold, double stiffness, double damping) {
  Impl& s = *impl_;
  // Gravity at the hold position, from MuJoCo's own model: qfrc_bias at zero velocity.
  mj_copyData(s.scratch, s.m, s.d);
  for (int j = 0; j < joints(); ++j) s.scratch->qpos[s.qpos[j]] = q_hold[j];
  for (int i = 0; i < s.m->nv; ++i) s.scratch->qvel[i] = 0;
  mj_forward(s.m, s.scratch);
  std::vector<JointCommand> hold(joints());
  for (int j = 0; j < joints(); ++j) {
    JointCommand& c = hold[j];
    c.mode = kModeAll;
    c.position = q_hold[j];
    c.velocity = 0;
    c.effort = s.scratch->qfrc_bias[s.dof[j]];
    c.stiffness = stiffness;
    c.damping = damping;
  }
  return hold;
}

Eigen::Vector3d MujocoSimulation::bodyPosition(const std::string& link) const {
  const int id = mj_name2id(impl_->m, mjOBJ_BODY, link.c_str());
  if (id < 0) throw std::invalid_argument("MuJoCo has no body '" + link + "'");
  mj_kinematics(impl_->m, impl_->d);
  return {impl_->d->xpos[3 * id], impl_->d->xpos[3 * id + 1], impl_->d->xpos[3 * id + 2]};
}

bool MujocoSimulation::hasBody(const std::string& link) const { return mj_name2id(impl_->m, mjOBJ_BODY, link.c_str()) >= 0; }

int MujocoSimulation::equalityCount() const { return impl_->m->neq; }

}  // namespace marmot::executor
