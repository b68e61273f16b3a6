#pragma once
#include "marmot/dynamics/data.hpp"

namespace marmot {

template <class S>
Data<S>::Data(const Model& model)
    : liMi(model.njoints()),
      oMi(model.njoints()),
      v(model.njoints()),
      a(model.njoints()),
      a_gf(model.njoints()),
      c(model.njoints()),
      f(model.njoints()),
      fext(model.njoints()),
      Ia(model.njoints(), Mat6<S>::Zero()),
      pa(model.njoints()),
      U(model.njoints(), Vec6<S>::Zero()),
      Dinv(model.njoints(), S(0)),
      u(model.njoints(), Vec6<S>::Zero()),
      ov(model.njoints()),
      oa(model.njoints()),
      oc(model.njoints()),
      subtree_mass(model.njoints(), S(0)),
      subtree_mc(model.njoints(), Vec3<S>::Zero()),
      oMf(model.nframes()),
      tau(VecX<S>::Zero(model.nv)),
      g(VecX<S>::Zero(model.nv)),
      nle(VecX<S>::Zero(model.nv)),
      ddq(VecX<S>::Zero(model.nv)),
      M(MatX<S>::Zero(model.nv, model.nv)),
      J(Mat6X<S>::Zero(6, model.nv)),
      Jcom(Mat3X<S>::Zero(3, model.nv)) {}

}  // namespace marmot
