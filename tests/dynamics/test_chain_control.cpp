// The n-generic joint-space controllers on the serial chains, through the simulator: computed torque on the exact
// model must track to integration precision (the controller's M, N q̇, G, F cancel the plant's at every RK4 stage),
// and a heavier plant (C1) must leave an error that the exact model does not.
#include <gtest/gtest.h>

#include "armlab/control/registry.hpp"
#include "armlab/model/robot_library.hpp"
#include "armlab/sim/simulator.hpp"
#include "chain_test_models.hpp"

namespace armlab {
namespace {

double maxError(const SerialChainDynamics& nominal, const ModelUncertainty& plantChange) {
  SimulationSetup setup;
  setup.nominal = nominal.clone();
  setup.plant = nominal.perturbed(plantChange);
  setup.controller = makeController("ctc", nominal.dof());
  setup.trajectory = testing::jointSines(nominal, 0.1);
  TrajectorySample start(nominal.dof());
  setup.trajectory->evaluate(0.0, start);
  setup.initialPosition = start.position;  // C13: start on the trajectory
  setup.initialVelocity = start.velocity;
  setup.config.duration = 2.0;
  setup.config.step = 1e-3;
  Simulator simulator(std::move(setup));
  EXPECT_EQ(simulator.run(), SimulationStatus::Finished) << simulator.message();
  double worst = 0.0;
  for (int j = 0; j < nominal.dof(); ++j)
    for (double e : simulator.recording().column(simulator.recording().errorColumn(j)).values)
      worst = std::max(worst, std::abs(e));
  return worst;
}

TEST(ChainControl, ComputedTorqueOnTheExactModelTracksToIntegrationPrecision) {
  for (const auto& robot : {makePlanarTwoLinkChain(), makeScaraDynamics(), makePuma560Dynamics()}) {
    const double exact = maxError(robot, {});
    EXPECT_LT(exact, 1e-8) << robot.name();
    ModelUncertainty heavier;
    heavier.massPercent = 20.0;
    const double mismatched = maxError(robot, heavier);
    EXPECT_GT(mismatched, 100.0 * std::max(exact, 1e-12)) << robot.name();
    std::cout << "[ " << robot.name() << " ] CTC max |e|: exact model " << exact << ", plant +20 % mass "
              << mismatched << "\n";
  }
}

}  // namespace
}  // namespace armlab
