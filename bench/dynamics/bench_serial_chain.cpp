// Cost of the serial-chain dynamics in the integrator's inner loop, per model: computeTerms (M, N, G, F and the
// bias), forwardDynamics (M by the CRBA + the bias by the RNEA at q̈ = 0 + in-place Cholesky), the two forward
// dynamics it was chosen against (issue 16: computeTerms + Cholesky, the path before; the articulated-body algorithm),
// inverseDynamics (RNEA, the computed-torque laws' path). For scale, the closed-form TwoLinkArm and Orocos KDL's
// ChainDynParam (M, C q̇, G — it gives no N matrix) on the same chains. And the EKF Jacobian's model work, the
// tangent recursions against the closed forms (docs/estimation.md).
//   ./build/bench/dynamics/armlab_bench_dynamics --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>

#include <kdl/chaindynparam.hpp>

#include "armlab/model/robot_library.hpp"
#include "armlab/model/two_link_arm.hpp"
#include "armlab/model/urdf_import.hpp"
#include "alternating.hpp"
#include "kdl_chain.hpp"

namespace {

using armlab::DynamicsData;
using armlab::DynamicsModel;
using armlab::Matrix;
using armlab::Vector;

struct State {
  Vector q, qd, torque;
};

State stateFor(const DynamicsModel& model) {
  const int n = model.dof();
  return {Vector::LinSpaced(n, -0.6, 0.9), Vector::LinSpaced(n, 0.8, -0.5), Vector::LinSpaced(n, 2.0, -1.0)};
}

// q alternates between two configurations from one iteration to the next (alternating.hpp): a fixed q would time
// only what follows the chains' cached kinematic pass. (Before, these benchmarks used one fixed state; their figures
// in docs/serial_chains.md say so.)
using armlab::bench::alternating;
using armlab::bench::shifted;

void computeTerms(benchmark::State& state, const DynamicsModel& model) {
  const State s = stateFor(model);
  DynamicsData data(model.dof());
  alternating(state, s.q, shifted(s.q), [&](const Vector& q) {
    model.computeTerms(q, s.qd, data);
    benchmark::DoNotOptimize(data.bias.data());
  });
}

void forwardDynamics(benchmark::State& state, const DynamicsModel& model) {
  const State s = stateFor(model);
  DynamicsData data(model.dof());
  alternating(state, s.q, shifted(s.q), [&](const Vector& q) {
    model.forwardDynamics(q, s.qd, s.torque, data);
    benchmark::DoNotOptimize(data.acceleration.data());
  });
}

// The forward dynamics before issue 16: every term (the full N), then q̈ = M⁻¹ (τ − bias) by Cholesky.
void forwardDynamicsTermsCholesky(benchmark::State& state, const armlab::SerialChainDynamics& model) {
  const State s = stateFor(model);
  const int n = model.dof();
  DynamicsData data(n);
  Matrix factorStorage(n, n);
  alternating(state, s.q, shifted(s.q), [&](const Vector& q) {
    model.computeTerms(q, s.qd, data);
    factorStorage = data.mass;
    Eigen::LLT<Eigen::Ref<Matrix>> cholesky(factorStorage);
    data.acceleration = s.torque - data.bias;
    cholesky.solveInPlace(data.acceleration);
    benchmark::DoNotOptimize(data.acceleration.data());
  });
}

void forwardDynamicsAba(benchmark::State& state, const armlab::SerialChainDynamics& model) {
  const State s = stateFor(model);
  armlab::SerialChainData data(model.chain());
  Vector acceleration(model.dof());
  alternating(state, s.q, shifted(s.q), [&](const Vector& q) {
    armlab::computeForwardDynamicsAba(model, data, q, s.qd, s.torque, acceleration);
    benchmark::DoNotOptimize(acceleration.data());
  });
}

void inverseDynamics(benchmark::State& state, const DynamicsModel& model) {
  const State s = stateFor(model);
  DynamicsData data(model.dof());
  Vector torque(model.dof());
  alternating(state, s.q, shifted(s.q), [&](const Vector& q) {
    model.inverseDynamics(q, s.qd, s.torque, data, torque);
    benchmark::DoNotOptimize(torque.data());
  });
}

// The EKF's Jacobian work on a chain: the joint-frame tangent recursions (∂τ/∂q and ∂τ/∂q̇, after M by the
// joint-frame CRBA, the RNEA bias and an LLT for q̈: the path before) against the one base-frame pass with closed
// forms (computeForwardDynamicsDerivatives: M, its Cholesky, q̈, both derivatives). q moves every iteration so that
// no pass is reused from the workspace's keys.
void derivativesByTangentRecursions(benchmark::State& state, const armlab::SerialChainDynamics& model) {
  State s = stateFor(model);
  const int n = model.dof();
  armlab::SerialChainData data(model.chain());
  Matrix mass(n, n), byPosition(n, n), byVelocity(n, n);
  Vector bias(n), acceleration(n);
  const Vector zero = Vector::Zero(n);
  Eigen::LLT<Matrix> factor(n);
  double t = 0.0;
  for (auto _ : state) {
    t += 1e-3;
    s.q[0] = -0.6 + 0.1 * std::sin(t);
    armlab::computeJointFrameMassMatrix(model, data, s.q, s.qd, mass);
    armlab::computeInverseDynamicsRnea(model, data, s.q, s.qd, zero, bias);
    factor.compute(mass);
    acceleration = factor.solve(s.torque - bias);
    armlab::computeInverseDynamicsDerivatives(model, data, s.q, s.qd, acceleration, byPosition, byVelocity);
    benchmark::DoNotOptimize(byPosition.data());
  }
}

void derivativesInClosedForm(benchmark::State& state, const armlab::SerialChainDynamics& model) {
  State s = stateFor(model);
  const int n = model.dof();
  armlab::SerialChainData data(model.chain());
  Matrix factor(n, n), byPosition(n, n), byVelocity(n, n);
  Vector acceleration(n);
  double t = 0.0;
  for (auto _ : state) {
    t += 1e-3;
    s.q[0] = -0.6 + 0.1 * std::sin(t);
    armlab::computeForwardDynamicsDerivatives(model, data, s.q, s.qd, s.torque, factor, acceleration, byPosition,
                                              byVelocity);
    benchmark::DoNotOptimize(byPosition.data());
  }
}

void kdlTerms(benchmark::State& state, const armlab::SerialChainDynamics& model) {
  const KDL::Chain chain = armlab::testing::toKdlChain(model);
  const Eigen::Vector3d g = model.activeGravity();
  KDL::ChainDynParam dynParam(chain, KDL::Vector(g.x(), g.y(), g.z()));
  const State s = stateFor(model);
  const auto n = static_cast<unsigned>(model.dof());
  KDL::JntArray q(n), qd(n), coriolis(n), gravity(n);
  q.data = s.q;
  qd.data = s.qd;
  KDL::JntSpaceInertiaMatrix mass(n);
  KDL::JntArray otherQ(n);
  otherQ.data = shifted(s.q);
  // As ArmLab's benchmarks, although KDL keeps no cache.
  alternating(state, q, otherQ, [&](const KDL::JntArray& at) {
    dynParam.JntToMass(at, mass);
    dynParam.JntToCoriolis(at, qd, coriolis);
    dynParam.JntToGravity(at, gravity);
    benchmark::DoNotOptimize(gravity.data.data());
  });
}

const int registered = [] {
  static const armlab::TwoLinkArm twoLink(armlab::TwoLinkPhysicalParameters::thesisEquivalent());
  static const std::vector<armlab::SerialChainDynamics> chains = {
      armlab::makePlanarTwoLinkChain(), armlab::makeScaraDynamics(), armlab::makePuma560Dynamics(),
      armlab::importShippedUrdfRobot("ur5e").dynamics, armlab::importShippedUrdfRobot("panda_like").dynamics};
  benchmark::RegisterBenchmark("computeTerms/two_link_closed_form", [](benchmark::State& s) { computeTerms(s, twoLink); });
  benchmark::RegisterBenchmark("forwardDynamics/two_link_closed_form",
                               [](benchmark::State& s) { forwardDynamics(s, twoLink); });
  for (const auto& chain : chains) {
    const armlab::SerialChainDynamics* model = &chain;
    benchmark::RegisterBenchmark(("computeTerms/" + chain.name()).c_str(),
                                 [model](benchmark::State& s) { computeTerms(s, *model); });
    benchmark::RegisterBenchmark(("forwardDynamics/" + chain.name()).c_str(),
                                 [model](benchmark::State& s) { forwardDynamics(s, *model); });
    benchmark::RegisterBenchmark(("forwardDynamicsTermsCholesky/" + chain.name()).c_str(),
                                 [model](benchmark::State& s) { forwardDynamicsTermsCholesky(s, *model); });
    benchmark::RegisterBenchmark(("forwardDynamicsAba/" + chain.name()).c_str(),
                                 [model](benchmark::State& s) { forwardDynamicsAba(s, *model); });
    benchmark::RegisterBenchmark(("inverseDynamicsRnea/" + chain.name()).c_str(),
                                 [model](benchmark::State& s) { inverseDynamics(s, *model); });
    benchmark::RegisterBenchmark(("derivativesByTangentRecursions/" + chain.name()).c_str(),
                                 [model](benchmark::State& s) { derivativesByTangentRecursions(s, *model); });
    benchmark::RegisterBenchmark(("derivativesInClosedForm/" + chain.name()).c_str(),
                                 [model](benchmark::State& s) { derivativesInClosedForm(s, *model); });
    benchmark::RegisterBenchmark(("kdlMassCoriolisGravity/" + chain.name()).c_str(),
                                 [model](benchmark::State& s) { kdlTerms(s, *model); });
  }
  return 0;
}();

}  // namespace

BENCHMARK_MAIN();
