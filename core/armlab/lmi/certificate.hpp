#pragma once
// Independent checks of an LMI result with Eigen only (no SDP solver): the eigenvalues of the LMI matrix, and the
// frequency-domain value that the analysis problem must reproduce (thesis E14a):
//
//   min { β : AᵀP + PA + β⁻¹PP + I ≺ 0, P ≻ 0 }  =  sup_ω ‖(jωI − A)⁻¹‖²    (bounded-real lemma, B = C = I).
#include "armlab/util/types.hpp"

namespace armlab::lmi {

/// A = [[0, I], [−diag(kp), −diag(kv)]] (2n×2n): the error dynamics ë + kv ė + kp e = 0 of (4.68)–(4.69) (E15).
/// Throws InputError if kp and kv differ in size, are empty or are not finite.
Matrix pdClosedLoopMatrix(ConstVectorRef kp, ConstVectorRef kv);

/// True if every eigenvalue of A has a real part below −1e-12·(1 + ‖A‖).
bool isHurwitz(ConstMatrixRef A);

struct ResolventPeak {
  bool hurwitz = false;
  double value = 0.0;      ///< sup_ω σ_max((jωI − A)⁻¹)²; +∞ when A is not Hurwitz
  double frequency = 0.0;  ///< ω (rad/s) where the supremum is reached
  int iterations = 0;
};

/// sup_ω ‖(jωI − A)⁻¹‖² by the Bruinsma–Steinbuch Hamiltonian iteration (relative accuracy ≈ 1e-9 in the value).
ResolventPeak resolventPeak(ConstMatrixRef A);

/// σ_max((jωI − A)⁻¹) at one frequency.
double resolventNorm(ConstMatrixRef A, double omega);

/// The LMI matrix of (4.40)/(4.93) in Riccati form: AᵀP + PA + β⁻¹PP + I.
Matrix riccatiLmiMatrix(ConstMatrixRef A, ConstMatrixRef P, double beta);

struct GainCertificate {
  double lmiMaxEigenvalue = 0.0;  ///< λ_max(AᵀP + PA + β⁻¹PP + I); < 0 certifies the gain
  double pMinEigenvalue = 0.0;    ///< λ_min(P); > 0 required
  double frequencyBeta = 0.0;     ///< sup_ω ‖(jωI − A)⁻¹‖², the least β any P can certify for this A
  bool holds = false;             ///< lmiMaxEigenvalue < 0, pMinEigenvalue > 0 and frequencyBeta ≤ β (1 + 1e-7)
};

/// Checks (A, P, β) with Eigen: the LMI matrix eigenvalues and the frequency-domain bound.
GainCertificate certifyGain(ConstMatrixRef A, ConstMatrixRef P, double beta);

}  // namespace armlab::lmi
