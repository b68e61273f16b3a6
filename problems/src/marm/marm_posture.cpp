#include "marmot/problems/marm/marm_posture.hpp"

#include "marmot/dynamics/kinematics.hpp"
#include "marmot/problems/marm/marm_urdf.hpp"

namespace marmot::marm {
namespace {

void placeBase(const Model& model, VecX<double>& q, double base_height) {
  if (!model.hasFreeFlyerRoot()) return;
  const int i = model.joints[1].idx_q;
  q.segment<7>(i) << 0.0, 0.0, base_height, 0.0, 0.0, 0.0, 1.0;
}

}  // namespace

VecX<double> extendedConfiguration(const Model& model, double base_height) {
  VecX<double> q = VecX<double>::Zero(model.nq);
  placeBase(model, q, base_height);
  return q;
}

VecX<double> standingConfiguration(const Model& model, MarmVariant variant, double base_height) {
  VecX<double> q = extendedConfiguration(model, base_height);
  const std::pair<MarmJointRole, double> posture[] = {{MarmJointRole::HipPitch, kStandingHipPitch},
                                                      {MarmJointRole::Knee, kStandingKnee},
                                                      {MarmJointRole::WristPitch, kStandingWristPitch}};
  for (int arm = 1; arm <= kMarmArms; ++arm)
    for (const auto& [role, angle] : posture) {
      const JointIndex j = model.jointIndex(marmJointName(arm, jointNumber(variant, role)));
      q[model.joints[j].idx_q] = angle;
    }
  return q;
}

double standingBaseHeight(const Model& model, MarmVariant variant) {
  const VecX<double> q = standingConfiguration(model, variant, 0.0);
  Data<double> data(model);
  forwardKinematics(model, data, q);
  const SE3<double> tcp = framePlacement(model, data, model.frameIndex(marmTcpFrame(1)));
  // Without a free-flyer the base sits at the origin, so the same height applies.
  return -tcp.p.z();
}

}  // namespace marmot::marm
