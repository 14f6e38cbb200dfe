#pragma once
// out = A·x (+ out) for the small dense matrices of joint-space dynamics. Eigen's dynamic-size product dispatches
// to a general GEMV kernel whose set-up dominates at n = 2…6 (measured with callgrind, bench/core); a plain loop is
// several times cheaper there.
#include "armlab/util/types.hpp"

namespace armlab {

inline void multiplyInto(const Matrix& a, const Vector& x, Vector& out) {
  const Eigen::Index rows = a.rows(), cols = a.cols();
  for (Eigen::Index r = 0; r < rows; ++r) {
    double sum = 0.0;
    for (Eigen::Index c = 0; c < cols; ++c) sum += a(r, c) * x[c];
    out[r] = sum;
  }
}

template <typename Out>
inline void multiplyAddInto(const Matrix& a, const Vector& x, Out&& out) {
  const Eigen::Index rows = a.rows(), cols = a.cols();
  for (Eigen::Index r = 0; r < rows; ++r) {
    double sum = 0.0;
    for (Eigen::Index c = 0; c < cols; ++c) sum += a(r, c) * x[c];
    out[r] += sum;
  }
}

}  // namespace armlab
