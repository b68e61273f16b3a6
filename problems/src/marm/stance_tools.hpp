#pragma once
// What the MARM stance scenarios (single stance 1 g and 0 g, double stance) share: socket poses,
// the collision model, postures that put given TCPs at given sockets, the least-effort posture
// search, and the pivoted guess of a single stance. Internal to problems/.

#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "marmot/constraints/collision_model.hpp"
#include "marmot/constraints/frame_terms.hpp"
#include "marmot/constraints/sirom_wrench.hpp"
#include "marmot/ocp/problem.hpp"
#include "marmot/problems/marm/single_stance.hpp"

namespace marmot::marm::detail {

inline constexpr const char* kBase = "pelvis";

/// Throws std::invalid_argument, naming `scenario`, unless nodes >= 4, spacing, duration and effort
/// scale > 0, clearance, margin and tilt >= 0 and 0 <= reserve < 1.
void checkStanceSettings(const std::string& scenario, int nodes, double spacing, double clearance, double margin,
                         double tilt, double duration, double effort_scale, double reserve);

/// The robot of a scenario: its URDF, the floating-base model under `gravity` (m/s^2, along -z)
/// and its collision model.
struct StanceRobot {
  std::string urdf;
  std::shared_ptr<const Model> model;
  std::shared_ptr<const constraints::CollisionModel> collision;
};
StanceRobot stanceRobot(const MarmParameters& parameters, double gravity, double collision_margin);
/// Fills the urdf, model and collision members of a scenario's setup with stanceRobot().
template <class Setup>
void setRobot(Setup& setup, const MarmParameters& parameters, double gravity, double collision_margin) {
  StanceRobot robot = stanceRobot(parameters, gravity, collision_margin);
  setup.urdf = std::move(robot.urdf);
  setup.model = std::move(robot.model);
  setup.collision = std::move(robot.collision);
}

/// The sockets under the three feet of the start posture, on a triangular lattice of `spacing`:
/// limb 1 at the origin, the base above the triangle's centroid (x = -spacing / sqrt 3, y = 0),
/// limb i at azimuth 120 (i - 1) degrees from the base.
struct LatticeStance {
  Vec3<double> base;                 ///< centroid at the nominal base height
  std::array<Vec3<double>, 3> feet;  ///< sockets of limbs 1, 2, 3
};
LatticeStance latticeStance(double spacing);

/// A TCP placement at a socket: origin at the socket, z axis pointing down into the ground.
SE3<double> socketPose(const Vec3<double>& p);

/// q with the free-flyer base moved by a rotation `yaw` about the vertical axis through `pivot`.
VecX<double> pivotBase(const VecX<double>& q, const Vec3<double>& pivot, double yaw);

/// The URDF's collision geometry; pairs farther apart than margin + 0.15 m are not computed (their
/// rows are capped there: the constraint only looks at the near field).
std::shared_ptr<const constraints::CollisionModel> marmCollisionModel(const std::string& urdf, const Model& model,
                                                                      double margin);

/// A TCP placed at a pose: full pose for a latched foot, position and approach axis for a swing foot.
struct TcpTarget {
  std::string frame;
  SE3<double> pose;
  constraints::TargetMode mode = constraints::TargetMode::Pose;
};

/// The posture closest to `reference` (in the tangent) that meets `targets` within the joint limits
/// (and with the base level if `level`): a one-node problem solved with Ceres. Throws
/// std::runtime_error when none is found.
VecX<double> closestPosture(const std::shared_ptr<const Model>& model, const std::vector<TcpTarget>& targets,
                            const VecX<double>& reference, bool level);

/// A posture meeting `targets` with the base level, closest to the team's start posture with the
/// base at `base_guess` (a one-node problem solved with Ceres). Throws std::runtime_error when no
/// posture is found.
VecX<double> targetPosture(const std::shared_ptr<const Model>& model, MarmVariant variant,
                           const std::vector<TcpTarget>& targets, const Vec3<double>& base_guess);

/// `count` starts: `first`, then copies with the joints of `limb` drawn uniformly within their
/// limits (generator seeded with `seed`).
std::vector<VecX<double>> randomLimbSeeds(const Model& model, MarmVariant variant, const VecX<double>& first, int limb,
                                          int count, unsigned seed);

/// Limits of a static posture: SIROM limits on each stance wrench, base tilt, collision margin.
struct PostureLimits {
  double max_tilt = 0;
  double collision_margin = 0;
  constraints::SiromLimits sirom;
};

/// The least-effort posture: `targets` met (the stance feet are those whose frames are in
/// `stance_frames`; they carry the wrenches), the base balanced by the stance wrenches, SIROM and
/// tilt limits, self-collision margin (none if `collision` is null), joint limits; minimises t
/// such that every actuated |tau_j| <= t effort_j, from each of `seeds` (the best is kept).
/// StartPosture::w holds the stance wrenches one after the other (6 per stance frame).
StartPosture leastEffortPosture(const std::shared_ptr<const Model>& model,
                                const std::shared_ptr<const constraints::CollisionModel>& collision,
                                const std::vector<TcpTarget>& targets, const std::vector<std::string>& stance_frames,
                                const std::vector<VecX<double>>& seeds, const PostureLimits& limits);

/// Node time steps of the cosine time law t_k = T acos(1 - 2k/N) / pi: a path that starts and ends
/// at rest with bounded acceleration (uniform steps put an acceleration spike on the end intervals).
VecX<double> cosineTimeSteps(int intervals, double duration);

/// The single-stance guess at node k of N: `posture` pivoted about `pivot` by yaw k/N, the stance
/// limb's distal yaw turning back with it (its sign chosen by forward kinematics so the stance TCP
/// keeps its orientation `stance_pose`).
VecX<double> pivotedPosture(const Model& model, Data<double>& data, const VecX<double>& posture,
                            const Vec3<double>& pivot, double yaw, const Joint& distal, const std::string& stance_frame,
                            const SE3<double>& stance_pose);

/// A stance scenario's problem on `nodes` intervals, with its built guess when `with_guess` (else
/// the caller sets the guess).
using AssembleStance = std::function<std::shared_ptr<ocp::Problem>(int nodes, bool with_guess)>;

/// The scenario on `nodes` intervals. When 0 < coarse_nodes < nodes it is first assembled on
/// coarse_nodes and solved with Ipopt; if that answer is usable it becomes, resampled
/// (ocp::setGuessFromSolution), the guess of the fine problem, whose own guess is then not built
/// (the double stance's costs a posture solve per node). `record` says what happened.
std::shared_ptr<ocp::Problem> assembleCoarseToFine(const AssembleStance& assemble, int nodes, int coarse_nodes,
                                                   CoarseGuess& record);

/// The kinematic and load limits every stance scenario puts on its nodes.
struct StanceTerms {
  std::vector<TcpTarget> stance;  ///< latched feet (full pose), on every node
  TcpTarget swing_start, swing_goal;  ///< the swing TCP at node 0 and node N
  double clearance = 0.1;         ///< m, least swing TCP height on the middle half of the nodes
  double lowest = 0.0;            ///< m, least swing TCP height on every interior node
  double max_tilt = 0;            ///< rad
  double collision_margin = 0.02; ///< m
  std::shared_ptr<const constraints::CollisionModel> collision;  ///< null: no self-collision term
  constraints::SiromLimits sirom;  ///< on each stance wrench
};

/// Adds to `p`, for the configuration `q` (ConfigurationSpace state) and the stance wrenches `w`
/// (one 6-vector state per stance foot, in that order): joint-limit bounds, the stance locks
/// ("stance_lock" for one foot, "stance_lock_<frame>" for several), "swing_start", "swing_goal",
/// "swing_clearance", "swing_above_ground", SIROM limits ("sirom_limits", or "sirom_<frame>"),
/// "base_tilt" and "self_collision".
void addStanceTerms(ocp::Problem& p, ocp::VariableRef q, const std::vector<ocp::VariableRef>& w,
                    const std::shared_ptr<const Model>& model, const StanceTerms& terms);

}  // namespace marmot::marm::detail
