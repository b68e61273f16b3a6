#pragma once
// MuJoCo 2.2.2 as an independent oracle for marmot's rigid-body dynamics (tests and benchmarks).
//
// 1. makeOracleUrdf() turns a URDF into one both implementations load with the same dynamics
//    (MuJoCo refuses or alters some URDFs; see docs/dynamics-oracle.md).
// 2. MujocoModel loads that string into MuJoCo and maps marmot's coordinates onto MuJoCo's:
//    per marmot velocity index the MuJoCo dof, per marmot Body frame the MuJoCo body (by name),
//    and the free-joint conventions:
//      marmot  q = (p, qx, qy, qz, qw),  v = (R^T p', w_body),     a = dv/dt
//      MuJoCo  qpos = (p, qw, qx, qy, qz), qvel = (p', w_body)
//    so qvel = T v with T = diag(R, I) per free joint, qacc = T a + T' v where T' v = (R (w x v_lin), 0),
//    and generalized forces map by duality: tau_marmot = T^T qfrc_mujoco.
//    The quantity functions below return results in marmot's coordinates, ready to compare.
// Contacts, joint limits, friction loss, passive forces (damping), equality constraints and
// actuation are disabled: the oracle computes the unconstrained rigid-body dynamics only.

#include <memory>
#include <string>
#include <vector>

#include "marmot/dynamics/model.hpp"

struct mjModel_;
struct mjData_;

namespace marmot::test {

/// A URDF corrected so that marmot and MuJoCo model the same rigid bodies.
struct OracleUrdf {
  std::string xml;                 ///< load this string in both implementations
  std::vector<std::string> fixes;  ///< one human-readable line per change made, e.g. for a report
};

/// Name of the floating joint (and of the new root link) that makeOracleUrdf adds for a floating base.
inline constexpr const char* kOracleRootJoint = "root_joint";
inline constexpr const char* kOracleWorldLink = "world";

/// Returns a copy of `urdf_xml` that both marmot and MuJoCo load with identical dynamics:
///  - every <visual> and <collision> is removed (MuJoCo would open meshes; geometry plays no part),
///    and every joint <dynamics> (damping, friction: passive forces, which neither side computes here);
///  - a moving link (child of a non-fixed joint) without mass gets mass 1e-6 kg and inertia 1e-9 kg m^2;
///  - an inertia breaking the triangle inequality gets the smallest δ added to its diagonal
///    (δ = C - A - B of its principal moments, plus 1e-10 C so that MuJoCo's check passes);
///  - a full inertia (non-zero products) is rewritten as its principal moments on rotated inertial
///    axes (same body to ~1e-16): MuJoCo 2.2.2 diagonalises full inertias only to ~1e-7;
///  - floating_base: a root link "world" and a joint "root_joint" of type floating to the original
///    root, so marmot (loaded WITHOUT UrdfOptions::floating_base) builds its free-flyer from the URDF
///    joint and MuJoCo a free joint;
///  - a <mujoco><compiler/></mujoco> element that keeps the URDF's dynamics (no fusing of fixed
///    joints, no inertia from geometry, no inertia balancing, visuals discarded).
/// Throws std::runtime_error naming the problem if the XML is not a URDF it can correct.
OracleUrdf makeOracleUrdf(const std::string& urdf_xml, bool floating_base);

/// MuJoCo's model and data for a marmot Model built from the same XML (RAII; move-only).
/// The quantity functions fill the internal mjData; they are not thread-safe (one object per thread).
class MujocoModel {
 public:
  /// Loads `xml` (a URDF, normally from makeOracleUrdf) into MuJoCo and builds the index maps to
  /// `model`. Throws std::runtime_error with MuJoCo's message if it refuses the XML, or naming the
  /// joint or link of `model` that MuJoCo lacks or models with another joint type.
  /// Keeps a pointer to `model`: it must outlive this object.
  MujocoModel(const std::string& xml, const Model& model);
  ~MujocoModel();
  MujocoModel(MujocoModel&&) noexcept;
  MujocoModel& operator=(MujocoModel&&) noexcept;
  MujocoModel(const MujocoModel&) = delete;
  MujocoModel& operator=(const MujocoModel&) = delete;

  /// The raw MuJoCo objects (e.g. for benchmarks); owned by this object.
  const mjModel_* mujocoModel() const { return m_; }
  mjData_* mujocoData() const { return d_; }

  /// MuJoCo dof index of marmot velocity index i (size model.nv).
  const std::vector<int>& dofOfVelocity() const { return dof_of_v_; }
  /// MuJoCo body id carrying marmot frame f, -1 unless f is a Body frame (size model.nframes()).
  const std::vector<int>& bodyOfFrame() const { return body_of_frame_; }

  // Coordinate maps (marmot -> MuJoCo, and back for forces and accelerations).
  VecX<double> toQpos(const VecX<double>& q) const;
  VecX<double> toQvel(const VecX<double>& q, const VecX<double>& v) const;
  VecX<double> toQacc(const VecX<double>& q, const VecX<double>& v, const VecX<double>& a) const;
  VecX<double> toQfrc(const VecX<double>& q, const VecX<double>& tau) const;
  VecX<double> fromQfrc(const VecX<double>& q, const VecX<double>& qfrc) const;
  VecX<double> fromQacc(const VecX<double>& q, const VecX<double>& v, const VecX<double>& qacc) const;
  /// T (nv x nv, MuJoCo dof rows, marmot velocity columns) with qvel = T v.
  MatX<double> velocityMap(const VecX<double>& q) const;

  /// Writes qpos, qvel (and qacc) into mjData. The quantity functions call it themselves.
  void setState(const VecX<double>& q, const VecX<double>& v, const VecX<double>& a) const;

  // MuJoCo's answers, in marmot's coordinates (dims as marmot's: nq, nv).
  /// Inverse dynamics M a + C v + g (mj_rne with acceleration).
  VecX<double> inverseDynamics(const VecX<double>& q, const VecX<double>& v, const VecX<double>& a) const;
  /// Joint-space inertia T^T M_mj T (mj_crb + mj_fullM).
  MatX<double> massMatrix(const VecX<double>& q) const;
  /// Generalized gravity (inverse dynamics at v = 0, a = 0).
  VecX<double> gravity(const VecX<double>& q) const;
  /// Nonlinear effects C v + g (inverse dynamics at a = 0; includes the free-joint T' v term).
  VecX<double> nonLinearEffects(const VecX<double>& q, const VecX<double>& v) const;
  /// Forward dynamics: the marmot acceleration a under joint forces tau (mj_forward).
  VecX<double> forwardDynamics(const VecX<double>& q, const VecX<double>& v, const VecX<double>& tau) const;
  /// worldMbody of the MuJoCo body carrying Body frame `frame` (xpos, xmat).
  SE3<double> bodyPlacement(const VecX<double>& q, FrameIndex frame) const;
  /// Jacobian of Body frame `frame` (mj_jacBody) in WORLD or LOCAL_WORLD_ALIGNED, 6 x nv, marmot
  /// velocity columns and marmot's (linear, angular) row order, so that twist = J v.
  Mat6X<double> frameJacobian(const VecX<double>& q, FrameIndex frame, ReferenceFrame rf) const;

 private:
  void release();

  const Model* model_ = nullptr;
  mjModel_* m_ = nullptr;
  mjData_* d_ = nullptr;
  std::vector<int> dof_of_v_, qpos_of_joint_, body_of_frame_;
};

}  // namespace marmot::test
