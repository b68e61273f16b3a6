#include "marmot/dynamics/contact_balance.hpp"

#include <Eigen/SVD>
#include <stdexcept>

#include "marmot/dynamics/jacobian.hpp"
#include "marmot/dynamics/rnea.hpp"

namespace marmot {

ContactDynamics balanceContactWrenches(const Model& model, Data<double>& data, const VecX<double>& q,
                                       const VecX<double>& v, const VecX<double>& a,
                                       const std::vector<std::string>& contact_frames,
                                       const std::vector<VecX<double>>& prior) {
  const std::string who = "balanceContactWrenches (model '" + model.name + "'): ";
  if (model.njoints() < 2 || model.joints[1].type != JointType::FreeFlyer)
    throw std::invalid_argument(who + "needs a free-flyer root");
  if (q.size() != model.nq || v.size() != model.nv || a.size() != model.nv)
    throw std::invalid_argument(who + "q, v, a have sizes " + std::to_string(q.size()) + ", " +
                                std::to_string(v.size()) + ", " + std::to_string(a.size()) + "; expected nq = " +
                                std::to_string(model.nq) + ", nv = " + std::to_string(model.nv));
  const std::size_t n = contact_frames.size();
  if (!prior.empty() && prior.size() != n)
    throw std::invalid_argument(who + std::to_string(prior.size()) + " prior wrenches for " + std::to_string(n) +
                                " contacts");
  for (const VecX<double>& w : prior)
    if (w.size() != 6) throw std::invalid_argument(who + "a prior wrench has size " + std::to_string(w.size()) + ", expected 6");
  const int base = model.joints[1].idx_v;

  std::vector<FrameIndex> frames;
  for (const std::string& f : contact_frames) frames.push_back(model.frameIndex(f));
  VecX<double> w = VecX<double>::Zero(6 * static_cast<Eigen::Index>(n));
  for (std::size_t c = 0; c < prior.size(); ++c) w.segment<6>(6 * c) = prior[c];

  // A = base columns of J^T (6 x 6n): tau_base = rnea_base - A w.
  computeJointJacobians<double>(model, data, q);
  Eigen::MatrixXd A(6, 6 * n);
  Eigen::Matrix<double, 6, Eigen::Dynamic> J(6, model.nv);
  for (std::size_t c = 0; c < n; ++c) {
    J.setZero();
    frameJacobian<double>(model, data, frames[c], ReferenceFrame::Local, J);
    A.middleCols<6>(6 * c) = J.middleCols<6>(base).transpose();
  }
  const VecX<double> id = rnea<double>(model, data, q, v, a);
  if (n > 0) {
    const VecX<double> r = id.segment<6>(base) - A * w;
    w += A.transpose() * (A * A.transpose()).completeOrthogonalDecomposition().solve(r);
  }

  ContactDynamics out;
  std::vector<FrameWrench<double>> fext;
  for (std::size_t c = 0; c < n; ++c) {
    out.wrenches.push_back(w.segment<6>(6 * c));
    fext.push_back(FrameWrench<double>{frames[c], Force<double>(w.segment<3>(6 * c), w.segment<3>(6 * c + 3)),
                                       ReferenceFrame::Local});
  }
  out.tau = rnea<double>(model, data, q, v, a, fext);
  out.base_residual = out.tau.segment<6>(base).cwiseAbs().maxCoeff();
  return out;
}

}  // namespace marmot
