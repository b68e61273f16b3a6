#pragma once
// MuJoCo's best configuration of the same model: the oracle URDF loaded with fusestatic="true",
// so that, like marmot, MuJoCo merges the links of fixed joints into their parent body instead of
// carrying (and propagating) a body per URDF link. Used for timing; its states come from the
// unfused test::MujocoModel, whose joint and dof layout it is checked to share.
#include <memory>
#include <string>

#include "support/mujoco_model.hpp"

struct mjModel_;

namespace marmot::bench {

class FusedMujocoModel {
 public:
  /// Loads `oracle_xml` (from test::makeOracleUrdf) with fixed links fused, with the disable flags
  /// and gravity of `reference`. Throws std::runtime_error if MuJoCo refuses it or if its joints
  /// or dofs are not laid out as in `reference` (then the state maps would not apply).
  FusedMujocoModel(const std::string& oracle_xml, const test::MujocoModel& reference);
  ~FusedMujocoModel();
  FusedMujocoModel(const FusedMujocoModel&) = delete;
  FusedMujocoModel& operator=(const FusedMujocoModel&) = delete;

  const mjModel_* mujocoModel() const { return m_; }

 private:
  mjModel_* m_ = nullptr;
};

}  // namespace marmot::bench
