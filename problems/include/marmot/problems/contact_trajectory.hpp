#pragma once
// What a trajectory file of a contact problem holds beyond its decision variables: the velocity,
// acceleration, joint torques and contact wrenches along the path, by inverse dynamics.
//
//   v_k  central differences of q over the node times (q_{k+1} ⊖ q_{k-1}) / (t_{k+1} - t_{k-1}),
//        zero at the first and last node (the motion starts and ends at rest);
//   a_k  the same differences of v; zero at the ends too: the first and last samples are the rest
//        states the robot starts from and holds (their torques are the static ones);
//   f_c  the wrench at each contact frame c (LOCAL, N and N m) that balances the floating base
//        for (q, v, a), closest to the problem's own wrench variable when it has one
//        (balanceContactWrenches): for a quasi-static solution the dynamic terms are the only
//        correction, and with one contact the wrench is unique;
//   tau  RNEA(q, v, a) - sum_c J_c^T f_c: the actuated torques; the free-flyer rows vanish.
// The additions are Derived variables "v", "a", "tau" (component names model.v_names) and
// "f_<frame>" (fx, fy, fz, mx, my, mz). A dynamic problem whose decision variables are v and a
// (named in `motion`) keeps them: only tau and the wrenches are added.

#include <string>
#include <vector>

#include "marmot/dynamics/model.hpp"
#include "marmot/ocp/solution.hpp"

namespace marmot::problems {

struct ContactSpec {
  std::string frame;     ///< contact frame of the model (e.g. arm_1_TCP)
  std::string variable;  ///< the solution's wrench variable at that frame (size 6), or empty
};

/// The solution's own velocity and acceleration variables (size nv on every node), if it has them.
struct MotionVariables {
  std::string velocity, acceleration;
};

/// Throws std::invalid_argument naming what is missing (no variable `q_variable` of size nq on
/// every node, a wrench variable that is absent or not of size 6) and std::out_of_range for an
/// unknown frame.
ocp::Solution withContactDynamics(const ocp::Solution& solution, const Model& model, const std::string& q_variable,
                                  const std::vector<ContactSpec>& contacts, const MotionVariables& motion = {});

}  // namespace marmot::problems
