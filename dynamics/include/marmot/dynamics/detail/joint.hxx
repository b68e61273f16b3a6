#pragma once
// Joint models: placement of a joint frame relative to its parent for a given q, and joint twists.

#include <cmath>
#include <type_traits>

#include "marmot/dynamics/model.hpp"
#include "marmot/dynamics/scalar.hpp"

// GCC stops inlining once a translation unit has grown by --param inline-unit-growth (40%). The Jet
// instantiation reaches that limit early, after which every Jet operation inside Eigen expressions
// becomes an out-of-line call (2.5-3.7x the instructions, callgrind). The kernels are therefore flattened:
// everything they call is inlined into them, whatever the unit's growth. A flattened function may
// still grow by only --param large-function-growth (100%), so big kernels are split into passes
// (MARMOT_DETAIL_PASS: flattened, and kept out of line so that their callers stay small).
#if defined(__GNUC__) && !defined(__clang__)
#define MARMOT_DETAIL_FLATTEN [[gnu::flatten]]
#define MARMOT_DETAIL_PASS [[gnu::flatten, gnu::noinline]]
#else
#define MARMOT_DETAIL_FLATTEN
#define MARMOT_DETAIL_PASS
#endif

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

/// Index of the coordinate axis (0, 1, 2) a 1-DoF joint's axis is equal to up to sign, or -1.
inline int coordinateAxis(const Joint& j) {
  for (int k = 0; k < 3; ++k)
    if (j.axis[k] == 1.0 || j.axis[k] == -1.0) return k;
  return -1;
}

/// R with columns i1 = (k+1)%3 and i2 = (k+2)%3 turned by the angle whose cosine is c and sine s:
/// R * rotation about coordinate axis k. R may be of another scalar than c and s.
template <class S, class RS>
Mat3<S> rotateColumns(const Mat3<RS>& R, int k, const S& c, const S& s) {
  const int i1 = (k + 1) % 3, i2 = (k + 2) % 3;
  Mat3<S> out;
  out.col(k) = R.col(k).template cast<S>();
  out.col(i1) = c * R.col(i1) + s * R.col(i2);
  out.col(i2) = c * R.col(i2) - s * R.col(i1);
  return out;
}

/// parentMjoint(q) for joint j. The constant placement stays in double: products with it are
/// Jet-times-double products when S is a Jet.
template <class S>
SE3<S> jointPlacement(const Joint& j, ConstVecRef<S> q) {
  const SE3<double>& X = j.placement;
  switch (j.type) {
    case JointType::Revolute: {
      // Most joints turn about a coordinate axis: rotate two columns of X.R instead of a full product.
      const int k = coordinateAxis(j);
      if (k >= 0) {
        using std::cos;
        using std::sin;
        const S c = cos(q[j.idx_q]), s = j.axis[k] * sin(q[j.idx_q]);
        return SE3<S>(rotateColumns<S>(X.R, k, c, s), X.p.template cast<S>());
      }
      return SE3<S>(X.R * axisAngle<S>(j.axis, q[j.idx_q]), X.p.template cast<S>());
    }
    case JointType::Prismatic: {
      Vec3<S> p = (X.R * j.axis) * q[j.idx_q];
      p += X.p;
      return SE3<S>(X.R.template cast<S>(), p);
    }
    case JointType::FreeFlyer: {
      const int i = j.idx_q;
      const SE3<S> M(quaternionToRotation<S>(q[i + 3], q[i + 4], q[i + 5], q[i + 6]),
                     Vec3<S>(q[i], q[i + 1], q[i + 2]));
      return X * M;
    }
    case JointType::Universe:
      break;
  }
  return X.template cast<S>();
}

/// liMi = parentMjoint(q) and oMi = oMp * liMi for joint j (oMp: the parent's world placement, or
/// null below the universe). For a coordinate-axis revolute joint oMi is formed as (oMp * X) * rot:
/// the full rotation product is then with the constant X (Jet times double), and the joint rotation
/// touches two columns only.
template <class S>
MARMOT_DETAIL_PASS void jointPlacements(const Joint& j, ConstVecRef<S> q, const SE3<S>* oMp, SE3<S>& liMi, SE3<S>& oMi) {
  // In double the plain product is cheaper (no Jet-times-Jet product to save).
  const int k = j.type == JointType::Revolute && !std::is_same_v<S, double> ? coordinateAxis(j) : -1;
  if (k < 0) {
    liMi = jointPlacement<S>(j, q);
    oMi = oMp ? *oMp * liMi : liMi;
    return;
  }
  using std::cos;
  using std::sin;
  const SE3<double>& X = j.placement;
  const S c = cos(q[j.idx_q]), s = j.axis[k] * sin(q[j.idx_q]);
  liMi.R = rotateColumns<S>(X.R, k, c, s);
  liMi.p = X.p.template cast<S>();
  if (!oMp) {
    oMi = liMi;
    return;
  }
  const SE3<S> oMX = *oMp * X;
  oMi.R = rotateColumns<S>(oMX.R, k, c, s);
  oMi.p = oMX.p;
}

/// Twist of joint j relative to its parent, in the joint frame: S(q) qdot.
template <class S>
Motion<S> jointTwist(const Joint& j, ConstVecRef<S> v) {
  switch (j.type) {
    case JointType::Revolute:
      return Motion<S>(Vec3<S>::Zero(), j.axis * v[j.idx_v]);
    case JointType::Prismatic:
      return Motion<S>(j.axis * v[j.idx_v], Vec3<S>::Zero());
    case JointType::FreeFlyer:
      return Motion<S>(v.template segment<3>(j.idx_v), v.template segment<3>(j.idx_v + 3));
    case JointType::Universe:
      break;
  }
  return Motion<S>::Zero();
}

/// World motion subspace of a 1-DoF joint: oMi.act(j.subspace()) without the products with its zeros.
template <class S>
Motion<S> worldSubspace(const Joint& j, const SE3<S>& oMi) {
  if (j.type == JointType::Prismatic) return Motion<S>(oMi.R * j.axis, Vec3<S>::Zero());
  const int k = coordinateAxis(j);
  const Vec3<S> w = k >= 0 ? Vec3<S>(j.axis[k] * oMi.R.col(k)) : Vec3<S>(oMi.R * j.axis);
  return Motion<S>(oMi.p.cross(w), w);
}

/// S^T f for joint j, written to out[j.idx_v ...].
template <class S, class Out>
void projectForce(const Joint& j, const Force<S>& f, Out& out) {
  switch (j.type) {
    case JointType::Revolute: {
      const int k = coordinateAxis(j);
      out[j.idx_v] = k >= 0 ? j.axis[k] * f.n[k] : j.axis.dot(f.n);
      break;
    }
    case JointType::Prismatic:
      out[j.idx_v] = j.axis.dot(f.f);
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
