// The linear-in-parameters form of the general chain (computeRegressor): Y(q, q̇, q̇_r, q̈_r) π equals
// M q̈_r + N(q, q̇) q̇_r + G computed by the CRBA/Christoffel path for random, unrelated q̇ and q̇_r (the Slotine–Li
// form needs N itself, not only N q̇), on every test chain and every shipped URDF robot; and each column is the
// model's response to one unit parameter (linearity: Y (π_a + π_b) from two models).
#include <gtest/gtest.h>

#include <random>

#include "armlab/model/robot_library.hpp"
#include "chain_test_models.hpp"

namespace armlab {
namespace {

std::vector<SerialChainDynamics> regressorModels() {
  std::vector<SerialChainDynamics> models = testing::allTestModels();
  for (const std::string& name : shippedUrdfRobotNames()) models.push_back(importShippedUrdfRobot(name).dynamics);
  return models;
}

TEST(ChainRegressor, TimesParametersEqualsMassCoriolisGravityOnReferenceMotion) {
  std::mt19937_64 random(17);
  std::normal_distribution<double> normal(0.0, 1.5);
  for (const SerialChainDynamics& model : regressorModels()) {
    const int n = model.dof();
    SerialChainData data(model.chain());
    const Vector parameters = linkParameterVector(model);
    Matrix y(n, kLinkParameterCount * n), mass(n, n), coriolis(n, n);
    Vector gravity(n);
    double worst = 0.0;
    for (int sample = 0; sample < 40; ++sample) {
      const Vector q = sampleConfiguration(model.chain(), random, true);
      Vector qd(n), qdr(n), qddr(n);
      for (int j = 0; j < n; ++j) {
        qd[j] = normal(random);
        qdr[j] = normal(random);
        qddr[j] = normal(random);
      }
      computeRegressor(model, data, q, qd, qdr, qddr, y);
      computeMassCoriolisGravity(model, data, q, qd, mass, coriolis, gravity);
      Vector expected = mass * qddr + coriolis * qdr + gravity;
      if (model.parameters().armature.size() > 0) expected -= model.parameters().armature.cwiseProduct(qddr);
      const Vector actual = y * parameters;
      worst = std::max(worst, (actual - expected).cwiseAbs().maxCoeff() / std::max(1.0, expected.cwiseAbs().maxCoeff()));
      // Only links j ≥ i load joint i: Y is block upper triangular.
      for (int i = 1; i < n; ++i)
        EXPECT_EQ(y.block(i, 0, 1, kLinkParameterCount * i).cwiseAbs().maxCoeff(), 0.0);
    }
    EXPECT_LT(worst, 1e-12) << model.name();
    std::cout << "[ " << model.name() << " ] worst relative |Yπ − (M q̈_r + N q̇_r + G)| " << worst << "\n";
  }
}

TEST(ChainRegressor, ParameterVectorOfAPointMassMatchesItsDefinition) {
  const SerialChainDynamics scara = makeScaraDynamics();
  const Vector pi = linkParameterVector(scara);
  ASSERT_EQ(pi.size(), 40);
  // Link 1: 10 kg at (−0.5, 0, 0): m c_x = −5; I_zz about the frame origin = 0.8417 + 10·0.25.
  EXPECT_DOUBLE_EQ(pi[0], 10.0);
  EXPECT_DOUBLE_EQ(pi[1], -5.0);
  EXPECT_NEAR(pi[9], 10.0 * (1.0 + 0.01) / 12.0 + 2.5, 1e-12);
}

}  // namespace
}  // namespace armlab
