// MARM kinematics from marmot's forward kinematics on the generated model: the 120 degree symmetry of
// the limbs, the fully extended height, the MARM team's start posture, and the reach of the offset
// and in-line designs with the SIROM axis vertical (the paper's workspace analysis, section II-C).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <numbers>
#include <random>

#include "marmot/dynamics/dynamics.hpp"
#include "marmot/problems/marm/marm_posture.hpp"
#include "marmot/problems/marm/marm_urdf.hpp"

namespace marmot::marm {
namespace {

constexpr double kPi = std::numbers::pi;

Mat3<double> rotZ(double angle) { return Eigen::AngleAxisd(angle, Vec3<double>::UnitZ()).toRotationMatrix(); }

SE3<double> placement(const Model& model, Data<double>& data, const VecX<double>& q, const std::string& frame) {
  forwardKinematics(model, data, q);
  return framePlacement(model, data, model.frameIndex(frame));
}

/// q with the same limb angles `limb` (size jointsPerLimb) on every arm; base (if any) at identity.
VecX<double> sameAnglesOnEveryArm(const Model& model, const VecX<double>& limb) {
  VecX<double> q = extendedConfiguration(model, 0.0);
  for (int arm = 1; arm <= 3; ++arm)
    for (int k = 0; k < limb.size(); ++k) q[model.joints[model.jointIndex(marmJointName(arm, k + 1))].idx_q] = limb[k];
  return q;
}

class MarmKinematics : public ::testing::TestWithParam<MarmVariant> {};

TEST_P(MarmKinematics, LimbsAreRelatedBy120DegreeRotations) {
  const MarmVariant variant = GetParam();
  const Model model = marmModel(MarmParameters::preset(MarmPreset::Final, variant), false);
  Data<double> data(model);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> angle(-2.0, 2.0);
  const int n = jointsPerLimb(variant);
  double worst = 0.0;
  for (int trial = 0; trial < 50; ++trial) {
    VecX<double> limb(n);
    for (int k = 0; k < n; ++k) limb[k] = angle(rng);
    const VecX<double> q = sameAnglesOnEveryArm(model, limb);
    forwardKinematics(model, data, q);
    updateFramePlacements(model, data);
    std::vector<std::string> suffixes;
    for (int k = 1; k <= n; ++k) suffixes.push_back("link_" + std::to_string(k));
    suffixes.push_back("TCP");
    for (const std::string& suffix : suffixes) {
      const SE3<double>& a1 = data.oMf[model.frameIndex("arm_1_" + suffix)];
      for (int arm = 2; arm <= 3; ++arm) {
        const SE3<double>& ai = data.oMf[model.frameIndex("arm_" + std::to_string(arm) + "_" + suffix)];
        const Mat3<double> Rz = rotZ(2 * kPi * (arm - 1) / 3);
        worst = std::max({worst, (ai.R - Rz * a1.R).cwiseAbs().maxCoeff(), (ai.p - Rz * a1.p).cwiseAbs().maxCoeff()});
      }
    }
  }
  EXPECT_LT(worst, 1e-14);
}

TEST_P(MarmKinematics, FullyExtendedHeightIs147ForTheDefaultLengths) {
  // Fully extended: every joint at 0, each limb hanging straight down from its hip; the height is
  // from the pelvis top to the SIROM faces (the lowest points).
  MarmParameters p = MarmParameters::preset(MarmPreset::Final, GetParam());
  const auto height = [](const MarmParameters& params) {
    const Model model = marmModel(params, true);
    Data<double> data(model);
    const VecX<double> q = extendedConfiguration(model, 0.0);
    double lowest = 0.0;
    for (int arm = 1; arm <= 3; ++arm) {
      const SE3<double> tcp = placement(model, data, q, marmTcpFrame(arm));
      lowest = std::min(lowest, tcp.p.z());
      EXPECT_NEAR(tcp.R.col(2).dot(-Vec3<double>::UnitZ()), 1.0, 1e-15);  // approach axis down
    }
    return params.pelvis_height / 2 - lowest;
  };
  EXPECT_NEAR(height(p), 1.47, 1e-12);
  p.thigh_length += 0.05;
  p.shin_length -= 0.02;
  EXPECT_NEAR(height(p), 1.47 + 0.03, 1e-12);
}

TEST_P(MarmKinematics, StartPostureStandsOnTheThreeFeetAtBaseHeight072) {
  const MarmVariant variant = GetParam();
  const MarmParameters p = MarmParameters::preset(MarmPreset::Final, variant);
  const Model model = marmModel(p, true);
  Data<double> data(model);
  const double h = standingBaseHeight(model, variant);
  std::cout << "[marm] " << toString(variant) << ": start posture base height " << h << " m\n";
  EXPECT_NEAR(h, kNominalBaseHeight, 1e-5);

  const VecX<double> q = standingConfiguration(model, variant, kNominalBaseHeight);
  double radius1 = 0.0;
  for (int arm = 1; arm <= 3; ++arm) {
    const SE3<double> tcp = placement(model, data, q, marmTcpFrame(arm));
    EXPECT_NEAR(tcp.p.z(), 0.0, 1e-5) << "arm " << arm;                 // on the ground
    EXPECT_GT(tcp.R.col(2).dot(-Vec3<double>::UnitZ()), 1.0 - 1e-15);   // approach axis into the ground
    const double radius = tcp.p.head<2>().norm();
    if (arm == 1) radius1 = radius;
    EXPECT_NEAR(radius, radius1, 1e-12);
    // The foot lies outside the hip: the limbs spread like a spider's.
    EXPECT_GT(radius, p.hip_mount_radius + 0.1);
    std::cout << "[marm]   arm " << arm << " TCP at (" << tcp.p.transpose() << ")\n";
  }
  // Every link stays above the ground; the knees are the highest points of the limbs.
  forwardKinematics(model, data, q);
  updateFramePlacements(model, data);
  for (int arm = 1; arm <= 3; ++arm) {
    const double knee_z = data.oMi[model.jointIndex(marmJointName(arm, jointNumber(variant, MarmJointRole::Knee)))].p.z();
    EXPECT_GT(knee_z, kNominalBaseHeight - p.pelvis_height / 2 - p.hip_yaw_length);
  }
  // Statically: the centre of mass is above the centre of the support triangle.
  centerOfMass(model, data, q);
  EXPECT_NEAR(data.com.head<2>().norm(), 0.0, 1e-12);
}

/// The TCP's distance from the hip yaw axis of arm 1 and whether the approach axis is vertical.
struct Reach {
  double distance;
  double verticality;  ///< dot(TCP z, -world z)
  double radial;       ///< signed, along the limb's radial direction x of joint 1
};

Reach reachOfArm1(const Model& model, Data<double>& data, const VecX<double>& q) {
  forwardKinematics(model, data, q);
  const SE3<double>& hip = data.oMi[model.jointIndex(marmJointName(1, 1))];
  const SE3<double> tcp = framePlacement(model, data, model.frameIndex(marmTcpFrame(1)));
  const Vec3<double> d = tcp.p - hip.p, axis = hip.R.col(2);
  const Vec3<double> across = d - d.dot(axis) * axis;
  return {across.norm(), tcp.R.col(2).dot(-Vec3<double>::UnitZ()), d.dot(hip.R.col(0))};
}

/// Arm 1 of a 6-DoF model with hip yaw q1, hip pitch q2, knee q3, wrist yaw q4 in {0, pi}, the
/// wrist pitch that keeps the SIROM axis vertical, distal yaw q6.
VecX<double> verticalToolConfiguration(const Model& model, double q1, double q2, double q3, bool wrist_flipped, double q6) {
  VecX<double> limb(6);
  // Hip and wrist pitch turn about +y, the knee about -y: the tool stays vertical (as at q = 0)
  // when q2 - q3 + q5 = 0; a wrist yaw of pi reverses the wrist pitch axis.
  limb << q1, q2, q3, wrist_flipped ? kPi : 0.0, wrist_flipped ? q2 - q3 : q3 - q2, q6;
  return sameAnglesOnEveryArm(model, limb);
}

bool withinLimits(const Model& model, const VecX<double>& q) {
  return ((q - model.lower_position).array() >= 0).all() && ((model.upper_position - q).array() >= 0).all();
}

INSTANTIATE_TEST_SUITE_P(Marm, MarmKinematics,
                         ::testing::Values(MarmVariant::SixDofOffset, MarmVariant::SixDofInline,
                                           MarmVariant::SevenDofOffset),
                         [](const auto& info) {
                           std::string name = toString(info.param);
                           for (char& c : name)
                             if (c == '-') c = '_';
                           return "v" + name;
                         });

TEST(MarmReach, OffsetAnkleCannotComeCloserThanDminInlineReachesTheAxis) {
  for (MarmVariant variant : {MarmVariant::SixDofOffset, MarmVariant::SixDofInline}) {
    const MarmParameters p = MarmParameters::preset(MarmPreset::Final, variant);
    const Model model = marmModel(p, false);
    Data<double> data(model);
    const double d_min = p.wristPitchOffset();  // pitch_offset, or 0 in line
    const double d_max = std::hypot(p.thigh_length + p.shin_length, d_min);

    // Random configurations with the SIROM axis vertical: never closer than D_min, never beyond D_max.
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    double closest = 1e9, farthest = 0.0;
    int kept = 0;
    for (int trial = 0; trial < 20000; ++trial) {
      const double q2 = -1.5 + 1.5 * u(rng), q3 = 2.9 * u(rng);
      const VecX<double> q = verticalToolConfiguration(model, 2.0 * u(rng), q2, q3, trial % 2 == 1, kPi * u(rng));
      if (!withinLimits(model, q)) continue;
      const Reach r = reachOfArm1(model, data, q);
      ASSERT_GT(r.verticality, 1.0 - 1e-12) << "the construction must keep the tool vertical";
      closest = std::min(closest, r.distance);
      farthest = std::max(farthest, r.distance);
      ++kept;
    }
    ASSERT_GT(kept, 5000);
    EXPECT_GE(closest, d_min - 1e-12) << toString(variant);
    EXPECT_LE(farthest, d_max + 1e-12) << toString(variant);

    // The near limit: knee at the start posture's -2.3, hip pitch found by bisection so that the
    // wrist is over the hip yaw axis (no radial component left).
    double lo = -1.9, hi = 0.0;
    const auto radial = [&](double q2) { return reachOfArm1(model, data, verticalToolConfiguration(model, 0, q2, -2.3, false, 0)).radial; };
    ASSERT_GT(radial(lo), 0.0);
    ASSERT_LT(radial(hi), 0.0);
    for (int it = 0; it < 200; ++it) {
      const double mid = 0.5 * (lo + hi);
      (radial(mid) > 0 ? lo : hi) = mid;
    }
    const Reach near = reachOfArm1(model, data, verticalToolConfiguration(model, 0, lo, -2.3, false, 0));
    EXPECT_NEAR(near.distance, d_min, 1e-9) << toString(variant);
    // The far limit: limb stretched horizontally, tool hanging vertical.
    const Reach far = reachOfArm1(model, data, verticalToolConfiguration(model, 0, -kPi / 2, 0, false, 0));
    EXPECT_NEAR(far.distance, d_max, 1e-12) << toString(variant);
    std::cout << "[marm] " << toString(variant) << ": TCP distance from the hip yaw axis with the SIROM axis vertical: "
              << "sampled " << closest << " .. " << farthest << " m over " << kept << " configurations; near limit "
              << near.distance << " m (hip pitch " << lo << ", knee -2.3), far limit " << far.distance << " m\n";
  }
}

}  // namespace
}  // namespace marmot::marm
