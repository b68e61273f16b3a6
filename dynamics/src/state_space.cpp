#include "marmot/dynamics/state_space.hpp"

#include <stdexcept>
#include <string>

#include "marmot/dynamics/configuration.hpp"

namespace marmot {
namespace {

void checkSize(const char* function, const char* argument, Eigen::Index got, int expected, const char* what) {
  if (got != expected)
    throw std::invalid_argument(std::string("StateSpace::") + function + ": " + argument + " has size " +
                                std::to_string(got) + ", expected " + std::to_string(expected) + " (" + what + ")");
}

template <class S>
VecX<S> concat(const VecX<S>& a, const VecX<S>& b) {
  VecX<S> out(a.size() + b.size());
  out << a, b;
  return out;
}

}  // namespace

int StateSpace::nq() const {
  if (!isSecondOrder()) throw std::logic_error("StateSpace::nq: the state space is not second order");
  return configurationSize();
}
int StateSpace::nv() const {
  if (!isSecondOrder()) throw std::logic_error("StateSpace::nv: the state space is not second order");
  return ndx() / 2;
}
int StateSpace::configurationSize() const { return nx(); }

VecX<double> StateSpace::integrate(const ConstVec<double>& x, const ConstVec<double>& dx) const {
  checkSize("integrate", "x", x.size(), nx(), "nx");
  checkSize("integrate", "dx", dx.size(), ndx(), "ndx");
  return doIntegrate(x, dx);
}
VecX<Jet> StateSpace::integrate(const ConstVec<Jet>& x, const ConstVec<Jet>& dx) const {
  checkSize("integrate", "x", x.size(), nx(), "nx");
  checkSize("integrate", "dx", dx.size(), ndx(), "ndx");
  return doIntegrate(x, dx);
}
VecX<double> StateSpace::difference(const ConstVec<double>& x0, const ConstVec<double>& x1) const {
  checkSize("difference", "x0", x0.size(), nx(), "nx");
  checkSize("difference", "x1", x1.size(), nx(), "nx");
  return doDifference(x0, x1);
}
VecX<Jet> StateSpace::difference(const ConstVec<Jet>& x0, const ConstVec<Jet>& x1) const {
  checkSize("difference", "x0", x0.size(), nx(), "nx");
  checkSize("difference", "x1", x1.size(), nx(), "nx");
  return doDifference(x0, x1);
}
VecX<double> StateSpace::integrateConfiguration(const ConstVec<double>& q, const ConstVec<double>& dq) const {
  checkSize("integrateConfiguration", "q", q.size(), nq(), "nq");
  checkSize("integrateConfiguration", "dq", dq.size(), nv(), "nv");
  return doIntegrateConfiguration(q, dq);
}
VecX<Jet> StateSpace::integrateConfiguration(const ConstVec<Jet>& q, const ConstVec<Jet>& dq) const {
  checkSize("integrateConfiguration", "q", q.size(), nq(), "nq");
  checkSize("integrateConfiguration", "dq", dq.size(), nv(), "nv");
  return doIntegrateConfiguration(q, dq);
}
VecX<double> StateSpace::doIntegrateConfiguration(const ConstVec<double>&, const ConstVec<double>&) const {
  throw std::logic_error("StateSpace::integrateConfiguration: the state space is not second order");
}
VecX<Jet> StateSpace::doIntegrateConfiguration(const ConstVec<Jet>&, const ConstVec<Jet>&) const {
  throw std::logic_error("StateSpace::integrateConfiguration: the state space is not second order");
}

// ---- EuclideanSpace

EuclideanSpace::EuclideanSpace(int n) : n_(n) {
  if (n < 0) throw std::invalid_argument("EuclideanSpace: negative dimension " + std::to_string(n));
}
EuclideanSpace EuclideanSpace::secondOrder(int nq) {
  if (nq < 0) throw std::invalid_argument("EuclideanSpace::secondOrder: negative nq " + std::to_string(nq));
  EuclideanSpace s(2 * nq);
  s.second_order_ = true;
  return s;
}
VecX<double> EuclideanSpace::doIntegrate(const ConstVec<double>& x, const ConstVec<double>& dx) const { return x + dx; }
VecX<Jet> EuclideanSpace::doIntegrate(const ConstVec<Jet>& x, const ConstVec<Jet>& dx) const { return x + dx; }
VecX<double> EuclideanSpace::doDifference(const ConstVec<double>& x0, const ConstVec<double>& x1) const {
  return x1 - x0;
}
VecX<Jet> EuclideanSpace::doDifference(const ConstVec<Jet>& x0, const ConstVec<Jet>& x1) const { return x1 - x0; }
VecX<double> EuclideanSpace::doIntegrateConfiguration(const ConstVec<double>& q, const ConstVec<double>& dq) const {
  return q + dq;
}
VecX<Jet> EuclideanSpace::doIntegrateConfiguration(const ConstVec<Jet>& q, const ConstVec<Jet>& dq) const {
  return q + dq;
}

// ---- MultibodyStateSpace

MultibodyStateSpace::MultibodyStateSpace(Model model) : model_(std::move(model)) {}

VecX<double> MultibodyStateSpace::neutral() const {
  return concat<double>(neutralConfiguration(model_), VecX<double>::Zero(model_.nv));
}

namespace {
template <class S>
VecX<S> multibodyIntegrate(const Model& m, const ConstVec<S>& x, const ConstVec<S>& dx) {
  return concat<S>(integrate<S>(m, x.head(m.nq), dx.head(m.nv)), x.tail(m.nv) + dx.tail(m.nv));
}
template <class S>
VecX<S> multibodyDifference(const Model& m, const ConstVec<S>& x0, const ConstVec<S>& x1) {
  return concat<S>(difference<S>(m, x0.head(m.nq), x1.head(m.nq)), x1.tail(m.nv) - x0.tail(m.nv));
}
}  // namespace

VecX<double> MultibodyStateSpace::doIntegrate(const ConstVec<double>& x, const ConstVec<double>& dx) const {
  return multibodyIntegrate<double>(model_, x, dx);
}
VecX<Jet> MultibodyStateSpace::doIntegrate(const ConstVec<Jet>& x, const ConstVec<Jet>& dx) const {
  return multibodyIntegrate<Jet>(model_, x, dx);
}
VecX<double> MultibodyStateSpace::doDifference(const ConstVec<double>& x0, const ConstVec<double>& x1) const {
  return multibodyDifference<double>(model_, x0, x1);
}
VecX<Jet> MultibodyStateSpace::doDifference(const ConstVec<Jet>& x0, const ConstVec<Jet>& x1) const {
  return multibodyDifference<Jet>(model_, x0, x1);
}
VecX<double> MultibodyStateSpace::doIntegrateConfiguration(const ConstVec<double>& q,
                                                           const ConstVec<double>& dq) const {
  return marmot::integrate<double>(model_, q, dq);
}
VecX<Jet> MultibodyStateSpace::doIntegrateConfiguration(const ConstVec<Jet>& q, const ConstVec<Jet>& dq) const {
  return marmot::integrate<Jet>(model_, q, dq);
}

// ---- ConfigurationSpace

ConfigurationSpace::ConfigurationSpace(Model model) : model_(std::move(model)) {}

VecX<double> ConfigurationSpace::neutral() const { return neutralConfiguration(model_); }

VecX<double> ConfigurationSpace::doIntegrate(const ConstVec<double>& x, const ConstVec<double>& dx) const {
  return marmot::integrate<double>(model_, x, dx);
}
VecX<Jet> ConfigurationSpace::doIntegrate(const ConstVec<Jet>& x, const ConstVec<Jet>& dx) const {
  return marmot::integrate<Jet>(model_, x, dx);
}
VecX<double> ConfigurationSpace::doDifference(const ConstVec<double>& x0, const ConstVec<double>& x1) const {
  return marmot::difference<double>(model_, x0, x1);
}
VecX<Jet> ConfigurationSpace::doDifference(const ConstVec<Jet>& x0, const ConstVec<Jet>& x1) const {
  return marmot::difference<Jet>(model_, x0, x1);
}

}  // namespace marmot
