// First-order kinematics checked against central finite differences (double only; the Jet
// derivatives are in test_jet_derivatives.cpp):
//  - frame Jacobians in WORLD, LOCAL and LOCAL_WORLD_ALIGNED: J v is the derivative of the frame
//    placement along q(t) = q ⊕ t v, and equals frameVelocity;
//  - frameJdotV is the derivative of J(q(t)) v, and frameAcceleration / frameClassicalAcceleration
//    equal J a + JdotV and the derivative of frameVelocity along (q ⊕ t v, v + t a);
//  - the centre-of-mass Jacobian is the derivative of com, and vcom = Jcom v;
//  - external wrenches enter RNEA as -J^T w, and ABA inverts that;
//  - M is symmetric positive definite.
// FD: central differences, step kStep; errors are relative, |fd - value| / (1 + max |value|).
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <random>

#include "dynamics/robot_cases.hpp"

namespace marmot {
namespace {

using test::relativeError;
using test::RobotCase;
using test::WorstError;

constexpr double kStep = 1e-5;    // central FD step: truncation ~1e-10, round-off ~1e-11
constexpr double kFdTol = 1e-7;   // relative tolerance for FD comparisons
constexpr double kExactTol = 1e-11;  // relative tolerance for identities that hold exactly
constexpr int kTrials = 5;
constexpr ReferenceFrame kAllRf[] = {ReferenceFrame::World, ReferenceFrame::Local,
                                     ReferenceFrame::LocalWorldAligned};

const char* rfName(ReferenceFrame rf) {
  switch (rf) {
    case ReferenceFrame::World: return "WORLD";
    case ReferenceFrame::Local: return "LOCAL";
    case ReferenceFrame::LocalWorldAligned: return "LOCAL_WORLD_ALIGNED";
  }
  return "?";
}

/// Twist of a moving frame at t = 0 from its placements at -h, 0, +h, in reference rf. LOCAL is
/// (R0^T dp/dt, vee(R0^T dR/dt)); WORLD is the spatial twist (dp/dt + p0 × w, w) with world w;
/// LOCAL_WORLD_ALIGNED is (dp/dt, w) with world w.
Vec6<double> twistByFiniteDifference(const SE3<double>& m0, const SE3<double>& mp, const SE3<double>& mm,
                                     double h, ReferenceFrame rf) {
  const Mat3<double> dR = (mp.R - mm.R) / (2.0 * h);
  const Vec3<double> dp = (mp.p - mm.p) / (2.0 * h);
  const Mat3<double> wl_hat = m0.R.transpose() * dR;  // skew up to O(h^2)
  const Vec3<double> w_local(0.5 * (wl_hat(2, 1) - wl_hat(1, 2)), 0.5 * (wl_hat(0, 2) - wl_hat(2, 0)),
                             0.5 * (wl_hat(1, 0) - wl_hat(0, 1)));
  const Vec3<double> w_world = m0.R * w_local;
  Vec6<double> out;
  switch (rf) {
    case ReferenceFrame::Local:
      out << m0.R.transpose() * dp, w_local;
      break;
    case ReferenceFrame::World:
      out << dp + m0.p.cross(w_world), w_world;
      break;
    case ReferenceFrame::LocalWorldAligned:
      out << dp, w_world;
      break;
  }
  return out;
}

class Derivatives : public ::testing::TestWithParam<RobotCase> {};

TEST_P(Derivatives, FrameJacobianIsDerivativeOfPlacementAndGivesFrameVelocity) {
  MARMOT_LOAD_ROBOT_CASE(model, GetParam());
  WorstError worst(GetParam().label);
  Data<double> data(model), data_p(model), data_m(model);
  Mat6X<double> J(6, model.nv);
  std::mt19937 rng(7);
  for (int trial = 0; trial < kTrials; ++trial) {
    const VecX<double> q = randomConfiguration(model, rng);
    const VecX<double> v = test::randomTangent(model, rng);
    const VecX<double> qp = integrate(model, q, kStep * v), qm = integrate(model, q, -kStep * v);
    computeJointJacobians<double>(model, data, q);
    forwardKinematics<double>(model, data, q, v);  // data.J stays from computeJointJacobians
    updateFramePlacements<double>(model, data);
    forwardKinematics<double>(model, data_p, qp);
    updateFramePlacements<double>(model, data_p);
    forwardKinematics<double>(model, data_m, qm);
    updateFramePlacements<double>(model, data_m);
    for (FrameIndex f = 0; f < model.nframes(); ++f) {
      for (ReferenceFrame rf : kAllRf) {
        frameJacobian<double>(model, data, f, rf, J);
        const Vec6<double> Jv = J * v;
        const Vec6<double> fd = twistByFiniteDifference(data.oMf[f], data_p.oMf[f], data_m.oMf[f], kStep, rf);
        const double e_fd = relativeError(Jv, fd);
        worst.record(std::string("J v vs FD, ") + rfName(rf), e_fd);
        EXPECT_LT(e_fd, kFdTol) << "frame '" << model.frames[f].name << "' " << rfName(rf) << " trial " << trial
                                << "\nJ v = " << Jv.transpose() << "\nFD  = " << fd.transpose();
        const Vec6<double> vf = frameVelocity<double>(model, data, f, rf).toVector();
        const double e_v = relativeError(vf, Jv);
        worst.record(std::string("frameVelocity vs J v, ") + rfName(rf), e_v);
        EXPECT_LT(e_v, kExactTol) << "frame '" << model.frames[f].name << "' " << rfName(rf);
      }
    }
  }
}

TEST_P(Derivatives, FrameJdotVIsDerivativeOfJv) {
  MARMOT_LOAD_ROBOT_CASE(model, GetParam());
  WorstError worst(GetParam().label);
  Data<double> data(model), data_p(model), data_m(model);
  Mat6X<double> Jp(6, model.nv), Jm(6, model.nv);
  const VecX<double> zero = VecX<double>::Zero(model.nv);
  std::mt19937 rng(11);
  for (int trial = 0; trial < kTrials; ++trial) {
    const VecX<double> q = randomConfiguration(model, rng);
    const VecX<double> v = test::randomTangent(model, rng);
    const VecX<double> qp = integrate(model, q, kStep * v), qm = integrate(model, q, -kStep * v);
    forwardKinematics<double>(model, data, q, v, zero);
    computeJointJacobians<double>(model, data_p, qp);
    computeJointJacobians<double>(model, data_m, qm);
    for (FrameIndex f = 0; f < model.nframes(); ++f) {
      for (ReferenceFrame rf : kAllRf) {
        frameJacobian<double>(model, data_p, f, rf, Jp);
        frameJacobian<double>(model, data_m, f, rf, Jm);
        const Vec6<double> fd = (Jp * v - Jm * v) / (2.0 * kStep);
        const Vec6<double> jdotv = frameJdotV<double>(model, data, f, rf).toVector();
        const double e = relativeError(jdotv, fd);
        worst.record(std::string("JdotV vs FD, ") + rfName(rf), e);
        EXPECT_LT(e, kFdTol) << "frame '" << model.frames[f].name << "' " << rfName(rf) << " trial " << trial
                             << "\nJdotV = " << jdotv.transpose() << "\nFD    = " << fd.transpose();
        // At a = 0 the documented identities: frameAcceleration for LOCAL and WORLD,
        // frameClassicalAcceleration for LOCAL_WORLD_ALIGNED.
        const Vec6<double> acc = rf == ReferenceFrame::LocalWorldAligned
                                     ? frameClassicalAcceleration<double>(model, data, f, rf).toVector()
                                     : frameAcceleration<double>(model, data, f, rf).toVector();
        const double e_acc = relativeError(acc, jdotv);
        worst.record(std::string("acceleration at a=0 vs JdotV, ") + rfName(rf), e_acc);
        EXPECT_LT(e_acc, kExactTol) << "frame '" << model.frames[f].name << "' " << rfName(rf);
      }
    }
  }
}

TEST_P(Derivatives, FrameAccelerationsAreJaPlusJdotVAndDerivativeOfFrameVelocity) {
  MARMOT_LOAD_ROBOT_CASE(model, GetParam());
  WorstError worst(GetParam().label);
  Data<double> data(model), data0(model), data_p(model), data_m(model);
  Mat6X<double> J(6, model.nv);
  const VecX<double> zero = VecX<double>::Zero(model.nv);
  std::mt19937 rng(13);
  for (int trial = 0; trial < kTrials; ++trial) {
    const VecX<double> q = randomConfiguration(model, rng);
    const VecX<double> v = test::randomTangent(model, rng);
    const VecX<double> a = test::randomTangent(model, rng);
    // Along q(t) = q ⊕ t v with velocity v(t) = v + t a: q'(0) = v, v'(0) = a.
    const VecX<double> qp = integrate(model, q, kStep * v), qm = integrate(model, q, -kStep * v);
    const VecX<double> vp = v + kStep * a, vm = v - kStep * a;
    computeJointJacobians<double>(model, data, q);
    forwardKinematics<double>(model, data, q, v, a);
    forwardKinematics<double>(model, data0, q, v, zero);
    forwardKinematics<double>(model, data_p, qp, vp);
    forwardKinematics<double>(model, data_m, qm, vm);
    for (FrameIndex f = 0; f < model.nframes(); ++f) {
      const std::string frame = model.frames[f].name;
      // Spatial accelerations (LOCAL, WORLD) are J a + JdotV and d/dt of frameVelocity.
      for (ReferenceFrame rf : {ReferenceFrame::Local, ReferenceFrame::World}) {
        frameJacobian<double>(model, data, f, rf, J);
        const Vec6<double> acc = frameAcceleration<double>(model, data, f, rf).toVector();
        const Vec6<double> expected = J * a + frameJdotV<double>(model, data0, f, rf).toVector();
        const double e = relativeError(acc, expected);
        worst.record(std::string("frameAcceleration vs J a + JdotV, ") + rfName(rf), e);
        EXPECT_LT(e, kExactTol) << "frame '" << frame << "' " << rfName(rf);
        const Vec6<double> fd = (frameVelocity<double>(model, data_p, f, rf).toVector() -
                                 frameVelocity<double>(model, data_m, f, rf).toVector()) / (2.0 * kStep);
        const double e_fd = relativeError(acc, fd);
        worst.record(std::string("frameAcceleration vs FD of frameVelocity, ") + rfName(rf), e_fd);
        EXPECT_LT(e_fd, kFdTol) << "frame '" << frame << "' " << rfName(rf) << " trial " << trial;
      }
      // LOCAL_WORLD_ALIGNED frameAcceleration is the LOCAL one with world axes (Pinocchio).
      {
        const Vec6<double> local = frameAcceleration<double>(model, data, f, ReferenceFrame::Local).toVector();
        const Mat3<double> R = framePlacement<double>(model, data, f).R;
        Vec6<double> rotated;
        rotated << R * local.head<3>(), R * local.tail<3>();
        const Vec6<double> lwa =
            frameAcceleration<double>(model, data, f, ReferenceFrame::LocalWorldAligned).toVector();
        EXPECT_LT(relativeError(lwa, rotated), kExactTol) << "frame '" << frame << "'";
      }
      // Classical acceleration: LOCAL_WORLD_ALIGNED (and WORLD, which the header defines the same)
      // is J_lwa a + JdotV_lwa and d/dt of the LOCAL_WORLD_ALIGNED velocity (dp/dt, w).
      frameJacobian<double>(model, data, f, ReferenceFrame::LocalWorldAligned, J);
      const Vec6<double> classical_expected =
          J * a + frameJdotV<double>(model, data0, f, ReferenceFrame::LocalWorldAligned).toVector();
      const Vec6<double> fd_lwa =
          (frameVelocity<double>(model, data_p, f, ReferenceFrame::LocalWorldAligned).toVector() -
           frameVelocity<double>(model, data_m, f, ReferenceFrame::LocalWorldAligned).toVector()) /
          (2.0 * kStep);
      for (ReferenceFrame rf : {ReferenceFrame::LocalWorldAligned, ReferenceFrame::World}) {
        const Vec6<double> classical = frameClassicalAcceleration<double>(model, data, f, rf).toVector();
        const double e = relativeError(classical, classical_expected);
        worst.record(std::string("frameClassicalAcceleration vs J a + JdotV (LWA), ") + rfName(rf), e);
        EXPECT_LT(e, kExactTol) << "frame '" << frame << "' " << rfName(rf);
        const double e_fd = relativeError(classical, fd_lwa);
        worst.record(std::string("frameClassicalAcceleration vs FD, ") + rfName(rf), e_fd);
        EXPECT_LT(e_fd, kFdTol) << "frame '" << frame << "' " << rfName(rf) << " trial " << trial;
      }
      // LOCAL classical acceleration is the LOCAL_WORLD_ALIGNED one in the frame's axes.
      const Mat3<double> R = framePlacement<double>(model, data, f).R;
      Vec6<double> local_expected;
      local_expected << R.transpose() * classical_expected.head<3>(), R.transpose() * classical_expected.tail<3>();
      const Vec6<double> local_classical =
          frameClassicalAcceleration<double>(model, data, f, ReferenceFrame::Local).toVector();
      EXPECT_LT(relativeError(local_classical, local_expected), kExactTol) << "frame '" << frame << "'";
    }
  }
}

TEST_P(Derivatives, CenterOfMassJacobianIsDerivativeOfCenterOfMass) {
  MARMOT_LOAD_ROBOT_CASE(model, GetParam());
  WorstError worst(GetParam().label);
  Data<double> data(model), data_p(model), data_m(model);
  std::mt19937 rng(17);
  for (int trial = 0; trial < kTrials; ++trial) {
    const VecX<double> q = randomConfiguration(model, rng);
    const VecX<double> v = test::randomTangent(model, rng);
    const Mat3X<double> Jcom = jacobianCenterOfMass<double>(model, data, q);
    Mat3X<double> fd(3, model.nv);
    for (int k = 0; k < model.nv; ++k) {
      const VecX<double> dk = kStep * VecX<double>::Unit(model.nv, k);
      const Vec3<double> cp = centerOfMass<double>(model, data_p, integrate(model, q, dk));
      const Vec3<double> cm = centerOfMass<double>(model, data_m, integrate(model, q, -dk));
      fd.col(k) = (cp - cm) / (2.0 * kStep);
    }
    const double e = relativeError(Jcom, fd);
    worst.record("Jcom vs FD", e);
    EXPECT_LT(e, kFdTol) << "trial " << trial << "\nJcom =\n" << Jcom << "\nFD =\n" << fd;
    centerOfMass<double>(model, data_p, q, v);
    const double e_v = relativeError(data_p.vcom, Vec3<double>(Jcom * v));
    worst.record("vcom vs Jcom v", e_v);
    EXPECT_LT(e_v, kExactTol);
    EXPECT_LT(relativeError(data_p.com, data.com), kExactTol);
    EXPECT_NEAR(data.mass, model.totalMass(), 1e-12 * model.totalMass());
  }
}

TEST_P(Derivatives, ExternalWrenchesEnterRneaAsJacobianTransposeAndAbaInvertsThem) {
  MARMOT_LOAD_ROBOT_CASE(model, GetParam());
  WorstError worst(GetParam().label);
  Data<double> data(model);
  Mat6X<double> J(6, model.nv);
  std::mt19937 rng(19);
  std::normal_distribution<double> n(0.0, 10.0);
  std::uniform_int_distribution<int> pick(0, model.nframes() - 1);
  for (int trial = 0; trial < kTrials; ++trial) {
    const VecX<double> q = randomConfiguration(model, rng);
    const VecX<double> v = test::randomTangent(model, rng);
    const VecX<double> a = test::randomTangent(model, rng);
    const VecX<double> tau0 = rnea<double>(model, data, q, v, a);
    computeJointJacobians<double>(model, data, q);
    // Three wrenches on random frames, one in each reference.
    std::vector<FrameWrench<double>> wrenches;
    VecX<double> expected = tau0;
    for (ReferenceFrame rf : kAllRf) {
      FrameWrench<double> w;
      w.frame = pick(rng);
      w.reference = rf;
      w.wrench = Force<double>(Vec3<double>(n(rng), n(rng), n(rng)), Vec3<double>(n(rng), n(rng), n(rng)));
      frameJacobian<double>(model, data, w.frame, rf, J);
      expected -= J.transpose() * w.wrench.toVector();
      wrenches.push_back(w);
    }
    const VecX<double> tau = rnea<double>(model, data, q, v, a, wrenches);
    const double e = relativeError(tau, expected);
    worst.record("rnea(fext) vs rnea - sum J^T w", e);
    EXPECT_LT(e, kExactTol) << "trial " << trial;
    const VecX<double> ddq = aba<double>(model, data, q, v, tau, wrenches);
    const double e_aba = relativeError(ddq, a);
    worst.record("aba(rnea(fext), fext) vs a", e_aba);
    EXPECT_LT(e_aba, 1e-8) << "trial " << trial;
  }
}

TEST_P(Derivatives, MassMatrixIsSymmetricPositiveDefinite) {
  MARMOT_LOAD_ROBOT_CASE(model, GetParam());
  Data<double> data(model);
  std::mt19937 rng(23);
  double worst_ratio = 1.0;
  for (int trial = 0; trial < 20; ++trial) {
    const VecX<double> q = randomConfiguration(model, rng);
    const MatX<double> M = crba<double>(model, data, q);
    EXPECT_LT((M - M.transpose()).cwiseAbs().maxCoeff(), 1e-14 * (1.0 + M.cwiseAbs().maxCoeff()));
    const Eigen::LLT<MatX<double>> llt(M);
    EXPECT_EQ(llt.info(), Eigen::Success) << "trial " << trial;
    const Eigen::SelfAdjointEigenSolver<MatX<double>> eig(M);
    const double lo = eig.eigenvalues().minCoeff(), hi = eig.eigenvalues().maxCoeff();
    EXPECT_GT(lo, 0.0) << "trial " << trial;
    worst_ratio = std::min(worst_ratio, lo / hi);
  }
  std::printf("[ worst    ] %s smallest eig(M) / largest: %.3g\n", GetParam().label, worst_ratio);
}

INSTANTIATE_TEST_SUITE_P(Robots, Derivatives, ::testing::ValuesIn(test::derivativeRobotCases()),
                         test::robotCaseName);

}  // namespace
}  // namespace marmot
