#pragma once
// Joint models: placement of a joint frame relative to its parent for a given q, and joint twists.

#include <cmath>

#include "marmot/dynamics/model.hpp"
#include "marmot/dynamics/scalar.hpp"

namespace marmot::detail {

/// Rotation of a (not necessarily unit) quaternion (x, y, z, w); the norm is divided out.
template <class S>
Mat3<S> quaternionToRotation(const S& x, const S& y, const S& z, const S& w) {
  const S n2 = x * x + y * y + z * z + w * w;
  const S s = S(2) / n2;
  const S xx = s * x * x, yy = s * y * y, zz = s * z * z;
  const S xy = s * x * y, xz = s * x * z, yz = s * y * z;
  const S wx = s * w * x, wy = s * w * y, wz = s * w * z;
  Mat3<S> R;
  R << S(1) - (yy + zz), xy - wz, xz + wy,  //
      xy + wz, S(1) - (xx + zz), yz - wx,   //
      xz - wy, yz + wx, S(1) - (xx + yy);
  return R;
}

/// parentMjoint(q) for joint j.
template <class S>
SE3<S> jointPlacement(const Joint& j, ConstVecRef<S> q) {
  const SE3<S> X = j.placement.template cast<S>();
  switch (j.type) {
    case JointType::Revolute: {
      // Most joints turn about a coordinate axis: rotate two columns of X.R instead of a full product.
      const Vec3<double>& a = j.axis;
      for (int k = 0; k < 3; ++k) {
        if (a[k] != 1.0 && a[k] != -1.0) continue;
        using std::cos;
        using std::sin;
        const S c = cos(q[j.idx_q]), s = a[k] * sin(q[j.idx_q]);
        const int i1 = (k + 1) % 3, i2 = (k + 2) % 3;
        SE3<S> out(X.R, X.p);
        out.R.col(i1) = c * X.R.col(i1) + s * X.R.col(i2);
        out.R.col(i2) = c * X.R.col(i2) - s * X.R.col(i1);
        return out;
      }
      return SE3<S>(X.R * axisAngle<S>(j.axis, q[j.idx_q]), X.p);
    }
    case JointType::Prismatic:
      return SE3<S>(X.R, X.p + X.R * (j.axis.template cast<S>() * q[j.idx_q]));
    case JointType::FreeFlyer: {
      const int i = j.idx_q;
      const SE3<S> M(quaternionToRotation<S>(q[i + 3], q[i + 4], q[i + 5], q[i + 6]),
                     Vec3<S>(q[i], q[i + 1], q[i + 2]));
      return X * M;
    }
    case JointType::Universe:
      break;
  }
  return X;
}

/// Twist of joint j relative to its parent, in the joint frame: S(q) qdot.
template <class S>
Motion<S> jointTwist(const Joint& j, ConstVecRef<S> v) {
  switch (j.type) {
    case JointType::Revolute:
      return Motion<S>(Vec3<S>::Zero(), j.axis.template cast<S>() * v[j.idx_v]);
    case JointType::Prismatic:
      return Motion<S>(j.axis.template cast<S>() * v[j.idx_v], Vec3<S>::Zero());
    case JointType::FreeFlyer:
      return Motion<S>(v.template segment<3>(j.idx_v), v.template segment<3>(j.idx_v + 3));
    case JointType::Universe:
      break;
  }
  return Motion<S>::Zero();
}

/// S^T f for joint j, written to out[j.idx_v ...].
template <class S, class Out>
void projectForce(const Joint& j, const Force<S>& f, Out& out) {
  switch (j.type) {
    case JointType::Revolute:
      out[j.idx_v] = j.axis.template cast<S>().dot(f.n);
      break;
    case JointType::Prismatic:
      out[j.idx_v] = j.axis.template cast<S>().dot(f.f);
      break;
    case JointType::FreeFlyer:
      out.template segment<3>(j.idx_v) = f.f;
      out.template segment<3>(j.idx_v + 3) = f.n;
      break;
    case JointType::Universe:
      break;
  }
}

}  // namespace marmot::detail
