#pragma once
// The parts of a tuning specification that the dynamics (tune_spec.hpp) and the closed-loop IK (ik_tune_spec.hpp)
// specifications share, read by one code path so that both accept and refuse the same settings with the same
// messages ("tune: <key path>: <problem>").
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "armlab/tune/optimiser.hpp"
#include "armlab/tune/tune_spec.hpp"

namespace armlab::tune::detail {

/// A finite number at `key` of `object`; the error names `path`.`key`.
double numberAt(const nlohmann::json& object, const std::string& key, const std::string& path);
/// A weight of "cost" (default 0, must be ≥ 0).
double nonNegativeWeight(const nlohmann::json& cost, const std::string& key);
/// min / max (default: the metadata range, which they must lie in), min < max, and start (default `current`)
/// within them, from one entry of "parameters"; `named` is the entry's key path for the messages.
void readParameterRange(const nlohmann::json& entry, const std::string& named, double metaMinimum, double metaMaximum,
                        double current, TunedParameter& parameter);
/// The "parameters" array (non-empty; each entry an object with a unique name and only name, min, max, start).
/// `describe(entry, named, where, parameter)` fills the unit, range and start of one ("parameters[i] (name)" and
/// "parameters[i]" for its messages); `nameHint` says in the error what a name is.
std::vector<TunedParameter> readParameters(
    const nlohmann::json& root, const std::string& nameHint,
    const std::function<void(const nlohmann::json&, const std::string&, const std::string&, TunedParameter&)>& describe);
/// The "optimiser" object of `root` (algorithm, evaluations, seed, relative_tolerance) into `settings`, whose bounds
/// and start are then filled from `parameters`.
void readOptimiser(const nlohmann::json& root, const std::vector<TunedParameter>& parameters,
                   OptimiserSettings& settings);
/// The "robust" object of `root` (absent: not robust): the statistic, and the factors, design and seed read by the
/// sweep engine (sweep::parseDraws) over `candidateJson`, the candidate scenario at the start values, whose
/// validity `checkScenario` checks at each factor's edges. Errors "tune: robust: <problem>".
RobustSettings readRobust(const nlohmann::json& root, const std::string& candidateJson,
                          const std::function<void(const std::string&)>& checkScenario);

}  // namespace armlab::tune::detail
