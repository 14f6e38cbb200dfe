// Issue 14 item 4: every constant of the chapter-3 IK methods is reachable from an IK scenario file (or the CLI's
// point-IK options), and each one changes the result it should. Every run goes through parseIkScenario and
// resolveIkScenario, the route of `armlab-cli ik --scenario`; nothing compares with a stored number.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "armlab/ik/closed_loop_ik.hpp"
#include "armlab/ik/ik_scenario.hpp"
#include "armlab/ik/ik_solver.hpp"
#include "armlab/kinematics/models.hpp"
#include "armlab/util/error.hpp"

namespace armlab {
namespace {

ClosedLoopRun runScenarioText(const std::string& text) {
  const IkScenario scenario = parseIkScenario(text);
  const KinematicChain chain = makeKinematicModel(scenario.model);
  const IkRunSetup setup = resolveIkScenario(scenario, chain);
  return runClosedLoopIk(chain, *setup.reference, setup.q0, setup.options);
}

/// Largest distance between two runs' joint paths (same sampling).
double pathDistance(const ClosedLoopRun& a, const ClosedLoopRun& b) {
  EXPECT_EQ(a.q.size(), b.q.size());
  double largest = 0.0;
  for (std::size_t k = 0; k < std::min(a.q.size(), b.q.size()); ++k) largest = std::max(largest, (a.q[k] - b.q[k]).norm());
  return largest;
}

// The §3.2.1 experiment: the planar arm from (0.5, 0.5) to the point (−0.5, 0.8), with `extra` keys added.
std::string planarScenario(const std::string& method, const std::string& extra) {
  return R"({"model": "planar_2link", "method": ")" + method +
         R"(", "q0": [0.5, 0.5], "duration": 1.5, "step": 1e-3, "gain": 5,
             "trajectory": {"kind": "point", "point": [-0.5, 0.8]})" + (extra.empty() ? "" : ", " + extra) + "}";
}

TEST(IkParameters, DlsDampingChangesTheDlsAndFuzzyPaths) {
  for (const std::string method : {"dls", "fuzzy_pd"}) {
    const ClosedLoopRun defaults = runScenarioText(planarScenario(method, ""));
    const ClosedLoopRun same = runScenarioText(planarScenario(method, R"("damping": {"lambda": 0.1})"));
    const ClosedLoopRun wider = runScenarioText(planarScenario(method, R"("damping": {"lambda": 0.2})"));
    EXPECT_EQ(pathDistance(defaults, same), 0.0) << method;  // λ = 0.1 is the default
    EXPECT_GT(pathDistance(defaults, wider), 1e-4) << method;
    EXPECT_DOUBLE_EQ(wider.minDamping, 0.2) << method;  // the loop ran with the file's λ
    EXPECT_DOUBLE_EQ(wider.maxDamping, 0.2) << method;
  }
}

TEST(IkParameters, FuzzyMappingTransposeChangesThePathAndDropsTheDamping) {
  const ClosedLoopRun dls = runScenarioText(planarScenario("fuzzy_pd", R"("fuzzy": {"mapping": "dls"})"));
  EXPECT_EQ(pathDistance(dls, runScenarioText(planarScenario("fuzzy_pd", ""))), 0.0);  // dls is the default
  const ClosedLoopRun transpose = runScenarioText(planarScenario("fuzzy_pd", R"("fuzzy": {"mapping": "transpose"})"));
  ASSERT_TRUE(transpose.completed) << transpose.message;
  EXPECT_GT(pathDistance(dls, transpose), 1e-4);
  EXPECT_TRUE(std::isnan(transpose.minDamping));  // q̇ = Jᵀ U has no λ
  // λ only enters the DLS map: with the transpose map it changes nothing.
  const ClosedLoopRun transposeOtherLambda = runScenarioText(
      planarScenario("fuzzy_pd", R"("fuzzy": {"mapping": "transpose"}, "damping": {"lambda": 0.3})"));
  EXPECT_EQ(pathDistance(transpose, transposeOtherLambda), 0.0);
}

TEST(IkParameters, FuzzyGainsChangeThePath) {
  const ClosedLoopRun defaults = runScenarioText(planarScenario("fuzzy_pd", ""));
  for (const char* gain : {R"("ke": 0.5)", R"("kd": 0.1)", R"("kf": 20)"}) {
    const ClosedLoopRun changed = runScenarioText(planarScenario("fuzzy_pd", std::string(R"("fuzzy": {)") + gain + "}"));
    EXPECT_GT(pathDistance(defaults, changed), 1e-4) << gain;
  }
}

TEST(IkParameters, MembershipPeaksAtOneHalfAreTable31AndEachPeakChangesThePath) {
  for (const std::string method : {"fuzzy_pd", "fuzzy_pd_t2"}) {
    const ClosedLoopRun defaults = runScenarioText(planarScenario(method, ""));
    const ClosedLoopRun same = runScenarioText(planarScenario(
        method, R"("fuzzy": {"membership": {"error_peak": 0.5, "rate_peak": 0.5, "output_peak": 0.5}})"));
    EXPECT_EQ(pathDistance(defaults, same), 0.0) << method;
    for (const char* key : {"error_peak", "rate_peak", "output_peak"}) {
      const ClosedLoopRun changed = runScenarioText(
          planarScenario(method, std::string(R"("fuzzy": {"membership": {")") + key + R"(": 0.3}})"));
      ASSERT_TRUE(changed.completed) << changed.message;
      EXPECT_GT(pathDistance(defaults, changed), 1e-4) << method << " " << key;
    }
  }
}

TEST(IkParameters, MembershipPeaksOutsideTheUnitIntervalAndTooWideFootprintsAreRefused) {
  const auto errorOf = [](const std::string& fuzzy) {
    try {
      (void)parseIkScenario(planarScenario("fuzzy_pd_t2", R"("fuzzy": )" + fuzzy));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(errorOf(R"({"membership": {"error_peak": 1}})").find("fuzzy.membership.error_peak = 1 is outside (0, 1)"),
            std::string::npos);
  EXPECT_NE(errorOf(R"({"membership": {"rate_peak": 0}})").find("fuzzy.membership.rate_peak"), std::string::npos);
  EXPECT_NE(errorOf(R"({"membership": {"width": 0.3}})").find("width"), std::string::npos);
  // A narrower set halves the footprint limit: a = 0.3 leaves sides of 0.3 and 0.7, so δ < 0.15.
  EXPECT_NE(errorOf(R"({"membership": {"error_peak": 0.3}, "footprint": 0.15})").find("fuzzy.footprint"),
            std::string::npos);
  EXPECT_EQ(errorOf(R"({"membership": {"error_peak": 0.3}, "footprint": 0.149})"), "no error");
}

// The SCARA nonsingular reference (3.49) with the SMC+PD loop of (3.29)–(3.34), short enough for a unit test.
std::string scaraSmc(const std::string& extra) {
  return R"({"model": "scara", "method": "smc_pd", "duration": 0.05, "step": 5e-6,
             "trajectory": {"kind": "scara_3_49"})" + (extra.empty() ? "" : ", " + extra) + "}";
}

TEST(IkParameters, SmcSlopeBetaAndGainsChangeTheSmcRun) {
  const ClosedLoopRun defaults = runScenarioText(scaraSmc(""));
  EXPECT_EQ(pathDistance(defaults, runScenarioText(scaraSmc(R"("smc": {"beta": 50})"))), 0.0);  // C6: β = 50
  for (const char* change : {R"("beta": 20)", R"("kp": 300)", R"("kd": 20)", R"("switching_gain": 300)",
                             R"("boundary_layer": 0.02)"}) {
    const ClosedLoopRun changed = runScenarioText(scaraSmc(std::string(R"("smc": {)") + change + "}"));
    ASSERT_TRUE(changed.completed) << change << ": " << changed.message;
    EXPECT_GT(pathDistance(defaults, changed), 1e-9) << change;
    EXPECT_NE(changed.iae[0], defaults.iae[0]) << change;
  }
}

TEST(IkParameters, InitialVelocityIsTheStartJointRateOfTheSecondOrderLoops) {
  const ClosedLoopRun moving = runScenarioText(scaraSmc(R"("initial_velocity": [0.2, -0.1, 0.05, 0.3])"));
  const Vector expected = (Vector(4) << 0.2, -0.1, 0.05, 0.3).finished();
  EXPECT_EQ(moving.qDot.front(), expected);  // the first recorded sample is t = start
  const ClosedLoopRun rest = runScenarioText(scaraSmc(""));
  EXPECT_EQ(rest.qDot.front(), Vector::Zero(4));
  EXPECT_GT(pathDistance(rest, moving), 1e-6);
}

TEST(IkParameters, NovakovicConstantsChangeTheRun) {
  const auto novakovic = [](const std::string& section) {
    return runScenarioText(R"({"model": "scara", "method": "novakovic", "duration": 0.05, "step": 5e-6,
                               "trajectory": {"kind": "scara_3_49"})" +
                           (section.empty() ? "" : R"(, "novakovic": {)" + section + "}") + "}");
  };
  const ClosedLoopRun defaults = novakovic("");
  for (const char* change : {R"("alpha": 20)", R"("delta": 30)", R"("denominator": "spong", "epsilon": 0.5)",
                             R"("epsilon": 0.5)"}) {
    const ClosedLoopRun changed = novakovic(change);
    ASSERT_TRUE(changed.completed) << change << ": " << changed.message;
    EXPECT_GT(pathDistance(defaults, changed), 1e-12) << change;
  }
}

TEST(IkParameters, ScaraTrajectoryConstantsFollowTheirFormula) {
  const KinematicChain scara = makeKinematicModel("scara");
  // No constants: the thesis reference itself.
  const IkScenario thesis = parseIkScenario(R"({"model": "scara", "trajectory": {"kind": "scara_3_56"}})");
  const IkRunSetup thesisSetup = resolveIkScenario(thesis, scara);
  const auto printed = makeScaraTrajectory356();
  // Overrides on top of (3.56)'s own: the keys left out keep −π/6 and 1.1.
  const IkScenario scenario = parseIkScenario(R"({"model": "scara", "trajectory": {"kind": "scara_3_56",
      "constants": {"link1_offset": 0.9, "absolute_offset": 1.4, "amplitude": 0.2, "frequency": 3, "z_start": 0.8}}})");
  const IkRunSetup setup = resolveIkScenario(scenario, scara);
  const ScaraParameters p;
  Vector x(4), v(4), a(4), xPrinted(4), xThesis(4);
  for (const double t : {0.0, 0.37, 1.9, 6.1}) {
    printed->evaluate(t, xPrinted, v, a);
    thesisSetup.reference->evaluate(t, xThesis, v, a);
    EXPECT_EQ(xThesis, xPrinted) << t;
    setup.reference->evaluate(t, x, v, a);
    // θ1_d = a0 + A sin ωt, θ1_d + θ2_d = b0 + A sin ωt + c cos t, z_d = z0 + v t.
    const double link1 = 0.9 + 0.2 * std::sin(3 * t);
    const double link2 = 1.4 + 0.2 * std::sin(3 * t) - std::numbers::pi / 6 * std::cos(t);
    EXPECT_NEAR(x[0], p.l11 * std::cos(link1) + p.l2 * std::cos(link2), 1e-12) << t;
    EXPECT_NEAR(x[1], p.l11 * std::sin(link1) + p.l2 * std::sin(link2), 1e-12) << t;
    EXPECT_NEAR(x[2], 0.8 + 1.1 * t, 1e-12) << t;
    EXPECT_NEAR(x[3], link2, 1e-12) << t;
  }
  // The start on the trajectory moves with the constants, and the run changes with them.
  EXPECT_NEAR(setup.q0[0], 0.9, 1e-15);
  const ClosedLoopRun changed = runScenarioText(R"({"model": "scara", "method": "smc_pd", "duration": 0.05,
      "step": 5e-6, "trajectory": {"kind": "scara_3_49", "constants": {"z_rate": 0.3}}})");
  EXPECT_GT(pathDistance(runScenarioText(scaraSmc("")), changed), 1e-4);
}

void expectScenarioError(const std::string& text, const std::string& named) {
  try {
    (void)resolveIkScenario(parseIkScenario(text), makeKinematicModel("scara"));
    ADD_FAILURE() << "accepted: " << text;
  } catch (const InputError& error) {
    EXPECT_NE(std::string(error.what()).find(named), std::string::npos) << error.what();
  }
}

TEST(IkParameters, BadValuesAreRefusedByTheirKeyPath) {
  const std::string head = R"({"model": "scara", "trajectory": {"kind": "scara_3_49"}, )";
  expectScenarioError(head + R"("smc": {"bet": 20}})", "smc.bet");
  expectScenarioError(head + R"("smc": {"beta": 0}})", "smc.beta");
  expectScenarioError(head + R"("smc": {"boundary_layer": -1}})", "smc.boundary_layer");
  expectScenarioError(head + R"("method": "fuzzy_pd", "fuzzy": {"mapping": "jt"}})", "fuzzy.mapping");
  expectScenarioError(head + R"("novakovic": {"denominator": "burton"}})", "novakovic.denominator");
  expectScenarioError(head + R"("novakovic": {"alpha": 3}, "smc": {"beta": 4}})", "novakovic.alpha");
  expectScenarioError(head + R"("method": "dls", "initial_velocity": [0, 0, 0, 0]})", "initial_velocity");
  expectScenarioError(head + R"("initial_velocity": [0, 0]})", "initial_velocity");
  expectScenarioError(head + R"("novakovic": {"epsilon": 0}})", "novakovic.epsilon");
  expectScenarioError(R"({"model": "scara", "trajectory": {"kind": "point", "point": [1, 1, 1, 0],
                          "constants": {"z_rate": 1}}})", "trajectory.constants");
  expectScenarioError(head.substr(0, head.size() - 3) + R"(, "constants": {"speed": 1}}})", "trajectory.constants.speed");
  expectScenarioError(head.substr(0, head.size() - 3) + R"(, "constants": {"frequency": "7"}}})",
                      "trajectory.constants.frequency");
}

// The iterative point solvers: a line search (the default) or the printed full steps. On a target out of reach
// the full steps overshoot, so the iterates differ; with the line search each iterate lowers the residual.
TEST(IkParameters, LineSearchChangesTheIteratesOfThePointSolvers) {
  const KinematicChain arm = makeKinematicModel("planar_2link");
  // Beyond the reach (2 m) and behind the arm (its tip points at ≈ 30°): the linearised steps overshoot.
  const Eigen::Vector3d target(-2.2, -1.0, 0.0);
  const Vector q0 = (Vector(2) << 0.3, 0.4).finished();
  for (const std::string name : {"jacobian_transpose", "pseudo_inverse", "dls"}) {
    double previous = INFINITY;
    bool differs = false;
    for (int iterations = 1; iterations <= 6; ++iterations) {
      IkOptions options;
      options.maxIterations = iterations;
      const IkResult searched = makeIkSolver(name, arm, options)->solvePosition(target, q0);
      options.lineSearch = false;
      const IkResult full = makeIkSolver(name, arm, options)->solvePosition(target, q0);
      EXPECT_LE(searched.residual, previous) << name << " " << iterations;
      previous = searched.residual;
      differs = differs || (searched.q - full.q).norm() > 1e-9;
    }
    EXPECT_TRUE(differs) << name;
  }
  // λ of the dls solver changes its iterates.
  IkOptions options;
  options.maxIterations = 2;
  const IkResult lambda01 = makeIkSolver("dls", arm, options)->solvePosition(Eigen::Vector3d(0.4, 1.2, 0), q0);
  options.damping = 0.2;
  const IkResult lambda02 = makeIkSolver("dls", arm, options)->solvePosition(Eigen::Vector3d(0.4, 1.2, 0), q0);
  EXPECT_GT((lambda01.q - lambda02.q).norm(), 1e-6);
}

}  // namespace
}  // namespace armlab
