// The URDF path against two independent engines that read the same text themselves: Orocos KDL through
// kdl_parser (ChainDynParam: M, C(q, q̇) q̇, G; ChainIdSolver_RNE: τ) to 1e-12, and DART's DartLoader
// (Skeleton::getMassMatrix, getCoriolisAndGravityForces) on M and the bias forces. Neither knows our friction
// model, so F is left out of the torque comparison. Files: random chains (urdf_test_support.hpp) and every
// shipped robot (resources/robots/).
#include <gtest/gtest.h>

#include <kdl/chaindynparam.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>

#include <dart/dynamics/DegreeOfFreedom.hpp>
#include <dart/dynamics/Joint.hpp>
#include <dart/dynamics/Skeleton.hpp>
#include <dart/utils/urdf/DartLoader.hpp>

#include <random>

#include "armlab/model/robot_library.hpp"
#include "armlab/model/urdf_import.hpp"
#include "urdf_test_support.hpp"

namespace armlab {
namespace {

struct CrossCheckCase {
  std::string label;
  std::string xml;
  std::string tip;
};

std::vector<CrossCheckCase> crossCheckCases() {
  std::vector<CrossCheckCase> cases;
  for (unsigned seed = 1; seed <= 6; ++seed) {
    testing::RandomUrdfOptions options;
    options.joints = 2 + static_cast<int>(seed);
    options.fixedLinks = seed % 3 != 0;
    cases.push_back({"random" + std::to_string(seed), testing::randomUrdf(seed, options), "tip"});
  }
  for (const std::string& name : shippedUrdfRobotNames()) cases.push_back({name, shippedUrdfRobot(name), ""});
  return cases;
}

KDL::JntArray toKdl(const Vector& v) {
  KDL::JntArray result(static_cast<unsigned>(v.size()));
  result.data = v;
  return result;
}

/// max |a − b| relative to max(1, max |b|).
double relativeDifference(const Matrix& a, const Matrix& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, b.cwiseAbs().maxCoeff());
}

class UrdfCrossCheck : public ::testing::TestWithParam<int> {
 protected:
  void SetUp() override {
    const auto cases = crossCheckCases();
    testCase = cases[static_cast<std::size_t>(GetParam())];
    UrdfImportOptions options;
    options.tip = testCase.tip;
    options.gravity = Eigen::Vector3d(0.3, -1.2, -9.81);  // oblique: exercises the base rotation of gravity
    robot = std::make_unique<UrdfRobot>(importUrdf(testCase.xml, options, testCase.label));
  }
  Vector randomVector(std::mt19937_64& random, int n) {
    std::normal_distribution<double> normal(0.0, 1.5);
    Vector v(n);
    for (int j = 0; j < n; ++j) v[j] = normal(random);
    return v;
  }
  CrossCheckCase testCase;
  std::unique_ptr<UrdfRobot> robot;
  const Eigen::Vector3d gravity = Eigen::Vector3d(0.3, -1.2, -9.81);
};

TEST_P(UrdfCrossCheck, KdlParserGivesTheSameMassCoriolisGravityAndTorques) {
  const SerialChainDynamics& model = robot->dynamics;
  const int n = model.dof();
  KDL::Tree tree;
  ASSERT_TRUE(kdl_parser::treeFromString(testCase.xml, tree));
  KDL::Chain chain;
  ASSERT_TRUE(tree.getChain(robot->rootLink, robot->tipLink, chain));
  ASSERT_EQ(static_cast<int>(chain.getNrOfJoints()), n);
  const KDL::Vector g(gravity.x(), gravity.y(), gravity.z());
  KDL::ChainDynParam dynParam(chain, g);
  KDL::ChainIdSolver_RNE rne(chain, g);
  KDL::JntSpaceInertiaMatrix massKdl(static_cast<unsigned>(n));
  KDL::JntArray coriolisKdl(static_cast<unsigned>(n)), gravityKdl(static_cast<unsigned>(n)),
      torqueKdl(static_cast<unsigned>(n));
  KDL::Wrenches noExternalForce(chain.getNrOfSegments(), KDL::Wrench::Zero());
  DynamicsData data(n);
  Vector torque(n), friction(n);
  std::mt19937_64 random(5);
  double worst[4] = {0, 0, 0, 0};
  for (int sample = 0; sample < 30; ++sample) {
    const Vector q = sampleConfiguration(model.chain(), random, true);
    const Vector qd = randomVector(random, n), qdd = randomVector(random, n);
    ASSERT_GE(dynParam.JntToMass(toKdl(q), massKdl), 0);
    ASSERT_GE(dynParam.JntToCoriolis(toKdl(q), toKdl(qd), coriolisKdl), 0);
    ASSERT_GE(dynParam.JntToGravity(toKdl(q), gravityKdl), 0);
    ASSERT_GE(rne.CartToJnt(toKdl(q), toKdl(qd), toKdl(qdd), noExternalForce, torqueKdl), 0);
    model.computeTerms(q, qd, data);
    model.inverseDynamics(q, qd, qdd, data, torque);
    model.friction(qd, friction);
    // kdl_parser reads no <transmission>: KDL has the rigid links only, without the rotors' J_m G² (the PUMA file).
    const Vector& armature = model.parameters().armature;
    data.mass.diagonal() -= armature;
    torque -= armature.cwiseProduct(qdd);
    worst[0] = std::max(worst[0], relativeDifference(data.mass, massKdl.data));
    worst[1] = std::max(worst[1], relativeDifference(data.coriolis * qd, coriolisKdl.data));
    worst[2] = std::max(worst[2], relativeDifference(data.gravity, gravityKdl.data));
    worst[3] = std::max(worst[3], relativeDifference(torque - friction, torqueKdl.data));
  }
  for (double w : worst) EXPECT_LT(w, 1e-12);
  std::cout << "[ " << testCase.label << " vs KDL ] worst relative |ΔM| " << worst[0] << ", |Δ(Nq̇)| " << worst[1]
            << ", |ΔG| " << worst[2] << ", |Δτ| " << worst[3] << "\n";
}

TEST_P(UrdfCrossCheck, DartGivesTheSameMassMatrixAndBiasForces) {
  const SerialChainDynamics& model = robot->dynamics;
  const int n = model.dof();
  dart::utils::DartLoader::Options options;
  options.mDefaultRootJointType = dart::utils::DartLoader::RootJointType::FIXED;
  // Links without <inertial> (the root, flanges) weigh nothing, as in URDF; DART's default would be 1 kg.
  options.mDefaultInertia = dart::dynamics::Inertia(0.0, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Zero());
  dart::utils::DartLoader loader(options);
  const dart::dynamics::SkeletonPtr skeleton = loader.parseSkeletonString(testCase.xml, "file:///");
  ASSERT_NE(skeleton, nullptr);
  skeleton->setGravity(gravity);
  std::vector<std::size_t> index;  // our joint j → DART's DOF index
  for (const std::string& name : robot->jointNames) {
    const dart::dynamics::Joint* joint = skeleton->getJoint(name);
    ASSERT_NE(joint, nullptr) << name;
    index.push_back(joint->getDof(0)->getIndexInSkeleton());
  }
  ASSERT_EQ(static_cast<int>(skeleton->getNumDofs()), n);
  DynamicsData data(n);
  std::mt19937_64 random(6);
  double worstMass = 0.0, worstBias = 0.0;
  for (int sample = 0; sample < 30; ++sample) {
    const Vector q = sampleConfiguration(model.chain(), random, true);
    const Vector qd = randomVector(random, n);
    Eigen::VectorXd qDart(n), qdDart(n);
    for (int j = 0; j < n; ++j) {
      qDart[static_cast<Eigen::Index>(index[static_cast<std::size_t>(j)])] = q[j];
      qdDart[static_cast<Eigen::Index>(index[static_cast<std::size_t>(j)])] = qd[j];
    }
    skeleton->setPositions(qDart);
    skeleton->setVelocities(qdDart);
    const Eigen::MatrixXd massDart = skeleton->getMassMatrix();
    const Eigen::VectorXd biasDart = skeleton->getCoriolisAndGravityForces();
    Matrix mass(n, n);
    Vector bias(n);
    for (int j = 0; j < n; ++j) {
      bias[j] = biasDart[static_cast<Eigen::Index>(index[static_cast<std::size_t>(j)])];
      for (int k = 0; k < n; ++k)
        mass(j, k) = massDart(static_cast<Eigen::Index>(index[static_cast<std::size_t>(j)]),
                              static_cast<Eigen::Index>(index[static_cast<std::size_t>(k)]));
    }
    model.computeTerms(q, qd, data);
    data.mass.diagonal() -= model.parameters().armature;  // DART's URDF loader reads no <transmission> either
    worstMass = std::max(worstMass, relativeDifference(data.mass, mass));
    worstBias = std::max(worstBias, relativeDifference(data.coriolis * qd + data.gravity, bias));
  }
  EXPECT_LT(worstMass, 1e-12);
  EXPECT_LT(worstBias, 1e-12);
  std::cout << "[ " << testCase.label << " vs DART ] worst relative |ΔM| " << worstMass << ", |Δ(Nq̇ + G)| "
            << worstBias << "\n";
}

INSTANTIATE_TEST_SUITE_P(Files, UrdfCrossCheck,
                         ::testing::Range(0, static_cast<int>(crossCheckCases().size())),
                         [](const ::testing::TestParamInfo<int>& info) {
                           return crossCheckCases()[static_cast<std::size_t>(info.param)].label;
                         });

}  // namespace
}  // namespace armlab
