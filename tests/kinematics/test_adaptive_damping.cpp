// Issue 15 items 2–3: the damping laws for DLS (Nakamura's rule, the fuzzy rule of thesis §6.2), the type-2 fuzzy
// PD loop, noise in the closed loop, and the IK scenario file.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <numbers>

#include "armlab/ik/adaptive_damping.hpp"
#include "armlab/ik/closed_loop_ik.hpp"
#include "armlab/ik/ik_scenario.hpp"
#include "armlab/kinematics/models.hpp"
#include "armlab/util/error.hpp"

namespace armlab {
namespace {

constexpr double kPi = std::numbers::pi;

Matrix taskJacobian(const KinematicChain& chain, const std::vector<TaskAxis>& axes, const Vector& q) {
  KinematicData data(chain);
  Vector values(static_cast<Eigen::Index>(axes.size()));
  Matrix jacobian(static_cast<Eigen::Index>(axes.size()), chain.dof());
  taskCoordinates(chain, axes, q, data, values, jacobian);
  return jacobian;
}

double sigmaMin(const Matrix& jacobian) { return Eigen::JacobiSVD<Matrix>(jacobian).singularValues().minCoeff(); }
double singularValueProduct(const Matrix& jacobian) { return Eigen::JacobiSVD<Matrix>(jacobian).singularValues().prod(); }

/// The PUMA 560 elbow angle q3 at which the position Jacobian is singular (forearm in line with the upper arm),
/// found by golden-section search on σ_min: singular to rounding (σ_min ~ 1e-16), not by construction.
Vector pumaStretchedElbow() {
  const KinematicChain chain = makePuma560();
  const std::vector<TaskAxis> axes = {TaskAxis::x, TaskAxis::y, TaskAxis::z};
  Vector q = Vector::Zero(6);
  const auto sigma = [&](double q3) {
    q[2] = q3;
    return sigmaMin(taskJacobian(chain, axes, q));
  };
  double a = -kPi / 2 - 0.3, b = -kPi / 2 + 0.3;
  const double ratio = (std::sqrt(5.0) - 1) / 2;
  for (int i = 0; i < 200; ++i) {
    const double c = b - ratio * (b - a), d = a + ratio * (b - a);
    if (sigma(c) < sigma(d)) b = d; else a = c;
  }
  q[2] = 0.5 * (a + b);
  return q;
}

TEST(Manipulability, FiniteAndZeroAtExactSingularities) {
  // SCARA θ2 = 0 (sin 0 = 0: exactly singular), the stretched 2-link arm, a zero row, a rank-1 matrix.
  const KinematicChain scara = makeScara();
  const Matrix scaraJ = taskJacobian(scara, {TaskAxis::x, TaskAxis::y, TaskAxis::z, TaskAxis::yaw},
                                     (Vector(4) << 0.3, 0.0, 1.0, 0.0).finished());
  const KinematicChain planar = makePlanarTwoLink();
  const Matrix planarJ = taskJacobian(planar, {TaskAxis::x, TaskAxis::y}, (Vector(2) << 0.7, 0.0).finished());
  Matrix zeroRowScratch = Matrix::Identity(3, 6);
  zeroRowScratch.row(1).setZero();
  const Matrix zeroRow = zeroRowScratch;
  const Matrix rankOne = Vector::Ones(3) * Vector::LinSpaced(6, 1, 6).transpose();
  for (const Matrix* jacobian : {&scaraJ, &planarJ, &zeroRow, &rankOne}) {
    const double w = manipulabilityMeasure(*jacobian);
    EXPECT_TRUE(std::isfinite(w));
    EXPECT_GE(w, 0.0);
    EXPECT_LT(w, 1e-7);
  }
  // Elsewhere it is Yoshikawa's measure, the product of the singular values.
  const Matrix regular = taskJacobian(scara, {TaskAxis::x, TaskAxis::y, TaskAxis::z, TaskAxis::yaw},
                                      (Vector(4) << 0.3, 0.9, 1.0, 0.2).finished());
  EXPECT_NEAR(manipulabilityMeasure(regular), singularValueProduct(regular), 1e-12);
  EXPECT_NEAR(manipulabilityMeasure(regular), std::abs(std::sin(0.9)), 1e-12);  // L11 L2 |sin θ2|
}

TEST(NakamuraDamping, FollowsItsFormula) {
  // λ² = λ0² (1 − w/w0)² for w < w0, else 0.
  EXPECT_DOUBLE_EQ(nakamuraDamping(0.0, 0.1, 0.2), 0.1);
  EXPECT_DOUBLE_EQ(nakamuraDamping(0.05, 0.1, 0.2), 0.075);
  EXPECT_DOUBLE_EQ(nakamuraDamping(0.2, 0.1, 0.2), 0.0);
  EXPECT_DOUBLE_EQ(nakamuraDamping(3.0, 0.1, 0.2), 0.0);
  for (double w = 0; w < 0.2; w += 0.001) {
    const double lambda = nakamuraDamping(w, 0.1, 0.2);
    EXPECT_NEAR(lambda * lambda, 0.01 * std::pow(1 - w / 0.2, 2), 1e-15);
  }
}

TEST(FuzzyDampingRule, StaysWithinItsBoundsEverywhere) {
  const double lambdaMin = 0.01, lambdaMax = 0.1, w0 = 0.2, e0 = 0.05;
  const FuzzyDampingRule rule(lambdaMin, lambdaMax, w0, e0);
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  for (double w = 0; w <= 3 * w0; w += w0 / 200) {
    for (double e = 0; e <= 10 * e0; e += e0 / 50) {
      const double lambda = rule.damping(w, e);
      ASSERT_TRUE(std::isfinite(lambda));
      ASSERT_GE(lambda, lambdaMin);
      ASSERT_LE(lambda, lambdaMax);
    }
  }
  for (double w : {0.0, inf, nan, -1.0}) {
    for (double e : {0.0, inf, nan, -1.0}) {
      const double lambda = rule.damping(w, e);
      EXPECT_TRUE(std::isfinite(lambda) && lambda >= lambdaMin && lambda <= lambdaMax) << w << ' ' << e;
    }
  }
  // The rules' intent: far from the singularity with a small error no damping beyond λmin; at the singularity at
  // least "medium" (2/3 of the range) and the full λmax with a large error.
  EXPECT_DOUBLE_EQ(rule.damping(w0, 0.0), lambdaMin);
  EXPECT_NEAR(rule.damping(0.0, 0.0), lambdaMin + 2.0 / 3.0 * (lambdaMax - lambdaMin), 1e-15);
  EXPECT_NEAR(rule.damping(0.0, e0), lambdaMax, 1e-15);
  // More damping closer to the singularity, for any error.
  for (double e = 0; e <= 2 * e0; e += e0 / 10) {
    for (double w = 0; w + w0 / 50 <= w0; w += w0 / 50) EXPECT_GE(rule.damping(w, e) + 1e-15, rule.damping(w + w0 / 50, e));
  }
  EXPECT_THROW(FuzzyDampingRule(-0.1, 0.1, w0, e0), InputError);
  EXPECT_THROW(FuzzyDampingRule(0.2, 0.1, w0, e0), InputError);
  EXPECT_THROW(FuzzyDampingRule(0.0, 0.0, w0, e0), InputError);
  EXPECT_THROW(FuzzyDampingRule(0.0, 0.1, 0.0, e0), InputError);
  EXPECT_THROW(FuzzyDampingRule(0.0, 0.1, w0, nan), InputError);
}

/// A short run from an exactly (SCARA, planar) or numerically (PUMA) singular start, with a target that asks for
/// motion the singular Jacobian cannot give (away from the workspace boundary along the stretched arm).
void expectFiniteFromSingularStart(ClosedLoopMethod method, double lambdaMin) {
  struct Case {
    KinematicChain chain;
    Vector q0;
    std::vector<TaskAxis> axes;
  };
  const std::vector<Case> cases = {
      {makeScara(), (Vector(4) << 0.3, 0.0, 1.0, 0.0).finished(), {TaskAxis::x, TaskAxis::y, TaskAxis::z, TaskAxis::yaw}},
      {makePlanarTwoLink(), (Vector(2) << 0.7, 0.0).finished(), {TaskAxis::x, TaskAxis::y}},
      {makePuma560(), pumaStretchedElbow(), {TaskAxis::x, TaskAxis::y, TaskAxis::z}}};
  for (const Case& c : cases) {
    KinematicData data(c.chain);
    Vector x0(static_cast<Eigen::Index>(c.axes.size()));
    Matrix j0(x0.size(), c.chain.dof());
    taskCoordinates(c.chain, c.axes, c.q0, data, x0, j0);
    ASSERT_LT(sigmaMin(j0), 1e-9) << c.chain.name();
    Vector target = x0;
    target.head(2) *= 1.05;  // radially outwards: beyond the reach, against the singular direction
    const auto reference = makeCartesianSetpoint(c.axes, target);
    ClosedLoopOptions options;
    options.method = method;
    options.clikGain = 10;
    options.duration = 0.2;
    options.step = 1e-4;
    options.dampingMin = lambdaMin;
    options.dampingMax = 0.1;
    options.manipulabilityThreshold = defaultManipulabilityThreshold(c.chain, c.axes);
    const ClosedLoopRun run = runClosedLoopIk(c.chain, *reference, c.q0, options);
    EXPECT_TRUE(run.completed) << c.chain.name() << ": " << run.message;
    for (const Vector& rate : run.qDot) ASSERT_TRUE(rate.allFinite()) << c.chain.name();
    // At the singular start the damping is positive even with λmin = 0 (so (JJᵀ + λ²I) is invertible).
    EXPECT_GT(run.maxDamping, 0.05) << c.chain.name();
    EXPECT_GE(run.minDamping, lambdaMin) << c.chain.name();
    EXPECT_LE(run.maxDamping, 0.1) << c.chain.name();
  }
}

TEST(AdaptiveDls, NoNaNFromAnExactlySingularStart) {
  expectFiniteFromSingularStart(ClosedLoopMethod::dls_fuzzy, 0.0);
  expectFiniteFromSingularStart(ClosedLoopMethod::dls_fuzzy, 0.02);
  expectFiniteFromSingularStart(ClosedLoopMethod::dls_nakamura, 0.0);
}

TEST(AdaptiveDls, TracksTheScaraSingularPassBetterThanFixedDamping) {
  // The first 1.5 s of (3.56)–(3.58), which starts at the singular instant t = 0. Far from the singularity the
  // adaptive rules use λ = 0, so their error there is the exact inverse's; the fixed λ = 0.1 keeps a bias.
  const KinematicChain chain = makeScara();
  const auto reference = makeScaraTrajectory356();
  const Vector q0 = *reference->referenceJoints(0.0);
  double iae[3] = {0, 0, 0};
  int index = 0;
  for (ClosedLoopMethod method : {ClosedLoopMethod::dls, ClosedLoopMethod::dls_nakamura, ClosedLoopMethod::dls_fuzzy}) {
    ClosedLoopOptions options;
    options.method = method;
    options.clikGain = 10;
    options.duration = 1.5;
    options.step = 1e-4;
    const ClosedLoopRun run = runClosedLoopIk(chain, *reference, q0, options);
    ASSERT_TRUE(run.completed);
    iae[index++] = run.iae.sum();
    if (method != ClosedLoopMethod::dls) {
      EXPECT_EQ(run.minDamping, 0.0);
      EXPECT_LE(run.maxDamping, 0.1);
    }
  }
  EXPECT_LT(iae[1], 0.5 * iae[0]);
  EXPECT_LT(iae[2], 0.5 * iae[0]);
}

ClosedLoopRun twoLinkFuzzyRun(ClosedLoopMethod method, double footprint, double noise, std::uint64_t seed) {
  const auto reference = makeCartesianSetpoint({TaskAxis::x, TaskAxis::y}, (Vector(2) << -0.5, 0.8).finished());
  ClosedLoopOptions options;
  options.method = method;
  options.duration = 2.0;
  options.step = 1e-3;
  options.recordInterval = 1e-3;
  options.footprint = footprint;
  options.targetNoise = noise;
  options.jointNoise = noise;
  options.noiseSeed = seed;
  return runClosedLoopIk(makePlanarTwoLink(), *reference, (Vector(2) << 0.5, 0.5).finished(), options);
}

TEST(FuzzyPdType2, ZeroFootprintLoopIsTheTypeOneLoopBitForBit) {
  for (double noise : {0.0, 0.01}) {
    const ClosedLoopRun typeOne = twoLinkFuzzyRun(ClosedLoopMethod::fuzzy_pd, 0.0, noise, 3);
    const ClosedLoopRun typeTwo = twoLinkFuzzyRun(ClosedLoopMethod::fuzzy_pd_t2, 0.0, noise, 3);
    ASSERT_EQ(typeOne.q.size(), typeTwo.q.size());
    for (std::size_t k = 0; k < typeOne.q.size(); ++k) {
      ASSERT_EQ(typeOne.q[k], typeTwo.q[k]) << "sample " << k;
      ASSERT_EQ(typeOne.qDot[k], typeTwo.qDot[k]) << "sample " << k;
    }
    EXPECT_EQ(typeOne.iae, typeTwo.iae);
  }
  // A positive footprint changes the loop (so the equality above is not vacuous).
  const ClosedLoopRun blurred = twoLinkFuzzyRun(ClosedLoopMethod::fuzzy_pd_t2, 0.1, 0.0, 3);
  EXPECT_NE(blurred.q.back(), twoLinkFuzzyRun(ClosedLoopMethod::fuzzy_pd, 0.0, 0.0, 3).q.back());
}

// The scara_fuzzy_t2_noise and puma560_fuzzy_t2_noise set-ups (4 task axes; 3 axes on 6 joints): δ = 0 is the
// type-1 loop bit for bit with noise, and the δ = 0.1 loop reaches the set-point (‖e‖ < 1 mm) without noise.
TEST(FuzzyPdType2, OnTheScaraAndThePumaZeroFootprintIsTypeOneAndTheBlurredLoopConverges) {
  struct Case {
    KinematicChain chain;
    std::vector<TaskAxis> axes;
    Vector q0, q1;
  };
  std::vector<Case> cases;
  cases.push_back({makeScara(), {TaskAxis::x, TaskAxis::y, TaskAxis::z, TaskAxis::yaw},
                   (Vector(4) << 0.0, kPi / 2, 1.0, 0.0).finished(), (Vector(4) << 0.6, 1.1, 1.5, 0.4).finished()});
  cases.push_back({makePuma560(), {TaskAxis::x, TaskAxis::y, TaskAxis::z}, Vector::Zero(6),
                   (Vector(6) << 0.4, -0.3, 0.3, 0.0, 0.0, 0.0).finished()});
  for (const Case& c : cases) {
    KinematicData data(c.chain);
    Vector target(static_cast<Eigen::Index>(c.axes.size()));
    Matrix jacobian(target.size(), c.chain.dof());
    taskCoordinates(c.chain, c.axes, c.q1, data, target, jacobian);
    const auto reference = makeCartesianSetpoint(c.axes, target);
    const auto run = [&](ClosedLoopMethod method, double footprint, double noise, double duration) {
      ClosedLoopOptions options;
      options.method = method;
      options.duration = duration;
      options.step = 1e-3;
      options.footprint = footprint;
      options.targetNoise = options.jointNoise = noise;
      return runClosedLoopIk(c.chain, *reference, c.q0, options);
    };
    const ClosedLoopRun typeOne = run(ClosedLoopMethod::fuzzy_pd, 0.0, 0.01, 1.0);
    const ClosedLoopRun typeTwo = run(ClosedLoopMethod::fuzzy_pd_t2, 0.0, 0.01, 1.0);
    ASSERT_EQ(typeOne.q.size(), typeTwo.q.size());
    for (std::size_t k = 0; k < typeOne.q.size(); ++k) ASSERT_EQ(typeOne.q[k], typeTwo.q[k]) << c.chain.name() << " " << k;
    const ClosedLoopRun blurred = run(ClosedLoopMethod::fuzzy_pd_t2, 0.1, 0.0, 6.0);
    ASSERT_TRUE(blurred.completed) << blurred.message;
    EXPECT_LT(blurred.error.back().norm(), 1e-3) << c.chain.name();
    EXPECT_GT(blurred.error.front().norm(), 0.1) << c.chain.name();  // a real move, not a start on the target
  }
}

TEST(ClosedLoopNoise, SeededReproducibleAndMeasuredAgainstTheTruth) {
  const ClosedLoopRun clean = twoLinkFuzzyRun(ClosedLoopMethod::fuzzy_pd, 0.0, 0.0, 1);
  const ClosedLoopRun a = twoLinkFuzzyRun(ClosedLoopMethod::fuzzy_pd, 0.0, 0.01, 1);
  const ClosedLoopRun b = twoLinkFuzzyRun(ClosedLoopMethod::fuzzy_pd, 0.0, 0.01, 1);
  const ClosedLoopRun c = twoLinkFuzzyRun(ClosedLoopMethod::fuzzy_pd, 0.0, 0.01, 2);
  EXPECT_EQ(a.q.back(), b.q.back());
  EXPECT_NE(a.q.back(), c.q.back());
  EXPECT_NE(a.q.back(), clean.q.back());
  // The recorded error is x_d − FK(q) of the true joints and the noise-free target, whatever the loop saw.
  const KinematicChain chain = makePlanarTwoLink();
  for (std::size_t k = 0; k < a.q.size(); k += 97) {
    const Eigen::Vector3d p = forwardKinematics(chain, a.q[k]).translation();
    EXPECT_NEAR(a.error[k][0], -0.5 - p.x(), 1e-14);
    EXPECT_NEAR(a.error[k][1], 0.8 - p.y(), 1e-14);
    EXPECT_EQ(a.xDesired[k], (Vector(2) << -0.5, 0.8).finished());
  }
}

TEST(ClosedLoopOptions, RejectsBadDampingFootprintAndNoise) {
  const auto reference = makeCartesianSetpoint({TaskAxis::x, TaskAxis::y}, (Vector(2) << -0.5, 0.8).finished());
  const KinematicChain chain = makePlanarTwoLink();
  const Vector q0 = (Vector(2) << 0.5, 0.5).finished();
  const auto run = [&](auto edit) {
    ClosedLoopOptions options;
    options.method = ClosedLoopMethod::dls_fuzzy;
    options.duration = 0.01;
    options.step = 1e-3;
    edit(options);
    return runClosedLoopIk(chain, *reference, q0, options);
  };
  EXPECT_THROW(run([](ClosedLoopOptions& o) { o.dampingMax = 0; }), InputError);
  EXPECT_THROW(run([](ClosedLoopOptions& o) { o.dampingMin = 0.2; }), InputError);
  EXPECT_THROW(run([](ClosedLoopOptions& o) { o.manipulabilityThreshold = -1; }), InputError);
  EXPECT_THROW(run([](ClosedLoopOptions& o) { o.dampingErrorScale = 0; }), InputError);
  EXPECT_THROW(run([](ClosedLoopOptions& o) { o.targetNoise = -0.1; }), InputError);
  EXPECT_THROW(run([](ClosedLoopOptions& o) { o.method = ClosedLoopMethod::fuzzy_pd_t2; o.footprint = 0.3; }), InputError);
  EXPECT_THROW(run([](ClosedLoopOptions& o) {
                 o.method = ClosedLoopMethod::fuzzy_pd_t2;
                 o.integrator = ClosedLoopIntegrator::rosenbrock2;
               }),
               InputError);
  EXPECT_NO_THROW(run([](ClosedLoopOptions&) {}));
  EXPECT_THROW(closedLoopMethodFromString("dls_fuzy"), InputError);
  EXPECT_EQ(closedLoopMethodFromString("fuzzy_pd_t2"), ClosedLoopMethod::fuzzy_pd_t2);
}

void expectScenarioError(const std::string& text, const std::string& named) {
  try {
    (void)parseIkScenario(text);
    ADD_FAILURE() << "accepted: " << text;
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find(named), std::string::npos) << error.what();
  }
}

TEST(IkScenario, ReadsEveryKeyAndNamesTheBadOnes) {
  const IkScenario scenario = parseIkScenario(R"({
      "model": "scara", "method": "dls_fuzzy", "q0": [0, 1.5, 1, 0], "start": 0.5, "duration": 3, "step": 1e-4,
      "record_interval": 2e-3, "integrator": "rk4", "convergence_tolerance": 1e-4, "gain": 7,
      "trajectory": {"kind": "line", "from": [1, 1, 1, 0], "to": [1.2, 1.2, 1, 0], "period": 2},
      "damping": {"lambda": 0.2, "lambda_min": 0.01, "lambda_max": 0.3, "manipulability_threshold": 0.15,
                  "error_scale": 0.02},
      "fuzzy": {"ke": 0.4, "kd": 0.1, "kf": 20, "footprint": 0.12},
      "noise": {"target": 0.001, "joints": 0.002, "seed": 9}})");
  const ClosedLoopOptions& o = scenario.options;
  EXPECT_EQ(scenario.model, "scara");
  EXPECT_EQ(o.method, ClosedLoopMethod::dls_fuzzy);
  EXPECT_EQ(scenario.trajectory, "line");
  EXPECT_EQ(scenario.to, (std::vector<double>{1.2, 1.2, 1, 0}));
  EXPECT_DOUBLE_EQ(scenario.period, 2);
  EXPECT_DOUBLE_EQ(o.startTime, 0.5);
  EXPECT_DOUBLE_EQ(o.duration, 3);
  EXPECT_DOUBLE_EQ(o.step, 1e-4);
  EXPECT_DOUBLE_EQ(o.recordInterval, 2e-3);
  EXPECT_DOUBLE_EQ(o.convergenceTolerance, 1e-4);
  EXPECT_DOUBLE_EQ(o.clikGain, 7);
  EXPECT_DOUBLE_EQ(o.dlsDamping, 0.2);
  EXPECT_DOUBLE_EQ(o.dampingMin, 0.01);
  EXPECT_DOUBLE_EQ(o.dampingMax, 0.3);
  EXPECT_TRUE(scenario.manipulabilityThresholdGiven);
  EXPECT_DOUBLE_EQ(o.manipulabilityThreshold, 0.15);
  EXPECT_DOUBLE_EQ(o.dampingErrorScale, 0.02);
  EXPECT_DOUBLE_EQ(o.fuzzyKe, 0.4);
  EXPECT_DOUBLE_EQ(o.fuzzyKd, 0.1);
  EXPECT_DOUBLE_EQ(o.fuzzyKf, 20);
  EXPECT_DOUBLE_EQ(o.footprint, 0.12);
  EXPECT_DOUBLE_EQ(o.targetNoise, 0.001);
  EXPECT_DOUBLE_EQ(o.jointNoise, 0.002);
  EXPECT_EQ(o.noiseSeed, 9u);
  const IkRunSetup setup = resolveIkScenario(scenario, makeScara());
  EXPECT_DOUBLE_EQ(setup.options.manipulabilityThreshold, 0.15);
  EXPECT_EQ(setup.reference->dimension(), 4);

  expectScenarioError(R"({"model": "scara", "dampin": {}})", "\"dampin\"");
  expectScenarioError(R"({"model": "scara", "damping": {"lambda_mx": 1}})", "damping.lambda_mx");
  expectScenarioError(R"({"model": "scara", "damping": {"lambda_max": -1}})", "damping.lambda_max");
  expectScenarioError(R"({"model": "scara", "damping": {"lambda_max": 0.1, "lambda_min": 0.2}})", "damping.lambda_min");
  expectScenarioError(R"({"model": "scara", "damping": {"manipulability_threshold": 0}})", "damping.manipulability_threshold");
  expectScenarioError(R"({"model": "scara", "fuzzy": {"footprint": 0.25}})", "fuzzy.footprint");
  expectScenarioError(R"({"model": "scara", "fuzzy": {"footprint": "wide"}})", "fuzzy.footprint");
  expectScenarioError(R"({"model": "scara", "noise": {"joints": -1}})", "noise.joints");
  expectScenarioError(R"({"model": "scara", "noise": {"seed": -3}})", "noise.seed");
  expectScenarioError(R"({"model": "scara", "method": "dls_fuzy"})", "dls_fuzy");
  expectScenarioError(R"({"model": "scara", "trajectory": {"kind": "circle"}})", "trajectory.kind");
  expectScenarioError(R"({"model": "scara", "trajectory": {"kind": "line", "from": [1, 2]}})", "trajectory.to");
  expectScenarioError(R"({"method": "dls"})", "model");
  expectScenarioError(R"({"model": "scara", "gain": 0})", "gain");
  expectScenarioError(R"({"model": "scara", "trajectory": {"kind": "point", "point": [1, 2, 3, 0]}, "step": 0})", "step");
  expectScenarioError("{\"model\": ", "not valid JSON");
  // Without a threshold the model's own default is used (10 % of its largest manipulability).
  const IkScenario defaults = parseIkScenario(R"({"model": "scara", "trajectory": {"kind": "scara_3_56"}})");
  const IkRunSetup resolved = resolveIkScenario(defaults, makeScara());
  EXPECT_NEAR(resolved.options.manipulabilityThreshold,
              defaultManipulabilityThreshold(makeScara(), resolved.reference->axes()), 0.0);
  EXPECT_GT(resolved.options.manipulabilityThreshold, 0.09);  // SCARA: max w = L11 L2 = 1
  EXPECT_LE(resolved.options.manipulabilityThreshold, 0.1);
  EXPECT_THROW((void)resolveIkScenario(parseIkScenario(R"({"model": "puma560", "trajectory": {"kind": "scara_3_49"}})"),
                                       makePuma560()),
               InputError);
}

TEST(CartesianLine, OnePassOutAndBackThenHeld) {
  const Vector from = (Vector(2) << 1.0, 0.0).finished(), to = (Vector(2) << 2.0, 1.0).finished();
  const auto line = makeCartesianLine({TaskAxis::x, TaskAxis::y}, from, to, 4.0);
  Vector x(2), v(2), a(2), xp(2), vp(2), ap(2), xm(2), vm(2), am(2);
  line->evaluate(2.0, x, v, a);
  EXPECT_LT((x - to).norm(), 1e-15);
  for (double t : {0.0, 4.0, 5.0, -1.0}) {
    line->evaluate(t, x, v, a);
    EXPECT_LT((x - from).norm(), 1e-15) << t;
    EXPECT_LT(v.norm(), 1e-15) << t;
  }
  for (double t : {0.3, 1.7, 3.1}) {
    const double h = 1e-6;
    line->evaluate(t, x, v, a);
    line->evaluate(t + h, xp, vp, ap);
    line->evaluate(t - h, xm, vm, am);
    EXPECT_LT(((xp - xm) / (2 * h) - v).norm(), 1e-8);
    EXPECT_LT(((vp - vm) / (2 * h) - a).norm(), 1e-6);
  }
  EXPECT_THROW(makeCartesianLine({TaskAxis::x, TaskAxis::y}, from, to, 0.0), InputError);
  EXPECT_THROW(makeCartesianLine({TaskAxis::x}, from, to, 1.0), InputError);
}

}  // namespace
}  // namespace armlab
