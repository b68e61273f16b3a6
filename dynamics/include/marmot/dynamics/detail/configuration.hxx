#pragma once
#include <cmath>

#include "marmot/dynamics/configuration.hpp"
#include "marmot/dynamics/detail/checks.hpp"

namespace marmot {

namespace detail {

template <class S>
using Quat = Eigen::Matrix<S, 4, 1>;  // (x, y, z, w)

template <class S>
Quat<S> quatMultiply(const Quat<S>& a, const Quat<S>& b) {
  const Vec3<S> va = a.template head<3>(), vb = b.template head<3>();
  Quat<S> r;
  r.template head<3>() = a[3] * vb + b[3] * va + va.cross(vb);
  r[3] = a[3] * b[3] - va.dot(vb);
  return r;
}

template <class S>
Vec3<S> quatRotate(const Quat<S>& q, const Vec3<S>& x) {  // q unit
  const Vec3<S> u = q.template head<3>();
  const Vec3<S> t = S(2) * u.cross(x);
  return x + q[3] * t + u.cross(t);
}

/// Coefficients of the SE(3) exponential's left Jacobian V(w) = I + b [w] + c [w]^2, theta = |w|,
/// with series expansions near zero so that Jets stay smooth.
template <class S>
void expCoefficients(const S& theta2, S& b, S& c) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  if (scalarValue(theta2) < 1e-8) {
    b = S(0.5) - theta2 / S(24);
    c = S(1.0 / 6.0) - theta2 / S(120);
    return;
  }
  const S theta = sqrt(theta2);
  b = (S(1) - cos(theta)) / theta2;
  c = (theta - sin(theta)) / (theta2 * theta);
}

/// exp of a body twist (v, w) as (quaternion, translation).
template <class S>
void se3Exp(const Vec3<S>& v, const Vec3<S>& w, Quat<S>& q, Vec3<S>& p) {
  using std::cos;
  using std::sin;
  using std::sqrt;
  const S theta2 = w.squaredNorm();
  S half_sinc;  // sin(theta/2) / theta
  S half_cos;
  if (scalarValue(theta2) < 1e-8) {
    half_sinc = S(0.5) - theta2 / S(48);
    half_cos = S(1) - theta2 / S(8);
  } else {
    const S theta = sqrt(theta2);
    half_sinc = sin(theta / S(2)) / theta;
    half_cos = cos(theta / S(2));
  }
  q.template head<3>() = half_sinc * w;
  q[3] = half_cos;
  S b, c;
  expCoefficients(theta2, b, c);
  p = v + b * w.cross(v) + c * w.cross(w.cross(v));
}

/// log of (quaternion, translation) as a body twist (v, w).
template <class S>
void se3Log(Quat<S> q, const Vec3<S>& p, Vec3<S>& v, Vec3<S>& w) {
  using std::atan2;
  using std::cos;
  using std::sin;
  using std::sqrt;
  if (scalarValue(q[3]) < 0.0) q = -q;  // shortest rotation
  const Vec3<S> u = q.template head<3>();
  const S s2 = u.squaredNorm();
  S scale;  // theta / |u|
  if (scalarValue(s2) < 1e-16) {
    scale = S(2) / q[3] * (S(1) - s2 / (S(3) * q[3] * q[3]));
  } else {
    const S s = sqrt(s2);
    scale = S(2) * atan2(s, q[3]) / s;
  }
  w = scale * u;
  const S theta2 = w.squaredNorm();
  // V^-1 = I - [w]/2 + d [w]^2
  S d;
  if (scalarValue(theta2) < 1e-8) {
    d = S(1.0 / 12.0) + theta2 / S(720);
  } else {
    const S theta = sqrt(theta2);
    d = (S(1) - theta * sin(theta) / (S(2) * (S(1) - cos(theta)))) / theta2;
  }
  v = p - S(0.5) * w.cross(p) + d * w.cross(w.cross(p));
}

}  // namespace detail

template <class S>
VecX<S> integrate(const Model& model, ConstVecRef<S> q, ConstVecRef<S> v) {
  detail::checkQ("integrate", model, q);
  detail::checkV("integrate", "v", model, v);
  VecX<S> out(model.nq);
  for (JointIndex i = 1; i < model.njoints(); ++i) {
    const Joint& j = model.joints[i];
    if (j.type != JointType::FreeFlyer) {
      out[j.idx_q] = q[j.idx_q] + v[j.idx_v];
      continue;
    }
    detail::Quat<S> q0 = q.template segment<4>(j.idx_q + 3);
    q0 /= q0.norm();
    detail::Quat<S> dq;
    Vec3<S> dp;
    detail::se3Exp<S>(v.template segment<3>(j.idx_v), v.template segment<3>(j.idx_v + 3), dq, dp);
    out.template segment<3>(j.idx_q) = q.template segment<3>(j.idx_q) + detail::quatRotate<S>(q0, dp);
    detail::Quat<S> q1 = detail::quatMultiply<S>(q0, dq);
    out.template segment<4>(j.idx_q + 3) = q1 / q1.norm();
  }
  return out;
}

template <class S>
VecX<S> difference(const Model& model, ConstVecRef<S> q0, ConstVecRef<S> q1) {
  detail::checkQ("difference", model, q0);
  detail::checkQ("difference", model, q1);
  VecX<S> out(model.nv);
  for (JointIndex i = 1; i < model.njoints(); ++i) {
    const Joint& j = model.joints[i];
    if (j.type != JointType::FreeFlyer) {
      out[j.idx_v] = q1[j.idx_q] - q0[j.idx_q];
      continue;
    }
    detail::Quat<S> a = q0.template segment<4>(j.idx_q + 3);
    detail::Quat<S> b = q1.template segment<4>(j.idx_q + 3);
    a /= a.norm();
    b /= b.norm();
    detail::Quat<S> a_inv = a;
    a_inv.template head<3>() = -a_inv.template head<3>();
    const detail::Quat<S> dq = detail::quatMultiply<S>(a_inv, b);
    const Vec3<S> dp = detail::quatRotate<S>(
        a_inv, Vec3<S>(q1.template segment<3>(j.idx_q) - q0.template segment<3>(j.idx_q)));
    Vec3<S> lin, ang;
    detail::se3Log<S>(dq, dp, lin, ang);
    out.template segment<3>(j.idx_v) = lin;
    out.template segment<3>(j.idx_v + 3) = ang;
  }
  return out;
}

}  // namespace marmot
