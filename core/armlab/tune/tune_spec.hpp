#pragma once
// A gain-tuning problem (issue 15, item 4; docs/tuning.md): a base scenario, one of its controllers, some of that
// controller's parameters with their search ranges (within the parameter metadata), a cost built from the
// metrics (IAE summed over joints, eq. (4.102), plus optional weights on RMS torque and chattering), an NLopt
// optimiser with a budget and a seed, and optionally a sweep's distribution over which the cost is averaged
// (or a quantile taken) so that the gains are robust rather than tuned to one draw.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "armlab/scenario/scenario.hpp"
#include "armlab/sweep/sweep_spec.hpp"
#include "armlab/tune/optimiser.hpp"

namespace armlab::tune {

/// The cost of a diverged (or failed) evaluation: finite, so every optimiser keeps going, and far above any IAE a
/// finished run of the shipped scenarios gives (rad·s; a 10 s run with a 3 rad error everywhere is 30 per joint).
inline constexpr double kDivergedCost = 1e6;

struct TunedParameter {
  std::string name;  ///< a parameter name ("kp1") or a per-joint group ("kp": one value for every joint)
  std::string unit;
  double minimum = 0, maximum = 0;  ///< the search range, within the metadata range
  double start = 0;
};

struct CostWeights {
  double rmsTorque = 0;   ///< per N·m of RMS torque, summed over joints
  double chattering = 0;  ///< per N·m of chattering (RMS of the torque's step-to-step change), summed over joints
};

enum class RobustStatistic { Mean, Quantile };

/// A cost taken over a sweep's distribution instead of one run (the dynamics and the IK tuning alike): "robust":
/// {"factors": [...], "design": {...}, "seed": N, "statistic": "mean" | "quantile", "quantile": q}.
struct RobustSettings {
  bool enabled = false;
  sweep::SweepSpec draws;  ///< factors, design and seed (the sweep engine's); its base is set per candidate
  RobustStatistic statistic = RobustStatistic::Mean;
  double quantile = 0.5;
};

/// The robust cost of a candidate scenario (its JSON text, of any kind): `costOfDraw` prices each draw's scenario
/// (the candidate with the draw's factor values set, sweep::scenarioJsonWithValues; a rejected one costs
/// kDivergedCost), the draws run in parallel through oneTBB, each into its own slot, and the mean (summed in draw
/// order) or the quantile (sweep::quantileOfSorted) is taken: the result does not depend on the thread count.
double robustCost(const RobustSettings& robust, const std::string& candidateJson,
                  const std::function<double(const std::string& drawJson)>& costOfDraw);

struct TuneSpec {
  std::string name = "tune";
  std::string baseDescription;
  Scenario base;                 ///< the base with its "set" applied
  int controllerIndex = 0;       ///< which of base.controllers is tuned
  std::vector<TunedParameter> parameters;
  CostWeights weights;
  OptimiserSettings optimiser;   ///< bounds and start filled from `parameters`
  RobustSettings robust;
};

/// Parses a tuning specification; `baseFolder` resolves a relative "base": {"file": ...}. Throws InputError
/// "tune: <key path>: <problem>".
TuneSpec parseTuneSpec(const std::string& jsonText, const std::string& baseFolder = ".");
TuneSpec loadTuneSpec(const std::string& path);

/// The scenario one evaluation runs: the base with only the tuned controller, its parameters set to `values`.
/// Saved as the tuned scenario, it reproduces the evaluation's cost under `armlab-cli run`.
Scenario candidateScenario(const TuneSpec& spec, const std::vector<double>& values);

struct ScenarioCost {
  double cost = kDivergedCost;
  bool diverged = true;
  double iae = 0, rmsTorque = 0, chattering = 0;  ///< summed over joints (finished runs only)
};
/// Runs controllers[0] of `scenario` and prices it: Σ IAE + w_τ Σ RMS τ + w_c Σ chattering, or kDivergedCost.
ScenarioCost scenarioCost(const Scenario& scenario, const CostWeights& weights);

/// The cost at `values`: the candidate's own cost, or, when robust, the mean or quantile of the costs over the
/// sweep's draws applied to the candidate (draws run in parallel through oneTBB; the result does not depend on
/// the thread count).
double evaluateCost(const TuneSpec& spec, const std::vector<double>& values);

}  // namespace armlab::tune
