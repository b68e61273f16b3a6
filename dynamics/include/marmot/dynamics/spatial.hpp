#pragma once
// Spatial algebra: rigid transforms, twists, wrenches and rigid-body inertias, templated on scalar.
//
// Notation (docs/notation.md): aMb maps coordinates in frame b to frame a, x_a = R x_b + p.
// A motion (twist) is (v, w): linear velocity of the point at the frame origin, angular velocity.
// A force (wrench) is (f, n): force, and moment about the frame origin.
// 6-vectors are stored linear part first, as in Pinocchio.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <type_traits>

namespace marmot {

/// Scalar of a product of an A and a B (double with ceres::Jet gives the Jet). The mixed-scalar
/// operations below let constant model data (double) act on variables (Jets) directly: a Jet times
/// a double costs half a Jet times a Jet, and no Jet copy of the constant is built.
template <class A, class B>
using ProductScalar = typename Eigen::ScalarBinaryOpTraits<A, B>::ReturnType;
/// T is another scalar than S (selects the mixed-scalar overloads).
template <class T, class S>
concept OtherScalar = !std::is_same_v<T, S>;

template <class S> using Vec3 = Eigen::Matrix<S, 3, 1>;
template <class S> using Vec6 = Eigen::Matrix<S, 6, 1>;
template <class S> using Mat3 = Eigen::Matrix<S, 3, 3>;
template <class S> using Mat6 = Eigen::Matrix<S, 6, 6>;
template <class S> using VecX = Eigen::Matrix<S, Eigen::Dynamic, 1>;
template <class S> using MatX = Eigen::Matrix<S, Eigen::Dynamic, Eigen::Dynamic>;
template <class S> using Mat6X = Eigen::Matrix<S, 6, Eigen::Dynamic>;
template <class S> using Mat3X = Eigen::Matrix<S, 3, Eigen::Dynamic>;

template <class S>
Mat3<S> skew(const Vec3<S>& x) {
  Mat3<S> m;
  m << S(0), -x.z(), x.y(), x.z(), S(0), -x.x(), -x.y(), x.x(), S(0);
  return m;
}

/// Twist (v, w) expressed in some frame, v the velocity of the point at that frame's origin.
template <class S>
struct Motion {
  Vec3<S> v = Vec3<S>::Zero();
  Vec3<S> w = Vec3<S>::Zero();

  Motion() = default;
  Motion(const Vec3<S>& lin, const Vec3<S>& ang) : v(lin), w(ang) {}
  static Motion Zero() { return Motion(); }
  template <class T>
  Motion<T> cast() const {
    return Motion<T>(v.template cast<T>(), w.template cast<T>());
  }
  static Motion fromVector(const Vec6<S>& x) { return Motion(x.template head<3>(), x.template tail<3>()); }
  Vec6<S> toVector() const {
    Vec6<S> x;
    x << v, w;
    return x;
  }
  Motion operator+(const Motion& o) const { return Motion(v + o.v, w + o.w); }
  Motion operator-(const Motion& o) const { return Motion(v - o.v, w - o.w); }
  Motion operator*(const S& s) const { return Motion(v * s, w * s); }
  Motion& operator+=(const Motion& o) {
    v += o.v;
    w += o.w;
    return *this;
  }
  /// Motion cross product (this ×): the derivative of a motion moving with this twist.
  Motion cross(const Motion& m) const { return Motion(w.cross(m.v) + v.cross(m.w), w.cross(m.w)); }
  template <class F>
  F crossForce(const F& f) const {  // this ×* f
    return F(w.cross(f.f), w.cross(f.n) + v.cross(f.f));
  }
};

/// Wrench (f, n) expressed in some frame, n the moment about that frame's origin.
template <class S>
struct Force {
  Vec3<S> f = Vec3<S>::Zero();
  Vec3<S> n = Vec3<S>::Zero();

  Force() = default;
  Force(const Vec3<S>& lin, const Vec3<S>& ang) : f(lin), n(ang) {}
  static Force Zero() { return Force(); }
  template <class T>
  Force<T> cast() const {
    return Force<T>(f.template cast<T>(), n.template cast<T>());
  }
  static Force fromVector(const Vec6<S>& x) { return Force(x.template head<3>(), x.template tail<3>()); }
  Vec6<S> toVector() const {
    Vec6<S> x;
    x << f, n;
    return x;
  }
  Force operator+(const Force& o) const { return Force(f + o.f, n + o.n); }
  Force operator-(const Force& o) const { return Force(f - o.f, n - o.n); }
  Force& operator+=(const Force& o) {
    f += o.f;
    n += o.n;
    return *this;
  }
  Force& operator-=(const Force& o) {
    f -= o.f;
    n -= o.n;
    return *this;
  }
  /// Power with a motion: f·v + n·w.
  S dot(const Motion<S>& m) const { return f.dot(m.v) + n.dot(m.w); }
};

/// Rigid transform aMb.
template <class S>
struct SE3 {
  Mat3<S> R = Mat3<S>::Identity();
  Vec3<S> p = Vec3<S>::Zero();

  SE3() = default;
  SE3(const Mat3<S>& rot, const Vec3<S>& trans) : R(rot), p(trans) {}
  static SE3 Identity() { return SE3(); }

  template <class T>
  SE3<T> cast() const {
    return SE3<T>(R.template cast<T>(), p.template cast<T>());
  }
  SE3 operator*(const SE3& b) const { return SE3(R * b.R, R * b.p + p); }
  SE3 inverse() const { return SE3(R.transpose(), -(R.transpose() * p)); }
  /// this^-1 * b without forming the inverse.
  SE3 actInv(const SE3& b) const { return SE3(R.transpose() * b.R, R.transpose() * (b.p - p)); }
  Vec3<S> act(const Vec3<S>& x) const { return R * x + p; }
  Vec3<S> actInv(const Vec3<S>& x) const { return R.transpose() * (x - p); }

  Motion<S> act(const Motion<S>& m) const {
    Vec3<S> w = R * m.w;
    return Motion<S>(R * m.v + p.cross(w), w);
  }
  Motion<S> actInv(const Motion<S>& m) const {
    return Motion<S>(R.transpose() * (m.v - p.cross(m.w)), R.transpose() * m.w);
  }
  Force<S> act(const Force<S>& f) const {
    Vec3<S> lin = R * f.f;
    return Force<S>(lin, R * f.n + p.cross(lin));
  }
  Force<S> actInv(const Force<S>& f) const {
    return Force<S>(R.transpose() * f.f, R.transpose() * (f.n - p.cross(f.f)));
  }

  // The same operations with an operand of another scalar type (e.g. a double placement and Jets).
  template <OtherScalar<S> T>
  SE3<ProductScalar<S, T>> operator*(const SE3<T>& b) const {
    return SE3<ProductScalar<S, T>>(R * b.R, R * b.p + p);
  }
  template <OtherScalar<S> T>
  Vec3<ProductScalar<S, T>> act(const Vec3<T>& x) const {
    return R * x + p;
  }
  template <OtherScalar<S> T>
  Motion<ProductScalar<S, T>> act(const Motion<T>& m) const {
    const Vec3<ProductScalar<S, T>> w = R * m.w;
    return Motion<ProductScalar<S, T>>(R * m.v + p.cross(w), w);
  }
  template <OtherScalar<S> T>
  Motion<ProductScalar<S, T>> actInv(const Motion<T>& m) const {
    return Motion<ProductScalar<S, T>>(R.transpose() * (m.v - p.cross(m.w)), R.transpose() * m.w);
  }
  template <OtherScalar<S> T>
  Force<ProductScalar<S, T>> act(const Force<T>& f) const {
    const Vec3<ProductScalar<S, T>> lin = R * f.f;
    return Force<ProductScalar<S, T>>(lin, R * f.n + p.cross(lin));
  }
  template <OtherScalar<S> T>
  Force<ProductScalar<S, T>> actInv(const Force<T>& f) const {
    return Force<ProductScalar<S, T>>(R.transpose() * f.f, R.transpose() * (f.n - p.cross(f.f)));
  }
  /// 6x6 motion transform (adjoint): act(m) == toActionMatrix() * m.toVector().
  Mat6<S> toActionMatrix() const {
    Mat6<S> X;
    X.template topLeftCorner<3, 3>() = R;
    X.template topRightCorner<3, 3>() = skew<S>(p) * R;
    X.template bottomLeftCorner<3, 3>().setZero();
    X.template bottomRightCorner<3, 3>() = R;
    return X;
  }
};

/// Rigid-body inertia: mass, centre of mass c (in the body frame), rotational inertia about c.
template <class S>
struct Inertia {
  S mass = S(0);
  Vec3<S> com = Vec3<S>::Zero();
  Mat3<S> I = Mat3<S>::Zero();  // about com, in the body frame axes

  Inertia() = default;
  Inertia(const S& m, const Vec3<S>& c, const Mat3<S>& Ic) : mass(m), com(c), I(Ic) {}
  static Inertia Zero() { return Inertia(); }

  template <class T>
  Inertia<T> cast() const {
    return Inertia<T>(T(mass), com.template cast<T>(), I.template cast<T>());
  }
  /// Momentum of the body moving with twist m (both in the body frame).
  Force<S> operator*(const Motion<S>& m) const {
    Vec3<S> f = mass * (m.v - com.cross(m.w));
    return Force<S>(f, I * m.w + com.cross(f));
  }
  template <OtherScalar<S> T>
  Force<ProductScalar<S, T>> operator*(const Motion<T>& m) const {
    using P = ProductScalar<S, T>;
    const Vec3<P> f = mass * (m.v - com.cross(m.w));
    return Force<P>(f, I * m.w + com.cross(f));
  }
  /// matrix() of transformedBy(aMb), for aMb of any scalar: the mass stays an S, the rotated
  /// inertia is computed once per symmetric pair, and no skew-matrix products are formed.
  template <class T>
  Mat6<ProductScalar<S, T>> matrixIn(const SE3<T>& aMb) const {
    using P = ProductScalar<S, T>;
    const Vec3<P> c = aMb.R * com + aMb.p;
    const Vec3<P> mc = mass * c;
    const Mat3<P> RI = aMb.R * I;
    Mat6<P> M;
    // Rotational block about the origin: R I R^T - m [c]^2 = R I R^T + m (|c|^2 1 - c c^T).
    const P mcc = mc.dot(c);
    for (int r = 0; r < 3; ++r)
      for (int k = r; k < 3; ++k) {
        P x = RI.row(r).dot(aMb.R.row(k)) - mc[r] * c[k];
        if (r == k) x += mcc;
        M(3 + r, 3 + k) = x;
        M(3 + k, 3 + r) = x;
      }
    M.template topLeftCorner<3, 3>().setZero();
    M(0, 0) = M(1, 1) = M(2, 2) = P(mass);
    // Coupling blocks: -m [c] (top right) and m [c] (bottom left).
    M(0, 3) = M(1, 4) = M(2, 5) = M(3, 0) = M(4, 1) = M(5, 2) = P(0);
    M(0, 4) = mc.z(), M(0, 5) = -mc.y(), M(1, 3) = -mc.z(), M(1, 5) = mc.x(), M(2, 3) = mc.y(), M(2, 4) = -mc.x();
    M(3, 1) = -mc.z(), M(3, 2) = mc.y(), M(4, 0) = mc.z(), M(4, 2) = -mc.x(), M(5, 0) = -mc.y(), M(5, 1) = mc.x();
    return M;
  }
  /// The same body seen from frame a when this is expressed in frame b (aMb).
  Inertia transformedBy(const SE3<S>& aMb) const {
    return Inertia(mass, aMb.act(com), aMb.R * I * aMb.R.transpose());
  }
  /// Two bodies rigidly joined, both expressed in the same frame.
  Inertia operator+(const Inertia& o) const {
    const S m = mass + o.mass;
    if (!(m > S(0))) return Inertia(m, Vec3<S>::Zero(), I + o.I);
    const Vec3<S> c = (mass * com + o.mass * o.com) / m;
    const Mat3<S> d = skew<S>(com - o.com);
    return Inertia(m, c, I + o.I - (mass * o.mass / m) * d * d);
  }
  /// 6x6 matrix mapping a twist (v, w) to a momentum (f, n) about the frame origin.
  Mat6<S> matrix() const {
    Mat6<S> M;
    const Mat3<S> c = skew<S>(com);
    M.template topLeftCorner<3, 3>() = mass * Mat3<S>::Identity();
    M.template topRightCorner<3, 3>() = -mass * c;
    M.template bottomLeftCorner<3, 3>() = mass * c;
    M.template bottomRightCorner<3, 3>() = I - mass * c * c;
    return M;
  }
};

/// Express a 6x6 spatial inertia-like matrix (motion -> force), given in frame b, in frame a.
/// Returns aXb^-T * Ib * aXb^-1, computed with 3x3 blocks.
template <class S>
Mat6<S> transformInertiaMatrix(const SE3<S>& aMb, const Mat6<S>& Ib) {
  const Mat3<S>& R = aMb.R;
  const Mat3<S> A = R * Ib.template topLeftCorner<3, 3>() * R.transpose();
  const Mat3<S> B = R * Ib.template topRightCorner<3, 3>() * R.transpose();
  const Mat3<S> C = R * Ib.template bottomRightCorner<3, 3>() * R.transpose();
  const Mat3<S> px = skew<S>(aMb.p);
  const Mat3<S> Bp = B - A * px;
  Mat6<S> out;
  out.template topLeftCorner<3, 3>() = A;
  out.template topRightCorner<3, 3>() = Bp;
  out.template bottomLeftCorner<3, 3>() = Bp.transpose();
  out.template bottomRightCorner<3, 3>() = C - B.transpose() * px + px * Bp;
  return out;
}

/// Rotation about a unit axis by angle q (Rodrigues).
template <class S>
Mat3<S> axisAngle(const Vec3<double>& axis, const S& q) {
  using std::cos;
  using std::sin;
  const S s = sin(q), c = cos(q);
  const S t = S(1) - c;
  const double x = axis.x(), y = axis.y(), z = axis.z();
  Mat3<S> R;
  R << c + t * (x * x), t * (x * y) - s * z, t * (x * z) + s * y,  //
      t * (x * y) + s * z, c + t * (y * y), t * (y * z) - s * x,   //
      t * (x * z) - s * y, t * (y * z) + s * x, c + t * (z * z);
  return R;
}

}  // namespace marmot
