// URDF import: the corpus of broken files (tests/urdf/broken/, each naming the message it must give), fixed-joint
// merging against inertias combined by hand, the tip and the locked branches, kinematics against KDL's forward
// kinematics of the same file, and the DH → URDF → DH round trip of the PUMA 560 and the SCARA.
#include <gtest/gtest.h>

#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <thread>

#include "armlab/model/robot_library.hpp"
#include "armlab/model/urdf_import.hpp"
#include "armlab/util/error.hpp"
#include "urdf_test_support.hpp"

namespace armlab {
namespace {

std::string readText(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

TEST(UrdfCorpus, EveryBrokenFileGivesItsMessage) {
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(ARMLAB_URDF_CORPUS_DIR)) {
    if (entry.path().extension() != ".urdf") continue;
    ++files;
    const std::string text = readText(entry.path());
    const auto start = text.find("<!-- expect: "), end = text.find(" -->");
    ASSERT_NE(start, std::string::npos) << entry.path() << " has no '<!-- expect: ... -->' line";
    const std::string expected = text.substr(start + 13, end - start - 13);
    try {
      importUrdfFile(entry.path());
      ADD_FAILURE() << entry.path().filename() << " was accepted";
    } catch (const InputError& error) {
      const std::string message = error.what();
      EXPECT_NE(message.find(expected), std::string::npos)
          << entry.path().filename() << ": expected \"" << expected << "\" in \"" << message << "\"";
      EXPECT_NE(message.find(entry.path().filename().string()), std::string::npos) << message;
      std::cout << "[ " << entry.path().filename().string() << " ] " << message << "\n";
    }
  }
  EXPECT_GE(files, 15);
}

TEST(UrdfImport, UnknownTipAndUnreadableFileAreNamed) {
  UrdfImportOptions options;
  options.tip = "hand";
  try {
    importUrdf(testing::randomUrdf(1), options, "arm.urdf");
    ADD_FAILURE();
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("tip link 'hand' is not in the file"), std::string::npos);
  }
  try {
    importUrdfFile("/nonexistent/robot.urdf");
    ADD_FAILURE();
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("cannot open /nonexistent/robot.urdf"), std::string::npos);
  }
}


TEST(UrdfImport, TipChosenOnABranchedTreeLocksTheOtherBranchAndCountsItsMass) {
  const std::string text = readText(std::filesystem::path(ARMLAB_URDF_CORPUS_DIR) / "branch_without_tip.urdf");
  UrdfImportOptions options;
  options.tip = "left1";
  const UrdfRobot robot = importUrdf(text, options, "two_arms");
  ASSERT_EQ(robot.dynamics.dof(), 1);
  EXPECT_EQ(robot.jointNames, std::vector<std::string>{"left_shoulder"});
  EXPECT_EQ(robot.lockedJoints, std::vector<std::string>{"right_shoulder"});
  // The right arm and the camera hang from the fixed torso: they load no joint of the left chain.
  EXPECT_NEAR(robot.dynamics.parameters().links[0].mass, 1.0, 1e-15);
}

TEST(UrdfImport, FixedChildrenMergeByTheParallelAxisTheoremInRotatedFrames) {
  // One revolute joint about z; body = l1 (2 kg, inertial frame rotated 90° about x, centre (0.1, 0, 0))
  // plus a fixed part (3 kg point-like box with its own tensor) at (0.5, 0, 0.2) rotated 90° about z.
  const std::string xml = std::string(R"(<robot name="merge"><link name="base"/>
<link name="l1"><inertial><origin xyz="0.1 0 0" rpy="1.5707963267948966 0 0"/><mass value="2"/>
<inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.03"/></inertial></link>
<link name="part"><inertial><origin xyz="0 0 0"/><mass value="3"/>
<inertia ixx="0.04" ixy="0" ixz="0" iyy="0.05" iyz="0" izz="0.06"/></inertial></link>
<joint name="j1" type="revolute"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/>
<limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
<joint name="bolt" type="fixed"><parent link="l1"/><child link="part"/>
<origin xyz="0.5 0 0.2" rpy="0 0 1.5707963267948966"/></joint></robot>)");
  const UrdfRobot robot = importUrdf(xml);
  ASSERT_EQ(robot.dynamics.dof(), 1);
  // Rotations by hand: Rx(90°) maps (y, z) → (z, −y), so l1's izz about its centre becomes its iyy:
  // l1 about the z axis through its centre: I_zz' = iyy = 0.02. The part's Rz(90°) swaps ixx and iyy: izz = 0.06.
  // About joint 1's axis (z through the origin): 0.02 + 2·0.1² + 0.06 + 3·0.5² = 0.85.
  Matrix mass(1, 1);
  robot.dynamics.massMatrix(Vector::Zero(1), mass);
  EXPECT_NEAR(mass(0, 0), 0.02 + 2 * 0.01 + 0.06 + 3 * 0.25, 1e-14);
  // Gravity about z is zero; tilt gravity to −x in the root frame: G = −(m r × g)_z = Σ m (r_y g_x − r_x g_y) …
  UrdfImportOptions tilted;
  tilted.gravity = Eigen::Vector3d(0.0, -9.81, 0.0);
  const UrdfRobot tiltedRobot = importUrdf(xml, tilted);
  Vector g(1);
  tiltedRobot.dynamics.gravity(Vector::Zero(1), g);
  // τ = −∂U/∂q with U = −m gᵀ c: moving mass 5 kg with its centre at x = (2·0.1 + 3·0.5)/5 = 0.34 → G = 5·9.81·0.34.
  EXPECT_NEAR(g[0], 5 * 9.81 * 0.34, 1e-12);
  EXPECT_EQ(robot.bodyLinks, std::vector<std::string>{"l1"});
}

TEST(UrdfImport, TriangleInequalityViolationIsAWarningNotAnError) {
  const std::string xml = std::string(R"(<robot name="thin"><link name="base"/>
<link name="l1"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.05"/></inertial></link>
<joint name="j1" type="continuous"><parent link="base"/><child link="l1"/><axis xyz="0 0 1"/></joint></robot>)");
  const UrdfRobot robot = importUrdf(xml);
  ASSERT_EQ(robot.warnings.size(), 1u);
  EXPECT_NE(robot.warnings[0].find("link 'l1'"), std::string::npos);
  EXPECT_NE(robot.warnings[0].find("triangle inequality"), std::string::npos);
  // A continuous joint gets ±2π.
  EXPECT_NEAR(robot.dynamics.chain().joint(0).upperLimit, 2 * 3.141592653589793, 1e-15);
}

TEST(UrdfImport, TipLinkSitsWhereKdlForwardKinematicsPutsIt) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    testing::RandomUrdfOptions options;
    options.joints = 3 + static_cast<int>(seed);
    const std::string xml = testing::randomUrdf(seed, options);
    const UrdfRobot robot = importUrdf(xml);
    ASSERT_EQ(robot.tipLink, "tip");
    KDL::Tree tree;
    ASSERT_TRUE(kdl_parser::treeFromString(xml, tree));
    KDL::Chain chain;
    ASSERT_TRUE(tree.getChain(robot.rootLink, robot.tipLink, chain));
    KDL::ChainFkSolverPos_recursive fk(chain);
    std::mt19937_64 random(seed);
    for (int sample = 0; sample < 10; ++sample) {
      const Vector q = sampleConfiguration(robot.dynamics.chain(), random, true);
      KDL::JntArray qK(static_cast<unsigned>(q.size()));
      qK.data = q;
      KDL::Frame frame;
      ASSERT_GE(fk.JntToCart(qK, frame), 0);
      const Eigen::Isometry3d ours = robot.base * forwardKinematics(robot.dynamics.chain(), q) * robot.tipInLastFrame;
      for (int r = 0; r < 3; ++r) {
        EXPECT_NEAR(ours.translation()[r], frame.p(r), 1e-12);
        for (int c = 0; c < 3; ++c) EXPECT_NEAR(ours.linear()(r, c), frame.M(r, c), 1e-12);
      }
    }
  }
}

void expectSameDynamics(const SerialChainDynamics& a, const SerialChainDynamics& b, double tolerance) {
  ASSERT_EQ(a.dof(), b.dof());
  const int n = a.dof();
  DynamicsData da(n), db(n);
  Vector ta(n), tb(n);
  std::mt19937_64 random(3);
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int sample = 0; sample < 25; ++sample) {
    const Vector q = sampleConfiguration(a.chain(), random, true);
    Vector qd(n), qdd(n);
    for (int j = 0; j < n; ++j) {
      qd[j] = normal(random);
      qdd[j] = normal(random);
    }
    a.computeTerms(q, qd, da);
    b.computeTerms(q, qd, db);
    a.inverseDynamics(q, qd, qdd, da, ta);
    b.inverseDynamics(q, qd, qdd, db, tb);
    EXPECT_LT((da.mass - db.mass).cwiseAbs().maxCoeff(), tolerance);
    EXPECT_LT((da.coriolis - db.coriolis).cwiseAbs().maxCoeff(), tolerance);
    EXPECT_LT((da.gravity - db.gravity).cwiseAbs().maxCoeff(), tolerance);
    EXPECT_LT((ta - tb).cwiseAbs().maxCoeff(), tolerance);
  }
}

TEST(UrdfExport, Puma560WithItsDrivesRoundTripsThroughTransmissions) {
  // With drives the PUMA has armature, which URDF's model cannot hold: written on each joint's <transmission>
  // (Drake's drake:rotor_inertia) and read back, the whole model returns, drives included.
  const SerialChainDynamics withDrives = makePuma560Dynamics();
  ASSERT_GT(withDrives.parameters().armature.minCoeff(), 0.1);
  const std::string xml = dhChainToUrdf(withDrives, "puma560");
  EXPECT_NE(xml.find("<drake:rotor_inertia"), std::string::npos);
  UrdfImportOptions options;
  options.gravity = withDrives.parameters().gravity;
  const UrdfRobot back = importUrdf(xml, options, "puma560 export");
  expectSameDynamics(withDrives, back.dynamics, 1e-12);
  EXPECT_LT((back.dynamics.parameters().armature - withDrives.parameters().armature).cwiseAbs().maxCoeff(), 1e-15);
  // Dropped on request: the file has no transmissions and reads back as the rigid links.
  const UrdfRobot dropped = importUrdf(dhChainToUrdf(withDrives, "puma560", true), options);
  EXPECT_EQ(dropped.dynamics.parameters().armature.cwiseAbs().maxCoeff(), 0.0);
}

// The transmission forms the importer reads, and what it refuses, each naming the transmission.
TEST(UrdfImport, RotorInertiaFromTransmissions) {
  const auto oneJoint = [](const std::string& transmission) {
    return "<robot name=\"r\" xmlns:drake=\"http://drake.mit.edu\"><link name=\"base\"/>"
           "<link name=\"l1\"><inertial><mass value=\"1\"/><inertia ixx=\"0.1\" ixy=\"0\" ixz=\"0\" iyy=\"0.1\" "
           "iyz=\"0\" izz=\"0.1\"/></inertial></link>"
           "<joint name=\"j1\" type=\"revolute\"><parent link=\"base\"/><child link=\"l1\"/><axis xyz=\"0 0 1\"/>"
           "<limit lower=\"-1\" upper=\"1\" effort=\"0\" velocity=\"0\"/></joint>" +
           transmission + "</robot>";
  };
  const auto armatureOf = [&](const std::string& transmission) {
    return importUrdf(oneJoint(transmission)).dynamics.parameters().armature[0];
  };
  EXPECT_EQ(armatureOf(""), 0.0);
  // Drake's gear ratio, ROS's mechanical reduction, none (ratio 1): J_m G² each time.
  EXPECT_DOUBLE_EQ(armatureOf("<transmission name=\"t\"><joint name=\"j1\"/><actuator name=\"m\">"
                              "<drake:rotor_inertia value=\"2e-4\"/><drake:gear_ratio value=\"-62.5\"/></actuator></transmission>"),
                   2e-4 * 62.5 * 62.5);
  EXPECT_DOUBLE_EQ(armatureOf("<transmission name=\"t\"><joint name=\"j1\"/><actuator name=\"m\">"
                              "<mechanicalReduction>50</mechanicalReduction><drake:rotor_inertia value=\"1e-4\"/>"
                              "</actuator></transmission>"),
                   1e-4 * 2500.0);
  EXPECT_DOUBLE_EQ(armatureOf("<transmission name=\"t\"><joint name=\"j1\"/><actuator name=\"m\">"
                              "<drake:rotor_inertia value=\"0.3\"/></actuator></transmission>"),
                   0.3);
  // A ROS transmission without a rotor inertia adds nothing.
  EXPECT_EQ(armatureOf("<transmission name=\"t\"><joint name=\"j1\"/><actuator name=\"m\">"
                       "<mechanicalReduction>50</mechanicalReduction></actuator></transmission>"),
            0.0);
  const auto refusal = [&](const std::string& transmission) {
    try {
      importUrdf(oneJoint(transmission));
    } catch (const InputError& error) {
      return std::string(error.what());
    }
    return std::string("(accepted)");
  };
  EXPECT_NE(refusal("<transmission name=\"t\"><joint name=\"j1\"/><actuator name=\"m\">"
                    "<drake:rotor_inertia value=\"-1\"/></actuator></transmission>")
                .find("transmission 't': <drake:rotor_inertia> must be ≥ 0"),
            std::string::npos);
  EXPECT_NE(refusal("<transmission name=\"t\"><joint name=\"j1\"/><actuator name=\"m\">"
                    "<drake:rotor_inertia value=\"abc\"/></actuator></transmission>")
                .find("transmission 't': <drake:rotor_inertia> must be a finite number, got 'abc'"),
            std::string::npos);
  EXPECT_NE(refusal("<transmission name=\"t\"><joint name=\"nope\"/><actuator name=\"m\">"
                    "<drake:rotor_inertia value=\"1\"/></actuator></transmission>")
                .find("drives joint 'nope', which the file does not have"),
            std::string::npos);
  EXPECT_NE(refusal("<transmission name=\"t\"><joint name=\"j1\"/><actuator name=\"m\">"
                    "<drake:rotor_inertia value=\"1\"/></actuator></transmission>"
                    "<transmission name=\"u\"><joint name=\"j1\"/><actuator name=\"m\">"
                    "<drake:rotor_inertia value=\"1\"/></actuator></transmission>")
                .find("transmission 'u': joint 'j1' already has a rotor inertia"),
            std::string::npos);
}

TEST(UrdfExport, Puma560WrittenAsUrdfAndReadBackHasTheSameDynamics) {
  const SerialChainDynamics rigid = makePuma560Dynamics(true, false);
  const std::string xml = dhChainToUrdf(rigid, "puma560");
  UrdfImportOptions options;
  options.gravity = rigid.parameters().gravity;
  const UrdfRobot back = importUrdf(xml, options, "puma560 export");
  expectSameDynamics(rigid, back.dynamics, 1e-12);
  // The joint limits and the end effector survive the trip.
  for (int j = 0; j < 6; ++j) {
    EXPECT_DOUBLE_EQ(back.dynamics.chain().joint(j).lowerLimit, rigid.chain().joint(j).lowerLimit);
    EXPECT_DOUBLE_EQ(back.dynamics.chain().joint(j).upperLimit, rigid.chain().joint(j).upperLimit);
  }
  const Vector q = (Vector(6) << 0.3, -0.4, 0.5, 0.6, -0.7, 0.8).finished();
  const Eigen::Isometry3d original = forwardKinematics(rigid.chain(), q);
  const Eigen::Isometry3d imported = back.base * forwardKinematics(back.dynamics.chain(), q) * back.tipInLastFrame;
  EXPECT_LT((original.matrix() - imported.matrix()).cwiseAbs().maxCoeff(), 1e-12);
  // With the armature dropped, the comment says so.
  EXPECT_NE(dhChainToUrdf(makePuma560Dynamics(), "puma", true).find("Armature (rotor inertia) left out"),
            std::string::npos);
}

TEST(UrdfExport, ScaraWithItsPrismaticJointAndFrictionRoundTrips) {
  const SerialChainDynamics scara = makeScaraDynamics();
  UrdfImportOptions options;
  options.gravity = scara.parameters().gravity;
  const UrdfRobot back = importUrdf(dhChainToUrdf(scara, "scara"), options);
  expectSameDynamics(scara, back.dynamics, 1e-12);
  EXPECT_EQ(back.dynamics.chain().joint(2).type, JointType::prismatic);
  EXPECT_DOUBLE_EQ(back.dynamics.parameters().viscous[2], 1.0);
  EXPECT_DOUBLE_EQ(back.dynamics.parameters().coulomb[3], 1.0);
}

TEST(UrdfExport, FileIsWrittenAtomically) {
  const auto path = std::filesystem::temp_directory_path() / "armlab_export_test.urdf";
  saveDhChainAsUrdf(makeScaraDynamics(), "scara", path.string());
  const UrdfRobot back = importUrdfFile(path);
  EXPECT_EQ(back.dynamics.dof(), 4);
  std::filesystem::remove(path);
  EXPECT_THROW(saveDhChainAsUrdf(makeScaraDynamics(), "scara", "/nonexistent/dir/x.urdf"), std::runtime_error);
}

TEST(UrdfImport, ImportedChainCanBeShared) {
  // Imports on several threads at once (urdfdom's error channel is global; the importer serialises it).
  std::vector<std::thread> threads;
  std::atomic<int> done{0};
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&, t] {
      for (int k = 0; k < 5; ++k) {
        const UrdfRobot robot = importUrdf(testing::randomUrdf(static_cast<unsigned>(10 + t)));
        if (robot.dynamics.dof() == 6) ++done;
      }
    });
  for (auto& thread : threads) thread.join();
  EXPECT_EQ(done.load(), 20);
}

}  // namespace
}  // namespace armlab

namespace armlab {
namespace {

TEST(ShippedRobots, Puma560FileReproducesTheDhModelWithItsDrives) {
  // The file is written by scripts/make_robot_urdfs.py from the same published table as makePuma560Dynamics:
  // an independent path (Python, URDF, import) to the same rigid links, friction and, through the transmissions'
  // rotor inertias and gear ratios, the same armature J_m G².
  const SerialChainDynamics expected = makePuma560Dynamics();
  const UrdfRobot shipped = importShippedUrdfRobot("puma560_urdf");
  expectSameDynamics(expected, shipped.dynamics, 1e-9);
  EXPECT_LT((shipped.dynamics.parameters().armature - expected.parameters().armature).cwiseAbs().maxCoeff(), 1e-12);
  // Link 3's published inertia violates the triangle inequality: reported, not refused.
  ASSERT_FALSE(shipped.warnings.empty());
  EXPECT_NE(shipped.warnings[0].find("link3"), std::string::npos);
}

TEST(ShippedRobots, ScaraFileReproducesTheDhModel) {
  const SerialChainDynamics dh = makeScaraDynamics();
  UrdfImportOptions options;
  options.gravity = dh.parameters().gravity;
  const UrdfRobot shipped = importUrdf(shippedUrdfRobot("scara_urdf"), options, "scara.urdf");
  expectSameDynamics(dh, shipped.dynamics, 1e-9);
}

TEST(ShippedRobots, EveryShippedRobotImportsAsANamedDynamicRobot) {
  const std::vector<std::string> names = shippedUrdfRobotNames();
  EXPECT_EQ(names, (std::vector<std::string>{"panda_like", "puma560_urdf", "scara_urdf", "ur5e"}));
  for (const std::string& name : names) {
    const auto robot = makeDynamicRobot(name);
    EXPECT_EQ(robot->name(), name);
    const UrdfRobot imported = importShippedUrdfRobot(name);
    EXPECT_FALSE(imported.visuals.empty()) << name;
  }
  EXPECT_EQ(makeDynamicRobot("ur5e")->dof(), 6);
  EXPECT_EQ(makeDynamicRobot("panda_like")->dof(), 7);
  const UrdfRobot ur5e = importShippedUrdfRobot("ur5e");
  EXPECT_EQ(ur5e.tipLink, "flange");
}

}  // namespace
}  // namespace armlab

#include "armlab/scenario/scenario.hpp"

namespace armlab {
namespace {

TEST(UrdfScenario, FileIsResolvedAgainstTheScenarioFolderAndSurvivesASave) {
  const auto folder = std::filesystem::temp_directory_path() / "armlab_urdf_scenario";
  std::filesystem::create_directories(folder / "robots");
  {
    std::ofstream(folder / "robots" / "ur5e.urdf") << shippedUrdfRobot("ur5e");
    std::ofstream(folder / "run.json") << R"({"name": "ur5e", "robot": {"kind": "urdf", "file": "robots/ur5e.urdf",
      "tip": "flange", "gravity": true}, "controllers": [{"kind": "pid", "tuning": {"bandwidth": 8, "damping_ratio": 0.9}}],
      "trajectory": {"kind": "sines", "amplitude": 0.1}, "initial_condition": {"kind": "trajectory"},
      "simulation": {"duration": 0.2}})";
  }
  const Scenario scenario = loadScenario((folder / "run.json").string());
  EXPECT_EQ(scenario.robot.file, (folder / "robots" / "ur5e.urdf").string());
  EXPECT_EQ(scenario.robot.tip, "flange");
  const SimulationSetup setup = buildSimulation(scenario, 0);
  EXPECT_EQ(setup.nominal->dof(), 6);
  // The tuning gave PID kp_j = M_jj ω² at q(0).
  Matrix mass(6, 6);
  setup.nominal->massMatrix(setup.initialPosition, mass);
  EXPECT_NEAR(setup.controller->parameters().value("kp2"), 64.0 * mass(1, 1), 1e-9);
  const Scenario again = parseScenario(serializeScenario(scenario));
  EXPECT_EQ(again.robot.file, scenario.robot.file);
  EXPECT_EQ(again.controllers[0].tuningBandwidth, 8.0);
  EXPECT_EQ(runScenario(again, 0).status, SimulationStatus::Finished);
  // Errors name the key or the file.
  try {
    parseScenario(R"({"robot": {"kind": "urdf"}})");
    ADD_FAILURE();
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("robot.file is required"), std::string::npos);
  }
  try {
    parseScenario(R"({"robot": {"kind": "urdf", "file": "/nonexistent/arm.urdf"}, "trajectory": {"kind": "sines"}})");
    ADD_FAILURE();
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find("cannot open /nonexistent/arm.urdf"), std::string::npos);
  }
  EXPECT_THROW(parseScenario(R"({"robot": {"kind": "scara", "file": "x.urdf"}})"), InputError);
  std::filesystem::remove_all(folder);
}

}  // namespace
}  // namespace armlab
