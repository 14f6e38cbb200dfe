#include "armlab/lmi/sdp.hpp"

#include <algorithm>
#include <cmath>
#include <mutex>
#include <sstream>

#include "armlab/util/error.hpp"

#ifdef ARMLAB_HAVE_DSDP
#include <dsdp/dsdp5.h>
#endif

namespace armlab::lmi {

const char* toString(SdpStatus status) {
  switch (status) {
    case SdpStatus::Optimal: return "optimal";
    case SdpStatus::Infeasible: return "infeasible";
    case SdpStatus::Unbounded: return "unbounded";
    case SdpStatus::SolverFailure: return "solver_failure";
    case SdpStatus::Unavailable: return "unavailable";
  }
  return "unknown";
}

namespace {

void validate(const SdpProblem& problem, const SdpSettings& settings) {
  require(problem.variableCount > 0, "sdp: the problem has no variables");
  require(problem.objective.size() == problem.variableCount,
          "sdp: objective has " + std::to_string(problem.objective.size()) + " entries, expected " +
              std::to_string(problem.variableCount));
  require(problem.objective.allFinite(), "sdp: objective is not finite");
  require(!problem.blocks.empty(), "sdp: the problem has no LMI blocks");
  require(problem.initialPoint.size() == 0 || problem.initialPoint.size() == problem.variableCount,
          "sdp: the initial point has " + std::to_string(problem.initialPoint.size()) + " entries, expected " +
              std::to_string(problem.variableCount));
  require(problem.initialPoint.allFinite(), "sdp: the initial point is not finite");
  require(settings.gapTolerance > 0.0 && settings.maxIterations > 0 && settings.variableBound > 0.0,
          "sdp: settings must be positive");
  for (std::size_t b = 0; b < problem.blocks.size(); ++b) {
    const LmiBlock& block = problem.blocks[b];
    const std::string where = "sdp: block " + std::to_string(b);
    const Eigen::Index size = block.constant.rows();
    require(size > 0 && block.constant.cols() == size, where + ": constant must be square and non-empty");
    require(static_cast<int>(block.coefficients.size()) == problem.variableCount,
            where + ": expected one coefficient matrix per variable");
    auto checkMatrix = [&](const Matrix& m, const std::string& what) {
      require(m.rows() == size && m.cols() == size, where + ": " + what + " is not " + std::to_string(size) + "×" +
                                                        std::to_string(size));
      require(m.allFinite(), where + ": " + what + " is not finite");
      require((m - m.transpose()).cwiseAbs().maxCoeff() <= 1e-12 * (1.0 + m.cwiseAbs().maxCoeff()),
              where + ": " + what + " is not symmetric");
    };
    checkMatrix(block.constant, "constant");
    for (std::size_t k = 0; k < block.coefficients.size(); ++k) {
      if (block.coefficients[k].size() == 0) continue;
      checkMatrix(block.coefficients[k], "coefficient " + std::to_string(k));
    }
  }
}

#ifdef ARMLAB_HAVE_DSDP
// DSDP keeps its event log and a few other values in globals, so solves are serialised (stack-notes.md).
std::mutex& dsdpMutex() {
  static std::mutex mutex;
  return mutex;
}

// DSDP reads the sparse data by pointer until DSDPDestroy (it does not copy), so the packed arrays live here.
struct PackedMatrix {
  std::vector<int> index;
  std::vector<double> value;
};

// DSDP's packed lower-triangular storage: element (i, j), i ≥ j, has index i(i+1)/2 + j.
PackedMatrix pack(const Matrix& m, double scale) {
  PackedMatrix packed;
  for (Eigen::Index i = 0; i < m.rows(); ++i) {
    for (Eigen::Index j = 0; j <= i; ++j) {
      const double v = m(i, j);
      if (v == 0.0) continue;
      packed.index.push_back(static_cast<int>(i * (i + 1) / 2 + j));
      packed.value.push_back(scale * v);
    }
  }
  return packed;
}

const char* describeStop(DSDPTerminationReason reason) {
  switch (reason) {
    case DSDP_CONVERGED: return "converged";
    case DSDP_INFEASIBLE_START: return "infeasible start";
    case DSDP_SMALL_STEPS: return "small steps (numerical difficulty)";
    case DSDP_INDEFINITE_SCHUR_MATRIX: return "indefinite Schur matrix";
    case DSDP_MAX_IT: return "iteration limit reached";
    case DSDP_NUMERICAL_ERROR: return "numerical error";
    case DSDP_UPPERBOUND: return "objective reached its upper bound";
    case DSDP_USER_TERMINATION: return "user termination";
    case CONTINUE_ITERATING: return "still iterating";
  }
  return "unknown stop reason";
}

const char* describeType(DSDPSolutionType type) {
  switch (type) {
    case DSDP_PDUNKNOWN: return "feasibility unknown";
    case DSDP_PDFEASIBLE: return "primal and dual feasible";
    case DSDP_UNBOUNDED: return "dual unbounded";
    case DSDP_INFEASIBLE: return "dual infeasible";
  }
  return "unknown solution type";
}
#endif

}  // namespace

namespace {

SdpSolution solveOnce(const SdpProblem& problem, const SdpSettings& settings) {
  SdpSolution solution;
  solution.y = Vector::Zero(problem.variableCount);
#ifndef ARMLAB_HAVE_DSDP
  solution.status = SdpStatus::Unavailable;
  solution.message = "ArmLab was built without DSDP (libdsdp-dev)";
  return solution;
#else
  const int m = problem.variableCount;
  const int blockCount = static_cast<int>(problem.blocks.size());
  // packed[b][0] is C = F0; packed[b][k + 1] is A_k = −F_k, because DSDP's dual constraint reads C − Σ y_k A_k ⪰ 0.
  std::vector<std::vector<PackedMatrix>> packed(blockCount);
  for (int b = 0; b < blockCount; ++b) {
    const LmiBlock& block = problem.blocks[b];
    packed[b].reserve(m + 1);
    packed[b].push_back(pack(block.constant, 1.0));
    for (int k = 0; k < m; ++k) {
      packed[b].push_back(block.coefficients[k].size() == 0 ? PackedMatrix{} : pack(block.coefficients[k], -1.0));
    }
  }

  bool startsInside = problem.initialPoint.size() == m &&
                      problem.initialPoint.cwiseAbs().maxCoeff() < settings.variableBound;
  for (int b = 0; b < blockCount && startsInside; ++b) {
    startsInside = blockMinimumEigenvalue(problem, b, problem.initialPoint) > 0.0;
  }

  std::lock_guard<std::mutex> lock(dsdpMutex());
  DSDP dsdp = nullptr;
  SDPCone cone = nullptr;
  int info = DSDPCreate(m, &dsdp);
  if (info != 0) {
    solution.message = "DSDPCreate failed";
    return solution;
  }
  for (int k = 0; k < m && info == 0; ++k) info = DSDPSetDualObjective(dsdp, k + 1, problem.objective[k]);
  if (info == 0) info = DSDPCreateSDPCone(dsdp, blockCount, &cone);
  for (int b = 0; b < blockCount && info == 0; ++b) {
    const int size = static_cast<int>(problem.blocks[b].constant.rows());
    info = SDPConeSetBlockSize(cone, b, size);
    int nonEmpty = 0;
    for (const PackedMatrix& p : packed[b]) nonEmpty += p.index.empty() ? 0 : 1;
    if (info == 0) info = SDPConeSetSparsity(cone, b, nonEmpty);
    for (int k = 0; k <= m && info == 0; ++k) {
      const PackedMatrix& p = packed[b][k];
      if (p.index.empty()) continue;
      info = SDPConeSetASparseVecMat(cone, b, k, size, 1.0, 0, p.index.data(), p.value.data(),
                                     static_cast<int>(p.index.size()));
    }
  }
  if (info == 0) info = DSDPSetGapTolerance(dsdp, settings.gapTolerance);
  if (info == 0) info = DSDPSetMaxIts(dsdp, settings.maxIterations);
  if (info == 0) info = DSDPSetYBounds(dsdp, -settings.variableBound, settings.variableBound);
  if (info == 0) info = DSDPSetStandardMonitor(dsdp, 0);
  if (info == 0 && startsInside) {
    for (int k = 0; k < m && info == 0; ++k) info = DSDPSetY0(dsdp, k + 1, problem.initialPoint[k]);
    if (info == 0) info = DSDPSetR0(dsdp, 0.0);
  }
  if (info == 0) info = DSDPSetup(dsdp);
  if (info == 0) info = DSDPSolve(dsdp);

  DSDPTerminationReason reason = CONTINUE_ITERATING;
  DSDPSolutionType type = DSDP_PDUNKNOWN;
  double primalObjective = 0.0, dualObjective = 0.0, primalInfeasibility = 0.0, dualInfeasibility = 0.0;
  if (info == 0) {
    DSDPStopReason(dsdp, &reason);
    DSDPGetSolutionType(dsdp, &type);
    DSDPGetY(dsdp, solution.y.data(), m);
    DSDPGetIts(dsdp, &solution.iterations);
    DSDPGetPPObjective(dsdp, &primalObjective);
    DSDPGetDDObjective(dsdp, &dualObjective);
    DSDPGetPInfeasibility(dsdp, &primalInfeasibility);
    DSDPGetR(dsdp, &dualInfeasibility);
  }
  DSDPDestroy(dsdp);

  std::ostringstream message;
  if (info != 0) {
    message << "DSDP returned error code " << info;
    solution.status = SdpStatus::SolverFailure;
    solution.message = message.str();
    return solution;
  }
  message << "DSDP: " << describeStop(reason) << ", " << describeType(type) << ", " << solution.iterations
          << " iterations";
  solution.primalObjective = primalObjective;
  solution.dualObjective = dualObjective;
  solution.relativeGap =
      std::abs(primalObjective - dualObjective) / std::max(std::abs(dualObjective), 1e-300);
  solution.objective = problem.objective.dot(solution.y);
  const double largest = solution.y.cwiseAbs().maxCoeff();
  if (type == DSDP_INFEASIBLE || (reason == DSDP_CONVERGED && dualInfeasibility > 1e-8)) {
    // DSDP adds r·I to the dual slack to start anywhere; an optimum with r > 0 means no y satisfies the LMIs.
    solution.status = SdpStatus::Infeasible;
    if (type != DSDP_INFEASIBLE) message << "; the dual infeasibility r = " << dualInfeasibility << " stayed positive";
  } else if (type == DSDP_UNBOUNDED || largest >= 0.999 * settings.variableBound) {
    solution.status = SdpStatus::Unbounded;
    if (type != DSDP_UNBOUNDED) message << "; a variable reached the bound " << settings.variableBound;
  } else if (reason == DSDP_CONVERGED && type == DSDP_PDFEASIBLE) {
    solution.status = SdpStatus::Optimal;
  } else if ((reason == DSDP_INDEFINITE_SCHUR_MATRIX || reason == DSDP_SMALL_STEPS || reason == DSDP_NUMERICAL_ERROR ||
              reason == DSDP_MAX_IT) &&
             type == DSDP_PDFEASIBLE && solution.relativeGap <= settings.acceptGap) {
    // DSDP is a dual interior-point method: its last iterate is dual feasible (checked below with Eigen). Its
    // end-game often stops on an ill-conditioned Schur matrix before the requested gap, with a primal estimate that
    // is not quite feasible; the dual point is accepted when the objectives agree within acceptGap. Callers that
    // need more check it independently (the analysis compares it with the frequency-domain value).
    solution.status = SdpStatus::Optimal;
    message << " (accepted: relative gap " << solution.relativeGap << ")";
  } else {
    solution.status = SdpStatus::SolverFailure;
    message << " (relative gap " << solution.relativeGap << ", primal infeasibility " << primalInfeasibility << ")";
  }
  // DSDP can stop with a point slightly outside the cone when it gives up; only a point inside the cone (up to the
  // solver's tolerance) counts as a solution.
  if (solution.status == SdpStatus::Optimal) {
    for (int b = 0; b < blockCount; ++b) {
      const double scale = 1.0 + problem.blocks[b].constant.cwiseAbs().maxCoeff();
      if (blockMinimumEigenvalue(problem, b, solution.y) < -1e-6 * scale) {
        solution.status = SdpStatus::SolverFailure;
        message << "; block " << b << " is violated at the returned point";
        break;
      }
    }
  }
  solution.message = message.str();
  return solution;
#endif
}

}  // namespace

SdpSolution solveSdp(const SdpProblem& problem, const SdpSettings& settings) {
  validate(problem, settings);
  SdpSolution first = solveOnce(problem, settings);
  if (first.status != SdpStatus::SolverFailure || !settings.rescale) return first;
  // DSDP's end-game breaks down when the solution's entries span many orders of magnitude (slow poles give
  // P entries from 1e-4 to 1e2). If its last point is dual feasible, rescale around it — variables to O(1), each
  // block by the congruence D S D with D = diag(S)^(−1/2) — and solve again. The LMIs describe the same set.
  for (std::size_t b = 0; b < problem.blocks.size(); ++b) {
    if (!(blockMinimumEigenvalue(problem, static_cast<int>(b), first.y) > 0.0)) return first;
  }
  const int m = problem.variableCount;
  const double largest = first.y.cwiseAbs().maxCoeff();
  if (!(largest > 0.0)) return first;
  const Vector scale = first.y.cwiseAbs().cwiseMax(1e-3 * largest);
  SdpProblem scaled;
  scaled.variableCount = m;
  scaled.objective = problem.objective.cwiseProduct(scale);
  scaled.initialPoint = first.y.cwiseQuotient(scale);  // strictly inside every block (checked above)
  for (std::size_t b = 0; b < problem.blocks.size(); ++b) {
    const LmiBlock& block = problem.blocks[b];
    Matrix slack = block.constant;
    for (int k = 0; k < m; ++k) {
      if (block.coefficients[k].size() != 0) slack += first.y[k] * block.coefficients[k];
    }
    const Vector d = slack.diagonal().cwiseMax(1e-300).cwiseSqrt().cwiseInverse();
    LmiBlock balanced;
    balanced.constant = d.asDiagonal() * block.constant * d.asDiagonal();
    for (int k = 0; k < m; ++k) {
      const Matrix& coefficient = block.coefficients[k];
      balanced.coefficients.push_back(coefficient.size() == 0
                                          ? Matrix()
                                          : Matrix(scale[k] * (d.asDiagonal() * coefficient * d.asDiagonal())));
    }
    scaled.blocks.push_back(std::move(balanced));
  }
  SdpSettings scaledSettings = settings;
  scaledSettings.variableBound = settings.variableBound / scale.minCoeff();
  SdpSolution second = solveOnce(scaled, scaledSettings);
  second.y = second.y.cwiseProduct(scale);
  second.objective = problem.objective.dot(second.y);
  second.iterations += first.iterations;
  second.message = first.message + "; rescaled and solved again: " + second.message;
  if (second.status == SdpStatus::Optimal) {
    for (std::size_t b = 0; b < problem.blocks.size(); ++b) {
      const double tolerance = 1e-6 * (1.0 + problem.blocks[b].constant.cwiseAbs().maxCoeff());
      if (blockMinimumEigenvalue(problem, static_cast<int>(b), second.y) < -tolerance) {
        second.status = SdpStatus::SolverFailure;
        second.message += "; the rescaled point violates block " + std::to_string(b);
        break;
      }
    }
  }
  return second.status == SdpStatus::Optimal ? second : first;
}

double blockMinimumEigenvalue(const SdpProblem& problem, int blockIndex, ConstVectorRef y) {
  require(blockIndex >= 0 && blockIndex < static_cast<int>(problem.blocks.size()), "sdp: no such block");
  require(y.size() == problem.variableCount, "sdp: y has the wrong size");
  const LmiBlock& block = problem.blocks[blockIndex];
  Matrix sum = block.constant;
  for (int k = 0; k < problem.variableCount; ++k) {
    if (block.coefficients[k].size() != 0) sum += y[k] * block.coefficients[k];
  }
  return Eigen::SelfAdjointEigenSolver<Matrix>(sum, Eigen::EigenvaluesOnly).eigenvalues()(0);
}

}  // namespace armlab::lmi
