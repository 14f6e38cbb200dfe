#pragma once
// Tuning a closed-loop IK run (issue 15, item 4: "... and the fuzzy membership functions"; docs/tuning.md): an IK
// scenario (ik_scenario.hpp), some of its numeric keys — the inner peaks of the PD-fuzzy loop's membership functions
// (fuzzy.membership.*), its scalings, the type-2 footprint, the CLIK gain, the damping, the SMC gains — with their
// search ranges, and a cost built from the run: the tracking IAE summed over the task axes ((3.52)–(3.55)) plus
// optional weights on the joint-rate peaks and the joint-rate chattering. The optimiser is the dynamics tuning's
// (optimiser.hpp), read from the same "optimiser" object.
//
//   {"name": "...", "ik": {"scenario": {...}} | {"file": PATH},
//    "parameters": [{"name": "fuzzy.membership.error_peak", "min": 0.1, "max": 0.9, "start": 0.5}, ...],
//    "cost": {"joint_rate_weight": 0.05, "chattering_weight": 0},
//    "optimiser": {"algorithm": "GN_CRS2_LM", "evaluations": 200, "seed": 1},
//    "robust": {"factors": [{"path": "noise.seed", "distribution": {...}, "integer": true}, {"path": "q0[1]", ...}],
//               "design": {"samples": 8}, "seed": 1, "statistic": "mean" | "quantile", "quantile": 0.9}}
// "robust" takes the cost over a sweep's draws (the dynamics tuning's code path, tune_spec.hpp): factors are IK
// scenario key paths (noise seeds and levels, the initial configuration, the target, …), not the tuned keys.
#include <string>
#include <vector>

#include "armlab/ik/ik_scenario.hpp"
#include "armlab/tune/optimiser.hpp"
#include "armlab/tune/tune_spec.hpp"

namespace armlab::tune {

struct IkCostWeights {
  double jointRate = 0;   ///< per rad/s (m/s for a prismatic joint) of peak |q̇_j|, summed over joints
  double chattering = 0;  ///< per rad/s of joint-rate chattering (RMS step-to-step change of q̇_j), summed over joints
};

/// A key of an IK scenario that can be tuned: its path, unit and meaning.
struct IkTunable {
  std::string name, unit, meaning;
};
/// Every tunable key; a spec's parameter names must be among them.
const std::vector<IkTunable>& ikTunableParameters();
/// The tunable keys that `scenario`'s method reads (the fuzzy methods' membership peaks first), each with its value
/// in the scenario: what the workbench's Tune tab offers, and the only names a spec on that method accepts.
struct IkTunableValue {
  IkTunable key;
  double current = 0;
};
std::vector<IkTunableValue> ikTunableParametersOf(const IkScenario& scenario);

struct IkTuneSpec {
  std::string name = "tune";
  std::string baseDescription;  ///< "IK scenario file PATH" or "inline IK scenario"
  std::string baseScenarioJson;  ///< the IK scenario as given
  std::vector<TunedParameter> parameters;
  IkCostWeights weights;
  OptimiserSettings optimiser;  ///< bounds and start filled from `parameters`
  RobustSettings robust;        ///< the draws' base is the candidate IK scenario
};

/// True for a tuning specification of an IK run (it has the key "ik"): armlab-cli tune dispatches on it.
bool isIkTuneSpec(const std::string& jsonText);

/// Parses an IK tuning specification; `baseFolder` resolves "ik": {"file": ...}. Every parameter needs "min" and
/// "max" (IK keys carry no metadata ranges). Every corner of the box must be a valid IK scenario: the validity
/// constraints of the tunable keys are intervals or convex (0 < a < 1, δ < min(a, 1 − a)/2, λmin ≤ λmax), so valid
/// corners make the whole box valid, and no candidate is refused for its membership functions. Throws InputError
/// "tune: <key path>: <problem>".
IkTuneSpec parseIkTuneSpec(const std::string& jsonText, const std::string& baseFolder = ".");
IkTuneSpec loadIkTuneSpec(const std::string& path);

/// The IK scenario (JSON text) one evaluation runs (a robust evaluation: the base of its draws): the base with the tuned keys set to `values`.
/// 'armlab-cli ik --scenario' on it reproduces the evaluation's cost.
std::string ikCandidateScenario(const IkTuneSpec& spec, const std::vector<double>& values);

struct IkScenarioCost {
  double cost = kDivergedCost;
  bool diverged = true;
  double iae = 0, peakJointRate = 0, chattering = 0;  ///< summed over task axes / joints (finished runs only)
};
/// Runs an IK scenario and prices it: Σ IAE + w_rate Σ max|q̇_j| + w_chat Σ chattering_j, or kDivergedCost for a
/// run that stopped (non-finite state), a rejected scenario or a non-finite cost.
IkScenarioCost ikScenarioCost(const std::string& scenarioJson, const IkCostWeights& weights);

/// The cost at `values`: the candidate's own, or, when robust, the mean or quantile over the draws (robustCost).
double evaluateIkCost(const IkTuneSpec& spec, const std::vector<double>& values);

}  // namespace armlab::tune
