// marmot's rigid-body dynamics against MuJoCo 2.2.2, the independent oracle (docs/dynamics-oracle.md).
// For each robot, both load the same makeOracleUrdf() string; on 100 seeded random states
// (q within limits, v, a, tau ~ N(0, 1)) every quantity must agree entry by entry within
//   |marmot - mujoco| <= kRelTol * max(|mujoco|, kAbsFloor).
// Each test prints the worst relative and absolute errors it saw (the table in the docs).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <random>
#include <sstream>

#include "marmot/dynamics/dynamics.hpp"
#include "support/mujoco_model.hpp"
#include "support/test_models.hpp"

namespace marmot {
namespace {

constexpr double kRelTol = 1e-9;
/// Entries smaller than this (SI units: N, N m, kg m^2, m, m/s^2, rad/s^2) are compared absolutely,
/// at kRelTol * kAbsFloor: a value that is the cancellation of O(1..100) terms carries a rounding
/// error of ~1e-14..1e-13 that no relative test can hold (see docs/dynamics-oracle.md).
constexpr double kAbsFloor = 1e-3;
constexpr int kStates = 100;

struct OracleCase {
  const char* name;  ///< gtest parameter name
  const char* file;
  bool floating_base;
  bool shared;  ///< in ../shared/robots (else tests/models)
};

/// The worst entry-wise error of one quantity over all states of one robot.
class ErrorTracker {
 public:
  explicit ErrorTracker(std::string quantity) : quantity_(std::move(quantity)) {}

  /// Compares two arrays of the same shape; `where` describes the state and what is compared.
  template <class A, class B>
  void compare(const A& marmot_value, const B& oracle_value, const std::string& where) {
    ASSERT_EQ(marmot_value.rows(), oracle_value.rows()) << quantity_ << " " << where;
    ASSERT_EQ(marmot_value.cols(), oracle_value.cols()) << quantity_ << " " << where;
    for (Eigen::Index c = 0; c < oracle_value.cols(); ++c)
      for (Eigen::Index r = 0; r < oracle_value.rows(); ++r) {
        const double m = marmot_value(r, c), o = oracle_value(r, c);
        const double abs_err = std::abs(m - o);
        const double rel_err = abs_err / std::max(std::abs(o), kAbsFloor);
        if (!std::isfinite(m) || !std::isfinite(o) || rel_err > kRelTol) {
          if (failures_++ < 5)
            ADD_FAILURE() << quantity_ << " " << where << " entry (" << r << ", " << c << "): marmot " << m
                          << ", MuJoCo " << o << ", relative error " << rel_err;
        }
        worst_abs_ = std::max(worst_abs_, abs_err);
        if (rel_err > worst_rel_) {
          worst_rel_ = rel_err;
          worst_where_ = where + " entry (" + std::to_string(r) + ", " + std::to_string(c) + ")";
        }
        ++entries_;
      }
  }

  void report(const std::string& robot) const {
    std::cout << "[oracle] " << robot << " " << quantity_ << ": worst relative error " << worst_rel_
              << " (at " << worst_where_ << "), worst absolute error " << worst_abs_ << ", " << entries_
              << " entries compared" << (failures_ ? ", " + std::to_string(failures_) + " beyond tolerance" : "")
              << "\n";
  }

 private:
  std::string quantity_;
  double worst_rel_ = 0.0, worst_abs_ = 0.0;
  std::string worst_where_ = "-";
  long entries_ = 0, failures_ = 0;
};

class MujocoOracle : public ::testing::TestWithParam<OracleCase> {
 protected:
  void SetUp() override {
    const OracleCase& c = GetParam();
    std::string path;
    if (c.shared) {
      MARMOT_REQUIRE_SHARED_ROBOT(shared_path, c.file);
      path = shared_path;
    } else {
      path = test::projectModel(c.file);
    }
    oracle_urdf_ = test::makeOracleUrdf(test::readFile(path), c.floating_base);
    UrdfOptions options;
    options.floating_base = false;  // the free-flyer comes from the URDF's floating joint
    std::vector<std::string> warnings;
    options.on_warning = [&warnings](const std::string& w) { warnings.push_back(w); };
    model_ = std::make_unique<Model>(buildModelFromUrdfString(oracle_urdf_.xml, options, c.file));
    // makeOracleUrdf removed every reason for a warning but mimic joints, which MuJoCo's URDF
    // import also leaves independent.
    for (const std::string& w : warnings) ASSERT_NE(w.find(" mimics "), std::string::npos) << w;
    data_ = std::make_unique<Data<double>>(*model_);
    mujoco_ = std::make_unique<test::MujocoModel>(oracle_urdf_.xml, *model_);
    robot_ = c.name;
  }

  /// Seeded random states: q within the limits, v, a, tau ~ N(0, 1).
  struct State {
    VecX<double> q, v, a, tau;
  };
  std::vector<State> randomStates() const {
    std::mt19937 rng(20240607);
    std::normal_distribution<double> normal(0.0, 1.0);
    std::vector<State> states(kStates);
    for (State& s : states) {
      s.q = randomConfiguration(*model_, rng);
      s.v.resize(model_->nv);
      s.a.resize(model_->nv);
      s.tau.resize(model_->nv);
      for (int i = 0; i < model_->nv; ++i) {
        s.v[i] = normal(rng);
        s.a[i] = normal(rng);
        s.tau[i] = normal(rng);
      }
    }
    return states;
  }

  static std::string at(int trial) { return "state " + std::to_string(trial); }

  test::OracleUrdf oracle_urdf_;
  std::unique_ptr<Model> model_;
  std::unique_ptr<Data<double>> data_;
  std::unique_ptr<test::MujocoModel> mujoco_;
  std::string robot_;
};

TEST_P(MujocoOracle, RneaMatchesMjRne) {
  ErrorTracker err("RNEA tau vs mj_rne");
  const auto states = randomStates();
  for (int t = 0; t < kStates; ++t) {
    const State& s = states[t];
    const VecX<double> tau = rnea(*model_, *data_, s.q, s.v, s.a);
    err.compare(tau, mujoco_->inverseDynamics(s.q, s.v, s.a), at(t));
  }
  err.report(robot_);
}

TEST_P(MujocoOracle, CrbaMassMatrixMatchesMjFullM) {
  ErrorTracker err("CRBA M vs mj_fullM");
  const auto states = randomStates();
  for (int t = 0; t < kStates; ++t) {
    const MatX<double> M = crba(*model_, *data_, states[t].q);
    err.compare(M, mujoco_->massMatrix(states[t].q), at(t));
  }
  err.report(robot_);
}

TEST_P(MujocoOracle, GeneralizedGravityMatchesMjRneAtRest) {
  ErrorTracker err("gravity g vs mj_rne(v=0,a=0)");
  const auto states = randomStates();
  for (int t = 0; t < kStates; ++t) {
    const VecX<double> g = computeGeneralizedGravity(*model_, *data_, states[t].q);
    err.compare(g, mujoco_->gravity(states[t].q), at(t));
  }
  err.report(robot_);
}

TEST_P(MujocoOracle, NonLinearEffectsMatchMjRneWithoutAcceleration) {
  ErrorTracker err("nle vs mj_rne(a=0)");
  const auto states = randomStates();
  for (int t = 0; t < kStates; ++t) {
    const State& s = states[t];
    const VecX<double> nle = nonLinearEffects(*model_, *data_, s.q, s.v);
    err.compare(nle, mujoco_->nonLinearEffects(s.q, s.v), at(t));
  }
  err.report(robot_);
}

TEST_P(MujocoOracle, AbaMatchesMjForwardQacc) {
  ErrorTracker err("ABA ddq vs mj_forward qacc");
  const auto states = randomStates();
  for (int t = 0; t < kStates; ++t) {
    const State& s = states[t];
    const VecX<double> ddq = aba(*model_, *data_, s.q, s.v, s.tau);
    err.compare(ddq, mujoco_->forwardDynamics(s.q, s.v, s.tau), at(t));
  }
  err.report(robot_);
}

TEST_P(MujocoOracle, LinkPlacementsMatchXposXmat) {
  ErrorTracker rot("link rotation oMf.R vs xmat"), pos("link position oMf.p vs xpos");
  const auto states = randomStates();
  for (int t = 0; t < kStates; ++t) {
    forwardKinematics(*model_, *data_, states[t].q);
    updateFramePlacements(*model_, *data_);
    for (FrameIndex f = 0; f < model_->nframes(); ++f) {
      if (model_->frames[f].type != FrameType::Body) continue;
      const SE3<double> oracle = mujoco_->bodyPlacement(states[t].q, f);
      const std::string where = at(t) + " link '" + model_->frames[f].name + "'";
      rot.compare(data_->oMf[f].R, oracle.R, where);
      pos.compare(data_->oMf[f].p, oracle.p, where);
    }
  }
  rot.report(robot_);
  pos.report(robot_);
}

TEST_P(MujocoOracle, FrameJacobiansMatchMjJacBody) {
  ErrorTracker lwa("frame Jacobian LOCAL_WORLD_ALIGNED vs mj_jacBody"), world("frame Jacobian WORLD vs mj_jacBody");
  const auto states = randomStates();
  Mat6X<double> J(6, model_->nv);
  for (int t = 0; t < kStates; ++t) {
    computeJointJacobians(*model_, *data_, states[t].q);
    for (FrameIndex f = 0; f < model_->nframes(); ++f) {
      if (model_->frames[f].type != FrameType::Body) continue;
      const std::string where = at(t) + " link '" + model_->frames[f].name + "'";
      frameJacobian(*model_, *data_, f, ReferenceFrame::LocalWorldAligned, J);
      lwa.compare(J, mujoco_->frameJacobian(states[t].q, f, ReferenceFrame::LocalWorldAligned), where);
      frameJacobian(*model_, *data_, f, ReferenceFrame::World, J);
      world.compare(J, mujoco_->frameJacobian(states[t].q, f, ReferenceFrame::World), where);
    }
  }
  lwa.report(robot_);
  world.report(robot_);
}

/// The fixes makeOracleUrdf applied, for the record (docs/dynamics-oracle.md lists them).
TEST_P(MujocoOracle, OracleUrdfFixesAreReported) {
  for (const std::string& fix : oracle_urdf_.fixes) std::cout << "[oracle] " << robot_ << " fix: " << fix << "\n";
  EXPECT_EQ(model_->nv, mujoco_->dofOfVelocity().size());
}

const OracleCase kCases[] = {
    {"oracle_mixed_tree", "oracle_mixed_tree.urdf", false, false},
    {"oracle_mixed_tree_floating", "oracle_mixed_tree.urdf", true, false},
    {"ur5_robot", "ur5_robot.urdf", false, true},
    {"panda", "panda.urdf", false, true},
    {"solo12", "solo12.urdf", true, true},
    {"anymal", "anymal.urdf", true, true},
    {"talos_reduced", "talos_reduced.urdf", true, true},
};

INSTANTIATE_TEST_SUITE_P(Robots, MujocoOracle, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<OracleCase>& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace marmot
