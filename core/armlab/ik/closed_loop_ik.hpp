#pragma once
// Closed-loop IK of thesis chapter 3: the IK problem restated as tracking control of a fictitious joint-space
// system, integrated through time along a Cartesian reference.
//
//   fuzzy_pd  (§3.2, C4, C5)  q̇ = J_DLS⁺ U (or Jᵀ U: fuzzyMapping),  U_i = kF · fuzzy(ke e_i, kd ė_i),  ė = ẋ_d − J q̇ (algebraic loop,
//                             solved within each evaluation), J_DLS⁺ = (JᵀJ + λ² I)⁻¹ Jᵀ, λ = 0.1.
//   dls       (2.17)           q̇ = J_DLS⁺ (ẋ_d + K e): the DLS comparator of §3.2.1, continuous-time, gain K.
//   pseudo_inverse (2.13, E5)  q̇ = J⁺ (ẋ_d + K e): the method whose joint rates blow up at singularities.
//   smc_pd    (3.29)–(3.34), C6 θ̈ = Jᵀ u,  u = kp e + kd ė + H sat(s/φ),  s = β e + ė.
//   novakovic (3.41)–(3.43)    θ̈ = ϑ Jᵀ S,  ϑ = (w + δ v) / D,  w = Sᵀ(α ė + ẍ_d − J̇ θ̇),  v = ½ SᵀS,  S = α e + ė,
//                              D = SᵀJJᵀS + ε² (3.46, Burton–Zinober) or max(SᵀJJᵀS, μ²) (3.48, Spong).
//   dls_nakamura (issue 15)    q̇ = Jᵀ(JJᵀ + λ²I)⁻¹ (ẋ_d + K e), λ = λ0 (1 − w/w0) for w < w0, else 0.
//   dls_fuzzy    (thesis §6.2) the same map with λ from the fuzzy rule of adaptive_damping.hpp (w, ‖e‖).
//   fuzzy_pd_t2  (§6.2)        fuzzy_pd with interval type-2 input sets (footprint δ) and Karnik–Mendel
//                              reduction (fuzzy.hpp); δ = 0 is fuzzy_pd bit for bit.
// Every method can see noise: uniform noise on the target (added to x_d) and on the measured joints (the loop
// computes x and J at q + n), one sample per integration step (SplitMix64, seeded); the recorded error and the
// metrics are always the true ones, x_d − FK(q).
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "armlab/ik/cartesian_trajectory.hpp"
#include "armlab/ik/fuzzy.hpp"
#include "armlab/kinematics/kinematic_chain.hpp"

namespace armlab {

enum class ClosedLoopMethod { fuzzy_pd, dls, pseudo_inverse, smc_pd, novakovic, dls_nakamura, dls_fuzzy, fuzzy_pd_t2 };
const char* toString(ClosedLoopMethod method);
/// Throws InputError listing the names if unknown.
ClosedLoopMethod closedLoopMethodFromString(const std::string& name);
std::vector<std::string> closedLoopMethodNames();

/// rk4: classic fixed step. rosenbrock2: linearly implicit, L-stable 2nd-order Rosenbrock (ROS2, γ = 1 + 1/√2)
/// with a finite-difference Jacobian, for the stiff SMC loop (C6: H/φ = 5·10⁴ needs dt ≈ 5 µs with RK4).
enum class ClosedLoopIntegrator { rk4, rosenbrock2 };
const char* toString(ClosedLoopIntegrator integrator);

enum class NovakovicDenominator { burton_zinober, spong };

/// The map from the fuzzy command U to joint rates in fuzzy_pd / fuzzy_pd_t2: dls, q̇ = J_DLS⁺ U (thesis C5, the
/// default), or transpose, q̇ = Jᵀ U (the Jacobian-transpose map of (2.10), no inverse and no λ).
enum class FuzzyMapping { dls, transpose };

struct ClosedLoopOptions {
  ClosedLoopMethod method = ClosedLoopMethod::smc_pd;
  ClosedLoopIntegrator integrator = ClosedLoopIntegrator::rk4;
  double startTime = 0.0;        ///< s; the run covers [startTime, startTime + duration]
  double duration = 10.0;        ///< s (C6: 10 s covers the singular instants)
  double step = 5e-6;            ///< integration step (s)
  double recordInterval = 1e-3;  ///< spacing of the recorded samples (s); metrics use every step
  double convergenceTolerance = 1e-3;  ///< time to converge: ‖e‖ stays below this to the end

  // fuzzy_pd (thesis C4, C5; §3.2.1 gains)
  double fuzzyKe = 0.3, fuzzyKd = 0.2, fuzzyKf = 30.0;
  /// The inner peaks a of the five-set partitions (FuzzyPdInference::fivePartition): sets at −1, −a, 0, a, 1 for
  /// the scaled error, the scaled error rate and the output. 0.5 each is C4's Table 3.1 sets (issue 15: tunable).
  double fuzzyErrorPeak = 0.5, fuzzyRatePeak = 0.5, fuzzyOutputPeak = 0.5;
  FuzzyMapping fuzzyMapping = FuzzyMapping::dls;
  double dlsDamping = 0.1;  ///< λ of J_DLS⁺ for fuzzy_pd and dls
  // dls / pseudo_inverse comparators
  double clikGain = 1.0;    ///< K (1/s)
  // smc_pd (§3.3.5 gains, C6 β)
  double kp = 500, kd = 10, switchingGain = 500, boundaryLayer = 0.01, slope = 50;
  // novakovic
  double novakovicDelta = 10.0;  ///< δ of (3.42)
  NovakovicDenominator denominator = NovakovicDenominator::burton_zinober;
  double denominatorEpsilon = 1e-2;  ///< ε of (3.46) or μ of (3.48)
  // dls_nakamura / dls_fuzzy (issue 15 item 2; the gain K is clikGain)
  double dampingMax = 0.1;   ///< λ0 of Nakamura's rule, λmax of the fuzzy rule (the thesis's fixed λ)
  double dampingMin = 0.0;   ///< λmin of the fuzzy rule
  double manipulabilityThreshold = 0.1;  ///< w0 (defaultManipulabilityThreshold gives a robot's own)
  double dampingErrorScale = 0.05;       ///< e0: ‖e‖ at which the fuzzy rule's error input is "large"
  // fuzzy_pd_t2 (issue 15 item 3)
  double footprint = 0.1;  ///< δ of the interval type-2 input sets (input units, after ke / kd scaling)
  // noise seen by the loop (any method)
  double targetNoise = 0.0;  ///< amplitude of the uniform noise on x_d (task units)
  double jointNoise = 0.0;   ///< amplitude of the uniform noise on the measured joints (rad or m)
  std::uint64_t noiseSeed = 1;
  /// Initial joint velocity (start joint rate) for the second-order methods smc_pd, novakovic (empty: at rest).
  Vector initialVelocity;
};

/// Sampled run (every recordInterval) and metrics over every integration step.
struct ClosedLoopRun {
  std::vector<TaskAxis> axes;
  std::vector<double> time;
  std::vector<Vector> q, qDot, x, xDesired, error;  ///< error = x_d − x (yaw wrapped to (−π, π])
  bool completed = true;   ///< false if the state became non-finite (the run stops there, no NaN is recorded)
  std::string message;
  Vector iae;              ///< ∫|e_i| dt per task axis, eq. (3.52)–(3.55)
  Vector maxAbsJointRate;  ///< max |q̇_i| per joint
  /// Joint-rate chattering per joint: the RMS over the run of q̇_i's change from one observed step to the next
  /// (rad/s or m/s per step; the analogue of the torque chattering of core/armlab/metrics, issue 15 tuning).
  Vector jointRateChattering;
  Vector maxAbsError;      ///< max |e_i| per task axis
  double timeToConverge = 0;  ///< s after startTime; NaN if ‖e‖ does not stay below the tolerance to the end
  double minSmallestSingularValue = 0;  ///< min over the run of σ_min of the task Jacobian
  /// Range of the DLS damping λ over the observed steps (NaN for methods without a DLS map).
  double minDamping = std::numeric_limits<double>::quiet_NaN(), maxDamping = std::numeric_limits<double>::quiet_NaN();
};

/// Builds a ClosedLoopRun sample by sample: metrics from every observed step (trapezoidal IAE), the sampled
/// series every `recordEvery` steps and at the last one. Shared by the closed-loop methods and the ANN baseline.
class ClosedLoopRecorder {
 public:
  ClosedLoopRecorder(std::vector<TaskAxis> axes, int dof, double startTime, double step, long recordEvery,
                     double convergenceTolerance);
  void observe(long k, bool last, ConstVectorRef q, ConstVectorRef qDot, ConstVectorRef x, ConstVectorRef xDesired,
               ConstVectorRef error);
  /// Marks the run as stopped early with `message`.
  void abort(const std::string& message);
  ClosedLoopRun& run() { return run_; }
  /// Final metrics (time to converge); call once after the last observe().
  ClosedLoopRun finish();

 private:
  ClosedLoopRun run_;
  double startTime_, step_;
  long recordEvery_;
  double tolerance_;
  Vector previousAbsError_, previousJointRate_, jointRateChangeSquares_;
  long observedSteps_ = 0;  ///< the last observed step index (changes counted in the chattering)
  double lastViolation_ = 0;
  bool violated_ = false, violatedAtEnd_ = false;
};

/// Integrates the chosen method from q0 along `reference`. Throws InputError on a wrong-sized or non-finite q0,
/// non-positive step/duration, a record interval smaller than the step, or axes the chain cannot express.
ClosedLoopRun runClosedLoopIk(const KinematicChain& chain, const CartesianTrajectory& reference, ConstVectorRef q0,
                              const ClosedLoopOptions& options);

/// Task coordinates of q for `axes`: values (yaw from (3.19)) and the task rows of the geometric Jacobian.
void taskCoordinates(const KinematicChain& chain, const std::vector<TaskAxis>& axes, ConstVectorRef q,
                     KinematicData& data, VectorRef values, MatrixRef jacobian);

}  // namespace armlab
