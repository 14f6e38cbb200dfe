#pragma once
// out = A·x (+ out) for the small dense matrices of joint-space dynamics. Eigen's dynamic-size product dispatches
// to a general GEMV kernel whose set-up dominates at n = 2…6 (measured with callgrind, bench/core); a plain loop is
// several times cheaper there.
#include <cmath>
#include <type_traits>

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

/// Calls f(std::integral_constant<int, N>{}) with N = n for the joint counts 2…7 of the shipped robots, and with
/// N = Eigen::Dynamic otherwise, so that a kernel written for a compile-time size (the helpers below, fixed-size
/// Eigen maps) runs unrolled on the common sizes and still serves any chain.
template <typename F>
inline void withJointCount(Eigen::Index n, F&& f) {
  switch (n) {
    case 2: f(std::integral_constant<int, 2>{}); break;
    case 3: f(std::integral_constant<int, 3>{}); break;
    case 4: f(std::integral_constant<int, 4>{}); break;
    case 5: f(std::integral_constant<int, 5>{}); break;
    case 6: f(std::integral_constant<int, 6>{}); break;
    case 7: f(std::integral_constant<int, 7>{}); break;
    default: f(std::integral_constant<int, Eigen::Dynamic>{});
  }
}

/// The lower Cholesky factor L of a symmetric positive definite `a` (L Lᵀ = a, read from a's lower triangle) into
/// a's lower triangle, the upper triangle left as it was. False when a pivot is not positive (a is not positive
/// definite; the factor is then incomplete). Plain loops, N the size when known at compile time (withJointCount):
/// at n = 2…14 Eigen's dynamic-size LLT and its triangular solves spend more in set-up and blocking than in
/// arithmetic (perf, the EKF update on the UR5e). The solves below multiply by 1/L_kk, computed once per k for all
/// columns: a division per entry was their critical path.
template <int N = Eigen::Dynamic, typename A>
inline bool choleskyInPlace(A& a) {
  const Eigen::Index n = N == Eigen::Dynamic ? a.rows() : N;
  for (Eigen::Index k = 0; k < n; ++k) {
    double pivot = a(k, k);
    for (Eigen::Index l = 0; l < k; ++l) pivot -= a(k, l) * a(k, l);
    if (!(pivot > 0.0)) return false;
    const double diagonal = std::sqrt(pivot), reciprocal = 1.0 / diagonal;
    a(k, k) = diagonal;
    for (Eigen::Index i = k + 1; i < n; ++i) {
      double sum = a(i, k);
      for (Eigen::Index l = 0; l < k; ++l) sum -= a(i, l) * a(k, l);
      a(i, k) = sum * reciprocal;
    }
  }
  return true;
}

/// b ← L⁻¹ b for the lower triangle L of `factor` (choleskyInPlace), every column of b.
template <int N = Eigen::Dynamic, typename L, typename B>
inline void forwardSubstituteInPlace(const L& factor, B& b) {
  const Eigen::Index n = N == Eigen::Dynamic ? factor.rows() : N, columns = b.cols();
  for (Eigen::Index k = 0; k < n; ++k) {
    const double reciprocal = 1.0 / factor(k, k);
    for (Eigen::Index c = 0; c < columns; ++c) {
      const double x = b(k, c) * reciprocal;
      b(k, c) = x;
      for (Eigen::Index i = k + 1; i < n; ++i) b(i, c) -= factor(i, k) * x;
    }
  }
}

/// b ← (L Lᵀ)⁻¹ b for the lower triangle L of `factor` (choleskyInPlace), every column of b.
template <int N = Eigen::Dynamic, typename L, typename B>
inline void choleskySolveInPlace(const L& factor, B& b) {
  forwardSubstituteInPlace<N>(factor, b);
  const Eigen::Index n = N == Eigen::Dynamic ? factor.rows() : N, columns = b.cols();
  for (Eigen::Index k = n - 1; k >= 0; --k) {
    const double reciprocal = 1.0 / factor(k, k);
    for (Eigen::Index c = 0; c < columns; ++c) {
      double sum = b(k, c);
      for (Eigen::Index i = k + 1; i < n; ++i) sum -= factor(i, k) * b(i, c);
      b(k, c) = sum * reciprocal;
    }
  }
}

}  // namespace armlab
