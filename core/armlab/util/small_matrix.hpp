#pragma once
// out = A·x (+ out) for the small dense matrices of joint-space dynamics. Eigen's dynamic-size product dispatches
// to a general GEMV kernel whose set-up dominates at n = 2…6 (measured with callgrind, bench/core); a plain loop is
// several times cheaper there.
#include <Eigen/Cholesky>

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

template <typename X, typename Out>
inline void multiplyAddInto(const Matrix& a, const X& x, Out&& out) {
  const Eigen::Index rows = a.rows(), cols = a.cols();
  for (Eigen::Index r = 0; r < rows; ++r) {
    double sum = 0.0;
    for (Eigen::Index c = 0; c < cols; ++c) sum += a(r, c) * x[c];
    out[r] += sum;
  }
}

/// Solves M x = b in place for a symmetric positive definite M (a mass matrix): in closed form for n = 2 (Cramer,
/// det M > 0), else by the Cholesky factor `factor`, kept by the caller so that it allocates once.
inline void solveSymmetricPositiveInPlace(const Matrix& m, Eigen::LLT<Matrix>& factor, Vector& b) {
  if (m.rows() == 2) {
    const double m00 = m(0, 0), m01 = m(0, 1), m11 = m(1, 1);
    const double inverseDet = 1.0 / (m00 * m11 - m01 * m01);
    const double b0 = b[0], b1 = b[1];
    b[0] = (m11 * b0 - m01 * b1) * inverseDet;
    b[1] = (m00 * b1 - m01 * b0) * inverseDet;
    return;
  }
  factor.compute(m);
  factor.solveInPlace(b);
}

}  // namespace armlab
