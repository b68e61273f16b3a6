#include "marmot/dynamics/ode.hpp"

#include <cmath>
#include <mutex>
#include <vector>
#include <sstream>
#include <stdexcept>

#include "marmot/dynamics/aba.hpp"
#include "marmot/dynamics/data.hpp"

namespace marmot {
namespace {

inline double valueOf(double x) { return x; }
inline double valueOf(const Jet& x) { return x.a; }

template <class S>
void checkArgument(const char* argument, const VecX<S>& x, int expected, const char* what) {
  if (x.size() != expected) {
    std::ostringstream os;
    os << "OdeSystem: " << argument << " has size " << x.size() << ", expected " << expected << " (" << what << ")";
    throw std::invalid_argument(os.str());
  }
  for (Eigen::Index i = 0; i < x.size(); ++i)
    if (!std::isfinite(valueOf(x[i]))) {
      std::ostringstream os;
      os << "OdeSystem: " << argument << "[" << i << "] is not finite";
      throw std::invalid_argument(os.str());
    }
}

template <class S>
void checkOutput(const VecX<S>& xdot, int ndx) {
  if (xdot.size() != ndx) {
    std::ostringstream os;
    os << "OdeSystem: the right-hand side resized xdot to " << xdot.size() << ", expected ndx = " << ndx;
    throw std::invalid_argument(os.str());
  }
  for (Eigen::Index i = 0; i < xdot.size(); ++i)
    if (!std::isfinite(valueOf(xdot[i]))) {
      std::ostringstream os;
      os << "OdeSystem: the right-hand side returned a non-finite xdot[" << i << "]";
      throw std::domain_error(os.str());
    }
}

void checkJacobianBlock(const char* name, const MatX<double>& m, Eigen::Index rows, Eigen::Index cols) {
  if (m.rows() != rows || m.cols() != cols) {
    std::ostringstream os;
    os << "OdeSystem: user Jacobian " << name << " is " << m.rows() << " x " << m.cols() << ", expected " << rows
       << " x " << cols;
    throw std::invalid_argument(os.str());
  }
  if (!m.allFinite()) throw std::domain_error(std::string("OdeSystem: user Jacobian ") + name + " is not finite");
}

}  // namespace

OdeSystem::OdeSystem(std::shared_ptr<const StateSpace> space, int nu, int np)
    : space_(std::move(space)), nu_(nu), np_(np) {
  if (!space_) throw std::invalid_argument("OdeSystem: the state space is null");
  if (nu < 0 || np < 0)
    throw std::invalid_argument("OdeSystem: negative nu (" + std::to_string(nu) + ") or np (" + std::to_string(np) +
                                ")");
}

void OdeSystem::rhs(const VecX<double>& x, const VecX<double>& u, const VecX<double>& p, VecX<double>& xdot) const {
  checkArgument("x", x, nx(), "nx");
  checkArgument("u", u, nu_, "nu");
  checkArgument("p", p, np_, "np");
  xdot.setZero(ndx());
  doRhs(x, u, p, xdot);
  checkOutput(xdot, ndx());
}

void OdeSystem::rhs(const VecX<Jet>& x, const VecX<Jet>& u, const VecX<Jet>& p, VecX<Jet>& xdot) const {
  checkArgument("x", x, nx(), "nx");
  checkArgument("u", u, nu_, "nu");
  checkArgument("p", p, np_, "np");
  xdot.setConstant(ndx(), Jet(0.0));
  doRhs(x, u, p, xdot);
  checkOutput(xdot, ndx());
}

void OdeSystem::jacobians(const VecX<double>& x, const VecX<double>& u, const VecX<double>& p,
                          OdeJacobians& J) const {
  rhs(x, u, p, J.f);
  J.fx.setZero(ndx(), ndx());
  J.fu.setZero(ndx(), nu_);
  J.fp.setZero(ndx(), np_);
  doJacobians(x, u, p, J);
  checkJacobianBlock("fx", J.fx, ndx(), ndx());
  checkJacobianBlock("fu", J.fu, ndx(), nu_);
  checkJacobianBlock("fp", J.fp, ndx(), np_);
}

void OdeSystem::doJacobians(const VecX<double>& x, const VecX<double>& u, const VecX<double>& p,
                            OdeJacobians& J) const {
  const int n = ndx();
  VecX<double> z(n + nu_ + np_);
  z << VecX<double>::Zero(n), u, p;
  const VecX<Jet> xj = x.cast<Jet>();
  const auto f = [&](const VecX<Jet>& in, VecX<Jet>& out) {
    const VecX<Jet> xi = space_->integrate(xj, in.head(n));
    doRhs(xi, VecX<Jet>(in.segment(n, nu_)), VecX<Jet>(in.tail(np_)), out);
  };
  const MatX<double> jac = jetJacobian(f, z, n);
  J.fx = jac.leftCols(n);
  J.fu = jac.middleCols(n, nu_);
  J.fp = jac.rightCols(np_);
}

// ---- rigid-body forward dynamics

namespace {

// Data objects reused across calls (a Data<Jet> costs ~100 us to build for an 18-dof robot): a
// call takes one from the pool, or makes one, and gives it back, so concurrent calls never share.
template <class S>
class DataPool {
 public:
  explicit DataPool(const Model& model) : model_(model) {}
  struct Lease {
    DataPool& pool;
    std::unique_ptr<Data<S>> data;
    ~Lease() {
      std::lock_guard<std::mutex> lock(pool.mutex_);
      pool.free_.push_back(std::move(data));
    }
  };
  Lease acquire() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!free_.empty()) {
        std::unique_ptr<Data<S>> d = std::move(free_.back());
        free_.pop_back();
        return Lease{*this, std::move(d)};
      }
    }
    return Lease{*this, std::make_unique<Data<S>>(model_)};
  }

 private:
  const Model& model_;
  std::mutex mutex_;
  std::vector<std::unique_ptr<Data<S>>> free_;
};

class ForwardDynamicsOde final : public OdeSystem {
 public:
  explicit ForwardDynamicsOde(std::shared_ptr<const MultibodyStateSpace> space)
      : OdeSystem(space, space->model().nv, 0), model_(space->model()), pool_double_(model_), pool_jet_(model_) {}

 private:
  template <class S>
  void eval(DataPool<S>& pool, const VecX<S>& x, const VecX<S>& u, VecX<S>& xdot) const {
    const auto lease = pool.acquire();
    const int nq = model_.nq, nv = model_.nv;
    xdot.head(nv) = x.tail(nv);
    xdot.tail(nv) = aba<S>(model_, *lease.data, x.head(nq), x.tail(nv), u);
  }
  void doRhs(const VecX<double>& x, const VecX<double>& u, const VecX<double>&, VecX<double>& xdot) const override {
    eval(pool_double_, x, u, xdot);
  }
  void doRhs(const VecX<Jet>& x, const VecX<Jet>& u, const VecX<Jet>&, VecX<Jet>& xdot) const override {
    eval(pool_jet_, x, u, xdot);
  }
  const Model& model_;  // owned by the state space, which OdeSystem keeps alive
  mutable DataPool<double> pool_double_;
  mutable DataPool<Jet> pool_jet_;
};

}  // namespace

std::shared_ptr<OdeSystem> makeForwardDynamicsOde(std::shared_ptr<const MultibodyStateSpace> space) {
  if (!space) throw std::invalid_argument("makeForwardDynamicsOde: the state space is null");
  return std::make_shared<ForwardDynamicsOde>(std::move(space));
}

}  // namespace marmot
