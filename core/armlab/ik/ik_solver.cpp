#include "armlab/ik/ik_solver.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>

#include "armlab/util/error.hpp"

namespace armlab {

namespace {

// Relative stationarity: ‖Jᵀe‖ ≤ this · ‖J‖_F ‖e‖ means the error is (numerically) orthogonal to the range of
// J, i.e. a local minimum of the distance — the closest reachable point when the residual stays above tolerance.
constexpr double kStationaryCosine = 1e-6;

void checkOptions(const IkOptions& options) {
  require(std::isfinite(options.tolerance) && options.tolerance >= 0, "IK tolerance must be finite and ≥ 0");
  require(options.maxIterations > 0, "IK maxIterations must be positive");
  require(std::isfinite(options.timeBudget) && options.timeBudget >= 0, "IK timeBudget must be finite and ≥ 0");
  require(options.weights.allFinite() && (options.weights.array() >= 0).all() && options.weights.sum() > 0,
          "IK task weights must be finite, non-negative and not all zero");
  require(std::isfinite(options.damping) && options.damping > 0, "IK damping λ must be positive");
  require(std::isfinite(options.singularThreshold) && options.singularThreshold >= 0,
          "IK singularThreshold must be finite and ≥ 0");
  require(options.maxAttempts > 0, "IK maxAttempts must be positive");
}

}  // namespace

const char* toString(IkStatus status) {
  switch (status) {
    case IkStatus::converged: return "converged";
    case IkStatus::max_iterations: return "max_iterations";
    case IkStatus::singular: return "singular";
    case IkStatus::unreachable: return "unreachable";
    case IkStatus::joint_limit: return "joint_limit";
  }
  return "unknown";
}

IkSolver::IkSolver(const KinematicChain& chain, const IkOptions& options)
    : chain_(chain), options_(options), data_(chain), jacobianW_(6, chain.dof()), lower_(chain.lowerLimits()),
      upper_(chain.upperLimits()) {
  checkOptions(options);
  errorW_.setZero();
  jacobianW_.setZero();
}

void IkSolver::setOptions(const IkOptions& options) {
  checkOptions(options);
  options_ = options;
}

bool IkSolver::timeExceeded() const { return hasDeadline_ && std::chrono::steady_clock::now() > deadline_; }

double IkSolver::evaluate(const Eigen::Isometry3d& target, ConstVectorRef q, KinematicData& data, bool withJacobian) {
  if (withJacobian) {
    computeFramesAndJacobian(chain_, q, data);
  } else {
    computeFrames(chain_, q, data);
  }
  Eigen::Isometry3d current = Eigen::Isometry3d::Identity();
  current.linear() = data.rotations.back();
  current.translation() = data.origins.back();
  errorW_ = options_.weights.cwiseProduct(poseError(target, current));
  if (withJacobian) jacobianW_ = options_.weights.asDiagonal() * data.jacobian;
  return errorW_.norm();
}

void IkSolver::clampToLimits(VectorRef q) const {
  if (!options_.enforceLimits) return;
  // Prismatic joints are clamped at every iterate. Revolute joints move freely and are wrapped by whole turns at
  // the end (wrapIntoLimits): clamping them too stalls the projected iteration at the limits (measured on the
  // PUMA 560: 42 % success instead of 100 % from random guesses), while the angle is periodic anyway.
  for (int i = 0; i < chain_.dof(); ++i) {
    if (chain_.joint(i).type == JointType::prismatic) q[i] = std::clamp(q[i], lower_[i], upper_[i]);
  }
}

bool IkSolver::wrapIntoLimits(VectorRef q) const {
  if (!options_.enforceLimits) return true;
  constexpr double kTurn = 2 * std::numbers::pi;
  bool inside = true;
  for (int i = 0; i < chain_.dof(); ++i) {
    if (chain_.joint(i).type == JointType::revolute && (q[i] < lower_[i] || q[i] > upper_[i])) {
      const double shifted = q[i] + kTurn * std::ceil((lower_[i] - q[i]) / kTurn);  // smallest value ≥ lower
      if (shifted <= upper_[i]) q[i] = shifted;
    }
    inside = inside && q[i] >= lower_[i] - 1e-12 && q[i] <= upper_[i] + 1e-12;
  }
  return inside;
}

IkStatus IkSolver::classifyFailure(const Eigen::Isometry3d& target, ConstVectorRef q) {
  Vector gradient = jacobianW_.transpose() * errorW_;  // descent direction of ½‖e_w‖²
  bool blocked = false;
  if (options_.enforceLimits) {
    const double slack = 1e-12;
    for (int i = 0; i < chain_.dof(); ++i) {
      const bool atLower = q[i] <= lower_[i] + slack && gradient[i] < 0;
      const bool atUpper = q[i] >= upper_[i] - slack && gradient[i] > 0;
      if (atLower || atUpper) {
        gradient[i] = 0;
        blocked = true;
      }
    }
  }
  const double residual = errorW_.norm();
  const double scale = jacobianW_.norm() * residual;
  const bool stationary = gradient.norm() <= kStationaryCosine * scale;
  const Eigen::JacobiSVD<Matrix> svd(jacobianW_, Eigen::ComputeFullV);
  const Vector& sigma = svd.singularValues();
  const double rankThreshold = std::max(options_.singularThreshold, 1e-9 * sigma.maxCoeff());
  if (stationary && blocked) return IkStatus::joint_limit;
  if (stationary) {
    // A stationary point at a singular configuration may be a saddle of the distance (e.g. the stretched arm with
    // the target inside the workspace): probe the directions J cannot see. If one lowers the residual the solver
    // is stuck on the singularity, not at the closest point.
    bool saddle = false;
    Vector probe(chain_.dof());
    for (int k = 0; k < chain_.dof() && !saddle; ++k) {
      if (k < sigma.size() && sigma[k] >= rankThreshold) continue;
      for (double sign : {1.0, -1.0}) {
        probe = q + sign * 1e-3 * svd.matrixV().col(k);
        clampToLimits(probe);
        if (evaluate(target, probe, data_, false) < residual - 1e-12 * std::max(1.0, residual)) saddle = true;
      }
    }
    evaluate(target, q, data_, true);  // restore the scratch at q
    return saddle ? IkStatus::singular : IkStatus::unreachable;
  }
  if (sigma.minCoeff() < options_.singularThreshold) return IkStatus::singular;
  return IkStatus::max_iterations;
}

void IkSolver::finish(const Eigen::Isometry3d& target, IkResult& result, bool converged) {
  const bool insideLimits = wrapIntoLimits(result.q);
  result.residual = evaluate(target, result.q, data_, true);
  result.achieved.linear() = data_.rotations.back();
  result.achieved.translation() = data_.origins.back();
  if (!insideLimits) {
    result.status = IkStatus::joint_limit;  // reaches (or approaches) the target only outside the limits
  } else if (converged || result.residual <= options_.tolerance) {
    result.status = IkStatus::converged;
  } else {
    const bool beyondReach = options_.weights.head<3>().sum() > 0 &&
                             (target.translation().norm() > chain_.reachBound());
    result.status = beyondReach ? IkStatus::unreachable : classifyFailure(target, result.q);
  }
}

void IkSolver::solve(const Eigen::Isometry3d& target, ConstVectorRef initialGuess, IkResult& result) {
  require(target.matrix().allFinite(), "IK target pose contains a non-finite value");
  chain_.checkConfiguration(initialGuess, "IK initial guess");
  hasDeadline_ = options_.timeBudget > 0;
  if (hasDeadline_) {
    deadline_ = std::chrono::steady_clock::now() +
                std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                    std::chrono::duration<double>(options_.timeBudget));
  }
  result.q = initialGuess;
  clampToLimits(result.q);
  result.iterations = 0;
  result.attempts = 1;
  solveFrom(target, result);
}

IkResult IkSolver::solve(const Eigen::Isometry3d& target, ConstVectorRef initialGuess) {
  IkResult result;
  solve(target, initialGuess, result);
  return result;
}

IkResult IkSolver::solvePosition(const Eigen::Vector3d& target, ConstVectorRef initialGuess) {
  const IkOptions saved = options_;
  options_.weights << 1, 1, 1, 0, 0, 0;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = target;
  IkResult result;
  try {
    solve(pose, initialGuess, result);
  } catch (...) {
    options_ = saved;
    throw;
  }
  options_ = saved;
  return result;
}

double IkSolver::backtrack(const Eigen::Isometry3d& target, Vector& q, const Vector& step, double residual,
                           Vector& trial) {
  // Armijo-style safeguard: keep the method's direction, halve the length until ‖e_w‖ decreases. Without it the
  // full steps of (2.10), (2.13) and (2.17) oscillate around the stretched arm when the target is out of reach.
  double fraction = 1.0;
  for (int halving = 0; halving < 40; ++halving, fraction *= 0.5) {
    trial = q + fraction * step;
    clampToLimits(trial);
    const double trialResidual = evaluate(target, trial, data_, true);
    if (trialResidual < residual) {
      q = trial;
      return trialResidual;
    }
  }
  evaluate(target, q, data_, true);  // restore the scratch at q
  return -1.0;
}

void IkSolver::descend(const Eigen::Isometry3d& target, IkResult& result, const std::function<bool(Vector&)>& direction) {
  Vector& q = result.q;
  Vector step(chain_.dof()), trial(chain_.dof());
  double residual = evaluate(target, q, data_, true);
  int iteration = 0;
  if (!options_.lineSearch) {
    // Full steps q ← q + Δq (the printed iterations (2.10), (2.13), (2.17)); they may overshoot and oscillate, so
    // the best iterate is kept and reported (a failed solve never returns a worse point than it passed).
    Vector best = q;
    double bestResidual = residual;
    for (; iteration < options_.maxIterations && residual > options_.tolerance; ++iteration) {
      if (timeExceeded() || !direction(step) || !step.allFinite()) break;
      q += step;
      clampToLimits(q);
      residual = evaluate(target, q, data_, true);
      if (!std::isfinite(residual)) break;
      if (residual < bestResidual) {
        best = q;
        bestResidual = residual;
      }
    }
    if (!(residual <= bestResidual)) {
      q = best;
      residual = evaluate(target, q, data_, true);  // the scratch at the reported point, for finish()
    }
    result.iterations += iteration;
    finish(target, result, residual <= options_.tolerance);
    return;
  }
  for (; iteration < options_.maxIterations && residual > options_.tolerance; ++iteration) {
    if (timeExceeded() || !direction(step)) break;
    const double next = backtrack(target, q, step, residual, trial);
    if (next < 0) break;
    residual = next;
  }
  result.iterations += iteration;
  finish(target, result, residual <= options_.tolerance);
}

void JacobianTransposeSolver::solveFrom(const Eigen::Isometry3d& target, IkResult& result) {
  Eigen::Matrix<double, 6, 1> jjte;
  descend(target, result, [&](Vector& step) {
    step.noalias() = jacobianW_.transpose() * errorW_;
    jjte.noalias() = jacobianW_ * step;
    const double denominator = jjte.squaredNorm();
    if (denominator <= 0) return false;  // Jᵀe = 0: stationary
    // eq. (2.10) with thesis E6: Δq = +α Jᵀ (x_d − x), α minimising the linearised error along Jᵀe.
    step *= errorW_.dot(jjte) / denominator;
    return true;
  });
}

void PseudoInverseSolver::solveFrom(const Eigen::Isometry3d& target, IkResult& result) {
  Eigen::JacobiSVD<Matrix> svd(6, chain_.dof(), Eigen::ComputeThinU | Eigen::ComputeThinV);
  descend(target, result, [&](Vector& step) {
    svd.compute(jacobianW_);
    // thesis E5: the SVD pseudo-inverse, general for any m × n; tiny singular values are truncated.
    svd.setThreshold(std::max(options_.singularThreshold, 1e-12));
    step = svd.solve(errorW_);
    return step.allFinite();
  });
}

void DampedLeastSquaresSolver::solveFrom(const Eigen::Isometry3d& target, IkResult& result) {
  const int n = chain_.dof();
  Matrix normal(n, n);
  Vector gradient(n);
  Eigen::LLT<Matrix> cholesky(n);
  const double lambdaSquared = options_.damping * options_.damping;
  descend(target, result, [&](Vector& step) {
    // eq. (2.17): Δq = (JᵀJ + λ² I)⁻¹ Jᵀ Δx.
    normal.noalias() = jacobianW_.transpose() * jacobianW_;
    normal.diagonal().array() += lambdaSquared;
    gradient.noalias() = jacobianW_.transpose() * errorW_;
    cholesky.compute(normal);
    step = cholesky.solve(gradient);
    return true;
  });
}

void LevenbergMarquardtSolver::solveFrom(const Eigen::Isometry3d& target, IkResult& result) {
  Vector& q = result.q;
  const int n = chain_.dof();
  Matrix normal(n, n), damped(n, n);
  Vector gradient(n), step(n), trial(n);
  Eigen::LLT<Matrix> cholesky(n);
  Eigen::Matrix<double, 6, 1> acceptedError;
  Eigen::Matrix<double, 6, Eigen::Dynamic> acceptedJacobian(6, n);

  double residual = evaluate(target, q, data_, true);
  double cost = 0.5 * residual * residual;
  normal.noalias() = jacobianW_.transpose() * jacobianW_;
  gradient.noalias() = jacobianW_.transpose() * errorW_;
  // Madsen–Nielsen: μ0 = τ · max diag(JᵀJ), τ = 1e-3; ν doubles on every rejection.
  double mu = 1e-3 * std::max(normal.diagonal().maxCoeff(), 1e-12);
  double nu = 2.0;
  int iteration = 0;
  for (; iteration < options_.maxIterations && residual > options_.tolerance; ++iteration) {
    if (timeExceeded()) break;
    if (gradient.norm() <= 1e-14 * std::max(1.0, jacobianW_.norm() * residual)) break;  // stationary
    damped = normal;
    damped.diagonal().array() += mu;  // (2.17) with λ² = μ
    cholesky.compute(damped);
    step = cholesky.solve(gradient);
    trial = q + step;
    clampToLimits(trial);
    step = trial - q;
    if (step.norm() <= 1e-15 * (q.norm() + 1e-15)) break;  // no representable progress
    acceptedError = errorW_;
    acceptedJacobian = jacobianW_;
    const double trialResidual = evaluate(target, trial, data_, true);
    const double trialCost = 0.5 * trialResidual * trialResidual;
    const double predicted = step.dot(gradient) - 0.5 * step.dot(normal * step);
    const double rho = predicted > 0 ? (cost - trialCost) / predicted : -1.0;
    if (rho > 0) {
      q = trial;
      residual = trialResidual;
      cost = trialCost;
      normal.noalias() = jacobianW_.transpose() * jacobianW_;
      gradient.noalias() = jacobianW_.transpose() * errorW_;
      const double factor = 2.0 * rho - 1.0;
      mu *= std::max(1.0 / 3.0, 1.0 - factor * factor * factor);
      nu = 2.0;
    } else {
      errorW_ = acceptedError;
      jacobianW_ = acceptedJacobian;
      mu *= nu;
      nu *= 2.0;
      if (!std::isfinite(mu) || mu > 1e30) break;
    }
  }
  result.iterations += iteration;
  finish(target, result, residual <= options_.tolerance);
}

namespace {

// Converged beats everything; then an attempt inside the limits beats one outside; then the smaller residual.
bool isBetterAttempt(const IkResult& candidate, const IkResult& best) {
  const auto rank = [](const IkResult& r) {
    return r.status == IkStatus::converged ? 0 : (r.status == IkStatus::joint_limit ? 2 : 1);
  };
  if (rank(candidate) != rank(best)) return rank(candidate) < rank(best);
  return candidate.residual < best.residual;
}

}  // namespace

RestartingIkSolver::RestartingIkSolver(std::unique_ptr<IkSolver> inner, const IkOptions& options)
    : IkSolver(inner ? inner->chain() : throw InputError("restarting IK solver needs an inner solver"), options),
      inner_(std::move(inner)),
      random_(options.seed) {}

RestartingIkSolver::RestartingIkSolver(const RestartingIkSolver& other)
    : IkSolver(other), inner_(other.inner_->clone()), random_(other.random_), attempt_(other.attempt_) {}

void RestartingIkSolver::solveFrom(const Eigen::Isometry3d& target, IkResult& result) {
  IkOptions innerOptions = inner_->options_;
  innerOptions.weights = options_.weights;
  innerOptions.tolerance = options_.tolerance;
  innerOptions.enforceLimits = options_.enforceLimits;
  innerOptions.maxIterations = options_.maxIterations;
  inner_->options_ = innerOptions;
  inner_->hasDeadline_ = hasDeadline_;
  inner_->deadline_ = deadline_;

  attempt_.q = result.q;
  attempt_.iterations = 0;
  inner_->solveFrom(target, attempt_);
  result = attempt_;
  int attempts = 1;
  int totalIterations = attempt_.iterations;
  // Beyond the reach bound no restart can help: the first attempt already found the closest point.
  const bool beyondReach = options_.weights.head<3>().sum() > 0 && target.translation().norm() > chain_.reachBound();
  while (result.status != IkStatus::converged && !beyondReach && attempts < options_.maxAttempts && !timeExceeded()) {
    attempt_.q = sampleConfiguration(chain_, random_, true);
    attempt_.iterations = 0;
    inner_->solveFrom(target, attempt_);
    ++attempts;
    totalIterations += attempt_.iterations;
    if (isBetterAttempt(attempt_, result)) result = attempt_;
  }
  result.iterations = totalIterations;
  result.attempts = attempts;
}

std::vector<std::string> ikSolverNames() {
  return {"jacobian_transpose", "pseudo_inverse", "dls", "lm", "lm_restarts"};
}

std::unique_ptr<IkSolver> makeIkSolver(const std::string& name, const KinematicChain& chain,
                                       const IkOptions& options) {
  if (name == "jacobian_transpose") return std::make_unique<JacobianTransposeSolver>(chain, options);
  if (name == "pseudo_inverse") return std::make_unique<PseudoInverseSolver>(chain, options);
  if (name == "dls") return std::make_unique<DampedLeastSquaresSolver>(chain, options);
  if (name == "lm") return std::make_unique<LevenbergMarquardtSolver>(chain, options);
  if (name == "lm_restarts") {
    return std::make_unique<RestartingIkSolver>(std::make_unique<LevenbergMarquardtSolver>(chain, options), options);
  }
  std::string known;
  for (const std::string& candidate : ikSolverNames()) known += (known.empty() ? "" : ", ") + candidate;
  throw InputError("unknown IK solver '" + name + "' (known: " + known + ")");
}

}  // namespace armlab
