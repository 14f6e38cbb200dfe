// IK on imported chains (issue 13, item 4): every point solver and every closed-loop method of chapter 3 runs on
// each shipped URDF robot, and what it reaches is checked by Orocos KDL reading the same file itself (kdl_parser):
// KDL's forward kinematics of the solution must put the tip where KDL puts it for the configuration that made the
// target. KDL's own Levenberg–Marquardt solver (ChainIkSolverPos_LMA) runs from the same starts as a yardstick.
#include <gtest/gtest.h>

#include <kdl/chainfksolverpos_recursive.hpp>
#include <kdl/chainiksolverpos_lma.hpp>
#include <kdl/tree.hpp>
#include <kdl_parser/kdl_parser.hpp>

#include <cmath>
#include <iostream>
#include <map>
#include <random>
#include <tuple>

#include "armlab/ik/cartesian_trajectory.hpp"
#include "armlab/ik/closed_loop_ik.hpp"
#include "armlab/ik/ik_solver.hpp"
#include "armlab/model/robot_library.hpp"

namespace armlab {
namespace {

/// The shipped robot and KDL's chain of the same file, root to tip.
struct ImportedRobot {
  explicit ImportedRobot(const std::string& name) : urdf(importShippedUrdfRobot(name)) {
    KDL::Tree tree;
    if (!kdl_parser::treeFromString(shippedUrdfRobot(name), tree) ||
        !tree.getChain(urdf.rootLink, urdf.tipLink, kdlChain))
      throw std::runtime_error("kdl_parser could not read " + name);
  }
  const KinematicChain& chain() const { return urdf.dynamics.chain(); }
  /// KDL's pose of the tip link in the root link's frame.
  Eigen::Isometry3d kdlTip(const Vector& q) const {
    KDL::ChainFkSolverPos_recursive fk(kdlChain);
    KDL::JntArray joints(static_cast<unsigned>(q.size()));
    joints.data = q;
    KDL::Frame frame;
    if (fk.JntToCart(joints, frame) < 0) throw std::runtime_error("KDL forward kinematics failed");
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    for (int r = 0; r < 3; ++r) {
      pose.translation()[r] = frame.p[r];
      for (int c = 0; c < 3; ++c) pose.linear()(r, c) = frame.M(r, c);
    }
    return pose;
  }
  UrdfRobot urdf;
  KDL::Chain kdlChain;
};

/// Position (m) and orientation (rad) distance between two poses.
std::pair<double, double> poseDistance(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return {(a.translation() - b.translation()).norm(),
          Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle()};
}

class UrdfPointIk : public ::testing::TestWithParam<std::tuple<std::string, std::string>> {};

TEST_P(UrdfPointIk, SolutionsPutTheTipWhereKdlPutsTheTarget) {
  const auto& [robotName, solverName] = GetParam();
  const ImportedRobot robot(robotName);
  const KinematicChain& chain = robot.chain();
  const int n = chain.dof();
  ASSERT_EQ(static_cast<int>(robot.kdlChain.getNrOfJoints()), n);
  IkOptions options;
  options.weights = chain.naturalTask();
  options.tolerance = 1e-8;
  options.maxIterations = solverName == "jacobian_transpose" ? 5000 : (solverName == "dls" ? 1000 : 300);
  options.maxAttempts = 30;
  auto solver = makeIkSolver(solverName, chain, options);
  // KDL's LMA on the same weights (position in m, orientation in rad).
  Eigen::Matrix<double, 6, 1> lmaWeights = options.weights;
  KDL::ChainIkSolverPos_LMA kdlSolver(robot.kdlChain, lmaWeights, 1e-8, 300);
  const bool global = solverName == "lm_restarts";
  std::mt19937_64 random(2026);
  std::uniform_real_distribution<double> perturbation(-0.3, 0.3);
  const int targets = 40;
  int converged = 0, kdlConverged = 0;
  double worstPosition = 0, worstAngle = 0;
  std::map<std::string, int> statuses;
  for (int k = 0; k < targets; ++k) {
    const Vector qTrue = sampleConfiguration(chain, random);
    // The target in the chain's own frames for our solver, and KDL's tip pose of the same joints.
    const Eigen::Isometry3d target = forwardKinematics(chain, qTrue);
    const Eigen::Isometry3d kdlTarget = robot.kdlTip(qTrue);
    Vector guess = global ? sampleConfiguration(chain, random) : Vector(qTrue);
    if (!global)
      for (int i = 0; i < n; ++i) guess[i] += perturbation(random);
    const IkResult result = solver->solve(target, guess);
    ASSERT_TRUE(result.q.allFinite()) << robotName << " / " << solverName;
    ++statuses[toString(result.status)];
    if (result.status == IkStatus::converged) {
      ++converged;
      const auto [position, angle] = poseDistance(robot.kdlTip(result.q), kdlTarget);
      worstPosition = std::max(worstPosition, position);
      worstAngle = std::max(worstAngle, angle);
    }
    KDL::JntArray start(static_cast<unsigned>(n)), solution(static_cast<unsigned>(n));
    start.data = guess;
    KDL::Frame goal;
    for (int r = 0; r < 3; ++r) {
      goal.p[r] = kdlTarget.translation()[r];
      for (int c = 0; c < 3; ++c) goal.M(r, c) = kdlTarget.linear()(r, c);
    }
    if (kdlSolver.CartToJnt(start, goal, solution) >= 0) ++kdlConverged;
  }
  std::string histogram;
  for (const auto& [status, count] : statuses) histogram += status + "=" + std::to_string(count) + " ";
  std::cout << "[ " << robotName << " / " << solverName << " ] converged " << converged << "/" << targets
            << " (KDL LMA " << kdlConverged << "/" << targets << " from the same starts); worst KDL-checked |Δp| "
            << worstPosition << " m, |Δθ| " << worstAngle << " rad; " << histogram << "\n";
  // Every converged answer, judged by KDL's kinematics, not ours. The residual 1e-8 mixes m and rad; 1e-7 leaves
  // room for the tip offset the chain carries beyond frame n.
  EXPECT_LT(worstPosition, 1e-7);
  EXPECT_LT(worstAngle, 1e-7);
  // The Newton-type solvers do at least as well as KDL's LMA from the same starts, less a margin of 2 targets
  // (ours keep to the joint limits, KDL's LMA does not); the linear-rate ones converge on fewer in their budget.
  // Measured (seed 2026): Jacobian transpose 16–37 of 40 at 5000 iterations (UR5e 16, Panda 21, PUMA 26, SCARA
  // 37), fixed-λ DLS 28–39 at 1000; bounds a little under the worst.
  if (solverName == "jacobian_transpose")
    EXPECT_GE(converged, 13) << histogram;
  else if (solverName == "dls")
    EXPECT_GE(converged, 24) << histogram;
  else
    EXPECT_GE(converged, kdlConverged - 2) << histogram;
}

INSTANTIATE_TEST_SUITE_P(Shipped, UrdfPointIk,
                         ::testing::Combine(::testing::ValuesIn(shippedUrdfRobotNames()),
                                            ::testing::ValuesIn(ikSolverNames())),
                         [](const auto& info) { return std::get<0>(info.param) + "_" + std::get<1>(info.param); });

class UrdfClosedLoopIk : public ::testing::TestWithParam<std::tuple<std::string, std::string>> {};

TEST_P(UrdfClosedLoopIk, ReachesAPositionSetpointThatKdlConfirms) {
  const auto& [robotName, methodName] = GetParam();
  const ImportedRobot robot(robotName);
  const KinematicChain& chain = robot.chain();
  const int n = chain.dof();
  // A point the arm reaches: FK of a configuration away from the limits; the loop starts 0.15 rad off it on
  // every joint. Position task (x, y, z): redundant for the 6- and 7-joint arms, which every method of
  // chapter 3 handles through J⁺, J_DLS⁺ or Jᵀ.
  std::mt19937_64 random(7);
  Vector qGoal = 0.5 * sampleConfiguration(chain, random);
  const Eigen::Vector3d point = forwardKinematics(chain, qGoal).translation();
  const Vector q0 = qGoal + Vector::Constant(n, 0.15);
  const std::vector<TaskAxis> axes{TaskAxis::x, TaskAxis::y, TaskAxis::z};
  const auto reference = makeCartesianSetpoint(axes, Vector(point));
  ClosedLoopOptions options;
  options.method = closedLoopMethodFromString(methodName);
  // The fuzzy PD loops (type-1 and its interval type-2 version, issue 15) are the slow ones (see below).
  options.duration = methodName == "fuzzy_pd" || methodName == "fuzzy_pd_t2" ? 10.0 : 3.0;
  options.recordInterval = 1e-2;
  const bool secondOrder = options.method == ClosedLoopMethod::smc_pd || options.method == ClosedLoopMethod::novakovic;
  // First-order loops are not stiff at these gains; the SMC+PD loop's H/φ is (C6), hence the Rosenbrock step.
  options.integrator = options.method == ClosedLoopMethod::smc_pd ? ClosedLoopIntegrator::rosenbrock2
                                                                  : ClosedLoopIntegrator::rk4;
  options.step = secondOrder ? 2e-4 : 1e-3;
  options.clikGain = 5.0;
  const ClosedLoopRun run = runClosedLoopIk(chain, *reference, q0, options);
  ASSERT_FALSE(run.q.empty());
  const Vector& qEnd = run.q.back();
  ASSERT_TRUE(qEnd.allFinite()) << robotName << " / " << methodName;
  const double ownError = run.error.back().norm();
  const double startError = (forwardKinematics(chain, q0).translation() - point).norm();
  // KDL's tip for the final joints against KDL's tip at the goal joints (same point, the file's own frames).
  const double kdlError = (robot.kdlTip(qEnd).translation() - robot.kdlTip(qGoal).translation()).norm();
  std::cout << "[ " << robotName << " / " << methodName << " ] ‖e‖ from " << startError << " m to " << ownError
            << " m (own FK), " << kdlError << " m (KDL) in " << options.duration << " s\n";
  // Each loop shrinks the start error (0.08–0.18 m) at least 50-fold. Measured in 3 s: J⁺ to ~5e-8 m, SMC+PD to
  // 1e-6 m or below, DLS and Novaković to 2e-6–7e-4 m. The fuzzy PD loop is the slowest (2.2 % left after 3 s, as
  // its rule base gives a small output for small errors at the thesis's kF = 30, ke = 0.3, set for the 2-link arm)
  // but not stuck: 4e-7–1.1e-6 m at 10 s, so it gets 10 s.
  EXPECT_LT(ownError, 0.02 * startError);
  EXPECT_LT(kdlError, 0.02 * startError);
  // Our FK and KDL's agree on the final error to rounding: the same point, whichever kinematics measures it.
  EXPECT_NEAR(ownError, kdlError, 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Shipped, UrdfClosedLoopIk,
                         ::testing::Combine(::testing::Values("ur5e", "panda_like", "puma560_urdf"),
                                            ::testing::ValuesIn(closedLoopMethodNames())),
                         [](const auto& info) { return std::get<0>(info.param) + "_" + std::get<1>(info.param); });

}  // namespace
}  // namespace armlab
