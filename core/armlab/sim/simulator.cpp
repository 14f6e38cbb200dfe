#include "armlab/sim/simulator.hpp"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <sstream>

#include "armlab/model/serial_chain_dynamics.hpp"
#include "armlab/util/error.hpp"

namespace armlab {

const char* toString(SimulationStatus status) {
  switch (status) {
    case SimulationStatus::Running: return "running";
    case SimulationStatus::Finished: return "finished";
    case SimulationStatus::Diverged: return "diverged";
    case SimulationStatus::Failed: return "failed";
  }
  return "unknown";
}

const char* integratorKey(IntegratorScheme scheme) {
  switch (scheme) {
    case IntegratorScheme::RungeKutta4: return "rk4";
    case IntegratorScheme::DormandPrince45: return "dopri45";
    case IntegratorScheme::SemiImplicitEuler: return "semi_implicit_euler";
  }
  return "unknown";
}

std::optional<IntegratorScheme> integratorFromKey(std::string_view key) {
  for (const IntegratorScheme scheme : kIntegratorSchemes)
    if (key == integratorKey(scheme)) return scheme;
  return std::nullopt;
}

const char* integratorName(IntegratorScheme scheme) {
  switch (scheme) {
    case IntegratorScheme::RungeKutta4: return "RK4";
    case IntegratorScheme::DormandPrince45: return "Dormand–Prince 4(5)";
    case IntegratorScheme::SemiImplicitEuler: return "semi-implicit Euler";
  }
  return "unknown";
}

namespace {

// Dormand–Prince 5(4) tableau (Hairer, Nørsett & Wanner, Table II.5.2).
constexpr double c2 = 1.0 / 5, c3 = 3.0 / 10, c4 = 4.0 / 5, c5 = 8.0 / 9;
constexpr double a21 = 1.0 / 5;
constexpr double a31 = 3.0 / 40, a32 = 9.0 / 40;
constexpr double a41 = 44.0 / 45, a42 = -56.0 / 15, a43 = 32.0 / 9;
constexpr double a51 = 19372.0 / 6561, a52 = -25360.0 / 2187, a53 = 64448.0 / 6561, a54 = -212.0 / 729;
constexpr double a61 = 9017.0 / 3168, a62 = -355.0 / 33, a63 = 46732.0 / 5247, a64 = 49.0 / 176,
                 a65 = -5103.0 / 18656;
constexpr double b1 = 35.0 / 384, b3 = 500.0 / 1113, b4 = 125.0 / 192, b5 = -2187.0 / 6784, b6 = 11.0 / 84;
// Error coefficients b − b̂ (5th minus 4th order).
constexpr double e1 = 71.0 / 57600, e3 = -71.0 / 16695, e4 = 71.0 / 1920, e5 = -17253.0 / 339200, e6 = 22.0 / 525,
                 e7 = -1.0 / 40;
constexpr int kMaxSubstepsPerOutputStep = 200000;

std::string formatNumber(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

}  // namespace

Simulator::Simulator(SimulationSetup setup) : setup_(std::move(setup)) {
  const SimulatorConfig& config = setup_.config;
  require(setup_.nominal && setup_.plant && setup_.controller && setup_.trajectory,
          "simulation: nominal model, plant, controller and trajectory are all required");
  n_ = setup_.plant->dof();
  require(setup_.nominal->dof() == n_, "simulation: the nominal model and the plant have different joint counts");
  require(setup_.trajectory->dof() == n_, "simulation: the trajectory has " +
                                              std::to_string(setup_.trajectory->dof()) + " joints, the robot " +
                                              std::to_string(n_));
  require(setup_.controller->dof() == n_, "simulation: the controller was made for a different joint count");
  require(!setup_.plantWithPayload || setup_.plantWithPayload->dof() == n_,
          "simulation: the payload plant has a different joint count");
  require(std::isfinite(config.step) && config.step > 0.0, "simulation: step must be > 0 (got " +
                                                               formatNumber(config.step) + ")");
  require(std::isfinite(config.duration) && config.duration > 0.0,
          "simulation: duration must be > 0 (got " + formatNumber(config.duration) + ")");
  require(config.duration / config.step <= 1e9, "simulation: duration/step exceeds 1e9 steps");
  require(std::isfinite(config.stateBound) && config.stateBound > 0.0, "simulation: state_bound must be > 0");
  require(config.recordEvery >= 1, "simulation: record_every must be >= 1");
  if (config.controllerMode == ControllerMode::Sampled) {
    require(std::isfinite(config.controlPeriod) && config.controlPeriod > 0.0,
            "simulation: control_period must be > 0");
    const double ratio = config.controlPeriod / config.step;
    stepsPerControl_ = static_cast<int>(std::lround(ratio));
    require(stepsPerControl_ >= 1 && std::abs(ratio - stepsPerControl_) < 1e-9 * std::max(1.0, ratio),
            "simulation: control_period must be a whole multiple of step");
  }
  if (config.scheme == IntegratorScheme::DormandPrince45) {
    require(config.relativeTolerance > 0.0 && config.absoluteTolerance > 0.0,
            "simulation: tolerances must be > 0");
    require(config.minimumStep > 0.0, "simulation: minimum_step must be > 0");
  }
  require(setup_.initialPosition.size() == n_ && setup_.initialVelocity.size() == n_,
          "simulation: the initial condition must have one value per joint");
  require(setup_.initialPosition.allFinite() && setup_.initialVelocity.allFinite(),
          "simulation: the initial condition must be finite");

  setup_.controller->reset(*setup_.nominal);
  nc_ = setup_.controller->stateSize();
  totalSteps_ = static_cast<std::int64_t>(std::llround(config.duration / config.step));
  if (totalSteps_ < 1) totalSteps_ = 1;

  x_.setZero(2 * n_ + nc_);
  x_.head(n_) = setup_.initialPosition;
  x_.segment(n_, n_) = setup_.initialVelocity;
  setup_.controller->initialState(x_.tail(nc_));
  measuredQ_.setZero(n_);
  measuredQd_.setZero(n_);
  noiseQ_.setZero(n_);
  noiseQd_.setZero(n_);
  desired_ = TrajectorySample(n_);
  torque_.setZero(n_);
  heldTorque_.setZero(n_);
  torqueRecorded_.setZero(n_);
  appliedTorque_.setZero(n_);
  heldControllerDerivative_.setZero(nc_);
  controllerDerivative_.setZero(nc_);
  disturbance_.setZero(n_);
  netTorque_.setZero(n_);
  plantData_.resize(n_);
  for (Vector* v : {&k1_, &k2_, &k3_, &k4_, &k5_, &k6_, &k7_, &xStage_, &xNew_, &xError_}) v->setZero(x_.size());
  adaptiveStep_ = config.step;
  plantArguments_[0].emplace(x_, n_);
  plantArguments_[1].emplace(xStage_, n_);
  plantArguments_[2].emplace(xNew_, n_);
  torqueArgument_.emplace(torque_);
  heldTorqueArgument_.emplace(heldTorque_);
  netTorqueArgument_.emplace(netTorque_);
  stagePlant_ = setup_.plant.get();

  auto internalNames = setup_.controller->internalNames();
  internals_.setZero(static_cast<Eigen::Index>(internalNames.size()));
  std::vector<bool> prismatic(static_cast<std::size_t>(n_), false);
  if (const auto* chain = dynamic_cast<const SerialChainDynamics*>(setup_.plant.get()))
    for (int j = 0; j < n_ && j < chain->dof(); ++j) prismatic[static_cast<std::size_t>(j)] = chain->chain().joint(j).type == JointType::prismatic;
  if (setup_.estimator) {
    // Encoders measure position: the estimator reads q only, so velocity noise would silently do nothing.
    require(setup_.velocityNoise.amplitude() == 0.0,
            "scenario: perturbations.noise.velocity must be 0 with an estimator (it measures joint positions only)");
    const double period = config.controllerMode == ControllerMode::Sampled ? config.controlPeriod : config.step;
    setup_.estimator->reset(*setup_.nominal, period);
    // Its columns follow the controller's internals, so the charts' pickers and the CSV offer them unchanged.
    const auto estimatorNames = setup_.estimator->recordedNames(prismatic);
    estimatorColumns_ = static_cast<int>(estimatorNames.size());
    internalNames.insert(internalNames.end(), estimatorNames.begin(), estimatorNames.end());
  }
  recording_.configure(n_, internalNames, prismatic);
  estimatorValues_.setZero(estimatorColumns_);
  // Reserve the whole run up to 2^20 rows (8 MiB a column); longer runs (the workbench allows 1e5 s) grow by
  // doubling instead of asking for gigabytes up front.
  constexpr std::int64_t kReservedRowsAtMost = std::int64_t{1} << 20;
  recording_.reserve(static_cast<std::size_t>(std::min(totalSteps_ / config.recordEvery + 2, kReservedRowsAtMost)));
  desiredOnGrid_ = setup_.trajectory->gridSampler(0.5 * config.step);
  noisyFeedback_ = feedbackIsNoisy();
  const Vector* integratorVectors[kIntegratorVectors] = {&x_, &xStage_, &xNew_};
  for (int i = 0; i < kIntegratorVectors; ++i) {
    const Vector& x = *integratorVectors[i];
    // Braced, then copied in: clang before 16 has no parenthesised aggregate initialisation (P0960), which
    // emplace(args...) needs. The Refs map the vectors directly, so the copy points at the same data.
    if (noisyFeedback_)
      controlInputs_[i].emplace(ControlInput{0.0, measuredQ_, measuredQd_, desired_, x.tail(nc_)});
    else
      controlInputs_[i].emplace(ControlInput{0.0, x.head(n_), x.segment(n_, n_), desired_, x.tail(nc_)});
  }
  // desired() before the first step; the first step samples q_d(0) afresh on the grid (desiredHalfStep_ = −1).
  setup_.trajectory->evaluate(0.0, desired_);
}

void Simulator::measure(const Vector& x) {
  // C12: measurement noise sits in the feedback path only; the sample is held over the integrator's stages.
  // Assigned in place (same size): the bound controlInputs_ read these vectors' storage.
  measuredQ_ = x.head(n_) + noiseQ_;
  measuredQd_ = x.segment(n_, n_) + noiseQd_;
}

bool Simulator::feedbackIsNoisy() const {
  return setup_.positionNoise.amplitude() != 0.0 || setup_.velocityNoise.amplitude() != 0.0;
}

void Simulator::sampleDesiredOffGrid(double t) {
  desiredHalfStep_ = -1;
  // Dormand–Prince's last stage is the next substep's first: remembering two samples saves re-evaluations.
  for (auto& cached : desiredCache_) {
    if (cached.valid && cached.time == t) {
      desired_ = cached.sample;
      return;
    }
  }
  setup_.trajectory->evaluate(t, desired_);
  auto& slot = desiredCache_[nextCacheSlot_];
  nextCacheSlot_ ^= 1;
  slot.valid = true;
  slot.time = t;
  slot.sample = desired_;
}

void Simulator::evaluateControllerOnEstimate(double t, const Vector& x, Vector& torque, Vector& controllerDerivative) {
  // The estimate of the last control instant, held over the integrator's stages like a noise sample.
  const ControlInput input{t, setup_.estimator->position(), setup_.estimator->velocity(), desired_, x.tail(nc_)};
  setup_.controller->compute(input, torque, controllerDerivative);
}

namespace {
// The integrator's vectors hold a handful of entries (6 for the 2-link arm with an adaptive controller): a plain
// loop costs a few instructions per entry, where a dynamic-size Eigen expression spends tens on size checks and
// packet peeling (bench/core, callgrind).

// out[0, size) = source[0, size), into a vector already of that size.
inline void copyEntries(const double* source, Eigen::Index size, Vector& out) {
  double* po = out.data();
  for (Eigen::Index i = 0; i < size; ++i) po[i] = source[i];
}

// out = a + h·b, all of a's size.
inline void addScaled(const Vector& a, double h, const Vector& b, Vector& out) {
  const double* pa = a.data();
  const double* pb = b.data();
  double* po = out.data();
  for (Eigen::Index i = 0, size = a.size(); i < size; ++i) po[i] = pa[i] + h * pb[i];
}
}  // namespace

void Simulator::derivative(double t, std::int64_t halfStep, const Vector& x, Vector& dx, bool continuousController) {
  double* d = dx.data();
  const double* xv = x.data();
  // The torque over this stage: the law's, or in sampled mode the held one, read in place (no copy per stage).
  const Vector* torque = &heldTorque_;
  const Eigen::Ref<const Vector>* applied = &*heldTorqueArgument_;
  if (continuousController) {
    evaluateController(t, halfStep, x, torque_, controllerDerivative_);
    for (int i = 0; i < nc_; ++i) d[2 * n_ + i] = controllerDerivative_[i];
    torque = &torque_;
    applied = &*torqueArgument_;
  } else {
    for (int i = 0; i < nc_; ++i) d[2 * n_ + i] = 0.0;
  }
  if (setup_.disturbance) {
    disturbanceAt(t);
    for (int j = 0; j < n_; ++j) netTorque_[j] = (*torque)[j] - disturbance_[j];  // (2.20): τ_d on the left side
    applied = &*netTorqueArgument_;
  }
  const PlantArguments& state = plantArgumentsOf(x);
  stagePlant_->forwardDynamics(state.position, state.velocity, *applied, plantData_);
  const double* acceleration = plantData_.acceleration.data();
  for (int j = 0; j < n_; ++j) {
    d[j] = xv[n_ + j];
    d[n_ + j] = acceleration[j];
  }
}

void Simulator::integrateRk4(double t0, double dt, std::int64_t k, bool firstStageReady) {
  const bool continuous = setup_.config.controllerMode == ControllerMode::Continuous;
  if (!firstStageReady) derivative(t0, 2 * k, x_, k1_, continuous);
  // With an estimator in continuous mode the law is evaluated at every stage, so the torque varies over the step:
  // the estimator's input is RK4's weighted mean (τ₁ + 2τ₂ + 2τ₃ + τ₄)/6 (holding τ₁ left the EKF a velocity
  // error of 1e-3 rad/s on 1 rad/s sines from kd·Δq̇_d alone).
  const bool averageTorque = continuous && setup_.estimator;
  if (averageTorque) copyEntries(torque_.data(), n_, appliedTorque_);
  // After derivative() the velocity entries of its k are the plant's q̈, still in plantData_: stages 3 and 4 and the
  // update read them from there (the same values) rather than from the copy just stored into k, one store-to-load
  // forwarding less per stage on the run's chain of dependent operations (issue 16). Stage 2 reads k1, which step()
  // may have evaluated before other work.
  const double* acceleration = plantData_.acceleration.data();
  auto stageAfter = [&](double h, const Vector& stageDerivative) {
    const double* x = x_.data();
    const double* d = stageDerivative.data();
    double* out = xStage_.data();
    for (int j = 0; j < n_; ++j) out[j] = x[j] + h * d[j];
    for (int j = n_; j < 2 * n_; ++j) out[j] = x[j] + h * acceleration[j - n_];
    for (Eigen::Index i = 2 * n_, size = x_.size(); i < size; ++i) out[i] = x[i] + h * d[i];
  };
  addScaled(x_, 0.5 * dt, k1_, xStage_);
  derivative(t0 + 0.5 * dt, 2 * k + 1, xStage_, k2_, continuous);
  if (averageTorque) addScaled(appliedTorque_, 2.0, torque_, appliedTorque_);
  stageAfter(0.5 * dt, k2_);
  derivative(t0 + 0.5 * dt, 2 * k + 1, xStage_, k3_, continuous);
  if (averageTorque) addScaled(appliedTorque_, 2.0, torque_, appliedTorque_);
  stageAfter(dt, k3_);
  derivative(t0 + dt, 2 * k + 2, xStage_, k4_, continuous);
  if (averageTorque) {
    addScaled(appliedTorque_, 1.0, torque_, appliedTorque_);
    appliedTorque_ *= 1.0 / 6.0;
  }
  const double sixth = dt / 6.0;
  double* x = x_.data();
  for (int j = 0; j < n_; ++j) x[j] += sixth * (k1_[j] + 2.0 * k2_[j] + 2.0 * k3_[j] + k4_[j]);
  for (int j = n_; j < 2 * n_; ++j) x[j] += sixth * (k1_[j] + 2.0 * k2_[j] + 2.0 * k3_[j] + acceleration[j - n_]);
  for (Eigen::Index i = 2 * n_, size = x_.size(); i < size; ++i)
    x[i] += sixth * (k1_[i] + 2.0 * k2_[i] + 2.0 * k3_[i] + k4_[i]);
}

void Simulator::integrateSemiImplicitEuler(double t0, double dt, std::int64_t k, bool derivativeReady) {
  // One stage at (t_k, x_k): the law (continuous mode) and the plant's q̈ there; then the velocity first and the
  // position with the new velocity (MuJoCo's mjINT_EULER without its implicit damping term), the controller's own
  // state by forward Euler.
  if (!derivativeReady) derivative(t0, 2 * k, x_, k1_, setup_.config.controllerMode == ControllerMode::Continuous);
  double* x = x_.data();
  const double* d = k1_.data();
  for (int j = 0; j < n_; ++j) {
    x[n_ + j] += dt * d[n_ + j];
    x[j] += dt * x[n_ + j];
  }
  for (Eigen::Index i = 2 * n_, size = x_.size(); i < size; ++i) x[i] += dt * d[i];
}

bool Simulator::integrateDormandPrince(double t0, double t1) {
  const SimulatorConfig& config = setup_.config;
  const bool continuous = config.controllerMode == ControllerMode::Continuous;
  double t = t0;
  double h = std::min(adaptiveStep_, t1 - t0);
  int substeps = 0;
  while (t < t1 - 1e-15 * std::max(1.0, std::abs(t1))) {
    if (++substeps > kMaxSubstepsPerOutputStep) {
      message_ = "failed at t = " + formatNumber(t) + " s: the adaptive integrator needed more than " +
                 std::to_string(kMaxSubstepsPerOutputStep) +
                 " substeps in one output step (discontinuous control such as sign()? use rk4)";
      return false;
    }
    const bool last = t + h >= t1;
    if (last) h = t1 - t;
    derivative(t, -1, x_, k1_, continuous);
    xStage_ = x_ + h * (a21 * k1_);
    derivative(t + c2 * h, -1, xStage_, k2_, continuous);
    xStage_ = x_ + h * (a31 * k1_ + a32 * k2_);
    derivative(t + c3 * h, -1, xStage_, k3_, continuous);
    xStage_ = x_ + h * (a41 * k1_ + a42 * k2_ + a43 * k3_);
    derivative(t + c4 * h, -1, xStage_, k4_, continuous);
    xStage_ = x_ + h * (a51 * k1_ + a52 * k2_ + a53 * k3_ + a54 * k4_);
    derivative(t + c5 * h, -1, xStage_, k5_, continuous);
    xStage_ = x_ + h * (a61 * k1_ + a62 * k2_ + a63 * k3_ + a64 * k4_ + a65 * k5_);
    derivative(t + h, -1, xStage_, k6_, continuous);
    xNew_ = x_ + h * (b1 * k1_ + b3 * k3_ + b4 * k4_ + b5 * k5_ + b6 * k6_);
    derivative(t + h, -1, xNew_, k7_, continuous);
    xError_ = h * (e1 * k1_ + e3 * k3_ + e4 * k4_ + e5 * k5_ + e6 * k6_ + e7 * k7_);
    double errorNorm = 0.0;
    for (Eigen::Index i = 0; i < x_.size(); ++i) {
      const double scale =
          config.absoluteTolerance + config.relativeTolerance * std::max(std::abs(x_[i]), std::abs(xNew_[i]));
      errorNorm = std::max(errorNorm, std::abs(xError_[i]) / scale);
    }
    if (!std::isfinite(errorNorm)) errorNorm = 1e10;
    const double factor = errorNorm == 0.0 ? 5.0 : std::clamp(0.9 * std::pow(errorNorm, -0.2), 0.2, 5.0);
    if (errorNorm <= 1.0) {
      t = last ? t1 : t + h;
      x_ = xNew_;
      if (!last) adaptiveStep_ = h * factor;
      h = std::min(h * factor, config.step);
    } else {
      h *= factor;
      if (h < config.minimumStep) {
        message_ = "failed at t = " + formatNumber(t) + " s: the adaptive step fell below minimum_step = " +
                   formatNumber(config.minimumStep) + " s";
        return false;
      }
    }
  }
  return true;
}

void Simulator::sampleNoise(std::uint64_t k) {
  const bool continuous = setup_.config.controllerMode == ControllerMode::Continuous;
  const std::uint64_t sampleIndex = continuous ? k : k / static_cast<std::uint64_t>(stepsPerControl_);
  for (int j = 0; j < n_; ++j) {
    noiseQ_[j] = setup_.positionNoise.sample(sampleIndex, static_cast<std::uint64_t>(j));
    noiseQd_[j] = setup_.velocityNoise.sample(sampleIndex, static_cast<std::uint64_t>(n_ + j));
  }
}

void Simulator::updateEstimator() {
  // y_k = q(t_k) + v_k (C12's sample of this control step); the input is the torque applied since the last update:
  // RK4's stage mean in continuous RK4 mode, the held torque in sampled mode, the step's first with Dormand–Prince.
  for (int j = 0; j < n_; ++j) measuredQ_[j] = x_[j] + noiseQ_[j];
  if (!estimatorStarted_) {
    setup_.estimator->initialize(measuredQ_);
    estimatorStarted_ = true;
  } else {
    const bool rk4Average = setup_.config.controllerMode == ControllerMode::Continuous &&
                            setup_.config.scheme == IntegratorScheme::RungeKutta4;
    setup_.estimator->update(measuredQ_, rk4Average ? appliedTorque_ : torqueRecorded_);
  }
}

void Simulator::recordRow(double t) {
  // Column by column in the standard layout (Recording::configure): t, then per joint q, dq, q_d, dq_d, e, de, tau,
  // tau_d; then the controller's internals and the estimator's columns. Each value goes straight into its column.
  Recording::RowAppender row = recording_.appendRow();
  row.add(t);
  for (int j = 0; j < n_; ++j) {
    const double q = x_[j], qd = x_[n_ + j], qDesired = desired_.position[j], qdDesired = desired_.velocity[j];
    row.add(q);
    row.add(qd);
    row.add(qDesired);
    row.add(qdDesired);
    // The recorded error is e = q_d − q for every controller (the hybrid's own e = q − q_d differs in sign only).
    row.add(qDesired - q);
    row.add(qdDesired - qd);
    row.add(torqueRecorded_[j]);
    row.add(disturbance_[j]);
  }
  if (internals_.size() > 0) {
    setup_.controller->internals(internals_);
    for (Eigen::Index i = 0; i < internals_.size(); ++i) row.add(internals_[i]);
  }
  if (estimatorColumns_ > 0) {
    setup_.estimator->recorded(x_.head(n_), x_.segment(n_, n_), estimatorValues_.data());
    for (int i = 0; i < estimatorColumns_; ++i) row.add(estimatorValues_[i]);
  }
  assert(row.written() == recording_.columnCount());
}

bool Simulator::explainDivergence(double t) {
  const double bound = setup_.config.stateBound;
  auto check = [&](double value, const std::string& what) {
    if (std::isfinite(value) && std::abs(value) <= bound) return true;
    message_ = "diverged at t = " + formatNumber(t) + " s: " + what + " = " + formatNumber(value) +
               (std::isfinite(value) ? " exceeds the bound " + formatNumber(bound) : " is not finite");
    return false;
  };
  for (int j = 0; j < n_; ++j) {
    if (!check(x_[j], "joint " + std::to_string(j + 1) + " position [rad]")) return false;
    if (!check(x_[n_ + j], "joint " + std::to_string(j + 1) + " velocity [rad/s]")) return false;
    // Torques are only required to be finite: large transient torques (e.g. a start from rest) are legitimate.
    if (!std::isfinite(torqueRecorded_[j])) {
      message_ = "diverged at t = " + formatNumber(t) + " s: joint " + std::to_string(j + 1) +
                 " torque [N·m] is not finite";
      return false;
    }
  }
  for (int i = 0; i < nc_; ++i)
    if (!check(x_[2 * n_ + i], "controller state " + std::to_string(i + 1))) return false;
  return true;
}

SimulationStatus Simulator::step() {
  if (status_ != SimulationStatus::Running) return status_;
  const SimulatorConfig& config = setup_.config;
  const double dt = config.step;
  const double t0 = time();
  stagePlant_ = &activePlant(t0);
  const auto k = static_cast<std::uint64_t>(stepIndex_);
  const bool continuous = config.controllerMode == ControllerMode::Continuous;

  // A control instant of a sampled controller (the division only when the period spans several steps).
  const bool controlInstant = !continuous && (stepsPerControl_ == 1 || stepIndex_ % stepsPerControl_ == 0);

  // One noise sample per control step (C12).
  if (noisyFeedback_) sampleNoise(k);
  if (setup_.estimator && (continuous || controlInstant)) updateEstimator();
  if (controlInstant) {
    // Sampled controller: evaluate, hold the torque for the period, update its state by forward Euler (a discrete
    // integrator at the control period).
    evaluateController(t0, 2 * stepIndex_, x_, heldTorque_, heldControllerDerivative_);
    x_.tail(nc_) += config.controlPeriod * heldControllerDerivative_;
  }

  // The recorded torque at t_k is the control law at (t_k, x_k), i.e. the first integrator stage (RK4's k₁, Euler's
  // only stage).
  const bool rk4 = config.scheme == IntegratorScheme::RungeKutta4;
  const bool euler = config.scheme == IntegratorScheme::SemiImplicitEuler;
  const bool fixedStep = rk4 || euler;
  if (continuous && fixedStep) {
    derivative(t0, 2 * stepIndex_, x_, k1_, true);
    copyEntries(torque_.data(), n_, torqueRecorded_);
  } else if (continuous) {
    evaluateController(t0, 2 * stepIndex_, x_, torqueRecorded_, controllerDerivative_);
  } else {
    copyEntries(heldTorque_.data(), n_, torqueRecorded_);
    desiredAt(t0, 2 * stepIndex_);
  }
  // The continuous fixed-step first stage has just evaluated τ_d(t0); the other paths have not.
  if (setup_.disturbance && !(continuous && fixedStep)) disturbanceAt(t0);
  // x_ is the state checked at the end of the previous step, unless a sampled controller has just updated its state:
  // then only the new torque needs checking.
  const bool stateUnchanged =
      stepIndex_ > 0 && (continuous || nc_ == 0 || !controlInstant);
  if (!checkDivergence(t0, stateUnchanged)) {
    status_ = SimulationStatus::Diverged;
    return status_;
  }
  if (config.recordEvery == 1 || stepIndex_ % config.recordEvery == 0) recordRow(t0);

  if (rk4) {
    integrateRk4(t0, dt, stepIndex_, continuous);
  } else if (euler) {
    integrateSemiImplicitEuler(t0, dt, stepIndex_, continuous);
  } else if (!integrateDormandPrince(t0, t0 + dt)) {
    status_ = SimulationStatus::Failed;
    return status_;
  }
  ++stepIndex_;
  const double t1 = time();
  desiredAt(t1, 2 * stepIndex_);

  if (!checkDivergence(t1)) {
    status_ = SimulationStatus::Diverged;
    return status_;
  }
  if (stepIndex_ >= totalSteps_) {
    // Final row at t_N, with the control law evaluated there.
    stagePlant_ = &activePlant(t1);
    if (setup_.estimator && (continuous || stepIndex_ % stepsPerControl_ == 0)) {
      if (noisyFeedback_) sampleNoise(static_cast<std::uint64_t>(stepIndex_));
      updateEstimator();
    }
    if (continuous) {
      evaluateController(t1, 2 * stepIndex_, x_, torqueRecorded_, controllerDerivative_);
    } else {
      desiredAt(t1, 2 * stepIndex_);
    }
    if (setup_.disturbance) disturbanceAt(t1);
    if (!checkDivergence(t1)) {
      status_ = SimulationStatus::Diverged;
      return status_;
    }
    recordRow(t1);
    status_ = SimulationStatus::Finished;
    message_ = "finished at t = " + formatNumber(t1) + " s";
  }
  return status_;
}

SimulationStatus Simulator::advanceTo(double t) {
  while (status_ == SimulationStatus::Running && time() < t - 0.5 * setup_.config.step) step();
  return status_;
}

SimulationStatus Simulator::run() {
  while (status_ == SimulationStatus::Running) step();
  return status_;
}

}  // namespace armlab
