#pragma once
// The LMI problems of §4.5 and §4.13 in the sound forms of thesis E14, solved with DSDP (armlab/lmi/sdp.hpp) and
// checked independently with Eigen (armlab/lmi/certificate.hpp).
//
// Error dynamics (E15): ẋ = A x + perturbation, x = [e; ė] (2n), A = [[0, I], [−Kp, −Kv]], Kp, Kv diagonal.
// Theorem 4.5: the loop tolerates any perturbation with ‖g(x)‖ ≤ γ‖x‖ if AᵀP + PA + γ²PP + I ≺ 0, P ≻ 0; β = 1/γ².
#include <string>
#include <vector>

#include "armlab/lmi/certificate.hpp"
#include "armlab/lmi/sdp.hpp"

namespace armlab::lmi {

/// (a) Analysis of a fixed structured gain (E14a): the least β such that AᵀP + PA + β⁻¹PP + I ≺ 0 has a solution
/// P ≻ 0, as the SDP  min β  s.t. [[AᵀP + PA + I, P], [P, −βI]] ⪯ 0, P ⪰ 0 (Schur complement, 4.52).
struct GainAnalysis {
  SdpStatus status = SdpStatus::SolverFailure;  ///< Infeasible when A is not Hurwitz (e.g. kv = 0, thesis E13)
  std::string message;
  Vector kp, kv;
  Matrix closedLoop;            ///< A (2n×2n)
  Matrix P;                     ///< 2n×2n, when optimal
  double beta = 0.0;            ///< least β (SDP), when optimal
  double gamma = 0.0;           ///< 1/√β: the largest perturbation gain the quadratic certificate admits
  double frequencyBeta = 0.0;   ///< sup_ω ‖(jωI − A)⁻¹‖² (Eigen, independent); +∞ if A is not Hurwitz
  double relativeMismatch = 0;  ///< |β − frequencyBeta| / frequencyBeta, when optimal
  int iterations = 0;
};

/// Throws InputError on empty, mismatched or non-finite gains.
GainAnalysis analyzeGain(ConstVectorRef kp, ConstVectorRef kv, const SdpSettings& settings = {});

/// (b) Synthesis with an explicit gain bound (E14b). Multiplying (4.93) by Q = P⁻¹ on both sides and writing
/// Y = F Q for the gain F = [Kp Kv] (A = A_I − B F, B = [0; I]) gives the LMI in (Q, Y, γ²):
///   [[A_I Q + Q A_Iᵀ − B Y − YᵀBᵀ + γ² I, Q], [Q, −I]] ≺ 0,   Q ⪰ q_min I,   ‖Y‖ ≤ ȳ,
/// maximise γ². Q is restricted to per-joint 2×2 blocks so that F comes out diagonal per joint (lossless: the error
/// dynamics decouple by joint). ‖F‖ ≤ ȳ / q_min, and the optimal gains sit on the bound: γ → 1 only as ȳ → ∞.
struct SynthesisOptions {
  int dof = 2;
  double gainBound = 5.0;     ///< ȳ: bound on the spectral norm of Y = F Q (must be > 0)
  double qMin = 0.01;         ///< Q ⪰ q_min I (0 < q_min < 1; γ² < 1 − q_min² for any gain)
  double margin = 1e-7;       ///< the strict LMI is imposed as ⪯ −margin·I
};

struct GainSynthesis {
  SdpStatus status = SdpStatus::SolverFailure;  ///< Infeasible when no γ > 0 is reachable within the bound
  std::string message;
  SynthesisOptions options;
  Vector kp, kv;                ///< per joint (n)
  Matrix Q, Y, P;               ///< P = Q⁻¹ (2n×2n)
  double gamma = 0.0;           ///< √(γ²) from the SDP
  double beta = 0.0;            ///< 1/γ²
  double exactBeta = 0.0;       ///< sup_ω ‖(jωI − A)⁻¹‖² of the returned gain (≤ beta)
  GainCertificate certificate;  ///< Eigen check of (A, P, β)
  int iterations = 0;
};

/// Throws InputError for dof < 1, a non-positive or non-finite bound, or q_min outside (0, 1).
GainSynthesis synthesizeGains(const SynthesisOptions& options, const SdpSettings& settings = {});

/// One point of the γ-vs-bound trade-off (E14: the gains sit on the bound).
struct TradeOffPoint {
  double gainBound = 0.0;
  SdpStatus status = SdpStatus::SolverFailure;
  double gamma = 0.0;
  double beta = 0.0;
  double exactBeta = 0.0;
  Vector kp, kv;
};
/// Synthesis for each bound (options.gainBound is replaced); the GUI plots gamma against gainBound.
std::vector<TradeOffPoint> gammaVersusBound(const SynthesisOptions& options, const std::vector<double>& bounds,
                                            const SdpSettings& settings = {});
/// `count` bounds spaced logarithmically in [low, high].
std::vector<double> logSpacedBounds(double low, double high, int count);

/// The LMIs as printed, which must be reported as what they are (E13, E14).
enum class PrintedProblem {
  Eq455,   ///< (4.55): min β, X = PK free, A_new = A_I − K C  → unbounded (β → 0, P → 0, K = P⁻¹X → ∞)
  Eq4101,  ///< (4.101): the same with K = [[0, 0], [Kp, Kv]], X free  → unbounded
};
struct PrintedProblemReport {
  PrintedProblem problem = PrintedProblem::Eq455;
  SdpStatus status = SdpStatus::SolverFailure;
  std::string message;
  double beta = 0.0;           ///< β at the solver's last point
  double pMinEigenvalue = 0.0; ///< λ_min(P) there
  double gainNorm = 0.0;       ///< ‖K‖ = ‖P⁻¹X‖ there (grows without bound as the solver tightens)
};
PrintedProblemReport solvePrintedProblem(PrintedProblem problem, int dof, const SdpSettings& settings = {});
const char* toString(PrintedProblem problem);

}  // namespace armlab::lmi
