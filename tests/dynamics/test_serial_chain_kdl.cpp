// Independent cross-check against Orocos KDL: ChainDynParam's mass matrix, Coriolis torque C(q, q̇) q̇ and gravity,
// and ChainIdSolver_RNE's inverse dynamics, for every model, to 1e-9. KDL knows no Coulomb or viscous friction, so
// the comparison leaves F out. The chain conversion: kdl_chain.hpp.
#include <gtest/gtest.h>

#include <kdl/chaindynparam.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>

#include <random>

#include "chain_test_models.hpp"
#include "kdl_chain.hpp"

namespace armlab {
namespace {

KDL::JntArray toKdl(const Vector& v) {
  KDL::JntArray result(static_cast<unsigned>(v.size()));
  result.data = v;
  return result;
}

class ChainVersusKdl : public ::testing::TestWithParam<int> {};

TEST_P(ChainVersusKdl, MassCoriolisGravityAndInverseDynamicsAgree) {
  // KDL compares without friction; the model's own friction is checked in the property tests.
  ModelUncertainty frictionless;
  frictionless.viscousPercent = -100.0;
  frictionless.coulombPercent = -100.0;
  const auto original = testing::allTestModels()[static_cast<std::size_t>(GetParam())];
  const auto perturbed = original.perturbed(frictionless);
  const auto& model = dynamic_cast<const SerialChainDynamics&>(*perturbed);
  const int n = model.dof();
  const KDL::Chain chain = testing::toKdlChain(model);
  ASSERT_EQ(static_cast<int>(chain.getNrOfJoints()), n);
  const Eigen::Vector3d g = model.activeGravity();
  KDL::ChainDynParam dynParam(chain, KDL::Vector(g.x(), g.y(), g.z()));
  KDL::ChainIdSolver_RNE rne(chain, KDL::Vector(g.x(), g.y(), g.z()));
  KDL::JntSpaceInertiaMatrix massKdl(static_cast<unsigned>(n));
  KDL::JntArray coriolisKdl(static_cast<unsigned>(n)), gravityKdl(static_cast<unsigned>(n)),
      torqueKdl(static_cast<unsigned>(n));
  KDL::Wrenches noExternalForce(static_cast<std::size_t>(n), KDL::Wrench::Zero());
  DynamicsData data(n);
  Vector torque(n);
  std::mt19937_64 random(11);
  std::normal_distribution<double> normal(0.0, 1.5);
  double worstMass = 0.0, worstCoriolis = 0.0, worstGravity = 0.0, worstTorque = 0.0;
  for (int sample = 0; sample < 40; ++sample) {
    const Vector q = sampleConfiguration(model.chain(), random, true);
    Vector qd(n), qdd(n);
    for (int j = 0; j < n; ++j) {
      qd[j] = normal(random);
      qdd[j] = normal(random);
    }
    const KDL::JntArray qK = toKdl(q), qdK = toKdl(qd), qddK = toKdl(qdd);
    ASSERT_GE(dynParam.JntToMass(qK, massKdl), 0);
    ASSERT_GE(dynParam.JntToCoriolis(qK, qdK, coriolisKdl), 0);
    ASSERT_GE(dynParam.JntToGravity(qK, gravityKdl), 0);
    ASSERT_GE(rne.CartToJnt(qK, qdK, qddK, noExternalForce, torqueKdl), 0);
    model.computeTerms(q, qd, data);
    model.inverseDynamics(q, qd, qdd, data, torque);
    worstMass = std::max(worstMass, (data.mass - massKdl.data).cwiseAbs().maxCoeff());
    worstCoriolis = std::max(worstCoriolis, (data.coriolis * qd - coriolisKdl.data).cwiseAbs().maxCoeff());
    worstGravity = std::max(worstGravity, (data.gravity - gravityKdl.data).cwiseAbs().maxCoeff());
    worstTorque = std::max(worstTorque, (torque - torqueKdl.data).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worstMass, 1e-9);
  EXPECT_LT(worstCoriolis, 1e-9);
  EXPECT_LT(worstGravity, 1e-9);
  EXPECT_LT(worstTorque, 1e-9);
  RecordProperty("worst_mass", std::to_string(worstMass));
  std::cout << "[ " << model.name() << " ] worst |ΔM| " << worstMass << ", |Δ(Nq̇)| " << worstCoriolis << ", |ΔG| "
            << worstGravity << ", |Δτ| " << worstTorque << "\n";
}

INSTANTIATE_TEST_SUITE_P(AllModels, ChainVersusKdl, ::testing::Range(0, testing::kTestModelCount),
                         [](const ::testing::TestParamInfo<int>& info) { return testing::modelLabel(info.param); });

}  // namespace
}  // namespace armlab
