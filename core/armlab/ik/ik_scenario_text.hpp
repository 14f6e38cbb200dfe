#pragma once
// IK scenarios as text and as a run (issue 14 item 4): what the workbench's IK tab edits, runs and saves, and what
// `armlab-cli ik --scenario` runs. The text is the JSON that parseIkScenario reads (ik_scenario.hpp) with every key
// at the scenario's value, so a user sees every constant of the method, not only those a file happened to set.
#include <string>

#include "armlab/ik/ik_presets.hpp"
#include "armlab/ik/ik_scenario.hpp"

namespace armlab {

/// JSON text that parseIkScenario reads back to the same scenario (each key at its value; parse ∘ serialize is the
/// identity on the options, tested).
std::string serializeIkScenario(const IkScenario& scenario);

/// A scenario to start from on `model` (kinematicModelNames()) with `method` (closedLoopMethodNames(); empty: the
/// model's own): the 2-link arms go to (−0.5, 0.8) from q0 = (0.5, 0.5) (§3.2.1, PD-fuzzy), the SCARA along the
/// singular pass (3.56)–(3.58) (§3.3.5, SMC+PD), any other chain to the point forward kinematics gives at q = 0.3 rad
/// on every joint, from q = 0 (DLS). Every other key, the step included, is the parser's default for the method.
IkScenario ikScenarioTemplate(const std::string& model, const std::string& method = {});

/// Runs a resolved scenario on its chain: one run labelled by its method, with the figures of appendRunFigures (and
/// the damping range of the DLS maps).
IkPresetResult runResolvedIkScenario(const KinematicChain& chain, const IkRunSetup& setup);
/// Resolves the scenario on its model and runs it. Throws InputError if the scenario does not fit its model.
IkPresetResult runIkScenario(const IkScenario& scenario);

}  // namespace armlab
