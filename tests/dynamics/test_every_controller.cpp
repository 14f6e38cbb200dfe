// Every joint-space controller on every chain (issue 13): PID, CTC, SMC (sign, sat), P-SMC, hybrid CTC-SMC, the
// adaptive PD-SMC with the chain regressor, the RBF-compensated CTC and the HJI network, with gains from one
// bandwidth (ω = 10 rad/s, ζ = 1, applyBandwidthTuning) on the 2-link chain, the SCARA, the PUMA 560, the UR5e and
// the 7-joint Panda-like arm, tracking joint sines at 1 kHz (RK4) for 2 s from the trajectory. Exact model: CTC
// error below 1e-6, the model-based laws below 0.05 rad; a plant 10 % heavier (C1): model-based laws below 0.1 rad,
// the others bounded below 1 rad (the figures are printed); the adaptive
// law's estimates stay bounded and V = ½ SᵀM S + θ̃ᵀθ̃/(2L) does not increase.
#include <gtest/gtest.h>

#include <set>

#include "armlab/control/bandwidth_gains.hpp"
#include "armlab/control/classical_controllers.hpp"
#include "armlab/control/registry.hpp"
#include "armlab/model/robot_library.hpp"
#include "armlab/sim/simulator.hpp"
#include "armlab/util/error.hpp"
#include "chain_test_models.hpp"

namespace armlab {
namespace {

const std::vector<std::string> kControllers = {"pid",    "ctc",            "smc_sign", "smc_sat", "psmc",
                                               "hybrid", "adaptive_pdsmc", "rbf_ctc",  "hji_nn"};

std::vector<SerialChainDynamics> robots() {
  return {makePlanarTwoLinkChain(), makeScaraDynamics(), makePuma560Dynamics(), importShippedUrdfRobot("ur5e").dynamics,
          importShippedUrdfRobot("panda_like").dynamics};
}

const std::set<std::string> kModelBased = {"ctc", "smc_sign", "smc_sat", "hybrid", "adaptive_pdsmc"};

struct TrackingRun {
  SimulationStatus status;
  std::string message;
  double maxError = 0.0;
  double learningRate = 0.0;
  Recording recording;
};

TrackingRun track(const SerialChainDynamics& robot, const std::string& kind, double massPercent) {
  SimulationSetup setup;
  setup.nominal = robot.clone();
  ModelUncertainty heavier;
  heavier.massPercent = massPercent;
  setup.plant = robot.perturbed(heavier);
  // +0.5 rad keeps the Panda's joint 2 off 0, where joints 1 and 3 align and M has a nearly massless mode that
  // per-joint torque gains cannot see (bandwidth_gains.hpp).
  setup.trajectory = testing::jointSines(robot, 0.5);
  TrajectorySample start(robot.dof());
  setup.trajectory->evaluate(0.0, start);
  setup.initialPosition = start.position;
  setup.initialVelocity = start.velocity;
  setup.controller = makeController(kind, robot.dof());
  applyBandwidthTuning(*setup.controller, robot, start.position, BandwidthTuning{10.0, 1.0});
  setup.config.duration = 2.0;
  setup.config.step = 1e-3;
  TrackingRun run;
  if (kind == "adaptive_pdsmc") run.learningRate = setup.controller->parameters().value("L");
  Simulator simulator(std::move(setup));
  run.status = simulator.run();
  run.message = simulator.message();
  run.recording = std::move(simulator.recording());
  for (int j = 0; j < robot.dof(); ++j)
    for (double e : run.recording.column(run.recording.errorColumn(j)).values)
      run.maxError = std::max(run.maxError, std::abs(e));
  return run;
}

TEST(EveryController, TracksJointSinesOnEveryChainAtOneKilohertz) {
  for (const SerialChainDynamics& robot : robots()) {
    std::cout << "[ " << robot.name() << " ] max |e| (rad or m), exact model / plant +10 % mass:";
    for (const std::string& kind : kControllers) {
      const TrackingRun exact = track(robot, kind, 0.0);
      const TrackingRun heavier = track(robot, kind, 10.0);
      ASSERT_EQ(exact.status, SimulationStatus::Finished) << robot.name() << " " << kind << ": " << exact.message;
      ASSERT_EQ(heavier.status, SimulationStatus::Finished) << robot.name() << " " << kind << ": " << heavier.message;
      if (kModelBased.count(kind)) {
        // From the trajectory, a reference of amplitude 0.2: the model-based laws hold it closely.
        EXPECT_LT(exact.maxError, 0.05) << robot.name() << " " << kind;
        EXPECT_LT(heavier.maxError, 0.1) << robot.name() << " " << kind;
      } else {
        // PID, P-SMC and the networks leave gravity or friction to feedback at ω = 10 rad/s: they sag (up to
        // 0.9 rad for PID on the Panda) but stay bounded.
        EXPECT_LT(exact.maxError, 1.0) << robot.name() << " " << kind;
        EXPECT_LT(heavier.maxError, 1.0) << robot.name() << " " << kind;
      }
      if (kind == "ctc") {
        EXPECT_LT(exact.maxError, 1e-6) << robot.name();
        EXPECT_GT(heavier.maxError, 10.0 * exact.maxError) << robot.name();
      }
      std::cout << " " << kind << " " << exact.maxError << " / " << heavier.maxError << ";";
    }
    std::cout << "\n";
  }
}

TEST(EveryController, AdaptiveEstimatesStayBoundedAndTheLyapunovFunctionDoesNotIncrease) {
  for (const SerialChainDynamics& robot : robots()) {
    const int n = robot.dof();
    const TrackingRun run = track(robot, "adaptive_pdsmc", 10.0);
    ASSERT_EQ(run.status, SimulationStatus::Finished) << run.message;
    // The plant's true parameters: every link's π scaled by 1.1 (C1), friction unchanged.
    ModelUncertainty heavier;
    heavier.massPercent = 10.0;
    const auto plantModel = robot.perturbed(heavier);
    const auto& plant = dynamic_cast<const SerialChainDynamics&>(*plantModel);
    Vector truth(12 * n);
    truth << linkParameterVector(plant), plant.parameters().viscous, plant.parameters().coulomb;
    const Recording& r = run.recording;
    const int first = r.firstInternalColumn();
    const double lambda = 10.0 / 2.0, learningRate = run.learningRate;  // Λ = ω/(2ζ); L from the tuning
    Matrix mass(n, n);
    double previous = 0.0, worstRise = 0.0, largestEstimate = 0.0, v0 = 0.0;
    for (std::size_t row = 0; row < r.rowCount(); ++row) {
      Vector q(n), s(n), estimate(12 * n);
      for (int j = 0; j < n; ++j) {
        q[j] = r.column(r.positionColumn(j)).values[row];
        const double e = r.column(r.desiredPositionColumn(j)).values[row] - q[j];
        const double de = r.column(r.desiredVelocityColumn(j)).values[row] - r.column(r.velocityColumn(j)).values[row];
        s[j] = de + lambda * e;
      }
      for (int k = 0; k < 12 * n; ++k) estimate[k] = r.column(first + k).values[row];
      plant.massMatrix(q, mass);
      const Vector error = estimate - truth;
      const double v = 0.5 * s.dot(mass * s) + 0.5 * error.squaredNorm() / learningRate;
      if (row == 0) v0 = v;
      if (row > 0) worstRise = std::max(worstRise, v - previous);
      previous = v;
      largestEstimate = std::max(largestEstimate, estimate.cwiseAbs().maxCoeff());
    }
    EXPECT_LE(worstRise, 1e-6 * v0) << robot.name();
    EXPECT_LT(previous, v0) << robot.name();
    EXPECT_LT(largestEstimate, 2.0 * truth.cwiseAbs().maxCoeff() + 1.0) << robot.name();
    std::cout << "[ " << robot.name() << " ] adaptive: V " << v0 << " → " << previous << ", worst one-step rise "
              << worstRise << ", largest |θ̂| " << largestEstimate << ", L " << learningRate << "\n";
  }
}

TEST(EveryController, BandwidthTuningRejectsBadInputAndUnknownLaws) {
  const SerialChainDynamics scara = makeScaraDynamics();
  auto ctc = makeController("ctc", 4);
  const Vector q = (Vector(4) << 0.0, 0.5, 1.0, 0.0).finished();
  EXPECT_THROW(applyBandwidthTuning(*ctc, scara, q, BandwidthTuning{0.0, 1.0}), InputError);
  EXPECT_THROW(applyBandwidthTuning(*ctc, scara, q, BandwidthTuning{10.0, -1.0}), InputError);
  // The SCARA's wrist (1.65e-3 kg·m²) and shoulder get gains in proportion to their inertia.
  auto pid = makeController("pid", 4);
  applyBandwidthTuning(*pid, scara, q, BandwidthTuning{10.0, 1.0});
  Matrix mass(4, 4);
  scara.massMatrix(q, mass);
  EXPECT_NEAR(pid->parameters().value("kp4"), 100.0 * mass(3, 3), 1e-12);
  EXPECT_NEAR(pid->parameters().value("kd1"), 20.0 * mass(0, 0), 1e-12);
}

}  // namespace
}  // namespace armlab
