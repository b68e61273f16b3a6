#pragma once
// Argument checks shared by the algorithms: sizes and finiteness, with messages that name the
// algorithm, the argument, what was expected and what was given.

#include <ceres/jet.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "marmot/dynamics/model.hpp"

namespace marmot::detail {

inline double scalarValue(double x) { return x; }
template <class T, int N>
double scalarValue(const ceres::Jet<T, N>& x) {
  return scalarValue(x.a);
}

[[noreturn]] void throwSizeError(const char* algorithm, const char* argument, long got, long expected,
                                 const char* what);
[[noreturn]] void throwNonFinite(const char* algorithm, const char* argument, long index,
                                 const std::string& coordinate);
[[noreturn]] void throwBadFrame(const char* algorithm, long frame, long nframes);

template <class Vector>
void checkVector(const char* algorithm, const char* argument, const Vector& x, long expected,
                 const char* what, const std::vector<std::string>& names) {
  if (x.size() != expected) throwSizeError(algorithm, argument, x.size(), expected, what);
  for (long i = 0; i < x.size(); ++i)
    if (!std::isfinite(scalarValue(x[i])))
      throwNonFinite(algorithm, argument, i, i < static_cast<long>(names.size()) ? names[i] : "");
}

[[noreturn]] void throwZeroQuaternion(const char* algorithm, const Joint& joint);

template <class Vector>
void checkQ(const char* algorithm, const Model& m, const Vector& q) {
  checkVector(algorithm, "q", q, m.nq, "model.nq", m.q_names);
  for (JointIndex i = 1; i < m.njoints(); ++i) {
    const Joint& j = m.joints[i];
    if (j.type != JointType::FreeFlyer) continue;
    double n2 = 0.0;
    for (int k = 3; k < 7; ++k) n2 += scalarValue(q[j.idx_q + k]) * scalarValue(q[j.idx_q + k]);
    if (!(n2 > 1e-12)) throwZeroQuaternion(algorithm, j);
  }
}
template <class Vector>
void checkV(const char* algorithm, const char* argument, const Model& m, const Vector& v) {
  checkVector(algorithm, argument, v, m.nv, "model.nv", m.v_names);
}
[[noreturn]] void throwDataMismatch(const char* algorithm, const Model& m, long njoints, long nframes, long nv);

/// A Data is only valid for the Model it was built from.
template <class DataT>
void checkData(const char* algorithm, const Model& m, const DataT& d) {
  const long nj = static_cast<long>(d.oMi.size()), nf = static_cast<long>(d.oMf.size()), nv = d.tau.size();
  if (nj != m.njoints() || nf != m.nframes() || nv != m.nv) throwDataMismatch(algorithm, m, nj, nf, nv);
}

inline void checkFrame(const char* algorithm, const Model& m, FrameIndex f) {
  if (f < 0 || f >= m.nframes()) throwBadFrame(algorithm, f, m.nframes());
}

}  // namespace marmot::detail
