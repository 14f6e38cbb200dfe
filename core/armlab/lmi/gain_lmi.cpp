#include "armlab/lmi/gain_lmi.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <sstream>

#include "armlab/control/neural_controllers.hpp"  // jointLyapunov
#include "armlab/util/error.hpp"

namespace armlab::lmi {

namespace {

using AffineMatrix = std::function<Matrix(const Vector& y)>;

// Turns an affine matrix function y ↦ F(y) into F0 + Σ y_k F_k. Exact: the maps below have small integer
// coefficients, so F(e_k) − F(0) carries no rounding.
LmiBlock affineBlock(int variableCount, const AffineMatrix& build) {
  LmiBlock block;
  Vector y = Vector::Zero(variableCount);
  block.constant = build(y);
  block.coefficients.reserve(variableCount);
  for (int k = 0; k < variableCount; ++k) {
    y[k] = 1.0;
    Matrix coefficient = build(y) - block.constant;
    y[k] = 0.0;
    block.coefficients.push_back(coefficient.isZero(0.0) ? Matrix() : std::move(coefficient));
  }
  return block;
}

// Symmetric s×s matrix from s(s+1)/2 consecutive variables starting at `first` (row-major upper triangle).
Matrix symmetricFrom(const Vector& y, int first, int size) {
  Matrix m(size, size);
  int k = first;
  for (int i = 0; i < size; ++i) {
    for (int j = i; j < size; ++j) {
      m(i, j) = y[k];
      m(j, i) = y[k];
      ++k;
    }
  }
  return m;
}

int symmetricCount(int size) { return size * (size + 1) / 2; }

// A 2n×2n symmetric matrix made of per-joint 2×2 blocks on (e_i, ė_i): variables 3i, 3i+1, 3i+2 are its (e_i, e_i),
// (e_i, ė_i) and (ė_i, ė_i) entries.
constexpr int kPerJointBlock = 3;
Matrix jointBlockMatrix(const Vector& y, int n, int first = 0) {
  Matrix m = Matrix::Zero(2 * n, 2 * n);
  for (int i = 0; i < n; ++i) {
    const int k = first + kPerJointBlock * i;
    m(i, i) = y[k];
    m(i, n + i) = m(n + i, i) = y[k + 1];
    m(n + i, n + i) = y[k + 2];
  }
  return m;
}

Matrix integratorChain(int n) {
  Matrix A = Matrix::Zero(2 * n, 2 * n);
  A.topRightCorner(n, n).setIdentity();
  return A;
}

double minimumEigenvalue(const Matrix& symmetric) {
  return Eigen::SelfAdjointEigenSolver<Matrix>(0.5 * (symmetric + symmetric.transpose()), Eigen::EigenvaluesOnly)
      .eigenvalues()
      .minCoeff();
}

}  // namespace

namespace {

struct JointAnalysis {
  SdpSolution solution;
  double beta = 0.0;
  Eigen::Matrix2d P = Eigen::Matrix2d::Zero();
};

// Strictly feasible starting points (SdpProblem::initialPoint), so that DSDP starts inside the cone instead of
// spending half its iterations on a phase-I infeasibility r. solveSdp checks them with Eigen and falls back to its
// default start if one is not strictly inside; they change where DSDP starts, not what it converges to.
//
// Inverse form, y = (P̃, t): P̃ = εI makes the Schur complement ε(A + Aᵀ) + (t + ε²)I, negative definite for any A
// once t < −ε λ_max(A + Aᵀ) − ε².
Vector inverseFormStart(const Matrix& A) {
  const double epsilon = 0.1 / (1.0 + A.norm());
  const double t = -(epsilon * 2.0 * A.norm() + epsilon * epsilon + 1.0);
  return (Vector(4) << epsilon, 0.0, epsilon, t).finished();
}

// Direct form, y = (P, β): the Lyapunov solution of AᵀP + PA = −2I (jointLyapunov, closed form; it exists when A is
// Hurwitz, i.e. kp, kv > 0) with β = 2‖P‖² gives AᵀP + PA + I + P²/β ⪯ −I/2. Otherwise no start exists (the problem
// is infeasible): empty.
Vector directFormStart(double kp, double kv) {
  if (!(kp > 0.0 && kv > 0.0)) return {};
  const JointLyapunov p = jointLyapunov(kp, kv, 2.0);
  const double normSquared = p.p11 * p.p11 + 2.0 * p.p12 * p.p12 + p.p22 * p.p22;  // Frobenius ≥ spectral
  return (Vector(4) << p.p11, p.p12, p.p22, 2.0 * normSquared).finished();
}

// The analysis SDP of one joint, A_i = [[0, 1], [−kp, −kv]]. Two equivalent forms:
//  inverse form: with P̃ = P/β and t = 1/β, (4.93) divided by β reads A_iᵀP̃ + P̃A_i + tI + P̃P̃ ≺ 0, i.e.
//                [[A_iᵀP̃ + P̃A_i + tI, P̃], [P̃, −I]] ⪯ 0, maximise t;
//  direct form:  (4.52) [[A_iᵀP + PA_i + I, P], [P, −βI]] ⪯ 0, minimise β.
// DSDP's end-game fails on different instances for the two, so the direct form is the fallback.
JointAnalysis analyzeJoint(double kp, double kv, bool inverseForm, const SdpSettings& settings) {
  const Matrix A = (Matrix(2, 2) << 0.0, 1.0, -kp, -kv).finished();
  constexpr int m = kPerJointBlock + 1;
  constexpr int scalarIndex = kPerJointBlock;
  SdpProblem problem;
  problem.variableCount = m;
  problem.objective = Vector::Zero(m);
  problem.objective[scalarIndex] = inverseForm ? 1.0 : -1.0;
  problem.blocks.push_back(affineBlock(m, [&](const Vector& y) {
    const Matrix P = jointBlockMatrix(y, 1);
    Matrix lmi(4, 4);
    lmi.topRightCorner(2, 2) = P;
    lmi.bottomLeftCorner(2, 2) = P;
    if (inverseForm) {
      lmi.topLeftCorner(2, 2) = A.transpose() * P + P * A + y[scalarIndex] * Matrix::Identity(2, 2);
      lmi.bottomRightCorner(2, 2) = -Matrix::Identity(2, 2);
    } else {
      lmi.topLeftCorner(2, 2) = A.transpose() * P + P * A + Matrix::Identity(2, 2);
      lmi.bottomRightCorner(2, 2) = -y[scalarIndex] * Matrix::Identity(2, 2);
    }
    return Matrix(-lmi);
  }));
  // P ⪰ 0 (4.56); implied by the first block when A_i is Hurwitz, kept so that the printed problem is solved as is.
  problem.blocks.push_back(affineBlock(m, [&](const Vector& y) { return jointBlockMatrix(y, 1); }));
  problem.initialPoint = inverseForm ? inverseFormStart(A) : directFormStart(kp, kv);
  JointAnalysis joint;
  joint.solution = solveSdp(problem, settings);
  if (inverseForm && joint.solution.status == SdpStatus::Optimal && !(joint.solution.y[scalarIndex] > 1e-8)) {
    // t = 0 with P̃ = 0 is always feasible; t* ≈ 0 means no finite β (A_i not Hurwitz, or β beyond 1e8).
    joint.solution.status = SdpStatus::Infeasible;
    joint.solution.message += "; no t = 1/β > 1e-8 is feasible";
  }
  if (joint.solution.status == SdpStatus::Optimal) {
    const double scalar = joint.solution.y[scalarIndex];
    joint.beta = inverseForm ? 1.0 / scalar : scalar;
    const Matrix P = jointBlockMatrix(joint.solution.y, 1);
    joint.P = inverseForm ? Eigen::Matrix2d(joint.beta * P) : Eigen::Matrix2d(P);
  }
  return joint;
}

}  // namespace

GainAnalysis analyzeGain(ConstVectorRef kp, ConstVectorRef kv, const SdpSettings& settings) {
  GainAnalysis analysis;
  analysis.closedLoop = pdClosedLoopMatrix(kp, kv);  // validates sizes and finiteness
  analysis.kp = kp;
  analysis.kv = kv;
  const int n = static_cast<int>(kp.size());
  analysis.frequencyBeta = resolventPeak(analysis.closedLoop).value;

  // A decouples by joint, so P can be taken block-diagonal over the joints' (e_i, ė_i) pairs without loss: the least
  // β is the worst joint's, and the joints' certificates, each valid for any larger β, together certify it. Solving
  // joint by joint also keeps each SDP small and well posed (a joint-coupled P is dual-degenerate).
  std::ostringstream message;
  analysis.status = SdpStatus::Optimal;
  analysis.P = Matrix::Zero(2 * n, 2 * n);
  double worstBeta = 0.0;
  std::vector<JointAnalysis> joints;
  joints.reserve(n);
  for (int i = 0; i < n && analysis.status == SdpStatus::Optimal; ++i) {
    int same = -1;
    for (int j = 0; j < i && same < 0; ++j) same = (kp[j] == kp[i] && kv[j] == kv[i]) ? j : -1;
    if (same >= 0) {
      joints.push_back(joints[same]);  // identical joints have the same certificate
    } else {
      JointAnalysis joint = analyzeJoint(kp[i], kv[i], true, settings);
      if (joint.solution.status == SdpStatus::SolverFailure) {
        JointAnalysis direct = analyzeJoint(kp[i], kv[i], false, settings);
        if (direct.solution.status != SdpStatus::SolverFailure) {
          joint = std::move(direct);
        } else {
          joint.solution.message += "; direct form (4.52): " + direct.solution.message;
        }
      }
      analysis.iterations += joint.solution.iterations;
      message << (i == 0 ? "" : "; ") << "joint " << i + 1 << ": " << joint.solution.message;
      joints.push_back(std::move(joint));
    }
    const JointAnalysis& joint = joints.back();
    analysis.status = joint.solution.status;
    if (joint.solution.status != SdpStatus::Optimal) break;
    worstBeta = std::max(worstBeta, joint.beta);
    analysis.P(i, i) = joint.P(0, 0);
    analysis.P(i, n + i) = analysis.P(n + i, i) = joint.P(0, 1);
    analysis.P(n + i, n + i) = joint.P(1, 1);
  }
  if (analysis.status == SdpStatus::Optimal) {
    analysis.beta = worstBeta;
    analysis.gamma = 1.0 / std::sqrt(analysis.beta);
    analysis.relativeMismatch = std::abs(analysis.beta - analysis.frequencyBeta) / analysis.frequencyBeta;
  } else {
    analysis.P.resize(0, 0);
    if (!std::isfinite(analysis.frequencyBeta)) {
      message << "; A is not Hurwitz, so no P ≻ 0 exists";
      if (kv.cwiseAbs().maxCoeff() == 0.0) message << " (thesis E13: a pure P gain leaves eigenvalues ±j√kp)";
    }
  }
  analysis.message = message.str();
  return analysis;
}

GainSynthesis synthesizeGains(const SynthesisOptions& options, const SdpSettings& settings) {
  require(options.dof >= 1 && options.dof <= 64, "lmi synthesis: dof must be between 1 and 64");
  require(std::isfinite(options.gainBound) && options.gainBound > 0.0,
          "lmi synthesis: the gain bound must be a positive finite number");
  require(std::isfinite(options.qMin) && options.qMin > 0.0 && options.qMin < 1.0,
          "lmi synthesis: q_min must lie in (0, 1) (γ² < 1 − q_min², so q_min ≥ 1 admits no γ > 0)");
  require(std::isfinite(options.margin) && options.margin >= 0.0 && options.margin < 1e-2,
          "lmi synthesis: the margin must lie in [0, 0.01)");
  // The error dynamics decouple by joint and every joint has the same bound, so the SDP is solved for one joint and
  // its solution repeated on the block diagonal (lossless: ‖Y‖ and λ_min(Q) of a block-diagonal matrix are the
  // worst block's). Variables: q11, q12, q22 (Q on (e, ė)), y1, y2 (Y), then γ².
  const int dof = options.dof;
  const int n = 1;
  const int s = 2;
  constexpr int perJoint = 5;
  const int gammaIndex = perJoint;
  const int m = gammaIndex + 1;
  auto buildQ = [](const Vector& y, int joints) {
    Matrix Q = Matrix::Zero(2 * joints, 2 * joints);
    for (int i = 0; i < joints; ++i) {
      Q(i, i) = y[0];
      Q(i, joints + i) = Q(joints + i, i) = y[1];
      Q(joints + i, joints + i) = y[2];
    }
    return Q;
  };
  auto buildY = [](const Vector& y, int joints) {
    Matrix Y = Matrix::Zero(joints, 2 * joints);
    for (int i = 0; i < joints; ++i) {
      Y(i, i) = y[3];
      Y(i, joints + i) = y[4];
    }
    return Y;
  };
  const Matrix AI = integratorChain(n);
  Matrix B = Matrix::Zero(s, n);
  B.bottomRows(n).setIdentity();

  SdpProblem problem;
  problem.variableCount = m;
  problem.objective = Vector::Zero(m);
  problem.objective[gammaIndex] = 1.0;  // maximise γ²
  // Q (4.93) Q with Q = P⁻¹: A Q + Q Aᵀ + γ² I + Q Q ≺ 0, Schur complement on QQ.
  problem.blocks.push_back(affineBlock(m, [&](const Vector& y) {
    const Matrix Q = buildQ(y, n);
    const Matrix Y = buildY(y, n);
    Matrix lmi(2 * s, 2 * s);
    lmi.topLeftCorner(s, s) = AI * Q + Q * AI.transpose() - B * Y - Y.transpose() * B.transpose() +
                              y[gammaIndex] * Matrix::Identity(s, s);
    lmi.topRightCorner(s, s) = Q;
    lmi.bottomLeftCorner(s, s) = Q;
    lmi.bottomRightCorner(s, s) = -Matrix::Identity(s, s);
    return Matrix(-lmi - options.margin * Matrix::Identity(2 * s, 2 * s));
  }));
  // Q ⪰ q_min I keeps P = Q⁻¹ from growing without bound.
  problem.blocks.push_back(affineBlock(m, [&](const Vector& y) {
    return Matrix(buildQ(y, n) - options.qMin * Matrix::Identity(s, s));
  }));
  // ‖Y‖ ≤ ȳ  ⇔  [[ȳ I, Y], [Yᵀ, ȳ I]] ⪰ 0.
  problem.blocks.push_back(affineBlock(m, [&](const Vector& y) {
    const Matrix Y = buildY(y, n);
    Matrix norm = options.gainBound * Matrix::Identity(n + s, n + s);
    norm.topRightCorner(n, s) = Y;
    norm.bottomLeftCorner(s, n) = Y.transpose();
    return norm;
  }));

  // Strictly feasible start (see inverseFormStart): Q = I (≻ q_min I as q_min < 1), Y = 0 (‖Y‖ < ȳ), and γ² = −3,
  // which leaves the Schur complement −[[0, 1], [1, 0]] − (γ² + margin)I − I/(1 − margin) ≻ 0 for margin < 0.01.
  problem.initialPoint = (Vector(m) << 1.0, 0.0, 1.0, 0.0, 0.0, -3.0).finished();

  GainSynthesis result;
  result.options = options;
  const SdpSolution solution = solveSdp(problem, settings);
  result.status = solution.status;
  result.iterations = solution.iterations;
  std::ostringstream message;
  message << solution.message;
  if (solution.status == SdpStatus::Optimal) {
    const double gammaSquared = solution.y[gammaIndex];
    if (!(gammaSquared > 0.0)) {
      // γ² is left free in the SDP so that it always has an interior; a non-positive optimum means no γ > 0.
      result.status = SdpStatus::Infeasible;
      message << "; no γ > 0 is reachable with ‖Y‖ ≤ " << options.gainBound << " and Q ⪰ " << options.qMin
              << " I (best γ² = " << gammaSquared << ")";
    } else {
      result.Q = buildQ(solution.y, dof);
      result.Y = buildY(solution.y, dof);
      result.P = result.Q.inverse();
      const Eigen::Matrix2d Qjoint = (Eigen::Matrix2d() << solution.y[0], solution.y[1], solution.y[1], solution.y[2])
                                         .finished();
      const Eigen::RowVector2d F = Eigen::RowVector2d(solution.y[3], solution.y[4]) * Qjoint.inverse();  // F = Y Q⁻¹
      result.kp = Vector::Constant(dof, F[0]);
      result.kv = Vector::Constant(dof, F[1]);
      result.gamma = std::sqrt(gammaSquared);
      result.beta = 1.0 / gammaSquared;
      const Matrix A = pdClosedLoopMatrix(result.kp, result.kv);
      result.certificate = certifyGain(A, result.P, result.beta);
      result.exactBeta = result.certificate.frequencyBeta;
      if (!result.certificate.holds) {
        result.status = SdpStatus::SolverFailure;
        message << "; the Eigen certificate rejected the solver's point (λ_max = "
                << result.certificate.lmiMaxEigenvalue << ")";
      }
    }
  }
  result.message = message.str();
  return result;
}

std::vector<TradeOffPoint> gammaVersusBound(const SynthesisOptions& options, const std::vector<double>& bounds,
                                            const SdpSettings& settings) {
  require(!bounds.empty(), "lmi trade-off: no bounds given");
  std::vector<TradeOffPoint> curve;
  curve.reserve(bounds.size());
  for (double bound : bounds) {
    SynthesisOptions point = options;
    point.gainBound = bound;
    const GainSynthesis result = synthesizeGains(point, settings);
    curve.push_back({bound, result.status, result.gamma, result.beta, result.exactBeta, result.kp, result.kv});
  }
  return curve;
}

std::vector<double> logSpacedBounds(double low, double high, int count) {
  require(std::isfinite(low) && std::isfinite(high) && low > 0.0 && high >= low,
          "lmi trade-off: bounds need 0 < low ≤ high");
  require(count >= 1 && count <= 1000, "lmi trade-off: the point count must be between 1 and 1000");
  std::vector<double> bounds(count);
  for (int i = 0; i < count; ++i) {
    const double fraction = count == 1 ? 0.0 : static_cast<double>(i) / (count - 1);
    bounds[i] = low * std::pow(high / low, fraction);
  }
  return bounds;
}

const char* toString(PrintedProblem problem) {
  switch (problem) {
    case PrintedProblem::Eq455: return "4.55";
    case PrintedProblem::Eq4101: return "4.101";
  }
  return "unknown";
}

PrintedProblemReport solvePrintedProblem(PrintedProblem which, int dof, const SdpSettings& settings) {
  require(dof >= 1 && dof <= 64, "lmi printed problem: dof must be between 1 and 64");
  const int n = dof;
  const int s = 2 * n;
  const int pCount = symmetricCount(s);
  const int xFirst = pCount;
  const int xCount = s * s;  // X = PK is left free, as printed
  const int betaIndex = xFirst + xCount;
  const int m = betaIndex + 1;
  const Matrix AI = integratorChain(n);
  // C in (4.55) and N in (4.101) are both the identity, so the two printed LMIs coincide once X is free.
  const Matrix output = Matrix::Identity(s, s);
  auto buildX = [&](const Vector& y) {
    Matrix X(s, s);
    for (int i = 0; i < s; ++i)
      for (int j = 0; j < s; ++j) X(i, j) = y[xFirst + i * s + j];
    return X;
  };

  SdpProblem problem;
  problem.variableCount = m;
  problem.objective = Vector::Zero(m);
  problem.objective[betaIndex] = -1.0;
  problem.blocks.push_back(affineBlock(m, [&](const Vector& y) {
    const Matrix P = symmetricFrom(y, 0, s);
    const Matrix X = buildX(y);
    Matrix lmi(2 * s, 2 * s);
    lmi.topLeftCorner(s, s) = P * AI - X * output + AI.transpose() * P - output.transpose() * X.transpose() +
                              Matrix::Identity(s, s);
    lmi.topRightCorner(s, s) = P;
    lmi.bottomLeftCorner(s, s) = P;
    lmi.bottomRightCorner(s, s) = -y[betaIndex] * Matrix::Identity(s, s);
    return Matrix(-lmi);
  }));
  problem.blocks.push_back(affineBlock(m, [&](const Vector& y) { return symmetricFrom(y, 0, s); }));

  PrintedProblemReport report;
  report.problem = which;
  const SdpSolution solution = solveSdp(problem, settings);
  std::ostringstream message;
  message << solution.message;
  report.status = solution.status;
  if (solution.status == SdpStatus::Optimal || solution.status == SdpStatus::Unbounded) {
    const Matrix P = symmetricFrom(solution.y, 0, s);
    const Matrix X = buildX(solution.y);
    report.beta = solution.y[betaIndex];
    report.pMinEigenvalue = minimumEigenvalue(P);
    report.gainNorm = report.pMinEigenvalue > 0.0 ? (P.inverse() * X).norm()
                                                  : std::numeric_limits<double>::infinity();
    // E14: with X free the infimum is β = 0, reached only by P = 0, i.e. K = P⁻¹X → ∞. A solver "optimum" with
    // β ≈ 0 is that limit, not a gain.
    const double zeroTolerance = 1e-5;
    if (report.beta <= zeroTolerance) {
      report.status = SdpStatus::Unbounded;
      message << "; thesis E14: β → 0 only as P → 0 and K = P⁻¹X → ∞ (last point β = " << report.beta
              << ", λ_min(P) = " << report.pMinEigenvalue << ", ‖K‖ = " << report.gainNorm
              << "), so (" << toString(which) << ") yields no gain";
    }
  }
  report.message = message.str();
  return report;
}

}  // namespace armlab::lmi
