#include "marmot/constraints/self_collision.hpp"

#include <cmath>
#include <limits>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "marmot/dynamics/jacobian.hpp"
#include "marmot/dynamics/kinematics.hpp"

namespace marmot::constraints {

void computeDistanceJacobians(const CollisionModel& model, CollisionData& data, ConstVecRef<double> q,
                              Eigen::Ref<MatX<double>> J) {
  const Model& m = model.model();
  if (J.rows() != model.numPairs() || J.cols() != m.nv)
    throw std::invalid_argument("computeDistanceJacobians: J is " + std::to_string(J.rows()) + " x " +
                                std::to_string(J.cols()) + ", expected " + std::to_string(model.numPairs()) + " x " +
                                std::to_string(m.nv) + " (pairs x nv)");
  computeDistances(model, data, q);
  computeJointJacobians(m, data.data, q);

  // One LOCAL_WORLD_ALIGNED Jacobian per body frame that carries a geometry of some pair.
  const auto& geometries = model.geometries();
  std::vector<Mat6X<double>> frame_jacobians(m.nframes());
  auto frameJ = [&](FrameIndex f) -> const Mat6X<double>& {
    Mat6X<double>& Jf = frame_jacobians[f];
    if (Jf.cols() != m.nv) {
      Jf.setZero(6, m.nv);
      frameJacobian(m, data.data, f, ReferenceFrame::LocalWorldAligned, Jf);
    }
    return Jf;
  };
  // nᵀ J_p for the point p fixed to the body of frame f: v_p = v_f + ω × (p - p_f), so
  // n·v_p = n·v_f + ω·((p - p_f) × n), i.e. nᵀ J_p = nᵀ J_v + ((p - p_f) × n)ᵀ J_ω.
  auto projected = [&](FrameIndex f, const Vec3<double>& p, const Vec3<double>& n) {
    const Mat6X<double>& Jf = frameJ(f);
    const Vec3<double> pf = framePlacement(m, data.data, f).p;
    const Vec3<double> rxn = (p - pf).cross(n);
    return Eigen::RowVectorXd(n.transpose() * Jf.topRows<3>() + rxn.transpose() * Jf.bottomRows<3>());
  };
  for (int k = 0; k < model.numPairs(); ++k) {
    const CollisionPair& pair = model.pairs()[k];
    const SignedDistance& d = data.distances[k];
    const CollisionGeometry& a = geometries[pair.first];
    const CollisionGeometry& b = geometries[pair.second];
    J.row(k) = projected(b.frame, d.point_b, d.normal) - projected(a.frame, d.point_a, d.normal);
  }
}

// --- the term -------------------------------------------------------------------------------------

class SelfCollisionDistance::Pool {
 public:
  explicit Pool(const CollisionModel& model) : model_(model) {}
  class Lease {
   public:
    Lease(Pool& pool, std::unique_ptr<CollisionData> d) : pool_(pool), data_(std::move(d)) {}
    ~Lease() { pool_.giveBack(std::move(data_)); }
    Lease(const Lease&) = delete;
    Lease& operator=(const Lease&) = delete;
    CollisionData& operator*() { return *data_; }

   private:
    Pool& pool_;
    std::unique_ptr<CollisionData> data_;
  };
  Lease acquire() {
    // Created under the lock too: FCL objects write their (shared) geometry's local AABB.
    std::lock_guard<std::mutex> lock(mutex_);
    if (free_.empty()) return Lease(*this, std::make_unique<CollisionData>(model_));
    std::unique_ptr<CollisionData> d = std::move(free_.back());
    free_.pop_back();
    return Lease(*this, std::move(d));
  }

 private:
  void giveBack(std::unique_ptr<CollisionData> d) {
    std::lock_guard<std::mutex> lock(mutex_);
    free_.push_back(std::move(d));
  }
  const CollisionModel& model_;
  std::mutex mutex_;
  std::vector<std::unique_ptr<CollisionData>> free_;
};

namespace {
const CollisionModel& checkedModel(const std::shared_ptr<const CollisionModel>& m) {
  if (!m) throw std::invalid_argument("SelfCollisionDistance: null collision model");
  if (m->numPairs() == 0)
    throw std::invalid_argument("SelfCollisionDistance: collision model of '" + m->model().name +
                                "' has no active pair (nothing to constrain)");
  return *m;
}
}  // namespace

SelfCollisionDistance::SelfCollisionDistance(std::shared_ptr<const CollisionModel> model, StateLayout layout)
    : model_(std::move(model)), layout_(layout), pool_(std::make_unique<Pool>(checkedModel(model_))) {}

SelfCollisionDistance::~SelfCollisionDistance() = default;

const VecX<double>& SelfCollisionDistance::stateOf(const ocp::TermArgs<double>& in) const {
  if (in.size() != 1)
    throw std::invalid_argument("SelfCollisionDistance: expects one state argument, got " + std::to_string(in.size()));
  const Model& m = model_->model();
  const int expected = layout_ == StateLayout::Configuration ? m.nq : m.nq + m.nv;
  if (in[0].size() != expected)
    throw std::invalid_argument("SelfCollisionDistance: the state argument has size " + std::to_string(in[0].size()) +
                                ", expected " + std::to_string(expected) +
                                (layout_ == StateLayout::Configuration ? " (model nq)" : " (model nq + nv)"));
  return in[0];
}

void SelfCollisionDistance::evaluate(const ocp::TermArgs<double>& in, Eigen::Ref<VecX<double>> out) const {
  const VecX<double>& x = stateOf(in);
  auto lease = pool_->acquire();
  CollisionData& data = *lease;
  computeDistances(*model_, data, x.head(model_->model().nq));
  for (int k = 0; k < outputSize(); ++k) out[k] = data.distances[k].distance;
}

void SelfCollisionDistance::evaluate(const ocp::TermArgs<Jet>&, Eigen::Ref<VecX<Jet>>) const {
  throw std::logic_error("SelfCollisionDistance: no Jet evaluation (FCL is double-only); use its analytic jacobians()");
}

bool SelfCollisionDistance::jacobians(const ocp::TermArgs<double>& in, Eigen::Ref<VecX<double>> out,
                                      std::span<MatX<double>> jac) const {
  const VecX<double>& x = stateOf(in);
  const Model& m = model_->model();
  const int ndx = layout_ == StateLayout::Configuration ? m.nv : 2 * m.nv;
  if (jac.size() != 1 || jac[0].rows() != outputSize() || jac[0].cols() != ndx)
    throw std::invalid_argument("SelfCollisionDistance::jacobians: expected one " + std::to_string(outputSize()) +
                                " x " + std::to_string(ndx) + " Jacobian");
  auto lease = pool_->acquire();
  CollisionData& data = *lease;
  jac[0].setZero();  // the v block of a (q, v) state stays zero
  computeDistanceJacobians(*model_, data, x.head(m.nq), jac[0].leftCols(m.nv));
  for (int k = 0; k < outputSize(); ++k) out[k] = data.distances[k].distance;
  return true;
}

StateLayout stateLayoutForSize(const Model& model, int nx) {
  if (nx == model.nq) return StateLayout::Configuration;
  if (nx == model.nq + model.nv) return StateLayout::ConfigurationVelocity;
  throw std::invalid_argument("state of size " + std::to_string(nx) + " is neither q (nq = " +
                              std::to_string(model.nq) + ") nor (q, v) (nq + nv = " +
                              std::to_string(model.nq + model.nv) + ") of model '" + model.name + "'");
}

int addSelfCollisionConstraint(ocp::Problem& problem, const std::string& name, const ocp::NodeSet& nodes,
                               ocp::VariableRef state, std::shared_ptr<const CollisionModel> collision,
                               double margin) {
  if (!collision) throw std::invalid_argument("addSelfCollisionConstraint '" + name + "': null collision model");
  if (!std::isfinite(margin))
    throw std::invalid_argument("addSelfCollisionConstraint '" + name + "': margin must be finite");
  const ocp::Variable& var = problem.variable(state);
  if (var.kind == ocp::VariableKind::Input)
    throw std::invalid_argument("addSelfCollisionConstraint '" + name + "': '" + var.name +
                                "' is an input: the distances are functions of a configuration (a state, or a single)");
  StateLayout layout;
  try {
    layout = stateLayoutForSize(collision->model(), var.nx());
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("addSelfCollisionConstraint '" + name + "': variable '" + var.name + "': " + e.what());
  }
  auto term = std::make_shared<SelfCollisionDistance>(collision, layout);
  const int m = term->outputSize();
  return problem.addConstraint(name, nodes, {state}, term, VecX<double>::Constant(m, margin),
                               VecX<double>::Constant(m, std::numeric_limits<double>::infinity()));
}

}  // namespace marmot::constraints
