#pragma once
// Point inverse kinematics behind one interface (like KDL ChainIkSolverPos::CartToJnt), with a typed status
// instead of integer codes (style.md §3). Methods of thesis §2.1: Jacobian transpose (2.10, E6), pseudo-inverse
// (2.13, E5), damped least squares (2.17) with fixed and adaptive (Levenberg–Marquardt) damping, and random
// restarts within a time budget.
//
// Task space: the weighted 6-D pose error e_w = diag(w) [p_d − p; log(R_d Rᵀ)] (kinematic_chain.hpp poseError),
// so w = (1,1,1,0,0,0) is position-only IK and w = 1 the full pose. The residual is ‖e_w‖₂.
#include <chrono>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "armlab/kinematics/kinematic_chain.hpp"

namespace armlab {

enum class IkStatus {
  converged,      ///< residual ≤ tolerance
  max_iterations, ///< iteration or time limit reached while still making progress
  singular,       ///< stopped at a configuration where the weighted Jacobian lost rank (and the target is not closest)
  unreachable,    ///< stopped where the error is orthogonal to every feasible motion: the closest reachable point
  joint_limit,    ///< stopped with the remaining descent direction blocked by joint limits
};
const char* toString(IkStatus status);

struct IkOptions {
  double tolerance = 1e-6;     ///< on the residual ‖e_w‖₂ (m and rad mixed as the weights say)
  int maxIterations = 200;     ///< per attempt
  double timeBudget = 0.0;     ///< s of wall time for the whole solve; 0 = unlimited
  TaskWeights weights = TaskWeights::Ones();
  bool enforceLimits = true;   ///< clamp prismatic joints, wrap revolute ones by whole turns; else status joint_limit
  double damping = 0.1;        ///< λ of fixed-damping DLS (2.17)
  /// Jacobian-transpose, pseudo-inverse and fixed-DLS solvers: true halves each step until ‖e_w‖ decreases
  /// (IkSolver::backtrack); false takes the full steps of (2.10), (2.13), (2.17) (the result is then the best
  /// iterate seen). The lm solvers accept only decreasing steps by construction and ignore it.
  bool lineSearch = true;
  double singularThreshold = 1e-6;  ///< σ_min(diag(w) J) below this counts as singular
  int maxAttempts = 100;       ///< restarts: attempts including the first one from the initial guess
  std::uint64_t seed = 1;      ///< restarts: seed of the random initial guesses
};

struct IkResult {
  IkStatus status = IkStatus::max_iterations;
  Vector q;                    ///< solution, or the best iterate (the closest point found) if not converged
  int iterations = 0;          ///< total over every attempt
  int attempts = 0;            ///< 1 without restarts
  double residual = 0;         ///< ‖e_w‖₂ at q
  Eigen::Isometry3d achieved = Eigen::Isometry3d::Identity();  ///< FK(q)
};

/// The common interface. A solver owns its scratch (sized for its chain at construction), so solve() does not
/// allocate once `result.q` has the right size; a solver object is therefore not shared between threads: clone it.
class IkSolver {
 public:
  IkSolver(const KinematicChain& chain, const IkOptions& options);
  virtual ~IkSolver() = default;
  virtual std::string name() const = 0;
  virtual std::unique_ptr<IkSolver> clone() const = 0;

  /// Solves for `target` from `initialGuess` (n). Throws InputError for a non-finite target, a wrong-sized or
  /// non-finite guess. Never returns NaN: a failed solve reports the best iterate with its status.
  void solve(const Eigen::Isometry3d& target, ConstVectorRef initialGuess, IkResult& result);
  IkResult solve(const Eigen::Isometry3d& target, ConstVectorRef initialGuess);
  /// Position-only convenience: weights (1,1,1,0,0,0) regardless of options().weights.
  IkResult solvePosition(const Eigen::Vector3d& target, ConstVectorRef initialGuess);

  const KinematicChain& chain() const { return chain_; }
  const IkOptions& options() const { return options_; }
  /// Changes options; throws InputError on a negative tolerance, non-positive iteration limit, etc.
  void setOptions(const IkOptions& options);

 protected:
  /// One attempt from result.q (already inside the limits); fills every field of result but `attempts`.
  virtual void solveFrom(const Eigen::Isometry3d& target, IkResult& result) = 0;
  bool timeExceeded() const;
  /// Weighted error at q into errorW and the weighted Jacobian into jacobianW; returns the residual.
  double evaluate(const Eigen::Isometry3d& target, ConstVectorRef q, KinematicData& data, bool withJacobian);
  /// Clamps prismatic joints into their limits (revolute joints are wrapped at the end instead).
  void clampToLimits(VectorRef q) const;
  /// Shifts revolute joints by whole turns into their limits; false if some joint stays outside.
  bool wrapIntoLimits(VectorRef q) const;
  /// Status of an attempt that stopped without converging, at q with scratch evaluated there (with Jacobian).
  /// A stationary point is `unreachable` (a local closest point) unless a direction in the Jacobian's null space
  /// still lowers the residual, which makes it `singular` (a saddle on a singularity).
  IkStatus classifyFailure(const Eigen::Isometry3d& target, ConstVectorRef q);
  void finish(const Eigen::Isometry3d& target, IkResult& result, bool converged);
  /// q ← q + s·step for the largest s = 2⁻ᵏ that lowers the residual; returns the new residual, or −1 (q kept)
  /// if no length does. `trial` is scratch (n).
  double backtrack(const Eigen::Isometry3d& target, Vector& q, const Vector& step, double residual, Vector& trial);
  /// The loop shared by the line-search methods: `direction(step)` fills the step at the current scratch
  /// (errorW_, jacobianW_) and returns false when there is none; then backtrack() until no progress or converged.
  void descend(const Eigen::Isometry3d& target, IkResult& result, const std::function<bool(Vector&)>& direction);

  KinematicChain chain_;
  IkOptions options_;
  KinematicData data_;
  Eigen::Matrix<double, 6, 1> errorW_;
  Eigen::Matrix<double, 6, Eigen::Dynamic> jacobianW_;
  Vector lower_, upper_;
  std::chrono::steady_clock::time_point deadline_;
  bool hasDeadline_ = false;

 private:
  friend class RestartingIkSolver;  // drives its inner solver's attempts under one shared deadline
};

/// Names: "jacobian_transpose", "pseudo_inverse", "dls", "lm" (adaptive DLS), "lm_restarts" (lm with random
/// restarts within options.timeBudget / maxAttempts).
std::vector<std::string> ikSolverNames();
/// Throws InputError listing the names if unknown.
std::unique_ptr<IkSolver> makeIkSolver(const std::string& name, const KinematicChain& chain,
                                       const IkOptions& options = {});

/// The Jacobian-transpose, pseudo-inverse and fixed-DLS solvers keep their direction and halve the step until
/// ‖e_w‖ decreases (IkSolver::backtrack), so they stop at the closest point when a target is out of reach; with
/// options.lineSearch = false they take full steps instead.

/// Δq = α Jᵀ e (2.10 with thesis E6: +α), α = ⟨e, J Jᵀ e⟩ / ‖J Jᵀ e‖² (the step that minimises the linearised
/// error along Jᵀe).
class JacobianTransposeSolver final : public IkSolver {
 public:
  using IkSolver::IkSolver;
  std::string name() const override { return "jacobian_transpose"; }
  std::unique_ptr<IkSolver> clone() const override { return std::make_unique<JacobianTransposeSolver>(*this); }

 protected:
  void solveFrom(const Eigen::Isometry3d& target, IkResult& result) override;
};

/// Newton–Raphson with Δq = J⁺ e, J⁺ from the SVD (thesis E5: the general pseudo-inverse, not J^T(JJ^T)⁻¹, which
/// fails for n < 6). Singular values below singularThreshold·σ_max are dropped.
class PseudoInverseSolver final : public IkSolver {
 public:
  using IkSolver::IkSolver;
  std::string name() const override { return "pseudo_inverse"; }
  std::unique_ptr<IkSolver> clone() const override { return std::make_unique<PseudoInverseSolver>(*this); }

 protected:
  void solveFrom(const Eigen::Isometry3d& target, IkResult& result) override;
};

/// Δq = (JᵀJ + λ² I)⁻¹ Jᵀ e, eq. (2.17), fixed λ = options.damping.
class DampedLeastSquaresSolver final : public IkSolver {
 public:
  using IkSolver::IkSolver;
  std::string name() const override { return "dls"; }
  std::unique_ptr<IkSolver> clone() const override { return std::make_unique<DampedLeastSquaresSolver>(*this); }

 protected:
  void solveFrom(const Eigen::Isometry3d& target, IkResult& result) override;
};

/// Adaptive damping: (2.17) with λ² chosen per step by the Levenberg–Marquardt gain ratio (Madsen–Nielsen
/// update), steps accepted only when they reduce ‖e_w‖.
class LevenbergMarquardtSolver final : public IkSolver {
 public:
  using IkSolver::IkSolver;
  std::string name() const override { return "lm"; }
  std::unique_ptr<IkSolver> clone() const override { return std::make_unique<LevenbergMarquardtSolver>(*this); }

 protected:
  void solveFrom(const Eigen::Isometry3d& target, IkResult& result) override;
};

/// Runs `inner` from the initial guess, then from uniform random guesses inside the joint limits, until one
/// converges, options.maxAttempts are used or options.timeBudget runs out. Returns the best attempt.
class RestartingIkSolver final : public IkSolver {
 public:
  RestartingIkSolver(std::unique_ptr<IkSolver> inner, const IkOptions& options);
  RestartingIkSolver(const RestartingIkSolver& other);
  std::string name() const override { return inner_->name() + "_restarts"; }
  std::unique_ptr<IkSolver> clone() const override { return std::make_unique<RestartingIkSolver>(*this); }

 protected:
  void solveFrom(const Eigen::Isometry3d& target, IkResult& result) override;

 private:
  std::unique_ptr<IkSolver> inner_;
  std::mt19937_64 random_;
  IkResult attempt_;
};

}  // namespace armlab
