#pragma once
// Scenario → Simulator → Recording (style.md §4). Fixed-step RK4 or semi-implicit Euler on t_k = k·dt, or adaptive
// Dormand–Prince 5(4) between the same output instants; the controller evaluated at every integrator stage
// (continuous) or at its own period and held (sampled). Divergence is detected every step and stops the run with a
// message.
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "armlab/control/controller.hpp"
#include "armlab/estimation/state_estimator.hpp"
#include "armlab/model/dynamics_model.hpp"
#include "armlab/perturbation/disturbance.hpp"
#include "armlab/sim/recording.hpp"
#include "armlab/trajectory/trajectory.hpp"

namespace armlab {

/// RK4 (fourth order, four stages per step), Dormand–Prince 5(4) (adaptive substeps), or semi-implicit Euler (first
/// order, one stage per step: q̇ₖ₊₁ = q̇ₖ + dt q̈ₖ, qₖ₊₁ = qₖ + dt q̇ₖ₊₁ — MuJoCo's default integrator, with the law
/// evaluated once per step as a digital controller at the step's rate). Euler is not symplectic here: the kinetic
/// energy q̇ᵀM(q)q̇/2 depends on q, so in (q, q̇) the method is not the symplectic Euler of a separable Hamiltonian;
/// the frictionless 2-link arm swinging from (0.3, 0.5) rad loses 4.4 J of 105 J in 5 s at 1 ms (RK4: 7e-7 J).
enum class IntegratorScheme { RungeKutta4, DormandPrince45, SemiImplicitEuler };
inline constexpr IntegratorScheme kIntegratorSchemes[] = {
    IntegratorScheme::RungeKutta4, IntegratorScheme::DormandPrince45, IntegratorScheme::SemiImplicitEuler};
/// The scenario key of a scheme ("rk4", "dopri45", "semi_implicit_euler"), the scheme of a key (nullopt if none),
/// and its name for people ("RK4", "Dormand–Prince 4(5)", "semi-implicit Euler").
const char* integratorKey(IntegratorScheme scheme);
std::optional<IntegratorScheme> integratorFromKey(std::string_view key);
const char* integratorName(IntegratorScheme scheme);
enum class ControllerMode { Continuous, Sampled };

/// Plain integrator settings (Drake simulator_config.h).
struct SimulatorConfig {
  IntegratorScheme scheme = IntegratorScheme::RungeKutta4;
  double step = 1e-3;        ///< output step dt (s), RK4's and Euler's step too; 1 kHz default
  double duration = 10.0;    ///< end time (s)
  ControllerMode controllerMode = ControllerMode::Continuous;
  double controlPeriod = 1e-3;  ///< sampled mode: period (s), a whole multiple of `step`
  double relativeTolerance = 1e-7;  ///< Dormand–Prince
  double absoluteTolerance = 1e-9;  ///< Dormand–Prince
  double minimumStep = 1e-12;       ///< Dormand–Prince: below this the run stops with a message
  double stateBound = 1e4;   ///< |q|, |q̇| or |controller state| above this → diverged
  int recordEvery = 1;       ///< record one row every k steps (1: every step)
};

enum class SimulationStatus { Running, Finished, Diverged, Failed };
const char* toString(SimulationStatus status);

/// Everything a run needs; built from a Scenario by buildSimulation() or by hand in tests.
struct SimulationSetup {
  std::unique_ptr<DynamicsModel> nominal;            ///< what the controller sees
  std::unique_ptr<DynamicsModel> plant;              ///< the perturbed arm that is integrated
  std::unique_ptr<DynamicsModel> plantWithPayload;   ///< optional: replaces `plant` from payloadTime on
  double payloadTime = 0.0;
  std::unique_ptr<Controller> controller;
  std::unique_ptr<Trajectory> trajectory;
  std::unique_ptr<Disturbance> disturbance;          ///< optional
  UniformNoise positionNoise;                        ///< C12: on measured q, one sample per control step
  UniformNoise velocityNoise;                        ///< off by default
  /// optional: between the measured q and the controller, updated once per control period (issue 15); the
  /// controller then reads its (q̂, q̂̇). nullptr: the controller reads the measurement, at no cost.
  std::unique_ptr<StateEstimator> estimator;
  Vector initialPosition;                            ///< q(0), n
  Vector initialVelocity;                            ///< q̇(0), n
  SimulatorConfig config;
};

class Simulator {
 public:
  /// Validates sizes and settings (throws InputError naming the problem) and records the initial row.
  explicit Simulator(SimulationSetup setup);
  // Not copyable or movable: the plant's and the controller's arguments are Eigen::Refs bound to this object's
  // vectors (below); hold a Simulator by std::unique_ptr to pass it on.
  Simulator(const Simulator&) = delete;
  Simulator& operator=(const Simulator&) = delete;

  /// Advances one output step dt. Returns Running, Finished (t reached duration) or Diverged/Failed.
  SimulationStatus step();
  /// Steps until time ≥ t (within dt/2) or the run ends.
  SimulationStatus advanceTo(double t);
  /// Runs to the configured duration.
  SimulationStatus run();

  SimulationStatus status() const { return status_; }
  /// Why the run stopped, e.g. "diverged at t = 1.234 s: joint 2 velocity 1.2e4 rad/s exceeds the bound 1e4".
  const std::string& message() const { return message_; }
  double time() const { return static_cast<double>(stepIndex_) * setup_.config.step; }
  std::int64_t stepIndex() const { return stepIndex_; }
  std::int64_t totalSteps() const { return totalSteps_; }

  /// The controller of this run: change its parameters between steps (GUI sliders).
  Controller& controller() { return *setup_.controller; }
  const Recording& recording() const { return recording_; }
  Recording& recording() { return recording_; }
  const SimulationSetup& setup() const { return setup_; }

  // The state where the run stands, as views of the integrated state (no copies per step). After a diverged or
  // failed step: where it stopped.
  Eigen::VectorBlock<const Vector> position() const { return x_.head(n_); }
  Eigen::VectorBlock<const Vector> velocity() const { return x_.segment(n_, n_); }
  Eigen::VectorBlock<const Vector> controllerState() const { return x_.tail(nc_); }
  /// Desired state at the current time (between steps the integrator's last sample is q_d(t), t = time()).
  const TrajectorySample& desired() const { return desired_; }
  /// Torque applied over the last step (the value recorded at its start).
  const Vector& lastTorque() const { return torqueRecorded_; }

 private:
  // Derivative of the augmented state [q; q̇; x_c] at time t (the controller is evaluated here in continuous mode).
  // `halfStep` ≥ 0 says t = halfStep·dt/2, a point of the fixed-step grid (RK4 stages, sampled control); −1 an
  // arbitrary time (Dormand–Prince stages).
  void derivative(double t, std::int64_t halfStep, const Vector& x, Vector& dx, bool evaluateController);
  void measure(const Vector& x);
  bool feedbackIsNoisy() const;
  void desiredAt(double t, std::int64_t halfStep) {
    if (halfStep >= 0) {
      if (halfStep == desiredHalfStep_) return;  // desired_ holds it: three of five RK4 asks
      // RK4 evaluates at t, t + h/2 (twice) and t + h, and t + h starts the next step: on that grid the sampler
      // remembers the last points and advances sums of sines by rotation (trajectory.hpp).
      desiredOnGrid_->sample(halfStep, desired_);
      desiredHalfStep_ = halfStep;
      return;
    }
    sampleDesiredOffGrid(t);
  }
  void sampleDesiredOffGrid(double t);
  // τ_d(t) into disturbance_. A disturbance is a function of t alone (disturbance.hpp), so the value at the time
  // last asked for is kept: RK4's two midpoint stages share their t, and a step's last stage is the next step's
  // first whenever k·dt + dt rounds to (k + 1)·dt — half of the libm sin calls of (4.59) and C11, results unchanged.
  void disturbanceAt(double t) {
    if (t == disturbanceTime_) return;
    setup_.disturbance->evaluate(t, disturbance_);
    disturbanceTime_ = t;
  }
  void evaluateController(double t, std::int64_t halfStep, const Vector& x, Vector& torque,
                          Vector& controllerDerivative) {
    desiredAt(t, halfStep);
    if (setup_.estimator) {
      evaluateControllerOnEstimate(t, x, torque, controllerDerivative);
      return;
    }
    // The bound input of x: noise-free, the controller reads the state itself (no copy into the measured vectors);
    // with noise, the measured vectors, refreshed here.
    if (noisyFeedback_) measure(x);
    ControlInput& input = *controlInputs_[integratorVectorIndex(x)];
    input.time = t;
    setup_.controller->compute(input, torque, controllerDerivative);
  }
  void evaluateControllerOnEstimate(double t, const Vector& x, Vector& torque, Vector& controllerDerivative);
  void recordRow(double t);
  // One control period of the estimator: y_k = q(t_k) + v_k, the torque held over the period before.
  void updateEstimator();
  void sampleNoise(std::uint64_t k);
  // False (with message_ set) if the state or the recorded torque has diverged. The test is inline, a few compares
  // per step; the message is built out of line.
  bool checkDivergence(double t, bool stateAlreadyChecked = false) {
    return withinBounds(stateAlreadyChecked) || explainDivergence(t);
  }
  // Every state within the bound and every torque finite (NaN fails both comparisons).
  bool withinBounds(bool stateAlreadyChecked) const {
    const double bound = setup_.config.stateBound;
    bool healthy = true;
    if (!stateAlreadyChecked)
      for (const double* x = x_.data(), *end = x + x_.size(); x != end; ++x) healthy &= std::abs(*x) <= bound;
    for (const double* tau = torqueRecorded_.data(), *end = tau + n_; tau != end; ++tau) healthy &= std::isfinite(*tau);
    return healthy;
  }
  // The first value out of bounds into message_; returns false (true only if every value is within bounds).
  [[gnu::cold]] bool explainDivergence(double t);
  void integrateRk4(double t0, double dt, std::int64_t k, bool firstStageReady);
  void integrateSemiImplicitEuler(double t0, double dt, std::int64_t k, bool derivativeReady);
  bool integrateDormandPrince(double t0, double t1);
  const DynamicsModel& activePlant(double t) const {
    return setup_.plantWithPayload && t >= setup_.payloadTime ? *setup_.plantWithPayload : *setup_.plant;
  }

  SimulationSetup setup_;
  int n_ = 0;
  int nc_ = 0;
  Recording recording_;
  SimulationStatus status_ = SimulationStatus::Running;
  std::string message_;
  std::int64_t stepIndex_ = 0;
  std::int64_t totalSteps_ = 0;
  int stepsPerControl_ = 1;

  Vector x_;                 // [q; q̇; x_c]
  Vector measuredQ_, measuredQd_, noiseQ_, noiseQd_;
  TrajectorySample desired_;
  Vector torque_, heldTorque_, heldControllerDerivative_, controllerDerivative_, disturbance_, netTorque_;
  Vector torqueRecorded_;
  Vector appliedTorque_;  // the estimator's input in continuous RK4 mode: RK4's mean torque over the last step
  DynamicsData plantData_;
  Vector k1_, k2_, k3_, k4_, k5_, k6_, k7_, xStage_, xNew_, xError_;
  double adaptiveStep_ = 0.0;
  // activePlant(t) at the step's start, fixed over its stages: the payload switches at step boundaries.
  const DynamicsModel* stagePlant_ = nullptr;
  Vector internals_, estimatorValues_;  // the recorded controller internals and estimator columns of a row
  int estimatorColumns_ = 0;
  bool estimatorStarted_ = false;
  struct CachedSample {
    bool valid = false;
    double time = 0.0;
    TrajectorySample sample;
  };
  CachedSample desiredCache_[2];  // off-grid times (Dormand–Prince)
  int nextCacheSlot_ = 0;
  std::unique_ptr<TrajectoryGridSampler> desiredOnGrid_;  // on the half-step grid k·dt/2
  std::int64_t desiredHalfStep_ = -1;                     // the grid point desired_ holds, or −1
  bool noisyFeedback_ = false;
  double disturbanceTime_ = std::numeric_limits<double>::quiet_NaN();  // the t of disturbance_ (NaN: none yet)
  // The plant's arguments as Eigen::Refs bound once to the state vectors the integrator passes (x_, xStage_, xNew_,
  // whose storage never moves after the constructor) and to the torque vectors: a Ref made per call costs its
  // construction and a free() of its unused internal copy at the end (three per RK4 stage, bench/core callgrind).
  struct PlantArguments {
    PlantArguments(const Vector& x, int n) : position(x.head(n)), velocity(x.segment(n, n)) {}
    Eigen::Ref<const Vector> position, velocity;
  };
  std::optional<PlantArguments> plantArguments_[3];  // of x_, xStage_, xNew_
  std::optional<Eigen::Ref<const Vector>> torqueArgument_, heldTorqueArgument_, netTorqueArgument_;
  // The controller's inputs, bound the same way: for each of x_, xStage_, xNew_ its q and q̇ (noise-free feedback)
  // or the measured vectors (C12 noise), and its controller state; only the time is set per call. Three Refs made
  // per stage cost their construction and three free()s (issue 16's perf profile: 1.6 % of a CTC run in free()).
  // With an estimator the input is made per call from the estimate's vectors, which the simulator does not own.
  std::optional<ControlInput> controlInputs_[3];
  static constexpr int kIntegratorVectors = 3;
  int integratorVectorIndex(const Vector& x) const { return &x == &x_ ? 0 : &x == &xStage_ ? 1 : 2; }
  const PlantArguments& plantArgumentsOf(const Vector& x) const { return *plantArguments_[integratorVectorIndex(x)]; }
};

}  // namespace armlab
