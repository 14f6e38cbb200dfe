// Bad input gets an InputError naming the problem, never a crash or a NaN; and the integrator's calls do not allocate.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <limits>
#include <new>

#include "armlab/kinematics/models.hpp"
#include "armlab/model/uncertainty.hpp"
#include "armlab/util/error.hpp"
#include "chain_test_models.hpp"

// Counting global allocations (this test binary only) to show computeTerms / forwardDynamics allocate nothing once
// the per-thread workspace exists.
namespace {
std::atomic<long> allocationCount{0};
}
void* operator new(std::size_t size) {
  allocationCount.fetch_add(1, std::memory_order_relaxed);
  if (void* memory = std::malloc(size == 0 ? 1 : size)) return memory;
  throw std::bad_alloc();
}
void operator delete(void* memory) noexcept { std::free(memory); }
void operator delete(void* memory, std::size_t) noexcept { std::free(memory); }

namespace armlab {
namespace {

const double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(SerialChainErrors, NonFiniteOrWronglySizedStateIsRejected) {
  const auto puma = makePuma560Dynamics();
  DynamicsData data(6);
  Matrix mass(6, 6);
  Vector q = Vector::Zero(6), qd = Vector::Zero(6), torque = Vector::Zero(6), out(6);
  Vector bad = q;
  bad[3] = kNaN;
  EXPECT_THROW(puma.massMatrix(bad, mass), InputError);
  EXPECT_THROW(puma.computeTerms(bad, qd, data), InputError);
  EXPECT_THROW(puma.computeTerms(q, bad, data), InputError);
  EXPECT_THROW(puma.forwardDynamics(q, qd, bad, data), InputError);
  EXPECT_THROW(puma.inverseDynamics(q, qd, bad, data, out), InputError);
  EXPECT_THROW(puma.potentialEnergy(bad), InputError);
  Vector infinite = q;
  infinite[0] = std::numeric_limits<double>::infinity();
  EXPECT_THROW(puma.gravity(infinite, out), InputError);
  const Vector shorter = Vector::Zero(5);
  EXPECT_THROW(puma.massMatrix(shorter, mass), InputError);
  EXPECT_THROW(puma.coriolisMatrix(q, shorter, mass), InputError);
  EXPECT_THROW(puma.friction(shorter, out), InputError);
  Matrix wrongMass(5, 5);
  EXPECT_THROW(puma.massMatrix(q, wrongMass), InputError);
  DynamicsData wrongData(2);
  EXPECT_THROW(puma.computeTerms(q, qd, wrongData), InputError);
  Vector wrongOut(3);
  EXPECT_THROW(puma.gravity(q, wrongOut), InputError);
  try {
    puma.massMatrix(bad, mass);
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("joint 4"), std::string::npos) << error.what();
  }
}

SerialChainInertialParameters planarParameters() {
  SerialChainInertialParameters p;
  LinkInertia rod;
  rod.mass = 1.0;
  rod.centreOfMass = Eigen::Vector3d(-0.5, 0.0, 0.0);
  rod.inertia = Eigen::Vector3d(0.0, 0.1, 0.1).asDiagonal();
  p.links = {rod, rod};
  return p;
}

TEST(SerialChainErrors, InvalidParametersAreRejected) {
  const KinematicChain chain = makePlanarTwoLink(1.0, 1.0);
  EXPECT_NO_THROW(SerialChainDynamics("ok", chain, planarParameters()));

  auto negativeMass = planarParameters();
  negativeMass.links[1].mass = -1.0;
  EXPECT_THROW(SerialChainDynamics("x", chain, negativeMass), InputError);

  auto nanCentre = planarParameters();
  nanCentre.links[0].centreOfMass.x() = kNaN;
  EXPECT_THROW(SerialChainDynamics("x", chain, nanCentre), InputError);

  auto asymmetric = planarParameters();
  asymmetric.links[0].inertia(0, 1) = 0.01;
  EXPECT_THROW(SerialChainDynamics("x", chain, asymmetric), InputError);

  auto indefinite = planarParameters();
  indefinite.links[0].inertia(2, 2) = -0.1;
  EXPECT_THROW(SerialChainDynamics("x", chain, indefinite), InputError);

  auto tooFewLinks = planarParameters();
  tooFewLinks.links.pop_back();
  EXPECT_THROW(SerialChainDynamics("x", chain, tooFewLinks), InputError);

  auto wrongFrictionSize = planarParameters();
  wrongFrictionSize.viscous = Vector::Ones(3);
  EXPECT_THROW(SerialChainDynamics("x", chain, wrongFrictionSize), InputError);

  auto negativeFriction = planarParameters();
  negativeFriction.coulomb = Eigen::Vector2d(1.0, -1.0);
  EXPECT_THROW(SerialChainDynamics("x", chain, negativeFriction), InputError);

  auto negativeArmature = planarParameters();
  negativeArmature.armature = Eigen::Vector2d(-0.1, 0.0);
  EXPECT_THROW(SerialChainDynamics("x", chain, negativeArmature), InputError);

  auto nanGravity = planarParameters();
  nanGravity.gravity.y() = kNaN;
  EXPECT_THROW(SerialChainDynamics("x", chain, nanGravity), InputError);

  // The last joint moves nothing: M is singular everywhere.
  auto emptyLastLink = planarParameters();
  emptyLastLink.links[1] = LinkInertia{};
  EXPECT_THROW(SerialChainDynamics("x", chain, emptyLastLink), InputError);
}

TEST(SerialChainErrors, InvalidPerturbationsAndNamesAreRejected) {
  const auto scara = makeScaraDynamics();
  ModelUncertainty u;
  u.massPercent = -100.0;
  EXPECT_THROW(scara.perturbed(u), InputError);
  u = {};
  u.payloadMass = -1.0;
  EXPECT_THROW(scara.perturbed(u), InputError);
  u = {};
  u.viscousPercent = kNaN;
  EXPECT_THROW(scara.perturbed(u), InputError);
  u = {};
  u.linkMassPercent = {0.0, -120.0, 0.0, 0.0};
  EXPECT_THROW(scara.perturbed(u), InputError);
  EXPECT_THROW(makeDynamicRobot("stanford_arm"), InputError);
  for (const auto& name : dynamicRobotNames()) {
    const auto robot = makeDynamicRobot(name);
    EXPECT_EQ(robot->name(), name);
  }
}

TEST(SerialChainErrors, IntegratorCallsDoNotAllocate) {
  for (const auto& m : testing::allTestModels()) {
    const int n = m.dof();
    DynamicsData data(n);
    const Vector q = 0.5 * (m.chain().lowerLimits() + m.chain().upperLimits());
    const Vector qd = Vector::LinSpaced(n, -0.5, 0.7), torque = Vector::LinSpaced(n, 1.0, -2.0);
    Vector out(n);
    // A plant 10 % heavier at the same (q, q̇) and the nominal model at another q: the shared kinematic pass reuses
    // part of the previous model's pass or none of it (issue 16), on storage sized once.
    ModelUncertainty plus10;
    plus10.massPercent = 10.0;
    const auto plant = m.perturbed(plus10);
    const Vector otherQ = q.array() + 0.1;
    m.forwardDynamics(q, qd, torque, data);  // sizes this thread's workspace
    const long before = allocationCount.load();
    for (int i = 0; i < 10; ++i) {
      m.computeTerms(q, qd, data);
      m.forwardDynamics(q, qd, torque, data);
      m.inverseDynamics(q, qd, data.acceleration, data, out);
      m.referenceTorque(q, qd, torque, data.acceleration, data, out);  // the sliding-mode law's recursion
      plant->forwardDynamics(q, qd, torque, data);
      m.inverseDynamics(otherQ, qd, data.acceleration, data, out);
    }
    EXPECT_EQ(allocationCount.load() - before, 0) << m.name();
  }
}

}  // namespace
}  // namespace armlab
