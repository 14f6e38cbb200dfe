// The URDF robots (resources/robots/ur5e.urdf, 6 joints; panda_like.urdf, 7 joints) in one run against Orocos KDL
// (kdl_parser: ChainIdSolver_RNE, ChainDynParam::JntToMass, ChainFdSolver_RNE) and DART (DartLoader:
// computeInverseDynamics, getMassMatrix, computeForwardDynamics) on the same files: inverse dynamics, mass matrix,
// forward dynamics; our regressor Y (no counterpart in either); and a 10 s, 1 kHz CTC run of the 7-joint arm
// (RK4, one recorded row in 1000). Bench only: KDL and DART are never linked into core.
//   ./build/bench/dynamics/armlab_bench_urdf --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <kdl/chaindynparam.hpp>
#include <kdl/chainfdsolver_recursive_newton_euler.hpp>
#include <kdl/chainidsolver_recursive_newton_euler.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>

#include <dart/dynamics/Skeleton.hpp>
#include <dart/utils/urdf/DartLoader.hpp>

#include "armlab/control/registry.hpp"
#include "armlab/model/robot_library.hpp"
#include "armlab/sim/simulator.hpp"
#include "alternating.hpp"

namespace {

using armlab::Vector;

struct Robot {
  std::string xml;
  armlab::UrdfRobot model;
  Vector q, qd, qdd;
};

Robot robotNamed(const std::string& name) {
  armlab::UrdfRobot model = armlab::importShippedUrdfRobot(name);
  const int n = model.dynamics.dof();
  return {armlab::shippedUrdfRobot(name), std::move(model), Vector::LinSpaced(n, -0.6, 0.9),
          Vector::LinSpaced(n, 0.8, -0.5), Vector::LinSpaced(n, 2.0, -1.0)};
}

const Robot& robot(const std::string& name) {
  static const Robot ur5e = robotNamed("ur5e"), panda = robotNamed("panda_like");
  return name == "ur5e" ? ur5e : panda;
}

using armlab::bench::alternating;
using armlab::bench::shifted;

// ---------------------------------------------------------------------------------------------------- ArmLab
void oursInverse(benchmark::State& state, const std::string& name) {
  const Robot& r = robot(name);
  armlab::DynamicsData data(r.q.size());
  Vector torque(r.q.size());
  alternating(state, r.q, shifted(r.q), [&](const Vector& q) {
    r.model.dynamics.inverseDynamics(q, r.qd, r.qdd, data, torque);
    benchmark::DoNotOptimize(torque.data());
  });
}
void oursMass(benchmark::State& state, const std::string& name) {
  const Robot& r = robot(name);
  armlab::Matrix mass(r.q.size(), r.q.size());
  alternating(state, r.q, shifted(r.q), [&](const Vector& q) {
    r.model.dynamics.massMatrix(q, mass);
    benchmark::DoNotOptimize(mass.data());
  });
}
void oursForward(benchmark::State& state, const std::string& name) {
  const Robot& r = robot(name);
  armlab::DynamicsData data(r.q.size());
  alternating(state, r.q, shifted(r.q), [&](const Vector& q) {
    r.model.dynamics.forwardDynamics(q, r.qd, r.qdd, data);
    benchmark::DoNotOptimize(data.acceleration.data());
  });
}
void oursRegressor(benchmark::State& state, const std::string& name) {
  const Robot& r = robot(name);
  const int n = static_cast<int>(r.q.size());
  armlab::SerialChainData data(r.model.dynamics.chain());
  armlab::Matrix y(n, armlab::kLinkParameterCount * n);
  alternating(state, r.q, shifted(r.q), [&](const Vector& q) {
    armlab::computeRegressor(r.model.dynamics, data, q, r.qd, r.qd, r.qdd, y);
    benchmark::DoNotOptimize(y.data());
  });
}

// ------------------------------------------------------------------------------------------------------ KDL
struct Kdl {
  KDL::Chain chain;
  KDL::JntArray q, qd, qdd, other;
  KDL::Wrenches noForce;
};
Kdl kdlFor(const Robot& r) {
  KDL::Tree tree;
  kdl_parser::treeFromString(r.xml, tree);
  Kdl k;
  tree.getChain(r.model.rootLink, r.model.tipLink, k.chain);
  const unsigned n = k.chain.getNrOfJoints();
  k.q = KDL::JntArray(n), k.qd = KDL::JntArray(n), k.qdd = KDL::JntArray(n), k.other = KDL::JntArray(n);
  k.q.data = r.q, k.qd.data = r.qd, k.qdd.data = r.qdd, k.other.data = shifted(r.q);
  k.noForce.assign(k.chain.getNrOfSegments(), KDL::Wrench::Zero());
  return k;
}
void kdlInverse(benchmark::State& state, const std::string& name) {
  Kdl k = kdlFor(robot(name));
  KDL::ChainIdSolver_RNE rne(k.chain, KDL::Vector(0, 0, -9.81));
  KDL::JntArray torque(k.chain.getNrOfJoints());
  alternating(state, k.q, k.other, [&](const KDL::JntArray& q) {
    rne.CartToJnt(q, k.qd, k.qdd, k.noForce, torque);
    benchmark::DoNotOptimize(torque.data.data());
  });
}
void kdlMass(benchmark::State& state, const std::string& name) {
  Kdl k = kdlFor(robot(name));
  KDL::ChainDynParam dynParam(k.chain, KDL::Vector(0, 0, -9.81));
  KDL::JntSpaceInertiaMatrix mass(k.chain.getNrOfJoints());
  alternating(state, k.q, k.other, [&](const KDL::JntArray& q) {
    dynParam.JntToMass(q, mass);
    benchmark::DoNotOptimize(mass.data.data());
  });
}
void kdlForward(benchmark::State& state, const std::string& name) {
  Kdl k = kdlFor(robot(name));
  KDL::ChainFdSolver_RNE fd(k.chain, KDL::Vector(0, 0, -9.81));
  KDL::JntArray acceleration(k.chain.getNrOfJoints());
  alternating(state, k.q, k.other, [&](const KDL::JntArray& q) {
    fd.CartToJnt(q, k.qd, k.qdd, k.noForce, acceleration);
    benchmark::DoNotOptimize(acceleration.data.data());
  });
}

// ----------------------------------------------------------------------------------------------------- DART
dart::dynamics::SkeletonPtr dartFor(const Robot& r) {
  dart::utils::DartLoader::Options options;
  options.mDefaultRootJointType = dart::utils::DartLoader::RootJointType::FIXED;
  options.mDefaultInertia = dart::dynamics::Inertia(0.0, Eigen::Vector3d::Zero(), Eigen::Matrix3d::Zero());
  const auto skeleton = dart::utils::DartLoader(options).parseSkeletonString(r.xml, "file:///");
  skeleton->setGravity(Eigen::Vector3d(0, 0, -9.81));
  skeleton->setPositions(r.q);
  skeleton->setVelocities(r.qd);
  skeleton->setAccelerations(r.qdd);
  skeleton->setForces(r.qdd);
  return skeleton;
}
void dartInverse(benchmark::State& state, const std::string& name) {
  const Robot& r = robot(name);
  const auto skeleton = dartFor(r);
  alternating(state, r.q, shifted(r.q), [&](const Vector& q) {
    skeleton->setPositions(q);
    skeleton->computeInverseDynamics();
    benchmark::DoNotOptimize(skeleton->getForces().data());
  });
}
void dartMass(benchmark::State& state, const std::string& name) {
  const Robot& r = robot(name);
  const auto skeleton = dartFor(r);
  alternating(state, r.q, shifted(r.q), [&](const Vector& q) {
    skeleton->setPositions(q);
    benchmark::DoNotOptimize(skeleton->getMassMatrix().data());
  });
}
void dartForward(benchmark::State& state, const std::string& name) {
  const Robot& r = robot(name);
  const auto skeleton = dartFor(r);
  alternating(state, r.q, shifted(r.q), [&](const Vector& q) {
    skeleton->setPositions(q);
    skeleton->computeForwardDynamics();
    benchmark::DoNotOptimize(skeleton->getAccelerations().data());
  });
}

// A 10 s, 1 kHz computed-torque run of the 7-joint arm (RK4, joint sines from the trajectory).
void ctcRunPanda(benchmark::State& state) {
  const armlab::SerialChainDynamics& model = robot("panda_like").model.dynamics;
  std::vector<double> offsets;
  std::vector<std::vector<armlab::SineTerm>> terms;
  for (int j = 0; j < model.dof(); ++j) {
    offsets.push_back(0.5 * (model.chain().joint(j).lowerLimit + model.chain().joint(j).upperLimit) + 0.5);
    terms.push_back({armlab::SineTerm{0.2, 1.0 + 0.3 * j, 0.5 * j}});
  }
  for (auto _ : state) {
    armlab::SimulationSetup setup;
    setup.nominal = model.clone();
    setup.plant = model.clone();
    setup.controller = armlab::makeController("ctc", model.dof());
    setup.trajectory = armlab::makeSineSumTrajectory(offsets, terms, "sines");
    armlab::TrajectorySample start(model.dof());
    setup.trajectory->evaluate(0.0, start);
    setup.initialPosition = start.position;
    setup.initialVelocity = start.velocity;
    setup.config.duration = 10.0;
    setup.config.step = 1e-3;
    setup.config.recordEvery = 1000;
    armlab::Simulator simulator(std::move(setup));
    benchmark::DoNotOptimize(simulator.run());
  }
  state.SetLabel("10 s at 1 kHz, RK4");
}

}  // namespace

#define ARMLAB_ROBOT_BENCHES(robotName)                                              \
  BENCHMARK_CAPTURE(oursInverse, robotName, #robotName);                             \
  BENCHMARK_CAPTURE(kdlInverse, robotName, #robotName);                              \
  BENCHMARK_CAPTURE(dartInverse, robotName, #robotName);                             \
  BENCHMARK_CAPTURE(oursMass, robotName, #robotName);                                \
  BENCHMARK_CAPTURE(kdlMass, robotName, #robotName);                                 \
  BENCHMARK_CAPTURE(dartMass, robotName, #robotName);                                \
  BENCHMARK_CAPTURE(oursForward, robotName, #robotName);                             \
  BENCHMARK_CAPTURE(kdlForward, robotName, #robotName);                              \
  BENCHMARK_CAPTURE(dartForward, robotName, #robotName);                             \
  BENCHMARK_CAPTURE(oursRegressor, robotName, #robotName);

ARMLAB_ROBOT_BENCHES(ur5e)
ARMLAB_ROBOT_BENCHES(panda_like)
BENCHMARK(ctcRunPanda)->Unit(benchmark::kMillisecond);

BENCHMARK_MAIN();
