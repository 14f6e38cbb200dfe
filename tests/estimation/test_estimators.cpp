// State estimators (issue 15 item 1): convergence without noise, the Kalman filters' covariance against the
// empirical error on long seeded runs, the EKF's Jacobian against central differences, its update against the dense
// textbook form, recording, and bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>
#include <sstream>

#include "armlab/estimation/state_estimator.hpp"
#include "armlab/model/robot_library.hpp"
#include "armlab/model/serial_chain_dynamics.hpp"
#include "armlab/model/two_link_arm.hpp"
#include "armlab/perturbation/disturbance.hpp"
#include "armlab/scenario/presets.hpp"
#include "armlab/scenario/scenario.hpp"
#include "armlab/util/error.hpp"
#include "../core/support.hpp"

namespace armlab {
namespace {

std::string errorOf(const std::string& json) { return testing::scenarioErrorOf(json); }

EstimatorSpec spec(const std::string& kind, const std::string& model = "constant_velocity") {
  EstimatorSpec s;
  s.kind = kind;
  s.model = model;
  return s;
}

// --- Convergence on noise-free signals in each model's class: the error goes to zero. -------------------------

struct SignalCase {
  const char* kind;
  const char* model;
  int order;  // 1: ramp (constant velocity), 2: parabola (constant acceleration)
};

TEST(Estimators, KinematicEstimatorsConvergeToZeroErrorOnTheirModelClass) {
  // A ramp q = 0.3 + 0.7 t for the constant-velocity filter and the observer, a parabola for the constant-
  // acceleration filter; each starts with q̂̇ = 0 (an error of 0.7 rad/s). Exact signals are in the model's null
  // space of error, so the error must decay to rounding.
  const double T = 1e-3;
  for (const SignalCase c : {SignalCase{"kalman", "constant_velocity", 1}, SignalCase{"high_gain", "", 1},
                             SignalCase{"kalman", "constant_acceleration", 2}}) {
    EstimatorSpec s = spec(c.kind, *c.model ? c.model : "constant_velocity");
    s.measurementStd = 0.01;
    s.processNoise = c.order == 1 ? 0.012 : 4.8;
    const auto estimator = makeStateEstimator(s, 2);
    ASSERT_TRUE(estimator);
    TwoLinkArm arm;
    estimator->reset(arm, T);
    auto truth = [&](double t, int j, bool rate) {
      const double sign = j == 0 ? 1.0 : -1.0;
      if (c.order == 1) return sign * (rate ? 0.7 : 0.3 + 0.7 * t);
      return sign * (rate ? 0.7 + 1.2 * t : 0.3 + 0.7 * t + 0.6 * t * t);
    };
    Vector y(2), torque = Vector::Zero(2);
    double initialError = 0.0, lastError = 0.0;
    for (int k = 0; k <= 6000; ++k) {
      const double t = k * T;
      for (int j = 0; j < 2; ++j) y[j] = truth(t, j, false);
      if (k == 0) estimator->initialize(y); else estimator->update(y, torque);
      double error = 0.0;
      for (int j = 0; j < 2; ++j)
        error = std::max({error, std::abs(estimator->position()[j] - truth(t, j, false)),
                          std::abs(estimator->velocity()[j] - truth(t, j, true))});
      if (k == 0) initialError = error;
      lastError = error;
    }
    EXPECT_NEAR(initialError, 0.7, 1e-12) << c.kind << " " << c.model;
    EXPECT_LT(lastError, 1e-7) << c.kind << " " << c.model;  // 6 s = 120 time constants of the 20 rad/s filter
  }
}

// The super-twisting observer on q = 0.3 + 0.5 sin 2t (|q̈| ≤ 2 rad/s²), started with q̂̇ = 0 against q̇(0) = 1 rad/s.
// Returns the largest position and velocity errors over t ∈ [from, 4 s]; `noise` > 0 adds uniform noise of that
// amplitude to the measurement (fixed seed).
struct ObserverErrors {
  double position = 0, velocity = 0, velocityRms = 0;
};
ObserverErrors slidingModeErrors(double bound, double period, double noise, double from) {
  EstimatorSpec s = spec("sliding_mode");
  s.accelerationBound = bound;
  const auto estimator = makeStateEstimator(s, 1);
  TwoLinkArm arm;
  estimator->reset(arm, period);
  std::mt19937_64 generator(7);
  std::uniform_real_distribution<double> uniform(-noise, noise);
  Vector y(1), torque = Vector::Zero(1);
  ObserverErrors errors;
  double squares = 0;
  long count = 0;
  const long steps = std::lround(4.0 / period);
  for (long k = 0; k <= steps; ++k) {
    const double t = static_cast<double>(k) * period;
    y[0] = 0.3 + 0.5 * std::sin(2 * t) + (noise > 0 ? uniform(generator) : 0.0);
    if (k == 0) estimator->initialize(y); else estimator->update(y, torque);
    if (t < from) continue;
    const double ep = std::abs(estimator->position()[0] - (0.3 + 0.5 * std::sin(2 * t)));
    const double ev = estimator->velocity()[0] - std::cos(2 * t);
    errors.position = std::max(errors.position, ep);
    errors.velocity = std::max(errors.velocity, std::abs(ev));
    squares += ev * ev;
    ++count;
  }
  errors.velocityRms = std::sqrt(squares / static_cast<double>(count));
  return errors;
}

TEST(Estimators, SlidingModeObserverConvergesInFiniteTimeToBandsOfOrderLTWithoutNoise) {
  // L = 25 rad/s² ≥ |q̈| = 2: after the reaching phase (well under 0.5 s from a 1 rad/s error) the discrete observer
  // stays in bands of order L T² and L T (stated factor 4; Levant's discrete accuracy), and they shrink with T.
  const double L = 25;
  const ObserverErrors coarse = slidingModeErrors(L, 1e-3, 0, 0.5);
  const ObserverErrors fine = slidingModeErrors(L, 2.5e-4, 0, 0.5);
  EXPECT_LT(coarse.position, 4 * L * 1e-3 * 1e-3);
  EXPECT_LT(coarse.velocity, 4 * L * 1e-3);
  EXPECT_LT(fine.velocity, 4 * L * 2.5e-4);
  EXPECT_GT(coarse.velocity / fine.velocity, 2.0);  // O(T): a quarter of the step, well under half the band
  // Below its acceleration bound (L = 0.5 < |q̈| = 2) it cannot follow: an O(1) velocity error that a smaller T
  // does not remove — the condition the preset's L is chosen to meet.
  const ObserverErrors tooLow = slidingModeErrors(0.5, 2.5e-4, 0, 0.5);
  EXPECT_GT(tooLow.velocity, 0.2);
}

TEST(Estimators, SlidingModeObserverStaysWithinLevantsNoiseBoundOnASeededNoisyRun) {
  // Fixed seed. Levant's worst-case bound for measurement noise of amplitude η: |q̂̇ − q̇| ≤ μ √(L η) (stated μ = 2)
  // and |q̂ − q| of order η (stated: 2η), over t ≥ 1 s; more noise gives a larger RMS error (at least 1.2× for 4×
  // the noise; white noise is partly averaged out, so the RMS grows more slowly than the bound's √).
  const double L = 25, T = 1e-3;
  const ObserverErrors low = slidingModeErrors(L, T, 0.005, 1.0);
  const ObserverErrors high = slidingModeErrors(L, T, 0.02, 1.0);
  std::cout << "sliding_mode: velocity error RMS / max " << low.velocityRms << " / " << low.velocity
            << " rad/s at eta 0.005, " << high.velocityRms << " / " << high.velocity << " at 0.02; sqrt(L eta) "
            << std::sqrt(L * 0.005) << ", " << std::sqrt(L * 0.02) << "\n";
  for (const auto& [errors, eta] : {std::pair{low, 0.005}, std::pair{high, 0.02}}) {
    EXPECT_LT(errors.velocity, 2.0 * std::sqrt(L * eta)) << eta;
    EXPECT_LT(errors.position, 2.0 * eta) << eta;
  }
  EXPECT_GT(high.velocityRms, 1.2 * low.velocityRms);
  // Noise-free at the same step the largest error (the discretisation band, about 1.4 L T) is below the noisy RMS.
  EXPECT_LT(slidingModeErrors(L, T, 0, 1.0).velocity, low.velocityRms);
}

Scenario noiseFreeScenario(const std::string& robot, const std::string& estimatorJson) {
  // On the trajectory (C13) of joint sines, so q̇(0) = Aω ≠ 0 while every estimator starts with q̂̇ = 0.
  const std::string json = R"({"robot": {"kind": ")" + robot + R"(", "gravity": true},
    "controllers": [{"kind": "ctc", "parameters": {"kp": 25, "kd": 10}}],
    "trajectory": {"kind": "sines", "amplitude": 0.5, "frequency": 2},
    "initial_condition": {"kind": "trajectory"},
    "simulation": {"duration": 4}, "estimator": )" + estimatorJson + "}";
  return parseScenario(json);
}

double maxColumnAfter(const Recording& r, const std::string& name, double from) {
  const int c = r.find(name);
  EXPECT_GE(c, 0) << name;
  if (c < 0) return 1e300;
  double worst = 0.0;
  const auto& t = r.column(Recording::kTime).values;
  for (std::size_t i = 0; i < r.rowCount(); ++i)
    if (t[i] >= from) worst = std::max(worst, std::abs(r.column(c).values[i]));
  return worst;
}

TEST(Estimators, EkfConvergesInTheLoopWithoutNoise) {
  // The EKF's model is the plant's (nominal = plant, no disturbance) and its mean step is the plant's RK4 with the
  // stage-mean torque: what remains is that RK4 with a varying torque is not RK4 with its mean (measured 1e-8 rad,
  // 3e-6 rad/s). The bounds, 1e-6 rad and 1e-4 rad/s after 1 s, are 10⁴ below the initial velocity error of
  // Aω = 1 rad/s — on the 2-link arm and the 6-joint PUMA (the generic Jacobian).
  // Re-linearising every 10th update (the chain's cheaper setting) changes only P, so the same bounds hold.
  const std::pair<const char*, const char*> cases[] = {
      {"two_link", R"({"kind": "ekf", "process_noise": 0.012})"},
      {"puma560", R"({"kind": "ekf", "process_noise": 0.012})"},
      {"puma560", R"({"kind": "ekf", "process_noise": 0.012, "jacobian_every": 10})"}};
  for (const auto& [robot, json] : cases) {
    const RunResult run = runScenario(noiseFreeScenario(robot, json));
    ASSERT_EQ(run.status, SimulationStatus::Finished) << run.message;
    const int n = run.recording.dof();
    EXPECT_NEAR(maxColumnAfter(run.recording, "dq1_est_error", 0.0), 1.0, 1e-9) << robot;
    for (int j = 1; j <= n; ++j) {
      const std::string i = std::to_string(j);
      EXPECT_LT(maxColumnAfter(run.recording, "q" + i + "_est_error", 1.0), 1e-6) << robot << " joint " << j;
      EXPECT_LT(maxColumnAfter(run.recording, "dq" + i + "_est_error", 1.0), 1e-4) << robot << " joint " << j;
    }
  }
}

TEST(Estimators, KinematicEstimatorsInTheLoopStayWithinTheirLagBound) {
  // On the sines the motion accelerates (|q̈| ≤ Aω² = 2 rad/s²), outside the constant-velocity class: the error of a
  // second-order tracking loop of bandwidth ω_e to an acceleration a is a/ω_e² (0.005 rad at 20 rad/s). After the
  // start it must stay below 1.5 times that, and the velocity error below 1.5 · 2ζa/ω_e, the loop's rate error for
  // its damping ζ (the filter's steady state is a Butterworth pair, ζ = 1/√2; the observer's α = (2, 1), ζ = 1).
  const double bandwidth = 20.0, accel = 0.5 * 4.0;
  const std::pair<const char*, double> cases[] = {
      {R"({"kind": "kalman", "measurement_std": 0.0086603, "process_noise": 0.012})", std::sqrt(0.5)},
      {R"({"kind": "high_gain", "epsilon": 0.05})", 1.0}};
  for (const auto& [json, damping] : cases) {
    const RunResult run = runScenario(noiseFreeScenario("two_link", json));
    ASSERT_EQ(run.status, SimulationStatus::Finished) << run.message;
    for (int j = 1; j <= 2; ++j) {
      const std::string i = std::to_string(j);
      EXPECT_LT(maxColumnAfter(run.recording, "q" + i + "_est_error", 1.0), 1.5 * accel / (bandwidth * bandwidth))
          << json;
      EXPECT_LT(maxColumnAfter(run.recording, "dq" + i + "_est_error", 1.0), 1.5 * 2.0 * damping * accel / bandwidth)
          << json;
    }
  }
}

// --- Covariance against the empirical error on long seeded runs. ---------------------------------------------

/// Standard normal from the counter-based noise (Box–Muller), reproducible on every platform.
double gaussian(const UniformNoise& uniform, std::uint64_t k, std::uint64_t channel) {
  const double u1 = 0.5 * (uniform.sample(k, 2 * channel) + 1.0) * (1.0 - 1e-16) + 1e-300;
  const double u2 = 0.5 * (uniform.sample(k, 2 * channel + 1) + 1.0);
  return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
}

/// Lower Cholesky factor of the discrete white-noise covariance of order m (2: acceleration, 3: jerk) for one joint.
Matrix processFactor(int m, double T, double q) {
  Matrix Q(m, m);
  if (m == 2) {
    Q << T * T * T / 3, T * T / 2, T * T / 2, T;
  } else {
    const double T2 = T * T, T3 = T2 * T, T4 = T3 * T, T5 = T4 * T;
    Q << T5 / 20, T4 / 8, T3 / 6, T4 / 8, T3 / 3, T2 / 2, T3 / 6, T2 / 2, T;
  }
  return Eigen::LLT<Matrix>(q * Q).matrixL();
}

struct CovarianceCheck {
  double empiricalPosition = 0, empiricalVelocity = 0, predictedPosition = 0, predictedVelocity = 0;
  long samples = 0;
};

/// Reads P's diagonal from the recorded columns of an estimator (q̂, q̂̇[, q̂̈], P_q, P_q̇, …) for joint 0.
void addSample(const StateEstimator& estimator, int order, const Vector& q, const Vector& qd, CovarianceCheck& c) {
  std::vector<double> row(estimator.recordedNames().size());
  estimator.recorded(q, qd, row.data());
  const double eq = q[0] - estimator.position()[0], eqd = qd[0] - estimator.velocity()[0];
  c.empiricalPosition += eq * eq;
  c.empiricalVelocity += eqd * eqd;
  c.predictedPosition += row[static_cast<std::size_t>(order)];
  c.predictedVelocity += row[static_cast<std::size_t>(order) + 1];
  ++c.samples;
}

void expectConsistent(const CovarianceCheck& c, const std::string& what) {
  // Stated factor: the empirical mean squared error within [0.8, 1.25] of the filter's P (200 000 correlated
  // samples; the KF is the exact optimal filter here, so the ratio's expectation is 1).
  const double positionRatio = c.empiricalPosition / c.predictedPosition;
  const double velocityRatio = c.empiricalVelocity / c.predictedVelocity;
  EXPECT_GT(positionRatio, 0.8) << what;
  EXPECT_LT(positionRatio, 1.25) << what;
  EXPECT_GT(velocityRatio, 0.8) << what;
  EXPECT_LT(velocityRatio, 1.25) << what;
  std::cout << what << ": empirical/P position " << positionRatio << ", velocity " << velocityRatio << "\n";
}

TEST(Estimators, KalmanCovarianceMatchesTheEmpiricalErrorOnALongNoisyRun) {
  // The truth is the filter's own model driven by white noise of the stated density (Gaussian, seed 7); the
  // measurement noise is the simulator's uniform C12 noise of amplitude 0.015 rad, σ = 0.015/√3 — not Gaussian, so
  // the filter is the best linear one and its P is still the error covariance.
  const double T = 1e-3, amplitude = 0.015;
  for (const int order : {2, 3}) {
    EstimatorSpec s = spec("kalman", order == 2 ? "constant_velocity" : "constant_acceleration");
    s.measurementStd = amplitude / std::sqrt(3.0);
    s.processNoise = order == 2 ? 0.012 : 4.8;
    const auto estimator = makeStateEstimator(s, 1);
    TwoLinkArm unused;
    estimator->reset(unused, T);
    const Matrix L = processFactor(order, T, s.processNoise);
    Matrix F = Matrix::Identity(order, order);
    F(0, 1) = T;
    if (order == 3) F(0, 2) = T * T / 2, F(1, 2) = T;
    const UniformNoise measurement(11, amplitude), process(7, 1.0);
    Vector x = Vector::Zero(order), w(order), y(1), q(1), qd(1), torque = Vector::Zero(1);
    x[1] = 0.2;
    CovarianceCheck check;
    for (std::uint64_t k = 0; k < 200000; ++k) {
      y[0] = x[0] + measurement.sample(k, 0);
      if (k == 0) estimator->initialize(y); else estimator->update(y, torque);
      q[0] = x[0];
      qd[0] = x[1];
      if (k >= 2000) addSample(*estimator, order, q, qd, check);
      for (int i = 0; i < order; ++i) w[i] = gaussian(process, k, static_cast<std::uint64_t>(i));
      x = (F * x + L * w).eval();
    }
    expectConsistent(check, order == 2 ? "kalman constant_velocity" : "kalman constant_acceleration");
  }
}

TEST(Estimators, EkfCovarianceMatchesTheEmpiricalErrorOnALongNoisyRun) {
  // The truth is the 2-link arm stepped by the EKF's own held-acceleration map under a known PD torque, plus white
  // acceleration noise of the EKF's density, measured with the uniform C12 noise: P must match the error.
  const double T = 1e-3, amplitude = 0.015;
  EstimatorSpec s = spec("ekf");
  s.measurementStd = amplitude / std::sqrt(3.0);
  s.processNoise = 1.0;
  const auto estimator = makeStateEstimator(s, 2);
  const TwoLinkArm arm(TwoLinkLumpedParameters{}, true);
  estimator->reset(arm, T);
  const Matrix L = processFactor(2, T, s.processNoise);
  DynamicsData data(2);
  const UniformNoise measurement(11, amplitude), process(7, 1.0);
  Vector q(2), qd(2), y(2), torque(2), target(2);
  q << 0.4, -0.3;
  qd << 0.5, -0.2;
  target << 0.5, -0.3;
  CovarianceCheck check;
  for (std::uint64_t k = 0; k < 200000; ++k) {
    for (int j = 0; j < 2; ++j) y[j] = q[j] + measurement.sample(k, static_cast<std::uint64_t>(j));
    if (k == 0) estimator->initialize(y); else estimator->update(y, torque);
    if (k >= 2000) addSample(*estimator, 2, q, qd, check);
    // Known input for the next period (the EKF receives it at its next update): PD with gravity compensation.
    arm.gravity(q, data.gravity);
    torque = data.gravity + 300.0 * (target - q) - 80.0 * qd;
    arm.forwardDynamics(q, qd, torque, data);
    for (int j = 0; j < 2; ++j) {
      const double w0 = gaussian(process, k, static_cast<std::uint64_t>(2 * j));
      const double w1 = gaussian(process, k, static_cast<std::uint64_t>(2 * j + 1));
      q[j] += T * qd[j] + 0.5 * T * T * data.acceleration[j] + L(0, 0) * w0;
      qd[j] += T * data.acceleration[j] + L(1, 0) * w0 + L(1, 1) * w1;
    }
  }
  expectConsistent(check, "ekf two_link");
}

// --- The EKF's Jacobian against central differences of the forward dynamics. --------------------------------

void expectJacobianMatchesCentralDifferences(const DynamicsModel& model, const Vector& q, const Vector& qd,
                                             const Vector& torque, double tolerance) {
  const int n = model.dof();
  ForwardDynamicsJacobian jacobian;
  jacobian.reset(model);
  jacobian.evaluate(q, qd, torque);
  DynamicsData data(n);
  model.forwardDynamics(q, qd, torque, data);
  EXPECT_LT((jacobian.acceleration() - data.acceleration).norm(), 1e-9 * (1.0 + data.acceleration.norm()))
      << model.name();
  const double h = 1e-6;
  Vector plus(n), minus(n);
  for (int j = 0; j < n; ++j) {
    for (const bool byVelocity : {false, true}) {
      Vector qa = q, qb = q, va = qd, vb = qd;
      (byVelocity ? va : qa)[j] += h;
      (byVelocity ? vb : qb)[j] -= h;
      model.forwardDynamics(qa, va, torque, data);
      plus = data.acceleration;
      model.forwardDynamics(qb, vb, torque, data);
      minus = data.acceleration;
      const Vector central = (plus - minus) / (2.0 * h);
      const Vector analytic = byVelocity ? Vector(jacobian.byVelocity().col(j)) : Vector(jacobian.byPosition().col(j));
      EXPECT_LT((analytic - central).norm(), tolerance * (1.0 + central.norm()))
          << model.name() << (byVelocity ? " dq̈/dq̇ column " : " dq̈/dq column ") << j << "\n analytic "
          << analytic.transpose() << "\n central  " << central.transpose();
    }
  }
}

TEST(Estimators, EkfJacobianMatchesCentralDifferences) {
  // Velocities away from zero (Coulomb's sgn is not differentiable there), gravity on.
  Vector q2(2), qd2(2), tau2(2);
  q2 << 0.7, -1.1;
  qd2 << 0.9, -1.3;
  tau2 << 40.0, -12.0;
  // The closed form of (2.30) (lumped and physical forms) and the generic path on the same arm as a chain.
  expectJacobianMatchesCentralDifferences(TwoLinkArm(TwoLinkLumpedParameters{}, true), q2, qd2, tau2, 1e-6);
  expectJacobianMatchesCentralDifferences(TwoLinkArm(TwoLinkPhysicalParameters::thesisEquivalent(), false), q2, qd2,
                                          tau2, 1e-6);
  for (const std::string& name : {std::string("planar_2link_chain"), std::string("scara"), std::string("puma560")}) {
    const auto robot = makeDynamicRobot(name, true);
    const int n = robot->dof();
    const Vector q = Vector::LinSpaced(n, 0.3, -0.6), qd = Vector::LinSpaced(n, 0.8, -0.7);
    // The torque of a moderate acceleration: a fixed torque on the SCARA's light wrist (1.65e-3 kg·m²) gives
    // q̈₄ ≈ 2000 rad/s², whose rounding alone swamps the central differences the result is checked against.
    Vector torque(n);
    DynamicsData data(n);
    robot->inverseDynamics(q, qd, Vector::LinSpaced(n, 2.0, -3.0), data, torque);
    // The generic path: ∂q̈/∂q̇ in closed form, ∂q̈/∂q by central differences of the inverse dynamics.
    expectJacobianMatchesCentralDifferences(*robot, q, qd, torque, 1e-5);
  }
}

// --- The EKF's update against its textbook dense form. -----------------------------------------------------------
// The update forms P⁻ = F P Fᵀ + Q from the blocks of F without the dense 2n×2n products, corrects with
// P = P⁻ − Wᵀ W (W = L⁻¹ P⁻_{q·}, S = L Lᵀ) and solves with its own Cholesky loops, and on a chain takes q̈ and
// ∂q̈/∂x from closed forms on one base-frame pass: the same quantities summed in another order, so the estimate and
// P may differ from the dense form in the last digits only. The reference below is the formulation it replaced,
// kept here: F assembled, dense products, K = P⁻Hᵀ S⁻¹ by Eigen's LLT, P = P⁻ − K H P⁻ symmetrised, and on a chain
// M (joint-frame CRBA), M⁻¹ by Eigen's LLT, q̈ = M⁻¹ (τ − RNEA bias) and ∂τ/∂x by the joint-frame tangent
// recursions; the mean is the same RK4 on forwardDynamics. Bounded at 1e-12 of each quantity's largest magnitude.
struct DenseReferenceEkf {
  DenseReferenceEkf(const DynamicsModel& model, const EstimatorSpec& spec, double period)
      : model(model), spec(spec), T(period), n(model.dof()) {
    const double qa = spec.processNoise;
    processCovariance.setZero(2 * n, 2 * n);
    for (int j = 0; j < n; ++j) {
      processCovariance(j, j) = qa * T * T * T / 3;
      processCovariance(j, n + j) = processCovariance(n + j, j) = qa * T * T / 2;
      processCovariance(n + j, n + j) = qa * T;
    }
    jacobian.reset(model);
    chain = dynamic_cast<const SerialChainDynamics*>(&model);
  }

  void initialize(const Vector& y) {
    q = y;
    qd.setZero(n);
    P.setZero(2 * n, 2 * n);
    P.topLeftCorner(n, n).diagonal().setConstant(spec.initialPositionStd * spec.initialPositionStd);
    P.bottomRightCorner(n, n).diagonal().setConstant(spec.initialVelocityStd * spec.initialVelocityStd);
  }

  // ∂q̈/∂q, ∂q̈/∂q̇ and q̈ at (q, q̇, τ).
  void linearise(const Vector& torque, Matrix& byPosition, Matrix& byVelocity, Vector& acceleration) {
    if (chain == nullptr) {
      jacobian.evaluate(q, qd, torque);
      byPosition = jacobian.byPosition();
      byVelocity = jacobian.byVelocity();
      acceleration = jacobian.acceleration();
      return;
    }
    SerialChainData workspace(chain->chain());
    Matrix mass(n, n), idByPosition(n, n), idByVelocity(n, n);
    Vector bias(n);
    computeJointFrameMassMatrix(*chain, workspace, q, qd, mass);
    computeInverseDynamicsRnea(*chain, workspace, q, qd, Vector::Zero(n), bias);
    const Matrix inverseMass = mass.llt().solve(Matrix::Identity(n, n));
    acceleration = inverseMass * (torque - bias);
    computeInverseDynamicsDerivatives(*chain, workspace, q, qd, acceleration, idByPosition, idByVelocity);
    byPosition = -inverseMass * idByPosition;
    byVelocity = -inverseMass * idByVelocity;
  }

  void update(const Vector& y, const Vector& torque) {
    Matrix A, B;
    Vector first;
    linearise(torque, A, B, first);
    Matrix F(2 * n, 2 * n);
    const Matrix I = Matrix::Identity(n, n);
    F << I + 0.5 * T * T * A, T * I + 0.5 * T * T * B, T * A, I + T * B;
    // RK4 with τ held, the first stage's q̈ from the linearisation.
    DynamicsData data(n);
    auto slope = [&](const Vector& p, const Vector& v) {
      model.forwardDynamics(p, v, torque, data);
      return Vector(data.acceleration);
    };
    const Vector k1q = qd, k1v = first;
    const Vector k2q = qd + 0.5 * T * k1v, k2v = slope(q + 0.5 * T * k1q, k2q);
    const Vector k3q = qd + 0.5 * T * k2v, k3v = slope(q + 0.5 * T * k2q, k3q);
    const Vector k4q = qd + T * k3v, k4v = slope(q + T * k3q, k4q);
    q += T / 6.0 * (k1q + 2.0 * k2q + 2.0 * k3q + k4q);
    qd += T / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
    P = F * P * F.transpose() + processCovariance;
    Matrix S = P.topLeftCorner(n, n);
    S.diagonal().array() += spec.measurementStd * spec.measurementStd;
    const Matrix gain = S.llt().solve(Matrix(P.topRows(n))).transpose();  // K = P⁻Hᵀ S⁻¹ (P, S symmetric)
    const Vector innovation = y - q;
    const Vector correction = gain * innovation;
    q += correction.head(n);
    qd += correction.tail(n);
    P -= gain * P.topRows(n);
    P = (0.5 * (P + P.transpose())).eval();
  }

  const DynamicsModel& model;
  EstimatorSpec spec;
  double T;
  int n;
  const SerialChainDynamics* chain = nullptr;
  ForwardDynamicsJacobian jacobian;
  Matrix processCovariance, P;
  Vector q, qd;
};

TEST(Estimators, EkfUpdateEqualsTheDenseFormToRoundingOnEveryModel) {
  const double T = 1e-3;
  for (const std::string robot : {"two_link", "scara", "puma560", "ur5e"}) {
    const std::unique_ptr<DynamicsModel> model =
        robot == "two_link" ? std::make_unique<TwoLinkArm>(TwoLinkLumpedParameters{}, true)
                            : makeDynamicRobot(robot, true);
    const int n = model->dof();
    EstimatorSpec s = spec("ekf");
    s.measurementStd = 0.005;
    s.processNoise = 0.5;
    const auto estimator = makeStateEstimator(s, n);
    estimator->reset(*model, T);
    DenseReferenceEkf reference(*model, s, T);
    // Measurements of joint sines (plus a deterministic ±σ ripple) and the torque that drives the model along them.
    DynamicsData data(n);
    Vector y(n), torque(n), qr(n), qdr(n), qddr(n);
    double worstQ = 0.0, worstQd = 0.0, worstP = 0.0, scaleQ = 0.0, scaleQd = 0.0, scaleP = 0.0;
    std::vector<double> recorded(estimator->recordedNames().size()), truth(n, 0.0);
    for (int k = 0; k < 3000; ++k) {
      const double t = k * T;
      for (int j = 0; j < n; ++j) {
        const double w = 1.0 + 0.3 * j;
        qr[j] = 0.2 + 0.4 * std::sin(w * t + j);
        qdr[j] = 0.4 * w * std::cos(w * t + j);
        qddr[j] = -0.4 * w * w * std::sin(w * t + j);
        y[j] = qr[j] + s.measurementStd * std::sin(977.0 * t + 3.0 * j);
      }
      if (k == 0) {
        estimator->initialize(y);
        reference.initialize(y);
      } else {
        estimator->update(y, torque);
        reference.update(y, torque);
      }
      model->inverseDynamics(qr, qdr, qddr, data, torque);  // held over the next period
      const Eigen::Map<const Vector> zero(truth.data(), n);
      estimator->recorded(zero, zero, recorded.data());
      for (int j = 0; j < n; ++j) {
        worstQ = std::max(worstQ, std::abs(estimator->position()[j] - reference.q[j]));
        worstQd = std::max(worstQd, std::abs(estimator->velocity()[j] - reference.qd[j]));
        scaleQ = std::max(scaleQ, std::abs(reference.q[j]));
        scaleQd = std::max(scaleQd, std::abs(reference.qd[j]));
        // recorded(): per joint q̂, q̂̇, P_qq, P_q̇q̇, errors.
        for (int i = 0; i < 2; ++i) {
          const double expected = reference.P(i * n + j, i * n + j);
          worstP = std::max(worstP, std::abs(recorded[static_cast<std::size_t>(6 * j + 2 + i)] - expected));
          scaleP = std::max(scaleP, std::abs(expected));
        }
      }
    }
    EXPECT_LE(worstQ, 1e-12 * scaleQ) << robot;
    EXPECT_LE(worstQd, 1e-12 * scaleQd) << robot;
    EXPECT_LE(worstP, 1e-12 * scaleP) << robot;
    std::cout << robot << ": largest difference from the dense form, relative: q " << worstQ / scaleQ << ", q̇ "
              << worstQd / scaleQd << ", P " << worstP / scaleP << "\n";
  }
}

// --- Recording, sampled mode, and "none" at no cost. ----------------------------------------------------------

TEST(Estimators, RecordsEstimateCovarianceAndErrorAfterTheControllerInternals) {
  const Scenario scenario = loadPreset("s4_6_2_noise_ekf");
  const RunResult run = runScenario(scenario, 2);  // P-SMC
  ASSERT_EQ(run.status, SimulationStatus::Finished) << run.message;
  const Recording& r = run.recording;
  const int first = r.find("q1_hat");
  ASSERT_GE(first, r.firstInternalColumn());
  EXPECT_EQ(r.column(first).unit, "rad");
  EXPECT_EQ(r.column(r.find("P_dq2")).unit, "rad²/s²");
  EXPECT_EQ(r.columnCount(), first + 12);  // 6 columns per joint, last in the row
  for (std::size_t i = 0; i < r.rowCount(); i += 97) {
    for (int j = 1; j <= 2; ++j) {
      const std::string s = std::to_string(j);
      const double q = r.column(r.find("q" + s)).values[i], qHat = r.column(r.find("q" + s + "_hat")).values[i];
      const double dq = r.column(r.find("dq" + s)).values[i], dqHat = r.column(r.find("dq" + s + "_hat")).values[i];
      EXPECT_EQ(r.column(r.find("q" + s + "_est_error")).values[i], q - qHat);
      EXPECT_EQ(r.column(r.find("dq" + s + "_est_error")).values[i], dq - dqHat);
      EXPECT_GT(r.column(r.find("P_q" + s)).values[i], 0.0);
    }
  }
  std::ostringstream csv;
  writeCsv(r, csv, 0.0, 0.0);
  EXPECT_NE(csv.str().find("q1_hat [rad],dq1_hat [rad/s],P_q1 [rad²],P_dq1 [rad²/s²],q1_est_error [rad]"),
            std::string::npos);
}

TEST(Estimators, PrismaticJointsAreRecordedInMetres) {
  // The SCARA's joint 3 slides (issue 11: its columns said rad): its estimate, variance and error are in m.
  const Scenario scenario = parseScenario(R"({"robot": {"kind": "scara"}, "trajectory": {"kind": "sines"},
      "controllers": [{"kind": "ctc", "tuning": {"bandwidth": 5}}], "simulation": {"duration": 0.01},
      "estimator": {"kind": "ekf"}})");
  const RunResult run = runScenario(scenario);
  ASSERT_EQ(run.status, SimulationStatus::Finished) << run.message;
  const Recording& r = run.recording;
  EXPECT_EQ(r.column(r.find("q3_hat")).unit, "m");
  EXPECT_EQ(r.column(r.find("dq3_hat")).unit, "m/s");
  EXPECT_EQ(r.column(r.find("P_dq3")).unit, "m²/s²");
  EXPECT_EQ(r.column(r.find("q3_est_error")).unit, "m");
  EXPECT_EQ(r.column(r.find("q2_hat")).unit, "rad");
  EXPECT_EQ(r.column(r.find("dq4_est_error")).unit, "rad/s");
}

TEST(Estimators, NoneChangesNothing) {
  // "kind": "none" builds no estimator: the recording is the one without the key, bit for bit.
  Scenario with = loadPreset("s4_6_2_noise");
  with.estimator.kind = "none";
  const RunResult a = runScenario(loadPreset("s4_6_2_noise"), 1), b = runScenario(parseScenario(serializeScenario(with)), 1);
  ASSERT_EQ(a.recording.columnCount(), b.recording.columnCount());
  for (int c = 0; c < a.recording.columnCount(); ++c)
    EXPECT_EQ(a.recording.column(c).values, b.recording.column(c).values) << a.recording.column(c).name;
  EXPECT_TRUE(buildSimulation(with).estimator == nullptr);
}

TEST(Estimators, SampledModeUpdatesAtTheControlPeriod) {
  Scenario scenario = loadPreset("s4_6_2_noise_kalman");
  scenario.simulation.controllerMode = ControllerMode::Sampled;
  scenario.simulation.controlPeriod = 0.005;
  scenario.simulation.duration = 1.0;
  const RunResult run = runScenario(scenario, 0);
  ASSERT_EQ(run.status, SimulationStatus::Finished) << run.message;
  const auto& estimate = run.recording.column(run.recording.find("q1_hat")).values;
  int changes = 0;
  for (std::size_t i = 1; i < estimate.size(); ++i) {
    if (estimate[i] != estimate[i - 1]) {
      ++changes;
      EXPECT_EQ(i % 5, 0u) << "row " << i;  // only at the control instants t = 5k ms
    }
  }
  EXPECT_GT(changes, 190);  // and at (nearly) every one of the 200
}

TEST(Estimators, ScenarioRoundTripsTheSettings) {
  for (const char* name : {"s4_6_2_noise_kalman", "s4_6_2_noise_kalman_ca", "s4_6_2_noise_ekf",
                           "s4_6_2_noise_high_gain", "s4_6_2_noise_sliding_mode"}) {
    const Scenario a = loadPreset(name);
    const Scenario b = parseScenario(serializeScenario(a));
    EXPECT_EQ(b.estimator.kind, a.estimator.kind) << name;
    EXPECT_EQ(b.estimator.model, a.estimator.model) << name;
    EXPECT_EQ(b.estimator.measurementStd, a.estimator.measurementStd) << name;
    EXPECT_EQ(b.estimator.processNoise, a.estimator.processNoise) << name;
    EXPECT_EQ(b.estimator.epsilon, a.estimator.epsilon) << name;
    EXPECT_EQ(b.estimator.accelerationBound, a.estimator.accelerationBound) << name;
    EXPECT_EQ(b.estimator.lambda1, a.estimator.lambda1) << name;
    EXPECT_EQ(b.estimator.lambda0, a.estimator.lambda0) << name;
  }
}

// --- Bad scenario input: InputError naming the key. -----------------------------------------------------------

TEST(Estimators, BadScenarioInputNamesTheKey) {
  const std::pair<const char*, const char*> cases[] = {
      {R"({"estimator": {"kind": "particle"}})", "estimator.kind"},
      {R"({"estimator": {"kind": "ekf", "gain": 1}})", "estimator.gain"},
      {R"({"estimator": {"kind": "kalman", "model": "constant_jerk"}})", "estimator.model"},
      {R"({"estimator": {"kind": "kalman", "measurement_std": 0}})", "estimator.measurement_std"},
      {R"({"estimator": {"kind": "kalman", "measurement_std": -1}})", "estimator.measurement_std"},
      {R"({"estimator": {"kind": "ekf", "process_noise": "a lot"}})", "estimator.process_noise"},
      {R"({"estimator": {"kind": "ekf", "process_noise": -1}})", "estimator.process_noise"},
      {R"({"estimator": {"kind": "ekf", "initial_std": {"velocity": -1}}})", "estimator.initial_std.velocity"},
      {R"({"estimator": {"kind": "ekf", "initial_std": {"acceleration": 1}}})", "estimator.initial_std.acceleration"},
      {R"({"estimator": {"kind": "ekf", "initial_std": {"speed": 1}}})", "estimator.initial_std.speed"},
      {R"({"estimator": {"kind": "kalman", "epsilon": 0.1}})", "estimator.epsilon"},
      {R"({"estimator": {"kind": "high_gain", "process_noise": 1}})", "estimator.process_noise"},
      {R"({"estimator": {"kind": "ekf", "model": "constant_velocity"}})", "estimator.model"},
      {R"({"estimator": {"kind": "high_gain", "epsilon": 0}})", "estimator.epsilon"},
      {R"({"estimator": {"kind": "high_gain", "epsilon": 0.0005}})", "estimator.epsilon"},  // unstable at 1 ms
      {R"({"estimator": {"kind": "high_gain", "alpha": [2]}})", "estimator.alpha"},
      {R"({"estimator": {"kind": "high_gain", "alpha": [2, -1]}})", "estimator.alpha"},
      {R"({"estimator": "ekf"})", "estimator"},
      {R"({"estimator": {"kind": "ekf", "jacobian_every": 0}})", "estimator.jacobian_every"},
      {R"({"estimator": {"kind": "sliding_mode", "acceleration_bound": 0}})", "estimator.acceleration_bound"},
      {R"({"estimator": {"kind": "sliding_mode", "lambda": [1.5]}})", "estimator.lambda"},
      {R"({"estimator": {"kind": "sliding_mode", "lambda": [1.5, -1]}})", "estimator.lambda"},
      {R"({"estimator": {"kind": "sliding_mode", "epsilon": 0.05}})", "estimator.epsilon"},
      {R"({"estimator": {"kind": "high_gain", "acceleration_bound": 10}})", "estimator.acceleration_bound"},
      {R"({"estimator": {"kind": "ekf", "jacobian_every": 2.5}})", "estimator.jacobian_every"},
      {R"({"estimator": {"kind": "kalman", "jacobian_every": 2}})", "estimator.jacobian_every"},
      {R"({"estimator": {"kind": "ekf"}, "perturbations": {"noise": {"velocity": 0.1}}})",
       "perturbations.noise.velocity"},
  };
  for (const auto& [json, key] : cases) {
    const std::string message = errorOf(json);
    EXPECT_NE(message.find(key), std::string::npos) << json << " → " << (message.empty() ? "(accepted)" : message);
  }
  // The observer's stability depends on the period: ε = 2.5 ms is stable at 1 ms, not in sampled mode at 10 ms.
  EXPECT_EQ(errorOf(R"({"estimator": {"kind": "high_gain", "epsilon": 0.0025}})"), "");
  EXPECT_NE(errorOf(R"({"estimator": {"kind": "high_gain", "epsilon": 0.0025},
                        "simulation": {"controller_mode": "sampled", "control_period": 0.01}})")
                .find("estimator.epsilon"),
            std::string::npos);
}

}  // namespace
}  // namespace armlab
