#include "armlab/lmi/certificate.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <vector>

#include "armlab/util/error.hpp"

namespace armlab::lmi {

Matrix pdClosedLoopMatrix(ConstVectorRef kp, ConstVectorRef kv) {
  require(kp.size() > 0, "lmi: kp is empty");
  require(kp.size() == kv.size(), "lmi: kp has " + std::to_string(kp.size()) + " entries but kv has " +
                                      std::to_string(kv.size()));
  require(kp.allFinite() && kv.allFinite(), "lmi: gains must be finite numbers");
  const Eigen::Index n = kp.size();
  Matrix A = Matrix::Zero(2 * n, 2 * n);
  A.topRightCorner(n, n).setIdentity();
  A.bottomLeftCorner(n, n) = Vector(-kp).asDiagonal();
  A.bottomRightCorner(n, n) = Vector(-kv).asDiagonal();
  return A;
}

bool isHurwitz(ConstMatrixRef A) {
  require(A.rows() == A.cols() && A.rows() > 0, "lmi: A must be square");
  require(A.allFinite(), "lmi: A is not finite");
  const Eigen::VectorXcd eigenvalues = Eigen::EigenSolver<Matrix>(A, false).eigenvalues();
  const double tolerance = 1e-12 * (1.0 + A.norm());
  return eigenvalues.real().maxCoeff() < -tolerance;
}

double resolventNorm(ConstMatrixRef A, double omega) {
  const Eigen::Index size = A.rows();
  Eigen::MatrixXcd shifted = -A.cast<std::complex<double>>();
  shifted.diagonal().array() += std::complex<double>(0.0, omega);
  const Eigen::VectorXd singular = Eigen::JacobiSVD<Eigen::MatrixXcd>(shifted).singularValues();
  const double smallest = singular(size - 1);
  return smallest > 0.0 ? 1.0 / smallest : std::numeric_limits<double>::infinity();
}

ResolventPeak resolventPeak(ConstMatrixRef A) {
  ResolventPeak peak;
  peak.hurwitz = isHurwitz(A);
  if (!peak.hurwitz) {
    peak.value = std::numeric_limits<double>::infinity();
    return peak;
  }
  const Eigen::Index size = A.rows();
  // Lower bound from ω = 0 and the pole frequencies (Bruinsma & Steinbuch 1990, step 1).
  double lower = resolventNorm(A, 0.0);
  double bestFrequency = 0.0;
  const Eigen::VectorXcd poles = Eigen::EigenSolver<Matrix>(A, false).eigenvalues();
  for (const auto& pole : poles) {
    for (double omega : {std::abs(pole.imag()), std::abs(pole)}) {
      const double value = resolventNorm(A, omega);
      if (value > lower) {
        lower = value;
        bestFrequency = omega;
      }
    }
  }
  // H(γ) = [[A, γ⁻² I], [−I, −Aᵀ]] has an eigenvalue jω exactly where some σ_i((jωI − A)⁻¹) = γ. Test γ just above
  // the lower bound; if no crossing exists the bound is the peak, otherwise the midpoints of the crossing intervals
  // raise it (the iteration converges quadratically).
  constexpr double relativeTolerance = 1e-10;
  Matrix hamiltonian(2 * size, 2 * size);
  for (peak.iterations = 0; peak.iterations < 60; ++peak.iterations) {
    const double gamma = (1.0 + 2.0 * relativeTolerance) * lower;
    hamiltonian.topLeftCorner(size, size) = A;
    hamiltonian.topRightCorner(size, size) = Matrix::Identity(size, size) / (gamma * gamma);
    hamiltonian.bottomLeftCorner(size, size) = -Matrix::Identity(size, size);
    hamiltonian.bottomRightCorner(size, size) = -A.transpose();
    const Eigen::VectorXcd eigenvalues = Eigen::EigenSolver<Matrix>(hamiltonian, false).eigenvalues();
    const double imaginaryTolerance = 1e-7 * (1.0 + hamiltonian.norm());
    std::vector<double> crossings;
    for (const auto& lambda : eigenvalues) {
      if (std::abs(lambda.real()) <= imaginaryTolerance) crossings.push_back(lambda.imag());
    }
    if (crossings.empty()) break;
    std::sort(crossings.begin(), crossings.end());
    double improved = lower;
    double improvedFrequency = bestFrequency;
    for (std::size_t i = 0; i + 1 < crossings.size(); ++i) {
      const double midpoint = std::abs(0.5 * (crossings[i] + crossings[i + 1]));
      const double value = resolventNorm(A, midpoint);
      if (value > improved) {
        improved = value;
        improvedFrequency = midpoint;
      }
    }
    if (improved <= lower) break;  // crossings without a higher midpoint: numerical touching, the bound is tight
    lower = improved;
    bestFrequency = improvedFrequency;
  }
  peak.value = lower * lower;
  peak.frequency = bestFrequency;
  return peak;
}

Matrix riccatiLmiMatrix(ConstMatrixRef A, ConstMatrixRef P, double beta) {
  require(A.rows() == A.cols() && P.rows() == A.rows() && P.cols() == A.cols(), "lmi: A and P sizes differ");
  require(std::isfinite(beta) && beta > 0.0, "lmi: β must be a positive finite number");
  return A.transpose() * P + P * A + (P * P) / beta + Matrix::Identity(A.rows(), A.cols());
}

GainCertificate certifyGain(ConstMatrixRef A, ConstMatrixRef P, double beta) {
  GainCertificate certificate;
  const Matrix lmi = riccatiLmiMatrix(A, P, beta);
  const Matrix symmetricLmi = 0.5 * (lmi + lmi.transpose());
  const Matrix symmetricP = 0.5 * (P + P.transpose());
  certificate.lmiMaxEigenvalue =
      Eigen::SelfAdjointEigenSolver<Matrix>(symmetricLmi, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff();
  certificate.pMinEigenvalue =
      Eigen::SelfAdjointEigenSolver<Matrix>(symmetricP, Eigen::EigenvaluesOnly).eigenvalues().minCoeff();
  certificate.frequencyBeta = resolventPeak(A).value;
  certificate.holds = certificate.lmiMaxEigenvalue < 0.0 && certificate.pMinEigenvalue > 0.0 &&
                      certificate.frequencyBeta <= beta * (1.0 + 1e-7);
  return certificate;
}

}  // namespace armlab::lmi
