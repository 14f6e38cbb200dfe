#include "armlab/ik/closed_loop_ik.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "armlab/util/error.hpp"

namespace armlab {

const char* toString(ClosedLoopMethod method) {
  switch (method) {
    case ClosedLoopMethod::fuzzy_pd: return "fuzzy_pd";
    case ClosedLoopMethod::dls: return "dls";
    case ClosedLoopMethod::pseudo_inverse: return "pseudo_inverse";
    case ClosedLoopMethod::smc_pd: return "smc_pd";
    case ClosedLoopMethod::novakovic: return "novakovic";
  }
  return "?";
}

std::vector<std::string> closedLoopMethodNames() { return {"fuzzy_pd", "dls", "pseudo_inverse", "smc_pd", "novakovic"}; }

ClosedLoopMethod closedLoopMethodFromString(const std::string& name) {
  for (ClosedLoopMethod method : {ClosedLoopMethod::fuzzy_pd, ClosedLoopMethod::dls, ClosedLoopMethod::pseudo_inverse,
                                  ClosedLoopMethod::smc_pd, ClosedLoopMethod::novakovic}) {
    if (name == toString(method)) return method;
  }
  throw InputError("unknown closed-loop IK method '" + name +
                   "' (known: fuzzy_pd, dls, pseudo_inverse, smc_pd, novakovic)");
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

/// The closed-loop right-hand side with its scratch, sized once (nothing allocates per evaluation).
class ClosedLoopSystem {
 public:
  ClosedLoopSystem(const KinematicChain& chain, const CartesianTrajectory& reference, const ClosedLoopOptions& options)
      : chain_(chain), reference_(reference), options_(options), axes_(reference.axes()), n_(chain.dof()),
        m_(reference.dimension()), data_(chain), fuzzy_(FuzzyPdInference::thesisTable31()) {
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

  /// dy/dt at (t, y). Leaves x_, xd_, error_, qDot_ and jacobian_ for the observer.
  void derivative(double t, const Vector& y, Vector& dy) {
    q_ = y.head(n_);
    reference_.evaluate(t, xd_, xdDot_, xdDdot_);
    taskCoordinates(chain_, axes_, q_, data_, x_, jacobian_);
    taskError();
    switch (options_.method) {
      case ClosedLoopMethod::fuzzy_pd: fuzzyRates(); break;
      case ClosedLoopMethod::dls: dlsRates(); break;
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

  const Vector& taskValue() const { return x_; }
  const Vector& desired() const { return xd_; }
  const Vector& error() const { return error_; }
  const Vector& jointRate() const { return qDot_; }
  const Matrix& taskJacobian() const { return jacobian_; }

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
    return options_.fuzzyKf * fuzzy_.evaluate(saturation(options_.fuzzyKe * error_[axis]),
                                              saturation(options_.fuzzyKd * errorDot));
  }

  void fuzzyRates() {
    updateDampedInverse();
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
    qDot_.noalias() = dampedInverse_ * command_;  // C5: q̇ = DLS(λ)·U
  }

  void dlsRates() {
    updateDampedInverse();
    command_ = xdDot_ + options_.clikGain * error_;
    qDot_.noalias() = dampedInverse_ * command_;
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
  Vector x_, xd_, xdDot_, xdDdot_, error_, errorDot_, command_, sliding_, qDot_, q_;
  Matrix jacobian_, shifted_, dampedInverse_, loopMatrix_;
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
  if (options.method == ClosedLoopMethod::fuzzy_pd) {
    require(options.integrator == ClosedLoopIntegrator::rk4,
            "fuzzy_pd integrates with rk4 only (its piecewise-linear inference has no useful Jacobian)");
  }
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
  Vector k1(size), k2(size), k3(size), k4(size), stage(size);
  Matrix stateJacobian(size, size), iteration(size, size);
  Eigen::PartialPivLU<Matrix> lu(size);
  const double gamma = 1.0 + 1.0 / std::sqrt(2.0);

  for (long k = 0; k <= steps; ++k) {
    const double t = options.startTime + static_cast<double>(k) * h;
    system.derivative(t, y, k1);
    if (!k1.allFinite() || !y.allFinite()) {
      recorder.abort("state became non-finite at t = " + std::to_string(t) + " s; run stopped");
      break;
    }
    // Observe at t_k (the first stage of the step is the derivative there).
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
  return recorder.finish();
}

}  // namespace armlab
