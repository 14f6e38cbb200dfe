#pragma once
// State estimation between the measured encoder signals and the controller (issue 15 item 1, the thesis's future
// work §6.2). The simulator hands an estimator the measured joint positions y_k = q(t_k) + v_k once per control
// period T (every step in continuous mode, every control_period in sampled mode) together with the torque applied
// over the period before; the controller then reads the estimate (q̂, q̂̇) instead of the measurement.
//
// Four estimators (docs/estimation.md has the equations):
//  - "kalman": a linear Kalman filter per joint on a kinematic model, constant velocity (white acceleration noise)
//    or constant acceleration (white jerk noise), position measured (Bar-Shalom, Li & Kirubarajan 2001, §6.2–6.3);
//  - "ekf": an extended Kalman filter on the arm's nominal dynamics q̈ = M⁻¹(τ − N q̇ − G − F) of (2.20), the
//    applied torque as its input, white acceleration noise for what the model does not know (τ_d, model errors);
//  - "high_gain": Khalil's high-gain observer per joint, x̂̇₁ = x̂₂ + (α₁/ε)(y − x̂₁), x̂̇₂ = (α₂/ε²)(y − x̂₁), the
//    model-free baseline;
//  - "sliding_mode": the super-twisting second-order sliding-mode observer per joint (Levant 1998; Davila, Fridman &
//    Levant 2005), x̂̇₁ = x̂₂ + λ₁√L |e|^½ sign e, x̂̇₂ = λ₀ L sign e, e = y − x̂₁, L a bound on |q̈|: model-free
//    like the high-gain observer, exact in finite time on a noise-free plant in continuous time.
// update() allocates nothing: the workspaces are sized by reset().
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "armlab/model/dynamics_model.hpp"
#include "armlab/model/serial_chain_dynamics.hpp"
#include "armlab/util/types.hpp"

namespace armlab {

/// The scenario's "estimator" object (scenario.cpp parses it with unknown-key checks).
struct EstimatorSpec {
  std::string kind = "none";                ///< none, kalman, ekf, high_gain, sliding_mode
  std::string model = "constant_velocity";  ///< kalman: constant_velocity or constant_acceleration
  double measurementStd = 0.01;             ///< σ_v of the position measurement (rad); R = σ_v² I
  /// kalman constant_velocity and ekf: spectral density of the white acceleration noise (rad²/s³);
  /// kalman constant_acceleration: of the white jerk noise (rad²/s⁵).
  double processNoise = 1.0;
  double initialPositionStd = 0.01;         ///< √P₀ of q (rad); x̂(0) takes q from the first measurement
  double initialVelocityStd = 1.0;          ///< √P₀ of q̇ (rad/s); q̂̇(0) = 0
  double initialAccelerationStd = 10.0;     ///< √P₀ of q̈ (rad/s²), constant_acceleration only; q̂̈(0) = 0
  /// ekf: re-linearise (∂q̈/∂x for the covariance) every this many updates; 1: every update, the textbook EKF.
  int jacobianEvery = 1;
  double epsilon = 0.05;                    ///< high_gain: ε (s); the observer's poles are at −1/ε for α = (2, 1)
  double alpha1 = 2.0, alpha2 = 1.0;        ///< high_gain: s² + α₁ s + α₂ Hurwitz
  double accelerationBound = 25.0;          ///< sliding_mode: L ≥ |q̈| (rad/s²) for which the observer is exact
  double lambda1 = 1.5, lambda0 = 1.1;      ///< sliding_mode: Levant's λ₁, λ₀ (x̂₁ gain λ₁√L, x̂₂ gain λ₀L)
};

class StateEstimator {
 public:
  virtual ~StateEstimator() = default;
  virtual std::string kind() const = 0;

  /// Binds the nominal model (kept by pointer; only the EKF uses it), the update period T (s), and sizes every
  /// workspace. Throws InputError naming the estimator key when the settings cannot work at this period.
  virtual void reset(const DynamicsModel& nominal, double period) = 0;
  /// First measurement: x̂ = [y; 0 …], P = P₀.
  virtual void initialize(ConstVectorRef measuredPosition) = 0;
  /// One period: predict from the last estimate (the EKF with `appliedTorque`, the torque held over the period just
  /// ended), then correct with the measurement y_k.
  virtual void update(ConstVectorRef measuredPosition, ConstVectorRef appliedTorque) = 0;

  const Vector& position() const { return position_; }
  const Vector& velocity() const { return velocity_; }

  /// Recorded columns ("name [unit]"): the estimate, the covariance diagonal where there is one, and the estimation
  /// errors q − q̂, q̇ − q̂̇. `prismatic[j]`: joint j slides (m instead of rad); missing entries are revolute.
  virtual std::vector<std::string> recordedNames(const std::vector<bool>& prismatic = {}) const = 0;
  /// The values of recordedNames() for the true state (q, q̇), into `out` (recordedNames().size()).
  virtual void recorded(ConstVectorRef trueQ, ConstVectorRef trueQd, double* out) const = 0;

 protected:
  Vector position_, velocity_;
};

/// Builds the estimator of `spec` for n joints; nullptr for kind "none". Throws InputError naming the key.
std::unique_ptr<StateEstimator> makeStateEstimator(const EstimatorSpec& spec, int dof);
/// The estimator kinds the scenario accepts.
const std::vector<std::string>& estimatorKinds();

/// ∂q̈/∂q and ∂q̈/∂q̇ of the forward dynamics q̈ = M⁻¹(τ − N q̇ − G − F) at (q, q̇, τ), and q̈ itself (the EKF's
/// Jacobian), −M⁻¹ times the derivatives of the inverse dynamics. Exact for the 2-link arm (closed form of (2.30))
/// and for a serial chain (computeForwardDynamicsDerivatives: closed forms on one base-frame pass); for any other model
/// ∂q̈/∂q̇ = −M⁻¹(2N + V) (the Christoffel N makes ∂(N q̇)/∂q̇ = 2N; V the viscous slopes) and ∂q̈/∂q by central
/// differences of the inverse dynamics (2n recursions). Holds its own workspace so that repeated calls do not
/// allocate.
class ForwardDynamicsJacobian {
 public:
  void reset(const DynamicsModel& model);
  void evaluate(ConstVectorRef q, ConstVectorRef qd, ConstVectorRef torque);
  const Matrix& byPosition() const { return byPosition_; }   ///< ∂q̈/∂q, n×n
  const Matrix& byVelocity() const { return byVelocity_; }   ///< ∂q̈/∂q̇, n×n
  const Vector& acceleration() const { return acceleration_; }

 private:
  void evaluateTwoLink(ConstVectorRef q, ConstVectorRef qd, ConstVectorRef torque);
  void evaluateChain(ConstVectorRef q, ConstVectorRef qd, ConstVectorRef torque);
  const DynamicsModel* model_ = nullptr;
  bool twoLink_ = false;
  DynamicsData data_;  ///< a chain's data_.mass: M in the upper triangle, its Cholesky factor in the lower
  Matrix byPosition_, byVelocity_, inverseMass_, idByPosition_;
  Vector acceleration_, viscousSlope_, shifted_, baseTorque_, shiftedTorque_;
  std::optional<SerialChainData> chainWorkspace_;    ///< a serial chain's own workspace (not the thread's)
  Eigen::LLT<Matrix> massFactor_;
};

}  // namespace armlab
