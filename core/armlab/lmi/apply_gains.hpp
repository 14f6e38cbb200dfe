#pragma once
// One call from an LMI synthesis to a controller: the gains kp, kv go into the controller's parameters (or a
// scenario's ControllerSpec) under the names that controller uses.
#include <string>
#include <vector>

#include "armlab/control/parameter.hpp"
#include "armlab/lmi/gain_lmi.hpp"
#include "armlab/scenario/scenario.hpp"

namespace armlab::lmi {

struct AppliedGains {
  std::vector<std::string> groups;  ///< parameter groups written, e.g. {"kp", "kv"}
  std::string note;                 ///< what could not be applied and why (empty if everything was)
};

/// Writes result.kp into group "kp" and result.kv into "kv" (hybrid, RBF CTC) or "kd" (CTC). A controller with
/// "kp" but no derivative group (P-SMC) gets kp only, and the note says that kv was dropped (thesis E13: the P-SMC
/// has no derivative gain; its sliding term supplies the damping). Throws InputError if the synthesis is not
/// optimal, the joint counts differ, or the set has no "kp" group.
AppliedGains applyGains(const GainSynthesis& result, ParameterSet& parameters);

/// The same for a scenario's controller: the controller kind is looked up in the registry to find its groups.
AppliedGains applyGains(const GainSynthesis& result, ControllerSpec& controller);

}  // namespace armlab::lmi
