#include "marmot/executor/interpolation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace marmot::executor {
namespace {

/// p, p', p'' at s of the polynomial sum c[i] s^i (degree 5).
Eigen::Vector3d evalPoly(const double (&c)[6], double s) {
  double p = 0, d = 0, dd = 0;
  for (int i = 5; i >= 0; --i) {
    dd = dd * s + 2 * d;
    d = d * s + p;
    p = p * s + c[i];
  }
  return {p, d, dd};
}

}  // namespace

Eigen::Vector3d quinticHermite(double s, double p0, double d0, double dd0, double p1, double d1,
                               double dd1) {
  // Basis polynomials (coefficients of s^0..s^5).
  static constexpr double H0[6] = {1, 0, 0, -10, 15, -6};     // p0
  static constexpr double H1[6] = {0, 1, 0, -6, 8, -3};       // d0
  static constexpr double H2[6] = {0, 0, 0.5, -1.5, 1.5, -0.5};  // dd0
  static constexpr double H3[6] = {0, 0, 0, 0.5, -1, 0.5};    // dd1
  static constexpr double H4[6] = {0, 0, 0, -4, 7, -3};       // d1
  static constexpr double H5[6] = {0, 0, 0, 10, -15, 6};      // p1
  return p0 * evalPoly(H0, s) + d0 * evalPoly(H1, s) + dd0 * evalPoly(H2, s) + dd1 * evalPoly(H3, s) +
         d1 * evalPoly(H4, s) + p1 * evalPoly(H5, s);
}

Eigen::Vector3d cubicHermite(double s, double p0, double d0, double p1, double d1) {
  static constexpr double H00[6] = {1, 0, -3, 2, 0, 0};
  static constexpr double H10[6] = {0, 1, -2, 1, 0, 0};
  static constexpr double H01[6] = {0, 0, 3, -2, 0, 0};
  static constexpr double H11[6] = {0, 0, -1, 1, 0, 0};
  return p0 * evalPoly(H00, s) + d0 * evalPoly(H10, s) + p1 * evalPoly(H01, s) + d1 * evalPoly(H11, s);
}

TrajectoryInterpolator::TrajectoryInterpolator(JointTrajectory trajectory, double slowdown)
    : trajectory_(std::move(trajectory)), slowdown_(slowdown) {
  if (!std::isfinite(slowdown) || slowdown < 1e-3)
    throw std::invalid_argument("slow-down factor must be a finite number >= 0.001, got " +
                                std::to_string(slowdown));
  if (trajectory_.nodes() == 0) throw std::invalid_argument("cannot interpolate a trajectory without nodes");
}

TrajectorySample TrajectoryInterpolator::sample(double t) const {
  TrajectorySample out;
  sample(t, out);
  return out;
}

void TrajectoryInterpolator::sample(double t, TrajectorySample& out) const {
  const JointTrajectory& tr = trajectory_;
  const int n = tr.joints();
  out.q.resize(n);
  out.v.resize(n);
  out.a.resize(n);
  out.effort.resize(n);
  const double tau = tr.times.front() + t / slowdown_;  // trajectory time
  const int last = tr.nodes() - 1;
  const auto hold = [&](int k, bool zero_velocity) {
    out.q = tr.q[k];
    if (zero_velocity) out.v.setZero(); else out.v = tr.v[k] / slowdown_;
    if (zero_velocity || !tr.hasAcceleration()) out.a.setZero();
    else out.a = tr.a[k] / (slowdown_ * slowdown_);
    if (tr.hasEffort()) out.effort = tr.effort[k]; else out.effort.setZero();
  };
  if (last == 0 || tau < tr.times.front()) return hold(0, last == 0);
  if (tau >= tr.times.back()) return hold(last, true);

  // Segment k: times[k] <= tau < times[k + 1].
  const int k = static_cast<int>(std::upper_bound(tr.times.begin(), tr.times.end(), tau) - tr.times.begin()) - 1;
  const double h = tr.times[k + 1] - tr.times[k];
  const double s = (tau - tr.times[k]) / h;
  for (int j = 0; j < n; ++j) {
    const Eigen::Vector3d p =
        tr.hasAcceleration()
            ? quinticHermite(s, tr.q[k][j], h * tr.v[k][j], h * h * tr.a[k][j], tr.q[k + 1][j],
                             h * tr.v[k + 1][j], h * h * tr.a[k + 1][j])
            : cubicHermite(s, tr.q[k][j], h * tr.v[k][j], tr.q[k + 1][j], h * tr.v[k + 1][j]);
    out.q[j] = p[0];
    out.v[j] = p[1] / h / slowdown_;
    out.a[j] = p[2] / (h * h) / (slowdown_ * slowdown_);
    out.effort[j] = tr.hasEffort() ? (1 - s) * tr.effort[k][j] + s * tr.effort[k + 1][j] : 0.0;
  }
}

}  // namespace marmot::executor
