// Derivatives carried by marmot::Jet (ceres::Jet<double, 8>) through the dynamics, against central
// finite differences in double: RNEA w.r.t. q (along the tangent, q ⊕ δ), v and a; ABA w.r.t. q, v
// and tau; frame placements w.r.t. q; integrate and difference. At most 8 directions are seeded per
// evaluation, so an nv-dimensional input takes ceil(nv / 8) Jet passes.
// Errors are relative: max |jet - fd| / (1 + max |fd|) over the whole Jacobian.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <functional>
#include <random>

#include "dynamics/robot_cases.hpp"

namespace marmot {
namespace {

using test::RobotCase;
using test::WorstError;

constexpr double kStep = 1e-6;   // central FD step in double
constexpr double kFdTol = 1e-6;  // relative tolerance of Jet vs FD
constexpr int kTrials = 3;

using JetVec = VecX<Jet>;
template <class S>
using Vec9 = Eigen::Matrix<S, 9, 1>;
using JetFn = std::function<JetVec(const JetVec& delta)>;
using DoubleFn = std::function<VecX<double>(const VecX<double>& delta)>;

/// d f(δ) / dδ at δ = 0 (δ of dimension n) by Jets, seeding 8 directions per pass.
MatX<double> jacobianByJets(int n, const JetFn& f) {
  MatX<double> D;
  for (int k0 = 0; k0 < n; k0 += kJetStride) {
    JetVec delta = JetVec::Constant(n, Jet(0.0));
    const int nd = std::min(kJetStride, n - k0);
    for (int i = 0; i < nd; ++i) delta[k0 + i].v[i] = 1.0;
    const JetVec y = f(delta);
    if (D.size() == 0) D.setZero(y.size(), n);
    for (int r = 0; r < y.size(); ++r)
      for (int i = 0; i < nd; ++i) D(r, k0 + i) = y[r].v[i];
  }
  return D;
}

/// The same by central differences of the double version.
MatX<double> jacobianByFiniteDifferences(int n, const DoubleFn& f) {
  MatX<double> D;
  for (int k = 0; k < n; ++k) {
    const VecX<double> e = kStep * VecX<double>::Unit(n, k);
    const VecX<double> col = (f(e) - f(-e)) / (2.0 * kStep);
    if (D.size() == 0) D.setZero(col.size(), n);
    D.col(k) = col;
  }
  return D;
}

JetVec constant(const VecX<double>& x) { return x.cast<Jet>(); }
VecX<double> values(const JetVec& x) {
  VecX<double> out(x.size());
  for (int i = 0; i < x.size(); ++i) out[i] = x[i].a;
  return out;
}

/// Frame placements flattened: for each frame, R (column-major, 9) then p (3).
template <class S>
VecX<S> flattenPlacements(const Model& model, Data<S>& data) {
  updateFramePlacements<S>(model, data);
  VecX<S> out(12 * model.nframes());
  for (FrameIndex f = 0; f < model.nframes(); ++f) {
    out.template segment<9>(12 * f) = Eigen::Map<const Vec9<S>>(data.oMf[f].R.data());
    out.template segment<3>(12 * f + 9) = data.oMf[f].p;
  }
  return out;
}

class JetDerivatives : public ::testing::TestWithParam<RobotCase> {
 protected:
  /// Compares Jet and FD Jacobians, records and asserts the error; returns the Jet Jacobian.
  MatX<double> compare(WorstError& worst, const std::string& what, int n, const JetFn& fj, const DoubleFn& fd,
                       int trial) {
    const MatX<double> Dj = jacobianByJets(n, fj);
    const MatX<double> Dfd = jacobianByFiniteDifferences(n, fd);
    EXPECT_EQ(Dj.rows(), Dfd.rows());
    const double e = test::relativeError(Dj, Dfd);
    worst.record(what, e);
    EXPECT_LT(e, kFdTol) << what << ", trial " << trial;
    return Dj;
  }
};

TEST_P(JetDerivatives, RneaWithRespectToQTangentVAndA) {
  MARMOT_LOAD_ROBOT_CASE(model, GetParam());
  WorstError worst(GetParam().label);
  Data<double> d(model);
  Data<Jet> dj(model);
  std::mt19937 rng(31);
  for (int trial = 0; trial < kTrials; ++trial) {
    const VecX<double> q = randomConfiguration(model, rng);
    const VecX<double> v = test::randomTangent(model, rng), a = test::randomTangent(model, rng);
    const JetVec qJ = constant(q), vJ = constant(v), aJ = constant(a);
    // Value carried by the Jets equals the double result.
    const JetVec tauJ = rnea<Jet>(model, dj, qJ, vJ, aJ);
    EXPECT_LT(test::relativeError(values(tauJ), rnea<double>(model, d, q, v, a)), 1e-13);
    compare(
        worst, "d rnea / dq (tangent)", model.nv,
        [&](const JetVec& dq) { return JetVec(rnea<Jet>(model, dj, integrate<Jet>(model, qJ, dq), vJ, aJ)); },
        [&](const VecX<double>& dq) { return VecX<double>(rnea<double>(model, d, integrate(model, q, dq), v, a)); },
        trial);
    compare(
        worst, "d rnea / dv", model.nv,
        [&](const JetVec& dv) { return JetVec(rnea<Jet>(model, dj, qJ, JetVec(vJ + dv), aJ)); },
        [&](const VecX<double>& dv) { return VecX<double>(rnea<double>(model, d, q, v + dv, a)); }, trial);
    const MatX<double> dtau_da = compare(
        worst, "d rnea / da", model.nv,
        [&](const JetVec& da) { return JetVec(rnea<Jet>(model, dj, qJ, vJ, JetVec(aJ + da))); },
        [&](const VecX<double>& da) { return VecX<double>(rnea<double>(model, d, q, v, a + da)); }, trial);
    // d tau / d a is the mass matrix.
    const MatX<double> M = crba<double>(model, d, q);
    const double e_M = test::relativeError(dtau_da, M);
    worst.record("d rnea / da vs crba", e_M);
    EXPECT_LT(e_M, 1e-12);
  }
}

TEST_P(JetDerivatives, AbaWithRespectToQTangentVAndTau) {
  MARMOT_LOAD_ROBOT_CASE(model, GetParam());
  WorstError worst(GetParam().label);
  Data<double> d(model);
  Data<Jet> dj(model);
  std::mt19937 rng(37);
  for (int trial = 0; trial < kTrials; ++trial) {
    const VecX<double> q = randomConfiguration(model, rng);
    const VecX<double> v = test::randomTangent(model, rng);
    const VecX<double> tau = rnea<double>(model, d, q, v, test::randomTangent(model, rng));
    const JetVec qJ = constant(q), vJ = constant(v), tauJ = constant(tau);
    compare(
        worst, "d aba / dq (tangent)", model.nv,
        [&](const JetVec& dq) { return JetVec(aba<Jet>(model, dj, integrate<Jet>(model, qJ, dq), vJ, tauJ)); },
        [&](const VecX<double>& dq) { return VecX<double>(aba<double>(model, d, integrate(model, q, dq), v, tau)); },
        trial);
    compare(
        worst, "d aba / dv", model.nv,
        [&](const JetVec& dv) { return JetVec(aba<Jet>(model, dj, qJ, JetVec(vJ + dv), tauJ)); },
        [&](const VecX<double>& dv) { return VecX<double>(aba<double>(model, d, q, v + dv, tau)); }, trial);
    const MatX<double> dddq_dtau = compare(
        worst, "d aba / dtau", model.nv,
        [&](const JetVec& dt) { return JetVec(aba<Jet>(model, dj, qJ, vJ, JetVec(tauJ + dt))); },
        [&](const VecX<double>& dt) { return VecX<double>(aba<double>(model, d, q, v, tau + dt)); }, trial);
    // d ddq / d tau is M^-1.
    const MatX<double> M = crba<double>(model, d, q);
    const double e = test::relativeError(MatX<double>(M * dddq_dtau), MatX<double>::Identity(model.nv, model.nv));
    worst.record("M * d aba / dtau vs I", e);
    EXPECT_LT(e, 1e-9);
  }
}

TEST_P(JetDerivatives, FramePlacementsWithRespectToQTangent) {
  MARMOT_LOAD_ROBOT_CASE(model, GetParam());
  WorstError worst(GetParam().label);
  Data<double> d(model);
  Data<Jet> dj(model);
  Mat6X<double> J(6, model.nv);
  std::mt19937 rng(41);
  for (int trial = 0; trial < kTrials; ++trial) {
    const VecX<double> q = randomConfiguration(model, rng);
    const JetVec qJ = constant(q);
    const MatX<double> D = compare(
        worst, "d placements / dq (tangent)", model.nv,
        [&](const JetVec& dq) {
          forwardKinematics<Jet>(model, dj, integrate<Jet>(model, qJ, dq));
          return flattenPlacements<Jet>(model, dj);
        },
        [&](const VecX<double>& dq) {
          forwardKinematics<double>(model, d, integrate(model, q, dq));
          return flattenPlacements<double>(model, d);
        },
        trial);
    // The same derivative read through the LOCAL_WORLD_ALIGNED Jacobian: dp/dδ = J_lin and
    // dR/dδ_k = [J_ang,k]x R.
    computeJointJacobians<double>(model, d, q);
    updateFramePlacements<double>(model, d);
    double e = 0.0;
    for (FrameIndex f = 0; f < model.nframes(); ++f) {
      frameJacobian<double>(model, d, f, ReferenceFrame::LocalWorldAligned, J);
      for (int k = 0; k < model.nv; ++k) {
        const Mat3<double> dR = skew<double>(J.col(k).tail<3>()) * d.oMf[f].R;
        e = std::max(e, (Eigen::Map<const Vec9<double>>(dR.data()) - D.block<9, 1>(12 * f, k)).cwiseAbs().maxCoeff());
        e = std::max(e, (J.col(k).head<3>() - D.block<3, 1>(12 * f + 9, k)).cwiseAbs().maxCoeff());
      }
    }
    worst.record("d placements / dq vs frame Jacobians", e);
    EXPECT_LT(e, 1e-12);
  }
}

TEST_P(JetDerivatives, IntegrateAndDifference) {
  MARMOT_LOAD_ROBOT_CASE(model, GetParam());
  WorstError worst(GetParam().label);
  std::mt19937 rng(43);
  for (int trial = 0; trial < kTrials; ++trial) {
    const VecX<double> q0 = randomConfiguration(model, rng), q1 = randomConfiguration(model, rng);
    const VecX<double> v = test::randomTangent(model, rng);
    const JetVec q0J = constant(q0), q1J = constant(q1), vJ = constant(v);
    compare(
        worst, "d integrate(q, v) / dv", model.nv,
        [&](const JetVec& dv) { return integrate<Jet>(model, q0J, JetVec(vJ + dv)); },
        [&](const VecX<double>& dv) { return integrate(model, q0, v + dv); }, trial);
    compare(
        worst, "d integrate(q ⊕ δ, v) / dδ", model.nv,
        [&](const JetVec& dq) { return integrate<Jet>(model, integrate<Jet>(model, q0J, dq), vJ); },
        [&](const VecX<double>& dq) { return integrate(model, integrate(model, q0, dq), v); }, trial);
    compare(
        worst, "d difference(q0, q1 ⊕ δ) / dδ", model.nv,
        [&](const JetVec& dq) { return difference<Jet>(model, q0J, integrate<Jet>(model, q1J, dq)); },
        [&](const VecX<double>& dq) { return difference(model, q0, integrate(model, q1, dq)); }, trial);
    compare(
        worst, "d difference(q0 ⊕ δ, q1) / dδ", model.nv,
        [&](const JetVec& dq) { return difference<Jet>(model, integrate<Jet>(model, q0J, dq), q1J); },
        [&](const VecX<double>& dq) { return difference(model, integrate(model, q0, dq), q1); }, trial);
    // At q1 = q0 the tangent derivative of difference is the identity (series branches of log/exp).
    const MatX<double> I = jacobianByJets(
        model.nv, [&](const JetVec& dq) { return difference<Jet>(model, q0J, integrate<Jet>(model, q0J, dq)); });
    const double e_I = (I - MatX<double>::Identity(model.nv, model.nv)).cwiseAbs().maxCoeff();
    worst.record("d difference(q, q ⊕ δ) / dδ vs I", e_I);
    EXPECT_LT(e_I, 1e-14);
  }
}

INSTANTIATE_TEST_SUITE_P(Robots, JetDerivatives, ::testing::ValuesIn(test::derivativeRobotCases()),
                         test::robotCaseName);

}  // namespace
}  // namespace marmot
