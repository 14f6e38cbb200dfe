// Fuzz target: any bytes as a scenario file. A bad scenario must end in InputError (never a crash, a hang, a
// sanitizer report or another exception); a good one is run for a few steps, so that what parses also runs.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <string>

#include "armlab/scenario/scenario.hpp"
#include "armlab/util/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  armlab::Scenario scenario;
  try {
    scenario = armlab::parseScenario(text);
  } catch (const armlab::InputError&) {
    return 0;
  }
  // A capped run: at most 50 steps and 2 controllers, whatever the file asked for.
  scenario.simulation.duration = std::min(scenario.simulation.duration, 50.0 * scenario.simulation.step);
  scenario.simulation.minimumStep = std::max(scenario.simulation.minimumStep, 1e-6);
  const int controllers = std::min<int>(2, static_cast<int>(scenario.controllers.size()));
  for (int i = 0; i < controllers; ++i) {
    try {
      (void)armlab::runScenario(scenario, i);
    } catch (const armlab::InputError&) {
      // e.g. a sampled control period longer than the capped run
    }
  }
  return 0;
}
