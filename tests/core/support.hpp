#pragma once
// Small builders shared by the core tests.
#include "armlab/control/registry.hpp"
#include "armlab/model/two_link_arm.hpp"
#include "armlab/scenario/scenario.hpp"
#include "armlab/util/error.hpp"
#include "armlab/sim/simulator.hpp"

namespace armlab::testing {

/// A 2-link setup with nominal = plant unless `uncertainty` is given; trajectory (4.103) unless given.
inline SimulationSetup twoLinkSetup(const std::string& controllerKind, std::unique_ptr<Trajectory> trajectory = {},
                                    const ModelUncertainty& uncertainty = {}, bool gravity = true,
                                    const TwoLinkLumpedParameters& parameters = {}) {
  SimulationSetup setup;
  setup.nominal = std::make_unique<TwoLinkArm>(parameters, gravity);
  setup.plant = setup.nominal->perturbed(uncertainty);
  setup.controller = makeController(controllerKind, 2);
  setup.trajectory = trajectory ? std::move(trajectory) : makeThesisTrajectory4103();
  setup.initialPosition = Vector::Zero(2);
  setup.initialVelocity = Vector::Zero(2);
  return setup;
}

/// Starts the setup on its trajectory (C13).
inline void startOnTrajectory(SimulationSetup& setup) {
  TrajectorySample start(2);
  setup.trajectory->evaluate(0.0, start);
  setup.initialPosition = start.position;
  setup.initialVelocity = start.velocity;
}

/// The InputError message of parsing `json` as a scenario, or "" if it parses.
inline std::string scenarioErrorOf(const std::string& json) {
  try {
    parseScenario(json);
  } catch (const InputError& error) {
    return error.what();
  }
  return "";
}

inline double maxAbsColumn(const Recording& recording, int column, double fromTime = 0.0) {
  const auto& t = recording.column(Recording::kTime).values;
  const auto& values = recording.column(column).values;
  double result = 0.0;
  for (std::size_t r = 0; r < values.size(); ++r)
    if (t[r] >= fromTime) result = std::max(result, std::abs(values[r]));
  return result;
}

}  // namespace armlab::testing
