#include "fused_mujoco_model.hpp"

#include <mujoco/mujoco.h>

#include <cstring>
#include <stdexcept>

namespace marmot::bench {
namespace {

mjModel* loadUrdfString(const std::string& xml) {
  static const char* kName = "marmot_bench_fused.urdf";
  auto vfs = std::make_unique<mjVFS>();  // ~2 MB: not on the stack
  mj_defaultVFS(vfs.get());
  if (mj_makeEmptyFileVFS(vfs.get(), kName, static_cast<int>(xml.size())) != 0)
    throw std::runtime_error("FusedMujocoModel: cannot create MuJoCo's virtual file");
  std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), kName)], xml.data(), xml.size());
  char error[1024] = "";
  mjModel* m = mj_loadXML(kName, vfs.get(), error, sizeof error);
  mj_deleteVFS(vfs.get());
  if (!m) throw std::runtime_error(std::string("FusedMujocoModel: MuJoCo refused the model: ") + error);
  return m;
}

}  // namespace

FusedMujocoModel::FusedMujocoModel(const std::string& oracle_xml, const test::MujocoModel& reference) {
  const std::string unfused = "fusestatic=\"false\"";
  std::string xml = oracle_xml;
  const auto at = xml.find(unfused);
  if (at == std::string::npos)
    throw std::runtime_error("FusedMujocoModel: the oracle URDF has no " + unfused + " compiler option to flip");
  xml.replace(at, unfused.size(), "fusestatic=\"true\"");
  m_ = loadUrdfString(xml);

  const mjModel* ref = reference.mujocoModel();
  m_->opt = ref->opt;  // disable flags and gravity of the oracle
  bool same = m_->nq == ref->nq && m_->nv == ref->nv && m_->njnt == ref->njnt;
  for (int j = 0; same && j < m_->njnt; ++j)
    same = m_->jnt_type[j] == ref->jnt_type[j] && m_->jnt_qposadr[j] == ref->jnt_qposadr[j] &&
           m_->jnt_dofadr[j] == ref->jnt_dofadr[j] &&
           std::strcmp(m_->names + m_->name_jntadr[j], ref->names + ref->name_jntadr[j]) == 0;
  if (!same) {
    mj_deleteModel(m_);
    throw std::runtime_error("FusedMujocoModel: fusing fixed links changed MuJoCo's joint or dof layout");
  }
}

FusedMujocoModel::~FusedMujocoModel() { mj_deleteModel(m_); }

}  // namespace marmot::bench
