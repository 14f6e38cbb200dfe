#include "armlab/estimation/state_estimator.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "armlab/model/serial_chain_dynamics.hpp"
#include "armlab/model/two_link_arm.hpp"
#include "armlab/util/small_matrix.hpp"
#include "armlab/util/error.hpp"

namespace armlab {

namespace {

std::string formatNumber(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

/// Column names per joint j (1-based) for an estimator with `order` estimated derivatives (2: q, q̇; 3: q, q̇, q̈)
/// and, if `covariance`, the diagonal of P. `prismatic[j]`: joint j slides, its columns in m (issue 11).
std::vector<std::string> columnNames(int dof, int order, bool covariance, const std::vector<bool>& prismatic) {
  static const char* rates[] = {"", "/s", "/s²"};
  static const char* squaredRates[] = {"²", "²/s²", "²/s⁴"};
  static const char* prefixes[] = {"q", "dq", "ddq"};
  std::vector<std::string> names;
  for (int j = 0; j < dof; ++j) {
    const std::string i = std::to_string(j + 1);
    const bool slides = static_cast<std::size_t>(j) < prismatic.size() && prismatic[static_cast<std::size_t>(j)];
    const std::string length = slides ? "m" : "rad";
    for (int k = 0; k < order; ++k) names.push_back(prefixes[k] + i + "_hat [" + length + rates[k] + "]");
    if (covariance)
      for (int k = 0; k < order; ++k) names.push_back(std::string("P_") + prefixes[k] + i + " [" + length + squaredRates[k] + "]");
    for (int k = 0; k < 2; ++k) names.push_back(prefixes[k] + i + "_est_error [" + length + rates[k] + "]");
  }
  return names;
}

// ---------------------------------------------------------------------------------------------------------------
// Kalman filter per joint on a kinematic model of order M (2: constant velocity, 3: constant acceleration).
// Every joint has the same F, Q, H = [1 0 …] and R, so the covariance and the gain are the same for all joints and
// are propagated once; only the states differ (Bar-Shalom et al. §6.2–6.3).
template <int M>
class JointKalmanFilter final : public StateEstimator {
 public:
  using Square = Eigen::Matrix<double, M, M>;
  using Column = Eigen::Matrix<double, M, 1>;

  JointKalmanFilter(const EstimatorSpec& spec, int dof) : spec_(spec), dof_(dof) {}
  std::string kind() const override { return "kalman"; }

  void reset(const DynamicsModel&, double period) override {
    const double T = period, q = spec_.processNoise;
    // Discrete white-noise models: x_{k+1} = F x_k + w_k, E[w wᵀ] = Q (white acceleration / jerk of spectral
    // density q over the period; Bar-Shalom (6.2.2-12) and (6.2.3-8)).
    if constexpr (M == 2) {
      transition_ << 1, T, 0, 1;
      processCovariance_ << T * T * T / 3, T * T / 2, T * T / 2, T;
    } else {
      transition_ << 1, T, T * T / 2, 0, 1, T, 0, 0, 1;
      const double T2 = T * T, T3 = T2 * T, T4 = T3 * T, T5 = T4 * T;
      processCovariance_ << T5 / 20, T4 / 8, T3 / 6, T4 / 8, T3 / 3, T2 / 2, T3 / 6, T2 / 2, T;
    }
    processCovariance_ *= q;
    measurementVariance_ = spec_.measurementStd * spec_.measurementStd;
    states_.setZero(M, dof_);
    position_.setZero(dof_);
    velocity_.setZero(dof_);
  }

  void initialize(ConstVectorRef y) override {
    states_.setZero();
    states_.row(0) = y.transpose();
    covariance_.setZero();
    covariance_(0, 0) = spec_.initialPositionStd * spec_.initialPositionStd;
    covariance_(1, 1) = spec_.initialVelocityStd * spec_.initialVelocityStd;
    if constexpr (M == 3) covariance_(2, 2) = spec_.initialAccelerationStd * spec_.initialAccelerationStd;
    publish();
  }

  void update(ConstVectorRef y, ConstVectorRef) override {
    // Predict: P⁻ = F P Fᵀ + Q. Correct: S = P⁻₀₀ + R, K = P⁻ Hᵀ / S, P = (I − K H) P⁻.
    const Square predicted = transition_ * covariance_ * transition_.transpose() + processCovariance_;
    const double innovationVariance = predicted(0, 0) + measurementVariance_;
    const Column gain = predicted.col(0) / innovationVariance;
    covariance_ = predicted - gain * predicted.row(0);
    covariance_ = 0.5 * (covariance_ + covariance_.transpose()).eval();
    for (int j = 0; j < dof_; ++j) {
      const Column prior = transition_ * states_.col(j);
      states_.col(j) = prior + gain * (y[j] - prior[0]);
    }
    publish();
  }

  std::vector<std::string> recordedNames(const std::vector<bool>& prismatic) const override {
    return columnNames(dof_, M, true, prismatic);
  }

  void recorded(ConstVectorRef trueQ, ConstVectorRef trueQd, double* out) const override {
    for (int j = 0; j < dof_; ++j) {
      for (int i = 0; i < M; ++i) *out++ = states_(i, j);
      for (int i = 0; i < M; ++i) *out++ = covariance_(i, i);
      *out++ = trueQ[j] - states_(0, j);
      *out++ = trueQd[j] - states_(1, j);
    }
  }

  const Square& covariance() const { return covariance_; }

 private:
  void publish() {
    for (int j = 0; j < dof_; ++j) {
      position_[j] = states_(0, j);
      velocity_[j] = states_(1, j);
    }
  }

  EstimatorSpec spec_;
  int dof_;
  Square transition_ = Square::Identity(), processCovariance_ = Square::Zero(), covariance_ = Square::Zero();
  double measurementVariance_ = 0.0;
  Eigen::Matrix<double, M, Eigen::Dynamic> states_;
};

// ---------------------------------------------------------------------------------------------------------------
// Extended Kalman filter on x = [q; q̇] with the nominal dynamics q̈ = f(q, q̇, τ) of (2.20), τ the applied torque.
// The mean is propagated over the period by one RK4 step of the nominal dynamics with the torque held (the plant's
// own integrator: in sampled mode with control_period = step the prediction is the plant's step). A held-
// acceleration step x⁺ = [q + T q̇ + ½T² q̈; q̇ + T q̈] was first-order: on the 2-link arm tracking 1 rad/s sines it
// left a velocity error of 2e-3 rad/s proportional to q̇ and to T; the midpoint rule (two dynamics calls instead of
// four) left 2e-4 rad/s there and 1e-2 rad/s on the PUMA 560, whose friction-to-inertia ratios make its fast modes
// λT ~ 0.1 at 1 kHz. The covariance uses the held-acceleration step's Jacobian,
//   F = [[I + ½T² A_q, T I + ½T² A_q̇], [T A_q, I + T A_q̇]],  A_q = ∂q̈/∂q, A_q̇ = ∂q̈/∂q̇,
// and the process noise is a white acceleration of spectral density q per joint, as the constant-velocity filter's.
class ExtendedKalmanFilter final : public StateEstimator {
 public:
  ExtendedKalmanFilter(const EstimatorSpec& spec, int dof) : spec_(spec), dof_(dof) {}
  std::string kind() const override { return "ekf"; }

  void reset(const DynamicsModel& nominal, double period) override {
    require(nominal.dof() == dof_, "estimator: the nominal model has a different joint count");
    period_ = period;
    const int n = dof_, m = 2 * n;
    jacobian_.reset(nominal);
    nominal_ = &nominal;
    stageData_.resize(n);
    for (Vector* v : {&stagePosition_, &stageVelocity_, &sumPosition_, &sumVelocity_}) v->setZero(n);
    position_.setZero(n);
    velocity_.setZero(n);
    for (Matrix* matrix : {&covariance_, &scratch_, &processCovariance_}) matrix->setZero(m, m);
    covarianceJacobian_.setZero(m, n);  // G = P Jᵀ
    const double T = period, q = spec_.processNoise;
    for (int j = 0; j < n; ++j) {
      processCovariance_(j, j) = q * T * T * T / 3;
      processCovariance_(j, n + j) = processCovariance_(n + j, j) = q * T * T / 2;
      processCovariance_(n + j, n + j) = q * T;
    }
    innovationCovariance_.setZero(n, n);
    gainTransposed_.setZero(n, m);
    innovation_.setZero(n);
  }

  void initialize(ConstVectorRef y) override {
    position_ = y;
    velocity_.setZero();
    covariance_.setZero();
    updatesSinceJacobian_ = 0;
    const int n = dof_;
    for (int j = 0; j < n; ++j) {
      covariance_(j, j) = spec_.initialPositionStd * spec_.initialPositionStd;
      covariance_(n + j, n + j) = spec_.initialVelocityStd * spec_.initialVelocityStd;
    }
  }

  void update(ConstVectorRef y, ConstVectorRef torque) override {
    // The Jacobian only propagates P; on a chain it is about a third of the update (one base-frame pass, the
    // composites and 2n solves), so `jacobian_every` > 1 re-linearises every that many updates and keeps A_q, A_q̇
    // in between (the mean is propagated exactly every update).
    const bool relinearise = updatesSinceJacobian_ == 0;
    if (relinearise) jacobian_.evaluate(position_, velocity_, torque);
    if (++updatesSinceJacobian_ >= spec_.jacobianEvery) updatesSinceJacobian_ = 0;
    predictMean(torque, relinearise);
    const Matrix& byPosition = jacobian_.byPosition();
    const Matrix& byVelocity = jacobian_.byVelocity();
    withJointCount(dof_, [&](auto size) { predictAndCorrect<decltype(size)::value>(byPosition, byVelocity, y); });
  }

  /// P⁻ = F P Fᵀ + Q without forming F: F = E + C J with E = [[I, T I], [0, I]], C = [c₁ I; c₂ I] (c₁ = ½T²,
  /// c₂ = T) and J = [A_q A_q̇] (n×2n), so with G = P Jᵀ (2n×n) and Z = J G (n×n, J P Jᵀ)
  ///   F P Fᵀ = E P Eᵀ + C (E G)ᵀ + (E G) Cᵀ + C Z Cᵀ,
  /// whose E and C parts are sums of blocks: two products, 4n³ + 2n³ multiply-adds, where the dense F P Fᵀ took
  /// 16n³ (and Eigen's blocked dynamic-size product spent as much again in packing at 12×12). Then the correction,
  /// H = [I 0]: S = P⁻_qq + R = L Lᵀ, W = L⁻¹ P⁻_{q·}, K ν = P⁻_{·q} S⁻¹ ν = Wᵀ (L⁻¹ ν), P = P⁻ − K P⁻_{q·} =
  /// P⁻ − Wᵀ W, symmetrised, (P + Pᵀ)/2, against the rounding asymmetry that would grow over 10⁴ updates.
  /// N is the joint count when withJointCount instantiates it (fixed-size Eigen maps onto the workspaces: unrolled,
  /// vectorised coefficient-wise products), Eigen::Dynamic otherwise; nothing allocates.
  template <int N>
  void predictAndCorrect(const Matrix& byPosition, const Matrix& byVelocity, ConstVectorRef y) {
    constexpr int M = N == Eigen::Dynamic ? Eigen::Dynamic : 2 * N;
    using Square = Eigen::Matrix<double, N, N>;
    using Double = Eigen::Matrix<double, M, M>;
    using Tall = Eigen::Matrix<double, M, N>;
    using Wide = Eigen::Matrix<double, N, M>;
    const Eigen::Index n = dof_, m = 2 * n;
    const double T = period_, c1 = 0.5 * T * T, c2 = T;
    Eigen::Map<Double> p(covariance_.data(), m, m), next(scratch_.data(), m, m);
    const Eigen::Map<const Square> a(byPosition.data(), n, n), b(byVelocity.data(), n, n);
    Eigen::Map<Tall> g(covarianceJacobian_.data(), m, n);
    Eigen::Map<Square> z(innovationCovariance_.data(), n, n);
    g.noalias() = p.template leftCols<N>(n).lazyProduct(a.transpose());
    g.noalias() += p.template rightCols<N>(n).lazyProduct(b.transpose());
    z.noalias() = a.lazyProduct(g.template topRows<N>(n));
    z.noalias() += b.lazyProduct(g.template bottomRows<N>(n));
    // next = E P Eᵀ + C Hᵀ + H Cᵀ + C Z Cᵀ + Q with H = E G = [G_q + T G_q̇; G_q̇] (into g in place), block by
    // block in one sweep (E P Eᵀ: [[P₁₁ + T(P₂₁ + P₁₂) + T² P₂₂, P₁₂ + T P₂₂], [P₂₁ + T P₂₂, P₂₂]]).
    g.template topRows<N>(n) += T * g.template bottomRows<N>(n);
    const double* q = processCovariance_.data();
    for (Eigen::Index j = 0; j < n; ++j)
      for (Eigen::Index i = 0; i < n; ++i) {
        const double p11 = p(i, j), p12 = p(i, n + j), p21 = p(n + i, j), p22 = p(n + i, n + j), zij = z(i, j);
        const double h1ij = g(i, j), h1ji = g(j, i), h2ij = g(n + i, j), h2ji = g(n + j, i);
        next(i, j) = p11 + T * (p21 + p12) + T * T * p22 + c1 * (h1ji + h1ij) + c1 * c1 * zij + q[i + m * j];
        next(i, n + j) = p12 + T * p22 + c1 * h2ji + c2 * h1ij + c1 * c2 * zij + q[i + m * (n + j)];
        next(n + i, j) = p21 + T * p22 + c2 * h1ji + c1 * h2ij + c1 * c2 * zij + q[n + i + m * j];
        next(n + i, n + j) = p22 + c2 * (h2ji + h2ij) + c2 * c2 * zij + q[n + i + m * (n + j)];
      }
    // The correction, on P⁻ as assembled (its two triangles equal up to rounding; P is symmetrised at the end).
    Eigen::Map<Square> factor(innovationCovariance_.data(), n, n);
    factor = next.template topLeftCorner<N, N>(n, n);
    factor.diagonal().array() += spec_.measurementStd * spec_.measurementStd;
    choleskyInPlace<N>(innovationCovariance_);  // S ≥ R = σ² I > 0
    Eigen::Map<Wide> w(gainTransposed_.data(), n, m);
    w = next.template topRows<N>(n);
    forwardSubstituteInPlace<N>(innovationCovariance_, gainTransposed_);
    for (Eigen::Index j = 0; j < n; ++j) innovation_[j] = y[j] - position_[j];
    forwardSubstituteInPlace<N>(innovationCovariance_, innovation_);
    const Eigen::Map<const Eigen::Matrix<double, N, 1>> nu(innovation_.data(), n);
    Eigen::Map<Eigen::Matrix<double, M, 1>> correction(covarianceJacobian_.data(), m);  // G is spent
    correction.noalias() = w.transpose().lazyProduct(nu);
    position_ += correction.head(n);
    velocity_ += correction.tail(n);
    next.noalias() -= w.transpose().lazyProduct(w);
    p = 0.5 * (next + next.transpose());
  }

  /// x̂ ← RK4 step of (q̇, q̈ = f(q, q̇, τ)) over the period, τ held.
  /// `firstStageKnown`: the Jacobian has just computed q̈ at x̂ (its first stage).
  void predictMean(ConstVectorRef torque, bool firstStageKnown) {
    const int n = dof_;
    const double T = period_;
    const Vector& a = stageData_.acceleration;
    // Stage k's (q, q̇) in stagePosition_/stageVelocity_, its slope added into sumPosition_/sumVelocity_ with RK4's
    // weights 1, 2, 2, 1.
    const Vector& first = firstStageKnown ? jacobian_.acceleration() : a;
    if (!firstStageKnown) nominal_->forwardDynamics(position_, velocity_, torque, stageData_);
    for (int j = 0; j < n; ++j) {
      sumPosition_[j] = velocity_[j];
      sumVelocity_[j] = first[j];
      stagePosition_[j] = position_[j] + 0.5 * T * velocity_[j];
      stageVelocity_[j] = velocity_[j] + 0.5 * T * first[j];
    }
    for (const double fraction : {0.5, 1.0}) {
      nominal_->forwardDynamics(stagePosition_, stageVelocity_, torque, stageData_);
      for (int j = 0; j < n; ++j) {
        const double v = stageVelocity_[j];
        sumPosition_[j] += 2.0 * v;
        sumVelocity_[j] += 2.0 * a[j];
        stagePosition_[j] = position_[j] + fraction * T * v;
        stageVelocity_[j] = velocity_[j] + fraction * T * a[j];
      }
    }
    nominal_->forwardDynamics(stagePosition_, stageVelocity_, torque, stageData_);
    for (int j = 0; j < n; ++j) {
      position_[j] += T / 6.0 * (sumPosition_[j] + stageVelocity_[j]);
      velocity_[j] += T / 6.0 * (sumVelocity_[j] + a[j]);
    }
  }

  std::vector<std::string> recordedNames(const std::vector<bool>& prismatic) const override {
    return columnNames(dof_, 2, true, prismatic);
  }

  void recorded(ConstVectorRef trueQ, ConstVectorRef trueQd, double* out) const override {
    const int n = dof_;
    for (int j = 0; j < n; ++j) {
      *out++ = position_[j];
      *out++ = velocity_[j];
      *out++ = covariance_(j, j);
      *out++ = covariance_(n + j, n + j);
      *out++ = trueQ[j] - position_[j];
      *out++ = trueQd[j] - velocity_[j];
    }
  }

  const Matrix& covariance() const { return covariance_; }

 private:
  EstimatorSpec spec_;
  int dof_;
  double period_ = 0.0;
  int updatesSinceJacobian_ = 0;
  ForwardDynamicsJacobian jacobian_;
  const DynamicsModel* nominal_ = nullptr;
  DynamicsData stageData_;
  Vector stagePosition_, stageVelocity_, sumPosition_, sumVelocity_;
  Matrix covariance_, scratch_, covarianceJacobian_, processCovariance_;
  Matrix innovationCovariance_;  ///< Z = J P Jᵀ in the prediction; S, then its Cholesky factor L (lower triangle)
  Matrix gainTransposed_;        ///< W = L⁻¹ P⁻_{q·} (Kᵀ = L⁻ᵀ W)
  Vector innovation_;
};

// ---------------------------------------------------------------------------------------------------------------
// Khalil's high-gain observer per joint (Nonlinear Systems, 3rd ed., §14.5), model-free:
//   x̂̇₁ = x̂₂ + (α₁/ε)(y − x̂₁),  x̂̇₂ = (α₂/ε²)(y − x̂₁),
// discretised at the period T as predict x̂⁻ = [x̂₁ + T x̂₂, x̂₂], correct with e = y − x̂₁⁻: x̂₁ = x̂₁⁻ + a e,
// x̂₂ = x̂₂⁻ + (b/T) e, a = α₁T/ε, b = α₂T²/ε² — an α–β filter, stable for 0 < a < 2, 0 < b < 4 − 2a (Jury).
/// What the two model-free observers share: the state x̂ = [q̂, q̂̇] per joint started at [y₀, 0], no covariance,
/// the recorded estimate and errors.
class ModelFreeObserver : public StateEstimator {
 public:
  ModelFreeObserver(const EstimatorSpec& spec, int dof) : spec_(spec), dof_(dof) {}

  void initialize(ConstVectorRef y) override {
    position_ = y;
    velocity_.setZero();
  }

  std::vector<std::string> recordedNames(const std::vector<bool>& prismatic) const override {
    return columnNames(dof_, 2, false, prismatic);
  }

  void recorded(ConstVectorRef trueQ, ConstVectorRef trueQd, double* out) const override {
    for (int j = 0; j < dof_; ++j) {
      *out++ = position_[j];
      *out++ = velocity_[j];
      *out++ = trueQ[j] - position_[j];
      *out++ = trueQd[j] - velocity_[j];
    }
  }

 protected:
  void resetState(double period) {
    period_ = period;
    position_.setZero(dof_);
    velocity_.setZero(dof_);
  }
  EstimatorSpec spec_;
  int dof_;
  double period_ = 0.0;
};

class HighGainObserver final : public ModelFreeObserver {
 public:
  using ModelFreeObserver::ModelFreeObserver;
  std::string kind() const override { return "high_gain"; }

  void reset(const DynamicsModel&, double period) override {
    positionGain_ = spec_.alpha1 * period / spec_.epsilon;
    velocityGain_ = spec_.alpha2 * period * period / (spec_.epsilon * spec_.epsilon);
    require(positionGain_ < 2.0 && velocityGain_ < 4.0 - 2.0 * positionGain_,
            "scenario: estimator.epsilon = " + formatNumber(spec_.epsilon) +
                " s is too small for the update period " + formatNumber(period) +
                " s: the discretised observer would be unstable (needs α₁T/ε < 2 and α₂T²/ε² < 4 − 2α₁T/ε)");
    resetState(period);
  }

  void update(ConstVectorRef y, ConstVectorRef) override {
    for (int j = 0; j < dof_; ++j) {
      const double prior = position_[j] + period_ * velocity_[j];
      const double innovation = y[j] - prior;
      position_[j] = prior + positionGain_ * innovation;
      velocity_[j] += velocityGain_ / period_ * innovation;
    }
  }

 private:
  double positionGain_ = 0.0, velocityGain_ = 0.0;
};

/// Super-twisting sliding-mode observer per joint (Levant 1998, "Robust exact differentiation via sliding mode
/// technique", Automatica 34(3); Davila, Fridman & Levant 2005, IEEE TAC 50(11), here without the model term):
///   x̂̇₁ = x̂₂ + λ₁ √L |e|^½ sign e,   x̂̇₂ = λ₀ L sign e,   e = y − x̂₁,
/// which reaches e = 0, x̂₂ = q̇ in finite time whenever |q̈| ≤ L (λ₁ = 1.5, λ₀ = 1.1 are Levant's). Discretised at T
/// like the high-gain observer (predict x̂₁⁻ = x̂₁ + T x̂₂, correct with e = y − x̂₁⁻, explicit Euler on the
/// corrections): the sign term then chatters, so on a noise-free plant the errors settle in bands of order L T²
/// (position) and L T (velocity) rather than at zero, and under noise of amplitude η the velocity error stays
/// within Levant's worst-case bound of order √(L η).
class SlidingModeObserver final : public ModelFreeObserver {
 public:
  using ModelFreeObserver::ModelFreeObserver;
  std::string kind() const override { return "sliding_mode"; }

  void reset(const DynamicsModel&, double period) override {
    rootGain_ = spec_.lambda1 * std::sqrt(spec_.accelerationBound);
    signGain_ = spec_.lambda0 * spec_.accelerationBound;
    resetState(period);
  }

  void update(ConstVectorRef y, ConstVectorRef) override {
    for (int j = 0; j < dof_; ++j) {
      const double prior = position_[j] + period_ * velocity_[j];
      const double innovation = y[j] - prior;
      const double sign = innovation > 0.0 ? 1.0 : (innovation < 0.0 ? -1.0 : 0.0);
      position_[j] = prior + period_ * rootGain_ * std::sqrt(std::abs(innovation)) * sign;
      velocity_[j] += period_ * signGain_ * sign;
    }
  }

 private:
  double rootGain_ = 0.0, signGain_ = 0.0;
};

}  // namespace

const std::vector<std::string>& estimatorKinds() {
  static const std::vector<std::string> kinds{"none", "kalman", "ekf", "high_gain", "sliding_mode"};
  return kinds;
}

std::unique_ptr<StateEstimator> makeStateEstimator(const EstimatorSpec& spec, int dof) {
  require(dof >= 1, "estimator: the robot has no joints");
  if (spec.kind == "none") return nullptr;
  require(std::isfinite(spec.measurementStd) && spec.measurementStd > 0.0,
          "scenario: estimator.measurement_std must be > 0");
  require(std::isfinite(spec.processNoise) && spec.processNoise >= 0.0,
          "scenario: estimator.process_noise must be >= 0");
  if (spec.kind == "kalman") {
    if (spec.model == "constant_velocity") return std::make_unique<JointKalmanFilter<2>>(spec, dof);
    if (spec.model == "constant_acceleration") return std::make_unique<JointKalmanFilter<3>>(spec, dof);
    throw InputError("scenario: estimator.model = " + quoteInput(spec.model) +
                     " is not one of: constant_acceleration, constant_velocity");
  }
  if (spec.kind == "ekf") return std::make_unique<ExtendedKalmanFilter>(spec, dof);
  if (spec.kind == "high_gain") {
    require(spec.epsilon > 0.0 && spec.alpha1 > 0.0 && spec.alpha2 > 0.0,
            "scenario: estimator.epsilon, alpha must be > 0");
    return std::make_unique<HighGainObserver>(spec, dof);
  }
  if (spec.kind == "sliding_mode") {
    require(std::isfinite(spec.accelerationBound) && spec.accelerationBound > 0.0,
            "scenario: estimator.acceleration_bound must be > 0");
    require(std::isfinite(spec.lambda1) && std::isfinite(spec.lambda0) && spec.lambda1 > 0.0 && spec.lambda0 > 0.0,
            "scenario: estimator.lambda must be two positive numbers [λ₁, λ₀]");
    return std::make_unique<SlidingModeObserver>(spec, dof);
  }
  throw InputError("scenario: estimator.kind = " + quoteInput(spec.kind) +
                   " is not one of: ekf, high_gain, kalman, none, sliding_mode");
}

// ---------------------------------------------------------------------------------------------------------------

void ForwardDynamicsJacobian::reset(const DynamicsModel& model) {
  model_ = &model;
  const int n = model.dof();
  twoLink_ = dynamic_cast<const TwoLinkArm*>(&model) != nullptr;
  const auto* chain = dynamic_cast<const SerialChainDynamics*>(&model);
  chainWorkspace_.reset();
  if (chain != nullptr) chainWorkspace_.emplace(chain->chain());
  data_.resize(n);
  for (Matrix* m : {&byPosition_, &byVelocity_, &inverseMass_, &idByPosition_}) m->setZero(n, n);
  for (Vector* v : {&acceleration_, &viscousSlope_, &shifted_, &baseTorque_, &shiftedTorque_}) v->setZero(n);
  // Sized by factoring I rather than by assigning LLT(n): Eigen 3.4's LLT(Index) leaves its info flag unset, and
  // moving that object reads it (UBSan: "load of value …, not a valid value for type ComputationInfo").
  massFactor_.compute(Matrix::Identity(n, n));
  // F(q̇) = v q̇ + p sgn q̇ (thesis C2): at q̇ = 2 and q̇ = 1 on every joint the Coulomb part is the same, so the
  // difference is the viscous slope v.
  Vector two = Vector::Constant(n, 2.0), one = Vector::Ones(n), f2(n), f1(n);
  model.friction(two, f2);
  model.friction(one, f1);
  viscousSlope_ = f2 - f1;
}

void ForwardDynamicsJacobian::evaluateTwoLink(ConstVectorRef q, ConstVectorRef qd, ConstVectorRef torque) {
  // (2.30) differentiated: q̈ = M⁻¹(τ − h), h = N q̇ + G + F, so ∂q̈/∂x = −M⁻¹(∂M/∂x q̈ + ∂h/∂x) with
  //   h₀ = −ε s₂ (2 q̇₁q̇₂ + q̇₂²) + g(e₁ c₁₂ + e₂ c₁) + F₀,  h₁ = ε s₂ q̇₁² + g e₁ c₁₂ + F₁,
  //   ∂M/∂q₂ = −ε s₂ [[2, 1], [1, 0]], M independent of q₁.
  const auto& arm = static_cast<const TwoLinkArm&>(*model_);
  const TwoLinkLumpedParameters& p = arm.lumped();
  const double g = arm.gravityOn() ? p.g : 0.0;
  const double s1 = std::sin(q[0]), c1 = std::cos(q[0]), s2 = std::sin(q[1]), c2 = std::cos(q[1]);
  const double s12 = std::sin(q[0] + q[1]), c12 = std::cos(q[0] + q[1]);
  const double m00 = p.alpha + 2.0 * p.epsilon * c2, m01 = p.beta + p.epsilon * c2, m11 = p.beta;
  const double b = p.epsilon * s2, db = p.epsilon * c2;
  const double h0 = -b * (2.0 * qd[0] * qd[1] + qd[1] * qd[1]) + g * (p.e1 * c12 + p.e2 * c1) +
                    p.viscous[0] * qd[0] + p.coulomb[0] * signum(qd[0]);
  const double h1 = b * qd[0] * qd[0] + g * p.e1 * c12 + p.viscous[1] * qd[1] + p.coulomb[1] * signum(qd[1]);
  const double inverseDet = 1.0 / (m00 * m11 - m01 * m01);
  const double i00 = m11 * inverseDet, i01 = -m01 * inverseDet, i11 = m00 * inverseDet;
  const double r0 = torque[0] - h0, r1 = torque[1] - h1;
  const double a0 = i00 * r0 + i01 * r1, a1 = i01 * r0 + i11 * r1;
  acceleration_[0] = a0;
  acceleration_[1] = a1;
  // ∂(M q̈ + h)/∂q: columns for q₁ and q₂.
  const double d0q1 = -g * (p.e1 * s12 + p.e2 * s1), d1q1 = -g * p.e1 * s12;
  const double d0q2 = -p.epsilon * s2 * (2.0 * a0 + a1) - db * (2.0 * qd[0] * qd[1] + qd[1] * qd[1]) - g * p.e1 * s12;
  const double d1q2 = -p.epsilon * s2 * a0 + db * qd[0] * qd[0] - g * p.e1 * s12;
  // ∂h/∂q̇ = 2N + V.
  const double d0v1 = -2.0 * b * qd[1] + p.viscous[0], d0v2 = -2.0 * b * (qd[0] + qd[1]);
  const double d1v1 = 2.0 * b * qd[0], d1v2 = p.viscous[1];
  byPosition_(0, 0) = -(i00 * d0q1 + i01 * d1q1);
  byPosition_(1, 0) = -(i01 * d0q1 + i11 * d1q1);
  byPosition_(0, 1) = -(i00 * d0q2 + i01 * d1q2);
  byPosition_(1, 1) = -(i01 * d0q2 + i11 * d1q2);
  byVelocity_(0, 0) = -(i00 * d0v1 + i01 * d1v1);
  byVelocity_(1, 0) = -(i01 * d0v1 + i11 * d1v1);
  byVelocity_(0, 1) = -(i00 * d0v2 + i01 * d1v2);
  byVelocity_(1, 1) = -(i01 * d0v2 + i11 * d1v2);
}

void ForwardDynamicsJacobian::evaluateChain(ConstVectorRef q, ConstVectorRef qd, ConstVectorRef torque) {
  // q̈ = M⁻¹(τ − h) with M by composite rigid bodies, ∂q̈/∂q̇ = −M⁻¹ ∂τ_ID/∂q̇ (= −M⁻¹(2N + V)) and
  // ∂q̈/∂q = −M⁻¹ ∂τ_ID/∂q at this q̈, the derivatives of the inverse dynamics exact, in closed form on one
  // base-frame pass (computeForwardDynamicsDerivatives; the joint-frame tangent recursions of
  // computeInverseDynamicsDerivatives cost 2n passes), solved with the Cholesky factor that gave q̈ (plain loops:
  // small_matrix.hpp); no explicit M⁻¹.
  const auto& chain = static_cast<const SerialChainDynamics&>(*model_);
  SerialChainData& workspace = *chainWorkspace_;
  if (!computeForwardDynamicsDerivatives(chain, workspace, q, qd, torque, data_.mass, acceleration_, byPosition_,
                                         byVelocity_))
    throw InputError(chain.name() + ": the mass matrix is not positive definite at this q");
  withJointCount(chain.dof(), [&](auto size) {
    constexpr int N = decltype(size)::value;
    choleskySolveInPlace<N>(data_.mass, byPosition_);
    choleskySolveInPlace<N>(data_.mass, byVelocity_);
  });
  byPosition_ = -byPosition_;
  byVelocity_ = -byVelocity_;
}

void ForwardDynamicsJacobian::evaluate(ConstVectorRef q, ConstVectorRef qd, ConstVectorRef torque) {
  if (twoLink_) {
    evaluateTwoLink(q, qd, torque);
    return;
  }
  if (chainWorkspace_) {
    evaluateChain(q, qd, torque);
    return;
  }
  const int n = model_->dof();
  model_->computeTerms(q, qd, data_);
  massFactor_.compute(data_.mass);
  inverseMass_.setIdentity();
  massFactor_.solveInPlace(inverseMass_);
  for (int j = 0; j < n; ++j) baseTorque_[j] = torque[j] - data_.bias[j];
  acceleration_.noalias() = inverseMass_.lazyProduct(baseTorque_);
  // ∂(N q̇)/∂q̇ = 2N for the Christoffel N (dynamics_model.hpp), so ∂q̈/∂q̇ = −M⁻¹(2N + V).
  idByPosition_ = 2.0 * data_.coriolis;
  idByPosition_.diagonal() += viscousSlope_;
  byVelocity_.noalias() = -inverseMass_.lazyProduct(idByPosition_);
  // ∂q̈/∂q = −M⁻¹ ∂τ_ID(q, q̇, q̈)/∂q at the q̈ above, τ_ID by central differences (step ∛ε_mach·max(1, |q_j|):
  // truncation and rounding both ~1e-11 relative). Forward differences were cheaper by n recursions but lost 3
  // digits on the SCARA, whose light wrist (M₄₄ = 1.65e-3 kg·m²) amplifies rounding in the other joints' torques.
  DynamicsData& scratch = data_;
  shifted_ = q;
  for (int j = 0; j < n; ++j) {
    const double h = std::cbrt(std::numeric_limits<double>::epsilon()) * std::max(1.0, std::abs(q[j]));
    shifted_[j] = q[j] + h;
    const double up = shifted_[j];
    model_->inverseDynamics(shifted_, qd, acceleration_, scratch, shiftedTorque_);
    shifted_[j] = q[j] - h;
    const double down = shifted_[j];
    model_->inverseDynamics(shifted_, qd, acceleration_, scratch, baseTorque_);
    shifted_[j] = q[j];
    for (int r = 0; r < n; ++r) idByPosition_(r, j) = (shiftedTorque_[r] - baseTorque_[r]) / (up - down);
  }
  byPosition_.noalias() = -inverseMass_.lazyProduct(idByPosition_);
}

}  // namespace armlab
