#include "armlab/ik/closed_loop_ik.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

#include "armlab/ik/adaptive_damping.hpp"
#include "armlab/perturbation/disturbance.hpp"
#include "armlab/util/error.hpp"

namespace armlab {

const char* toString(ClosedLoopMethod method) {
  switch (method) {
    case ClosedLoopMethod::fuzzy_pd: return "fuzzy_pd";
    case ClosedLoopMethod::dls: return "dls";
    case ClosedLoopMethod::pseudo_inverse: return "pseudo_inverse";
    case ClosedLoopMethod::smc_pd: return "smc_pd";
    case ClosedLoopMethod::novakovic: return "novakovic";
    case ClosedLoopMethod::dls_nakamura: return "dls_nakamura";
    case ClosedLoopMethod::dls_fuzzy: return "dls_fuzzy";
    case ClosedLoopMethod::fuzzy_pd_t2: return "fuzzy_pd_t2";
  }
  return "?";
}

namespace {

constexpr ClosedLoopMethod kAllMethods[] = {
    ClosedLoopMethod::fuzzy_pd,     ClosedLoopMethod::dls,       ClosedLoopMethod::pseudo_inverse,
    ClosedLoopMethod::smc_pd,       ClosedLoopMethod::novakovic, ClosedLoopMethod::dls_nakamura,
    ClosedLoopMethod::dls_fuzzy,    ClosedLoopMethod::fuzzy_pd_t2};

}  // namespace

std::vector<std::string> closedLoopMethodNames() {
  std::vector<std::string> names;
  for (ClosedLoopMethod method : kAllMethods) names.emplace_back(toString(method));
  return names;
}

ClosedLoopMethod closedLoopMethodFromString(const std::string& name) {
  std::string known;
  for (ClosedLoopMethod method : kAllMethods) {
    if (name == toString(method)) return method;
    known += (known.empty() ? "" : ", ") + std::string(toString(method));
  }
  throw InputError("unknown closed-loop IK method " + quoteInput(name) + " (known: " + known + ")");
}

const char* toString(ClosedLoopIntegrator integrator) {
  return integrator == ClosedLoopIntegrator::rk4 ? "rk4" : "rosenbrock2";
}

void taskCoordinates(const KinematicChain& chain, const std::vector<TaskAxis>& axes, ConstVectorRef q,
                     KinematicData& data, VectorRef values, MatrixRef jacobian) {
  computeFramesAndJacobian(chain, q, data);
  const Eigen::Vector3d& p = data.origins.back();
  for (std::size_t k = 0; k < axes.size(); ++k) {
    const auto row = static_cast<Eigen::Index>(k);
    switch (axes[k]) {
      case TaskAxis::x: values[row] = p.x(); jacobian.row(row) = data.jacobian.row(0); break;
      case TaskAxis::y: values[row] = p.y(); jacobian.row(row) = data.jacobian.row(1); break;
      case TaskAxis::z: values[row] = p.z(); jacobian.row(row) = data.jacobian.row(2); break;
      case TaskAxis::yaw:
        values[row] = rollPitchYaw(data.rotations.back())[2];  // φz of (3.19); (3.22) for the SCARA
        jacobian.row(row) = data.jacobian.row(5);
        break;
    }
  }
}

ClosedLoopRecorder::ClosedLoopRecorder(std::vector<TaskAxis> axes, int dof, double startTime, double step,
                                       long recordEvery, double convergenceTolerance)
    : startTime_(startTime), step_(step), recordEvery_(std::max<long>(1, recordEvery)),
      tolerance_(convergenceTolerance) {
  const auto m = static_cast<Eigen::Index>(axes.size());
  run_.axes = std::move(axes);
  run_.iae = Vector::Zero(m);
  run_.maxAbsError = Vector::Zero(m);
  run_.maxAbsJointRate = Vector::Zero(dof);
  run_.jointRateChattering = Vector::Zero(dof);
  previousJointRate_ = Vector::Zero(dof);
  jointRateChangeSquares_ = Vector::Zero(dof);
  run_.minSmallestSingularValue = std::numeric_limits<double>::quiet_NaN();
  previousAbsError_ = Vector::Zero(m);
}

void ClosedLoopRecorder::observe(long k, bool last, ConstVectorRef q, ConstVectorRef qDot, ConstVectorRef x,
                                 ConstVectorRef xDesired, ConstVectorRef error) {
  const double t = startTime_ + static_cast<double>(k) * step_;
  const Vector absError = error.cwiseAbs();
  if (k > 0) run_.iae += 0.5 * step_ * (absError + previousAbsError_);  // trapezoid, (3.52)–(3.55)
  previousAbsError_ = absError;
  run_.maxAbsError = run_.maxAbsError.cwiseMax(absError);
  run_.maxAbsJointRate = run_.maxAbsJointRate.cwiseMax(qDot.cwiseAbs());
  if (k > 0) jointRateChangeSquares_ += (qDot - previousJointRate_).cwiseAbs2();
  previousJointRate_ = qDot;
  observedSteps_ = k;
  if (error.norm() >= tolerance_) {
    lastViolation_ = t;
    violated_ = true;
    violatedAtEnd_ = last;
  }
  if (k % recordEvery_ == 0 || last) {
    run_.time.push_back(t);
    run_.q.push_back(q);
    run_.qDot.push_back(qDot);
    run_.x.push_back(x);
    run_.xDesired.push_back(xDesired);
    run_.error.push_back(error);
  }
}

void ClosedLoopRecorder::abort(const std::string& message) {
  run_.completed = false;
  run_.message = message;
}

ClosedLoopRun ClosedLoopRecorder::finish() {
  if (observedSteps_ > 0) run_.jointRateChattering = (jointRateChangeSquares_ / static_cast<double>(observedSteps_)).cwiseSqrt();
  if (!run_.completed || violatedAtEnd_) {
    run_.timeToConverge = std::numeric_limits<double>::quiet_NaN();
  } else {
    run_.timeToConverge = violated_ ? lastViolation_ - startTime_ + step_ : 0.0;
  }
  return std::move(run_);
}

namespace {

bool isSecondOrder(ClosedLoopMethod method) {
  return method == ClosedLoopMethod::smc_pd || method == ClosedLoopMethod::novakovic;
}

double saturation(double value) { return std::clamp(value, -1.0, 1.0); }

bool usesDlsMap(ClosedLoopMethod method) {
  return method == ClosedLoopMethod::fuzzy_pd || method == ClosedLoopMethod::fuzzy_pd_t2 ||
         method == ClosedLoopMethod::dls || method == ClosedLoopMethod::dls_nakamura ||
         method == ClosedLoopMethod::dls_fuzzy;
}

bool isFuzzyPd(ClosedLoopMethod method) {
  return method == ClosedLoopMethod::fuzzy_pd || method == ClosedLoopMethod::fuzzy_pd_t2;
}

// Noise channels of UniformNoise: task axes first, joints after (one sample per step and channel).
constexpr std::uint64_t kJointNoiseChannel = 64;

/// The closed-loop right-hand side with its scratch, sized once (nothing allocates per evaluation).
class ClosedLoopSystem {
 public:
  ClosedLoopSystem(const KinematicChain& chain, const CartesianTrajectory& reference, const ClosedLoopOptions& options)
      : chain_(chain), reference_(reference), options_(options), axes_(reference.axes()), n_(chain.dof()),
        m_(reference.dimension()), data_(chain),
        fuzzy_(FuzzyPdInference::fivePartition(options.fuzzyErrorPeak, options.fuzzyRatePeak, options.fuzzyOutputPeak)),
        targetNoise_(options.noiseSeed, options.targetNoise), jointNoise_(options.noiseSeed, options.jointNoise) {
    if (options.method == ClosedLoopMethod::fuzzy_pd_t2) type2_.emplace(fuzzy_, options.footprint);
    if (options.method == ClosedLoopMethod::dls_fuzzy) {
      dampingRule_.emplace(options.dampingMin, options.dampingMax, options.manipulabilityThreshold,
                           options.dampingErrorScale);
    }
    const bool transposeMap = isFuzzyPd(options.method) && options.fuzzyMapping == FuzzyMapping::transpose;
    damping_ = usesDlsMap(options.method) && !transposeMap ? options.dlsDamping : std::numeric_limits<double>::quiet_NaN();
    targetOffset_ = Vector::Zero(reference.dimension());
    jointOffset_ = Vector::Zero(chain.dof());
    xTrue_.resize(m_);
    xdTrue_.resize(m_);
    errorTrue_.resize(m_);
    jacobianTrue_.resize(m_, n_);
    x_.resize(m_);
    xd_.resize(m_);
    xdDot_.resize(m_);
    xdDdot_.resize(m_);
    error_.resize(m_);
    errorDot_.resize(m_);
    command_.resize(m_);
    sliding_.resize(m_);
    jacobian_.resize(m_, n_);
    shifted_.resize(m_, n_);
    dampedInverse_.resize(n_, m_);
    loopMatrix_.resize(m_, m_);
    qDot_.resize(n_);
    q_.resize(n_);
  }

  int stateSize() const { return isSecondOrder(options_.method) ? 2 * n_ : n_; }
  int dof() const { return n_; }
  bool noisy() const { return options_.targetNoise > 0 || options_.jointNoise > 0; }

  /// Draws the noise of integration step k; every stage of that step sees it (a zero-order hold per step).
  void setNoiseStep(long k) {
    if (!noisy()) return;
    const auto index = static_cast<std::uint64_t>(k);
    for (int i = 0; i < m_; ++i) targetOffset_[i] = targetNoise_.sample(index, static_cast<std::uint64_t>(i));
    for (int j = 0; j < n_; ++j)
      jointOffset_[j] = jointNoise_.sample(index, kJointNoiseChannel + static_cast<std::uint64_t>(j));
  }

  /// dy/dt at (t, y). Leaves x_, xd_, error_, qDot_ and jacobian_ (as the loop measured them) for the observer.
  void derivative(double t, const Vector& y, Vector& dy) {
    q_ = y.head(n_);
    reference_.evaluate(t, xd_, xdDot_, xdDdot_);
    if (noisy()) {
      xd_ += targetOffset_;
      q_ += jointOffset_;
    }
    taskCoordinates(chain_, axes_, q_, data_, x_, jacobian_);
    taskError();
    switch (options_.method) {
      case ClosedLoopMethod::fuzzy_pd:
      case ClosedLoopMethod::fuzzy_pd_t2: fuzzyRates(); break;
      case ClosedLoopMethod::dls: dlsRates(); break;
      case ClosedLoopMethod::dls_nakamura:
      case ClosedLoopMethod::dls_fuzzy: adaptiveDlsRates(); break;
      case ClosedLoopMethod::pseudo_inverse: pseudoInverseRates(); break;
      case ClosedLoopMethod::smc_pd:
      case ClosedLoopMethod::novakovic: qDot_ = y.tail(n_); break;
    }
    if (!isSecondOrder(options_.method)) {
      dy = qDot_;
      return;
    }
    errorDot_ = xdDot_ - jacobian_ * qDot_;  // (3.33)
    dy.head(n_) = qDot_;
    if (options_.method == ClosedLoopMethod::smc_pd) {
      // (3.29)–(3.34) with C6: θ̈ = Jᵀ u, u = kp e + kd ė + H sat(s/φ), s = β e + ė.
      for (int i = 0; i < m_; ++i) {
        const double s = options_.slope * error_[i] + errorDot_[i];
        command_[i] = options_.kp * error_[i] + options_.kd * errorDot_[i] +
                      options_.switchingGain * saturation(s / options_.boundaryLayer);
      }
      dy.tail(n_).noalias() = jacobian_.transpose() * command_;
    } else {
      novakovicAcceleration(dy);
    }
  }

  /// After derivative(t, y): without noise the loop's own x, x_d, e; with noise the true ones, x_d(t) − FK(q).
  void observeTruth(double t, const Vector& y) {
    if (!noisy()) return;
    reference_.evaluate(t, xdTrue_, xdDot_, xdDdot_);
    taskCoordinates(chain_, axes_, y.head(n_), data_, xTrue_, jacobianTrue_);
    errorTrue_ = xdTrue_ - xTrue_;
    for (int i = 0; i < m_; ++i) {
      if (axes_[static_cast<std::size_t>(i)] == TaskAxis::yaw) errorTrue_[i] = std::remainder(errorTrue_[i], 2 * std::numbers::pi);
    }
  }
  const Vector& taskValue() const { return noisy() ? xTrue_ : x_; }
  const Vector& desired() const { return noisy() ? xdTrue_ : xd_; }
  const Vector& error() const { return noisy() ? errorTrue_ : error_; }
  const Vector& jointRate() const { return qDot_; }
  const Matrix& taskJacobian() const { return noisy() ? jacobianTrue_ : jacobian_; }
  /// λ of the last evaluation (NaN for methods without a DLS map).
  double damping() const { return damping_; }

 private:
  void taskError() {
    error_ = xd_ - x_;  // (3.4), (3.32)
    for (int i = 0; i < m_; ++i) {
      if (axes_[static_cast<std::size_t>(i)] == TaskAxis::yaw) error_[i] = std::remainder(error_[i], 2 * std::numbers::pi);
    }
  }

  void updateDampedInverse() {
    // (2.17): J_DLS⁺ = (JᵀJ + λ² I)⁻¹ Jᵀ.
    Matrix normal = jacobian_.transpose() * jacobian_;
    normal.diagonal().array() += options_.dlsDamping * options_.dlsDamping;
    dampedInverse_ = normal.ldlt().solve(jacobian_.transpose());
  }

  double fuzzyOutput(int axis, double errorDot) const {
    // thesis C4: inputs scaled by ke, kd and clipped to [−1, 1]; output scaled by kF (3.1).
    const double e = saturation(options_.fuzzyKe * error_[axis]), ed = saturation(options_.fuzzyKd * errorDot);
    return options_.fuzzyKf * (type2_ ? type2_->evaluate(e, ed) : fuzzy_.evaluate(e, ed));
  }

  void fuzzyRates() {
    if (options_.fuzzyMapping == FuzzyMapping::transpose) {
      dampedInverse_ = jacobian_.transpose();  // q̇ = Jᵀ U, the map of (2.10)
    } else {
      updateDampedInverse();  // C5: q̇ = J_DLS⁺ U
    }
    loopMatrix_.noalias() = jacobian_ * dampedInverse_;  // P: ẋ = P U
    // thesis C5: ė = ẋ_d − J q̇ = ẋ_d − P U(e, ė) is an algebraic loop (kF kd = 6 > 1, so a delayed ė limit-cycles).
    // Solve g(ė) = ė − ẋ_d + P U(e, ė) = 0 by damped Newton; U is monotone in ė, so g has one root when P ≈ I.
    Vector errorDot = xdDot_;
    Vector residual(m_), trial(m_), trialResidual(m_), slopes(m_), step(m_);
    const auto evaluateResidual = [&](const Vector& candidate, Vector& out) {
      for (int i = 0; i < m_; ++i) command_[i] = fuzzyOutput(i, candidate[i]);
      out = candidate - xdDot_ + loopMatrix_ * command_;
    };
    evaluateResidual(errorDot, residual);
    for (int iteration = 0; iteration < 50 && residual.norm() > 1e-12; ++iteration) {
      const double h = 1e-7;
      for (int i = 0; i < m_; ++i) slopes[i] = (fuzzyOutput(i, errorDot[i] + h) - fuzzyOutput(i, errorDot[i] - h)) / (2 * h);
      Matrix newton = loopMatrix_ * slopes.asDiagonal();
      newton.diagonal().array() += 1.0;
      step = newton.partialPivLu().solve(-residual);
      double fraction = 1.0;
      for (int halving = 0; halving < 30; ++halving, fraction *= 0.5) {
        trial = errorDot + fraction * step;
        evaluateResidual(trial, trialResidual);
        if (trialResidual.norm() < (1.0 - 1e-4 * fraction) * residual.norm()) break;
      }
      errorDot = trial;
      residual = trialResidual;
    }
    for (int i = 0; i < m_; ++i) command_[i] = fuzzyOutput(i, errorDot[i]);
    errorDot_ = errorDot;
    qDot_.noalias() = dampedInverse_ * command_;  // C5: q̇ = DLS(λ)·U (or Jᵀ U)
  }

  void dlsRates() {
    updateDampedInverse();
    command_ = xdDot_ + options_.clikGain * error_;
    qDot_.noalias() = dampedInverse_ * command_;
  }

  void adaptiveDlsRates() {
    // (2.17) in its row form J_DLS⁺ = Jᵀ(JJᵀ + λ²I)⁻¹ (the same map for λ > 0), which stays defined at λ = 0 for a
    // redundant J of full row rank; λ = 0 only where w ≥ w0 > 0, so JJᵀ is then invertible.
    const double w = manipulabilityMeasure(jacobian_);
    damping_ = dampingRule_ ? dampingRule_->damping(w, error_.norm())
                            : nakamuraDamping(w, options_.dampingMax, options_.manipulabilityThreshold);
    command_ = xdDot_ + options_.clikGain * error_;
    if (m_ <= n_) {
      loopMatrix_.noalias() = jacobian_ * jacobian_.transpose();
      loopMatrix_.diagonal().array() += damping_ * damping_;
      qDot_.noalias() = jacobian_.transpose() * loopMatrix_.ldlt().solve(command_);
    } else {
      Matrix normal = jacobian_.transpose() * jacobian_;
      normal.diagonal().array() += damping_ * damping_;
      qDot_ = normal.ldlt().solve(jacobian_.transpose() * command_);
    }
  }

  void pseudoInverseRates() {
    command_ = xdDot_ + options_.clikGain * error_;
    // thesis E5: the SVD pseudo-inverse; exact singular values of zero are dropped, tiny ones are not (that is the
    // point of this comparator).
    const Eigen::JacobiSVD<Matrix> svd(jacobian_, Eigen::ComputeThinU | Eigen::ComputeThinV);
    qDot_ = svd.solve(command_);
  }

  void novakovicAcceleration(Vector& dy) {
    // J̇ θ̇ by a central difference of J along θ̇ (thesis E11: ẍ = J̇ q̇ + J q̈).
    const double norm = qDot_.norm();
    Vector jacobianRate = Vector::Zero(m_);
    if (norm > 0) {
      const double h = 1e-6 / std::max(1.0, norm);
      Vector values(m_);
      taskCoordinates(chain_, axes_, q_ + h * qDot_, data_, values, shifted_);
      jacobianRate = shifted_ * qDot_;
      taskCoordinates(chain_, axes_, q_ - h * qDot_, data_, values, shifted_);
      jacobianRate -= shifted_ * qDot_;
      jacobianRate /= 2 * h;
    }
    const double alpha = options_.slope;
    sliding_ = alpha * error_ + errorDot_;                                      // (3.36)
    const double w = sliding_.dot(alpha * errorDot_ + xdDdot_ - jacobianRate);  // (3.43)
    const double v = 0.5 * sliding_.squaredNorm();                              // (3.35)
    const Vector jts = jacobian_.transpose() * sliding_;
    const double quadratic = jts.squaredNorm();                                 // SᵀJJᵀS
    const double eps = options_.denominatorEpsilon;
    const double denominator = options_.denominator == NovakovicDenominator::burton_zinober
                                   ? quadratic + eps * eps              // (3.46)
                                   : std::max(quadratic, eps * eps);    // (3.48), continuous at ‖JᵀS‖ = μ
    dy.tail(n_) = ((w + options_.novakovicDelta * v) / denominator) * jts;  // (3.41)–(3.42)
  }

  const KinematicChain& chain_;
  const CartesianTrajectory& reference_;
  const ClosedLoopOptions& options_;
  std::vector<TaskAxis> axes_;
  int n_, m_;
  KinematicData data_;
  FuzzyPdInference fuzzy_;
  std::optional<IntervalType2FuzzyPd> type2_;
  std::optional<FuzzyDampingRule> dampingRule_;
  UniformNoise targetNoise_, jointNoise_;
  double damping_;
  Vector x_, xd_, xdDot_, xdDdot_, error_, errorDot_, command_, sliding_, qDot_, q_;
  Vector targetOffset_, jointOffset_, xTrue_, xdTrue_, errorTrue_;
  Matrix jacobian_, shifted_, dampedInverse_, loopMatrix_, jacobianTrue_;
};

void checkOptions(const KinematicChain& chain, const CartesianTrajectory& reference, ConstVectorRef q0,
                  const ClosedLoopOptions& options) {
  chain.checkConfiguration(q0, "closed-loop IK start q0");
  require(std::isfinite(options.duration) && options.duration > 0, "closed-loop IK duration must be positive");
  require(std::isfinite(options.startTime), "closed-loop IK startTime must be finite");
  require(std::isfinite(options.step) && options.step > 0, "closed-loop IK step must be positive");
  require(options.step <= options.duration, "closed-loop IK step exceeds the duration");
  require(std::isfinite(options.recordInterval) && options.recordInterval >= options.step,
          "closed-loop IK recordInterval must be at least the step");
  require(options.duration / options.step <= 1e8, "closed-loop IK: more than 1e8 steps; increase the step");
  require(std::isfinite(options.convergenceTolerance) && options.convergenceTolerance > 0,
          "closed-loop IK convergenceTolerance must be positive");
  require(options.boundaryLayer > 0 && std::isfinite(options.boundaryLayer), "SMC boundary layer φ must be positive");
  require(options.dlsDamping > 0 && std::isfinite(options.dlsDamping), "DLS damping λ must be positive");
  require(options.denominatorEpsilon > 0 && std::isfinite(options.denominatorEpsilon),
          "Novakovic denominator ε/μ must be positive");
  require(reference.dimension() > 0 && reference.dimension() <= chain.dof() + 6, "reference has no task axes");
  if (isSecondOrder(options.method) && options.initialVelocity.size() > 0) {
    require(options.initialVelocity.size() == chain.dof() && options.initialVelocity.allFinite(),
            "closed-loop IK initialVelocity must have one finite entry per joint");
  }
  if (isFuzzyPd(options.method)) {
    require(options.integrator == ClosedLoopIntegrator::rk4,
            std::string(toString(options.method)) +
                " integrates with rk4 only (its piecewise-linear inference has no useful Jacobian)");
  }
  const auto finite = [](double value) { return std::isfinite(value); };
  require(finite(options.dampingMax) && options.dampingMax > 0, "adaptive DLS: damping maximum λmax must be positive");
  require(finite(options.dampingMin) && options.dampingMin >= 0 && options.dampingMin <= options.dampingMax,
          "adaptive DLS: damping minimum λmin must lie in [0, λmax]");
  require(finite(options.manipulabilityThreshold) && options.manipulabilityThreshold > 0,
          "adaptive DLS: manipulability threshold w0 must be positive");
  require(finite(options.dampingErrorScale) && options.dampingErrorScale > 0,
          "adaptive DLS: error scale e0 must be positive");
  require(finite(options.targetNoise) && options.targetNoise >= 0, "closed-loop IK target noise must be ≥ 0");
  require(finite(options.jointNoise) && options.jointNoise >= 0, "closed-loop IK joint noise must be ≥ 0");
  // The footprint is checked by IntervalType2FuzzyPd against the input sets.
}

}  // namespace

ClosedLoopRun runClosedLoopIk(const KinematicChain& chain, const CartesianTrajectory& reference, ConstVectorRef q0,
                              const ClosedLoopOptions& options) {
  checkOptions(chain, reference, q0, options);
  ClosedLoopSystem system(chain, reference, options);
  const int n = chain.dof();
  const int size = system.stateSize();
  Vector y(size);
  y.head(n) = q0;
  if (size > n) y.tail(n) = options.initialVelocity.size() > 0 ? options.initialVelocity : Vector::Zero(n);

  const auto steps = static_cast<long>(std::llround(options.duration / options.step));
  const double h = options.step;
  ClosedLoopRecorder recorder(reference.axes(), n, options.startTime, h,
                              std::lround(options.recordInterval / h), options.convergenceTolerance);
  ClosedLoopRun& run = recorder.run();
  run.minSmallestSingularValue = std::numeric_limits<double>::infinity();
  run.minDamping = std::numeric_limits<double>::infinity();
  run.maxDamping = -std::numeric_limits<double>::infinity();
  Vector k1(size), k2(size), k3(size), k4(size), stage(size);
  Matrix stateJacobian(size, size), iteration(size, size);
  Eigen::PartialPivLU<Matrix> lu(size);
  const double gamma = 1.0 + 1.0 / std::sqrt(2.0);

  for (long k = 0; k <= steps; ++k) {
    const double t = options.startTime + static_cast<double>(k) * h;
    system.setNoiseStep(k);
    system.derivative(t, y, k1);
    if (!k1.allFinite() || !y.allFinite()) {
      recorder.abort("state became non-finite at t = " + std::to_string(t) + " s; run stopped");
      break;
    }
    // Observe at t_k (the first stage of the step is the derivative there).
    system.observeTruth(t, y);
    run.minDamping = std::min(run.minDamping, system.damping());
    run.maxDamping = std::max(run.maxDamping, system.damping());
    recorder.observe(k, k == steps, y.head(n), system.jointRate(), system.taskValue(), system.desired(),
                     system.error());
    if ((k % 20) == 0) {
      const Eigen::JacobiSVD<Matrix> svd(system.taskJacobian());
      run.minSmallestSingularValue = std::min(run.minSmallestSingularValue, svd.singularValues().minCoeff());
    }
    if (k == steps) break;

    if (options.integrator == ClosedLoopIntegrator::rk4) {
      stage = y + 0.5 * h * k1;
      system.derivative(t + 0.5 * h, stage, k2);
      stage = y + 0.5 * h * k2;
      system.derivative(t + 0.5 * h, stage, k3);
      stage = y + h * k3;
      system.derivative(t + h, stage, k4);
      y += (h / 6.0) * (k1 + 2 * k2 + 2 * k3 + k4);
    } else {
      // ROS2 (Verwer et al. 1999): (I − γhA) k1 = f(t, y), (I − γhA) k2 = f(t + h, y + h k1) − 2 k1,
      // y+ = y + 3/2 h k1 + 1/2 h k2; second order for any A, L-stable. A by forward differences.
      for (int j = 0; j < size; ++j) {
        const double delta = 1e-7 * (1.0 + std::abs(y[j]));
        stage = y;
        stage[j] += delta;
        system.derivative(t, stage, k4);
        stateJacobian.col(j) = (k4 - k1) / delta;
      }
      iteration = -gamma * h * stateJacobian;
      iteration.diagonal().array() += 1.0;
      lu.compute(iteration);
      k2 = lu.solve(k1);  // k2 holds the first Rosenbrock stage
      stage = y + h * k2;
      system.derivative(t + h, stage, k3);
      k3 -= 2.0 * k2;
      k4 = lu.solve(k3);
      y += 1.5 * h * k2 + 0.5 * h * k4;
    }
  }
  if (!usesDlsMap(options.method) || !(run.minDamping <= run.maxDamping)) {
    run.minDamping = run.maxDamping = std::numeric_limits<double>::quiet_NaN();
  }
  return recorder.finish();
}

}  // namespace armlab
