#pragma once
// A small semidefinite program in linear-matrix-inequality form, solved with DSDP 5.8 (libdsdp-dev):
//
//   maximise  cᵀy   subject to   F0_b + Σ_k y_k F_k,b  ⪰ 0   for every block b,   |y_k| ≤ variableBound.
//
// DSDP keeps global state (its event log), so every solve runs under one process-wide mutex (stack-notes.md);
// callers may call solveSdp from any thread.
#include <string>
#include <vector>

#include "armlab/util/types.hpp"

namespace armlab::lmi {

/// One symmetric block of the LMI: constant + Σ_k y_k coefficients[k]. All matrices are s×s and symmetric;
/// `coefficients` has one entry per variable (an empty 0×0 matrix means the variable does not enter this block).
struct LmiBlock {
  Matrix constant;
  std::vector<Matrix> coefficients;
};

struct SdpProblem {
  int variableCount = 0;
  Vector objective;             ///< c (variableCount): cᵀy is maximised
  std::vector<LmiBlock> blocks;
  /// Optional strictly feasible starting point (variableCount entries, every block ≻ 0 there). DSDP then starts
  /// inside the cone with r = 0 and skips its infeasibility phase — about half the iterations on the 2-link
  /// problems (41 → 19 for the synthesis). Empty, or not strictly feasible: DSDP's default start (y = 0 with r·I).
  Vector initialPoint;
};

struct SdpSettings {
  double gapTolerance = 1e-9;     ///< DSDP relative duality-gap tolerance
  int maxIterations = 200;
  double variableBound = 1e7;     ///< |y_k| ≤ bound; reaching it classifies the problem as unbounded
  /// A point where DSDP stopped for a numerical reason is still accepted as optimal if it is dual feasible and the
  /// relative gap between DSDP's primal and dual objectives is below this.
  double acceptGap = 1e-6;
  /// On a numerical failure with a dual-feasible last point, rescale the problem around that point and solve again.
  bool rescale = true;
};

enum class SdpStatus {
  Optimal,         ///< converged; y is a solution
  Infeasible,      ///< no y satisfies the LMIs
  Unbounded,       ///< the objective grows without limit, or the optimum is approached only as |y| → ∞
  SolverFailure,   ///< DSDP stopped for a numerical reason (see message)
  Unavailable,     ///< built without DSDP
};
const char* toString(SdpStatus status);

struct SdpSolution {
  SdpStatus status = SdpStatus::SolverFailure;
  Vector y;                   ///< variableCount
  double objective = 0.0;     ///< cᵀy
  int iterations = 0;
  double primalObjective = 0.0;  ///< DSDP's (P) objective, an upper bound on the optimum when (P) is feasible
  double dualObjective = 0.0;    ///< DSDP's (D) objective at y
  double relativeGap = 0.0;      ///< |primal − dual| / |dual|
  std::string message;        ///< DSDP's stop reason and solution type in words
};

/// Solves the problem with DSDP. Throws InputError on inconsistent sizes, asymmetric or non-finite data.
SdpSolution solveSdp(const SdpProblem& problem, const SdpSettings& settings = {});

/// Smallest eigenvalue of F0 + Σ y_k F_k for block `blockIndex` (an independent check with Eigen).
double blockMinimumEigenvalue(const SdpProblem& problem, int blockIndex, ConstVectorRef y);

}  // namespace armlab::lmi
