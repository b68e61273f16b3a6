#include "marmot/executor/reflected_inertia.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <stdexcept>

#include "marmot/dynamics/crba.hpp"
#include "marmot/dynamics/data.hpp"
#include "marmot/dynamics/jacobian.hpp"

namespace marmot::executor {

Eigen::MatrixXd standingJointInertia(const Model& model, const Eigen::VectorXd& q, const std::string& welded_frame) {
  if (q.size() != model.nq)
    throw std::invalid_argument("standingJointInertia: q has " + std::to_string(q.size()) + " entries, model '" +
                                model.name + "' has nq = " + std::to_string(model.nq));
  const bool floating = model.hasFreeFlyerRoot();
  if (!welded_frame.empty() && !floating)
    throw std::invalid_argument("standingJointInertia: a welded frame ('" + welded_frame +
                                "') needs a model with a free-flyer root; model '" + model.name + "' has a fixed base");
  if (!welded_frame.empty() && !model.hasFrame(welded_frame))
    throw std::invalid_argument("standingJointInertia: model '" + model.name + "' has no frame '" + welded_frame + "'");

  Data<double> data(model);
  const Eigen::MatrixXd& M = crba<double>(model, data, q);  // also data.oMi and data.J
  if (!floating) return M;

  const int n = model.nv - 6;  // the free flyer's velocity comes first (joints[1])
  if (welded_frame.empty())
    return M.bottomRightCorner(n, n) -
           M.bottomLeftCorner(n, 6) * M.topLeftCorner(6, 6).ldlt().solve(M.topRightCorner(6, n));
  Mat6X<double> J(6, model.nv);
  frameJacobian<double>(model, data, model.frameIndex(welded_frame), ReferenceFrame::World, J);
  Eigen::MatrixXd T(model.nv, n);
  T.topRows(6) = -J.leftCols(6).partialPivLu().solve(J.rightCols(n));
  T.bottomRows(n).setIdentity();
  return T.transpose() * M * T;
}

Eigen::VectorXd reflectedInertia(const Model& model, const Eigen::VectorXd& q, const std::string& welded_frame) {
  const Eigen::MatrixXd standing = standingJointInertia(model, q, welded_frame);
  Eigen::VectorXd out = Eigen::VectorXd::Zero(model.nv);
  out.tail(standing.rows()) = standing.diagonal();
  return out;
}

}  // namespace marmot::executor
