// The shared kinematic passes (issue 16): computeJointFrameMotion (RNEA, reference torque, derivatives) skips the
// transforms and velocities, computeChainMotion (terms, CRBA, ABA) the frames, axes, velocities and inertias, that the workspace
// already holds for the same bits of the chain, q, q̇ (and links), so a run's plant reuses what the nominal model
// computed at the same (q, q̇) in the same integrator stage. Reused values are the results of the same
// operations on the same bits, so every result must equal, bit for bit, the one from a fresh workspace — and
// anything that differs (another chain of the same joint count, other link inertias, q or q̇ one ulp away, a pass
// without velocities) must be recomputed, which these tests would catch as a bit difference.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include "armlab/model/robot_library.hpp"
#include "armlab/model/uncertainty.hpp"
#include "chain_test_models.hpp"

namespace armlab {
namespace {

std::vector<SerialChainDynamics> everyChain() { return testing::allTestModelsAndShippedRobots(); }

bool sameBits(const Vector& x, const Vector& y) {
  return x.size() == y.size() && std::memcmp(x.data(), y.data(), sizeof(double) * x.size()) == 0;
}

// The plant's q̈ and the nominal model's inverse dynamics, each from a workspace of its own (nothing to reuse).
Vector freshAcceleration(const SerialChainDynamics& model, const Vector& q, const Vector& qd, const Vector& torque) {
  SerialChainData workspace(model.chain());
  Vector acceleration(model.dof());
  EXPECT_TRUE(computeForwardDynamicsAba(model, workspace, q, qd, torque, acceleration));
  return acceleration;
}
Vector freshInverse(const SerialChainDynamics& model, const Vector& q, const Vector& qd, const Vector& qdd) {
  SerialChainData workspace(model.chain());
  Vector torque(model.dof());
  computeInverseDynamicsRnea(model, workspace, q, qd, qdd, torque);
  return torque;
}

struct State {
  Vector q, qd, v;
};
std::vector<State> states(const SerialChainDynamics& m, int count) {
  std::mt19937_64 random(1616);
  std::normal_distribution<double> normal(0.0, 1.0);
  std::vector<State> result;
  for (int i = 0; i < count; ++i) {
    State s{sampleConfiguration(m.chain(), random, true), Vector(m.dof()), Vector(m.dof())};
    for (int j = 0; j < m.dof(); ++j) s.qd[j] = 2.0 * normal(random), s.v[j] = 10.0 * normal(random);
    result.push_back(s);
  }
  return result;
}

SerialChainDynamics heavier(const SerialChainDynamics& m) {
  ModelUncertainty plus10;
  plus10.massPercent = 10.0;
  return dynamic_cast<const SerialChainDynamics&>(*m.perturbed(plus10));
}

// What the simulator does in each stage: the controller's inverse dynamics on the nominal model (joint-frame pass),
// then the plant's forward dynamics at the same (q, q̇) (base-frame pass) — with the exact model and with a plant
// 10 % heavier. Then the other order.
TEST(SharedChainMotion, NominalThenPlantEqualsFreshBitForBit) {
  for (const auto& nominal : everyChain()) {
    DynamicsData data(nominal.dof());
    Vector torque(nominal.dof());
    for (const SerialChainDynamics& plant : {nominal, heavier(nominal)}) {
      for (const State& s : states(nominal, 10)) {
        nominal.inverseDynamics(s.q, s.qd, s.v, data, torque);
        EXPECT_TRUE(sameBits(torque, freshInverse(nominal, s.q, s.qd, s.v))) << nominal.name();
        plant.forwardDynamics(s.q, s.qd, torque, data);
        EXPECT_TRUE(sameBits(data.acceleration, freshAcceleration(plant, s.q, s.qd, torque))) << plant.name();
        nominal.inverseDynamics(s.q, s.qd, data.acceleration, data, torque);
        EXPECT_TRUE(sameBits(torque, freshInverse(nominal, s.q, s.qd, data.acceleration))) << nominal.name();
      }
    }
  }
}

// The reuse itself, seen through a workspace whose fields are altered behind its key's back. The joint-frame pass
// (RNEA, reference torque, derivatives): after the nominal model's RNEA, a 10 % heavier model at the same (q, q̇)
// reads the velocities left there (an altered one changes its torque) whatever its links, since body inertias in
// joint frames are constants of each model, not part of the pass.
TEST(SharedChainMotion, AnotherModelReadsTheJointFramePass) {
  const SerialChainDynamics nominal = makePuma560Dynamics();
  const SerialChainDynamics plant = heavier(nominal);
  const State s = states(nominal, 1).front();
  const int n = nominal.dof();
  Vector torque(n), heavierTorque(n);
  SerialChainData workspace(nominal.chain());
  computeInverseDynamicsRnea(nominal, workspace, s.q, s.qd, s.v, torque);
  workspace.jointFrames.velocities[static_cast<std::size_t>(n - 1)].angular[0] += 1.0;  // the last body's ω_x
  computeInverseDynamicsRnea(plant, workspace, s.q, s.qd, s.v, heavierTorque);
  EXPECT_FALSE(sameBits(heavierTorque, freshInverse(plant, s.q, s.qd, s.v)));
  // Clearing the key makes the next pass compute everything again.
  workspace.jointFrames.key.transforms = false;
  computeInverseDynamicsRnea(plant, workspace, s.q, s.qd, s.v, heavierTorque);
  EXPECT_TRUE(sameBits(heavierTorque, freshInverse(plant, s.q, s.qd, s.v)));
}

// The base-frame pass (the terms M, N, G, the CRBA, the ABA, the regressor): the second model at the same (q, q̇) reads the
// velocities left there, and the inertias only when its links are the same (a 10 % heavier model recomputes them).
TEST(SharedChainMotion, TermsReadTheBaseFramePassAndRecomputeOnlyOtherInertias) {
  const SerialChainDynamics nominal = makePuma560Dynamics();
  const SerialChainDynamics plant = heavier(nominal);
  const State s = states(nominal, 1).front();
  const int n = nominal.dof();
  Matrix mass(n, n), coriolis(n, n), freshMass(n, n), freshCoriolis(n, n);
  Vector gravity(n), freshGravity(n);
  SerialChainData workspace(nominal.chain());
  auto fresh = [&] {
    SerialChainData own(plant.chain());
    computeMassCoriolisGravity(plant, own, s.q, s.qd, freshMass, freshCoriolis, freshGravity);
    return own.inertias[0];
  };
  computeMassCoriolisGravity(nominal, workspace, s.q, s.qd, mass, coriolis, gravity);
  workspace.velocities[static_cast<std::size_t>(n - 1)][0] += 1.0;  // not recomputed, so the plant's N uses it
  workspace.inertias[0](5, 5) += 1.0;                                // recomputed for the plant's other links
  computeMassCoriolisGravity(plant, workspace, s.q, s.qd, mass, coriolis, gravity);
  EXPECT_EQ(workspace.inertias[0], fresh());
  EXPECT_NE(coriolis, freshCoriolis);
  workspace.motionKey.geometry = false;
  computeMassCoriolisGravity(plant, workspace, s.q, s.qd, mass, coriolis, gravity);
  fresh();
  EXPECT_EQ(coriolis, freshCoriolis);
  EXPECT_EQ(mass, freshMass);
}

// Two different chains with the same joint count share the thread's workspace: the second must not see the first's
// frames.
TEST(SharedChainMotion, AnotherChainOfTheSameJointCountIsRecomputed) {
  const std::vector<SerialChainDynamics> chains = everyChain();
  int pairs = 0;
  for (const auto& first : chains) {
    for (const auto& second : chains) {
      if (&first == &second || first.dof() != second.dof()) continue;
      ++pairs;
      DynamicsData data(first.dof());
      Vector torque(first.dof());
      const State s = states(first, 1).front();
      first.inverseDynamics(s.q, s.qd, s.v, data, torque);
      second.forwardDynamics(s.q, s.qd, torque, data);
      EXPECT_TRUE(sameBits(data.acceleration, freshAcceleration(second, s.q, s.qd, torque)))
          << first.name() << " then " << second.name();
    }
  }
  EXPECT_GE(pairs, 2);  // the PUMA 560, the PUMA URDF and the UR5e have six joints each
}

// q or q̇ one ulp away, and −0.0 for +0.0 (sin(−0.0) = −0.0), are new inputs; a pass without velocities (the mass
// matrix) leaves none to reuse.
TEST(SharedChainMotion, NeighbouringInputsAndPassesWithoutVelocityAreRecomputed) {
  for (const auto& m : everyChain()) {
    const int n = m.dof();
    DynamicsData data(n);
    Vector torque(n);
    Matrix mass(n, n);
    const State s = states(m, 1).front();
    Vector qNext = s.q, qdNext = s.qd, qZero = Vector::Zero(n), qNegativeZero = Vector::Constant(n, -0.0);
    qNext[n - 1] = std::nextafter(qNext[n - 1], 10.0);
    qdNext[0] = std::nextafter(qdNext[0], 10.0);

    m.inverseDynamics(s.q, s.qd, s.v, data, torque);
    m.inverseDynamics(qNext, s.qd, s.v, data, torque);
    EXPECT_TRUE(sameBits(torque, freshInverse(m, qNext, s.qd, s.v))) << m.name() << " q one ulp away";
    m.inverseDynamics(qNext, qdNext, s.v, data, torque);
    EXPECT_TRUE(sameBits(torque, freshInverse(m, qNext, qdNext, s.v))) << m.name() << " q̇ one ulp away";

    m.massMatrix(s.q, mass);  // frames and inertias at s.q, no velocities
    m.inverseDynamics(s.q, s.qd, s.v, data, torque);
    EXPECT_TRUE(sameBits(torque, freshInverse(m, s.q, s.qd, s.v))) << m.name() << " after the mass matrix";

    m.inverseDynamics(qZero, s.qd, s.v, data, torque);
    m.inverseDynamics(qNegativeZero, s.qd, s.v, data, torque);
    EXPECT_TRUE(sameBits(torque, freshInverse(m, qNegativeZero, s.qd, s.v))) << m.name() << " −0.0 after +0.0";
  }
}

}  // namespace
}  // namespace armlab
