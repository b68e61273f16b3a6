#pragma once
// Shared ground of the terms that evaluate a rigid-body model: the model, how a configuration is
// read from a term argument, and a thread-safe pool of Data so that evaluations never share
// scratch memory and do not rebuild it every call.

#include <memory>
#include <mutex>
#include <vector>

#include "marmot/dynamics/data.hpp"
#include "marmot/dynamics/model.hpp"
#include "marmot/ocp/term.hpp"

namespace marmot::constraints {

/// How a term finds the configuration in its state argument.
enum class StateLayout {
  Configuration,          ///< the argument is q (a ConfigurationSpace state), size nq
  ConfigurationVelocity,  ///< the argument is x = (q, v) (a MultibodyStateSpace state), size nq + nv
};

/// Data<S> objects for one model, handed out one per concurrent evaluation.
template <class S>
class DataPool {
 public:
  explicit DataPool(const Model& model) : model_(model) {}
  class Lease {
   public:
    Lease(DataPool& pool, std::unique_ptr<Data<S>> d) : pool_(pool), data_(std::move(d)) {}
    ~Lease() { pool_.giveBack(std::move(data_)); }
    Lease(const Lease&) = delete;
    Lease& operator=(const Lease&) = delete;
    Data<S>& operator*() { return *data_; }
    Data<S>* operator->() { return data_.get(); }

   private:
    DataPool& pool_;
    std::unique_ptr<Data<S>> data_;
  };
  Lease acquire() {
    std::lock_guard<std::mutex> lock(mutex_);
    if (free_.empty()) return Lease(*this, std::make_unique<Data<S>>(model_));
    std::unique_ptr<Data<S>> d = std::move(free_.back());
    free_.pop_back();
    return Lease(*this, std::move(d));
  }

 private:
  void giveBack(std::unique_ptr<Data<S>> d) {
    std::lock_guard<std::mutex> lock(mutex_);
    free_.push_back(std::move(d));
  }
  const Model& model_;
  std::mutex mutex_;
  std::vector<std::unique_ptr<Data<S>>> free_;
};

class ModelTerm : public ocp::TermFunction {
 public:
  ModelTerm(std::shared_ptr<const Model> model, StateLayout layout);
  const Model& model() const { return *model_; }
  StateLayout layout() const { return layout_; }
  /// Size expected of the state argument.
  int stateSize() const;

 protected:
  /// q (and v when the layout has it) out of a state argument; throws naming the term if the size
  /// is wrong.
  template <class S>
  VecX<S> configurationOf(const VecX<S>& x, const char* term) const {
    checkStateSize(x.size(), term);
    return x.head(model_->nq);
  }
  template <class S>
  VecX<S> velocityOf(const VecX<S>& x, const char* term) const {
    checkStateSize(x.size(), term);
    if (layout_ == StateLayout::Configuration) return VecX<S>::Zero(model_->nv);
    return x.tail(model_->nv);
  }
  void checkStateSize(Eigen::Index got, const char* term) const;

  template <class S>
  DataPool<S>& pool() const;

  std::shared_ptr<const Model> model_;
  StateLayout layout_;

 private:
  mutable DataPool<double> pool_double_;
  mutable DataPool<Jet> pool_jet_;
};

template <>
inline DataPool<double>& ModelTerm::pool<double>() const {
  return pool_double_;
}
template <>
inline DataPool<Jet>& ModelTerm::pool<Jet>() const {
  return pool_jet_;
}

}  // namespace marmot::constraints
