#pragma once
// Common linear-algebra aliases. SI units everywhere (rad, m, s, N·m, kg).
#include <Eigen/Dense>

namespace armlab {

using Vector = Eigen::VectorXd;
using Matrix = Eigen::MatrixXd;
using VectorRef = Eigen::Ref<Vector>;
using ConstVectorRef = const Eigen::Ref<const Vector>&;
using MatrixRef = Eigen::Ref<Matrix>;
using ConstMatrixRef = const Eigen::Ref<const Matrix>&;

}  // namespace armlab
