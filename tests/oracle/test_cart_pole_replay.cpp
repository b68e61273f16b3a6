// The cart-pole swing-up's optima replayed in MuJoCo: the solvers' answers are checked against an
// independent simulation of the same machine, not only against the cost they report.
//
// Kelly's cart-pole (problems/src/cart_pole.cpp) is a point mass m2 at (x + l sin θ, -l cos θ) on a
// cart m1 sliding along x. In MuJoCo: a slide joint along x carrying the cart, a hinge about -y
// carrying the pole mass l below it (θ = 0 hanging down), the force as qfrc_applied on the slide,
// RK4 with 1e-4 s steps. Each interval's force is linear in time (it is a state component driven by
// a piecewise-constant rate), so the replay applies F at each step's midpoint.
//
// Two local optima are known at N = 100 (RK4): Ipopt lands near Kelly's published 58.8392 (58.8297),
// the Ceres backend on a cheaper swing (58.2255, 1.04 % below; see tests/problems/test_solve.cpp;
// at N = 200 58.0829 against Ipopt's 58.8181: it is not a discretisation artefact). Both
// must reach the upright goal at rest in the replay, their reported cost must be ∫F² dt of the
// force they return, and Ipopt started from the Ceres answer must stay there (a second solver
// certifying it a local optimum of the same transcription: 6 iterations, states move 3e-6).
#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>

#include "marmot/problems/problem_spec.hpp"
#include "marmot/solvers/solver.hpp"

namespace marmot::problems {
namespace {

constexpr const char* kCartPoleMjcf = R"(
<mujoco model="kelly-cart-pole">
  <option timestep="1e-4" integrator="RK4" gravity="0 0 -9.81"/>
  <worldbody>
    <body name="cart">
      <joint name="slide" type="slide" axis="1 0 0"/>
      <inertial pos="0 0 0" mass="1.0" diaginertia="1e-6 1e-6 1e-6"/>
      <body name="pole">
        <joint name="hinge" type="hinge" axis="0 -1 0"/>
        <inertial pos="0 0 -0.5" mass="0.3" diaginertia="1e-9 1e-9 1e-9"/>
      </body>
    </body>
  </worldbody>
</mujoco>
)";

struct MjDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
  void operator()(mjData* d) const { mj_deleteData(d); }
};

/// MuJoCo's cart-pole, loaded once.
class MujocoCartPole {
 public:
  MujocoCartPole() {
    char error[512] = "";
    auto vfs = std::make_unique<mjVFS>();  // ~2 MB: not on the stack
    mj_defaultVFS(vfs.get());
    const std::string xml = kCartPoleMjcf;
    const char* name = "cart_pole.xml";
    if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0)
      throw std::runtime_error("MuJoCo: cannot create the virtual file for the cart-pole");
    std::copy(xml.begin(), xml.end(), static_cast<char*>(vfs->filedata[mj_findFileVFS(vfs.get(), name)]));
    model_.reset(mj_loadXML(name, vfs.get(), error, sizeof error));
    mj_deleteVFS(vfs.get());
    if (!model_) throw std::runtime_error(std::string("MuJoCo refused the cart-pole: ") + error);
    model_->opt.disableflags |= mjDSBL_CONTACT | mjDSBL_LIMIT | mjDSBL_PASSIVE;
    data_.reset(mj_makeData(model_.get()));
  }

  /// Integrates from state (x, θ, ẋ, θ̇) over `duration` with the force linear from f0 to f1.
  Eigen::Vector4d simulate(const Eigen::Vector4d& start, double duration, double f0, double f1) {
    data_->time = 0.0;
    data_->qpos[0] = start[0];
    data_->qpos[1] = start[1];
    data_->qvel[0] = start[2];
    data_->qvel[1] = start[3];
    const int steps = static_cast<int>(std::lround(duration / model_->opt.timestep));
    for (int i = 0; i < steps; ++i) {
      const double tau = (i + 0.5) / steps;  // the step's midpoint, as a fraction of the interval
      data_->qfrc_applied[0] = (1.0 - tau) * f0 + tau * f1;
      mj_step(model_.get(), data_.get());
    }
    return {data_->qpos[0], data_->qpos[1], data_->qvel[0], data_->qvel[1]};
  }

 private:
  std::unique_ptr<mjModel, MjDeleter> model_;
  std::unique_ptr<mjData, MjDeleter> data_;
};

struct ReplayErrors {
  double interval = 0.0;  ///< largest |MuJoCo from node k - node k+1| over the intervals
  Eigen::Vector4d open_loop_end = Eigen::Vector4d::Zero();  ///< MuJoCo from node 0 over the whole horizon
};

ReplayErrors replay(const ocp::Solution& s) {
  MujocoCartPole sim;
  const auto& x = s["x"];
  ReplayErrors out;
  Eigen::Vector4d open_loop = x[0].head<4>();
  for (std::size_t k = 0; k + 1 < x.size(); ++k) {
    const double h = s.times[k + 1] - s.times[k];
    const Eigen::Vector4d next = sim.simulate(x[k].head<4>(), h, x[k][4], x[k + 1][4]);
    out.interval = std::max(out.interval, (next - x[k + 1].head<4>()).cwiseAbs().maxCoeff());
    open_loop = sim.simulate(open_loop, h, x[k][4], x[k + 1][4]);
  }
  out.open_loop_end = open_loop;
  return out;
}

/// ∫ F² dt of the piecewise-linear force (exact: dt (a² + ab + b²) / 3 per interval).
double effort(const ocp::Solution& s) {
  const auto& x = s["x"];
  double sum = 0.0;
  for (std::size_t k = 0; k + 1 < x.size(); ++k) {
    const double a = x[k][4], b = x[k + 1][4];
    sum += (s.times[k + 1] - s.times[k]) * (a * a + a * b + b * b) / 3.0;
  }
  return sum;
}

bool hasSolver(const std::string& name) {
  const auto names = solvers::solverNames();
  return std::find(names.begin(), names.end(), name) != names.end();
}

class CartPoleReplay : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!hasSolver("ipopt") || !hasSolver("ceres")) GTEST_SKIP() << "needs the Ipopt and Ceres backends";
    built_ = findProblem("cart-pole").build({100, "rk4"});
    options_.max_time_s = 120;
  }
  BuiltProblem built_;
  solvers::Options options_;
};

TEST_F(CartPoleReplay, BothOptimaReachTheGoalInMujocoAndCostWhatTheyReport) {
  const solvers::Result ipopt = solvers::makeSolver("ipopt")->solve(*built_.problem, options_);
  const solvers::Result ceres = solvers::makeSolver("ceres")->solve(*built_.problem, options_);
  ASSERT_EQ(ipopt.status, solvers::Status::Converged) << ipopt.message;
  ASSERT_EQ(ceres.status, solvers::Status::Converged) << ceres.message;

  for (const solvers::Result* r : {&ipopt, &ceres}) {
    SCOPED_TRACE(r->solver);
    const ocp::Solution& s = r->solution;
    // The reported cost is the effort of the force returned (to rounding).
    EXPECT_NEAR(r->cost, effort(s), 1e-9 * r->cost);
    // Shot by MuJoCo from each node, every interval lands on the next node: the difference is the
    // local error of the transcription's RK4 at h = 0.02 s (measured 1.03e-5 / 1.15e-5; at N = 200
    // 3.2e-7 / 3.5e-7, the 2^5 of a fifth-order local error; halving MuJoCo's step changes the
    // fourth digit: MuJoCo has converged).
    const ReplayErrors e = replay(s);
    const Eigen::Vector4d goal(1.0, M_PI, 0.0, 0.0);
    const double end_error = (e.open_loop_end - goal).cwiseAbs().maxCoeff();
    std::printf("REPLAY | %s | cost %.6f | largest interval defect in MuJoCo %.3e | open-loop end %.3e from the goal\n",
                r->solver.c_str(), r->cost, e.interval, end_error);
    EXPECT_LT(e.interval, 2e-5);
    // Open loop over the whole 2 s the pole ends upright at rest to 1e-2: the upright is unstable
    // (|λ| = sqrt(g (m1 + m2) / (l m1)) ≈ 5 /s), so the interval errors grow on the way up.
    EXPECT_LT(end_error, 1e-2);
    // Within the problem's bounds: |x| <= 2 m, |F| <= 20 N, F(T) = 0.
    for (const auto& xk : s["x"]) {
      EXPECT_LE(std::abs(xk[0]), 2.0 + 1e-9);
      EXPECT_LE(std::abs(xk[4]), 20.0 + 1e-9);
    }
    EXPECT_NEAR(s["x"].back()[4], 0.0, 1e-9);
  }
  // Ipopt's within 1 % of Kelly's 58.8392 (the Ceres backend's is checked as a local optimum below,
  // whichever swing it lands on).
  EXPECT_NEAR(ipopt.cost, 58.8392, 0.01 * 58.8392);
}

TEST_F(CartPoleReplay, IpoptStartedAtTheCeresAnswerStaysThere) {
  const solvers::Result ceres = solvers::makeSolver("ceres")->solve(*built_.problem, options_);
  ASSERT_EQ(ceres.status, solvers::Status::Converged) << ceres.message;
  const solvers::Result ipopt = solvers::makeSolver("ipopt")->solve(*built_.problem, options_, &ceres.solution);
  ASSERT_EQ(ipopt.status, solvers::Status::Converged) << ipopt.message;
  EXPECT_NEAR(ipopt.cost, ceres.cost, 1e-6 * ceres.cost);
  EXPECT_LT(ipopt.max_violation, 1e-6);
  double moved = 0.0;
  for (std::size_t k = 0; k < ceres.solution["x"].size(); ++k)
    moved = std::max(moved, (ipopt.solution["x"][k] - ceres.solution["x"][k]).cwiseAbs().maxCoeff());
  std::printf("WARM | ipopt from ceres: cost %.8f (ceres %.8f), %d iterations, largest state change %.3e\n",
              ipopt.cost, ceres.cost, ipopt.iterations, moved);
  EXPECT_LT(moved, 1e-3);
}

}  // namespace
}  // namespace marmot::problems
