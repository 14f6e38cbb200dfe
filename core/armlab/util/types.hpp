#pragma once
// Common linear-algebra aliases. SI units everywhere (rad, m, s, N·m, kg).
#include <optional>

#include <Eigen/Dense>

namespace armlab {

using Vector = Eigen::VectorXd;
using Matrix = Eigen::MatrixXd;
using VectorRef = Eigen::Ref<Vector>;
using ConstVectorRef = const Eigen::Ref<const Vector>&;
using MatrixRef = Eigen::Ref<Matrix>;
using ConstMatrixRef = const Eigen::Ref<const Matrix>&;

/// A vector with an Eigen::Ref<const Vector> bound to it once, for a ConstVectorRef argument in an inner loop: a
/// Ref made from a Vector per call costs its construction and, at the end of the call, a free() of the unused
/// internal copy every const Ref carries (issue 16's perf profile of a CTC run). A copy binds to its own storage.
class RefBoundVector {
 public:
  explicit RefBoundVector(Eigen::Index size = 0) : values_(Vector::Zero(size)) { ref_.emplace(values_); }
  RefBoundVector(const RefBoundVector& other) : values_(other.values_) { ref_.emplace(values_); }
  RefBoundVector& operator=(const RefBoundVector& other) {
    values_ = other.values_;
    ref_.emplace(values_);
    return *this;
  }
  double& operator[](Eigen::Index i) { return values_[i]; }
  double operator[](Eigen::Index i) const { return values_[i]; }
  Eigen::Index size() const { return values_.size(); }
  const Vector& vector() const { return values_; }
  /// The bound Ref: pass it where a ConstVectorRef is taken.
  operator ConstVectorRef() const { return *ref_; }

 private:
  Vector values_;  // never resized after construction: ref_ points into its storage
  std::optional<Eigen::Ref<const Vector>> ref_;
};

}  // namespace armlab
