#include "armlab/tune/ik_tune_spec.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <limits>

#include <nlohmann/json.hpp>

#include "armlab/ik/ik_scenario.hpp"
#include "armlab/kinematics/models.hpp"
#include "armlab/scenario/scenario.hpp"
#include "armlab/tune/spec_reading.hpp"
#include "armlab/util/error.hpp"
#include "armlab/util/json_checks.hpp"

namespace armlab::tune {

using Json = nlohmann::json;

namespace {

struct TunableKey {
  IkTunable description;
  std::function<double(const ClosedLoopOptions&)> current;  ///< the value a parsed scenario gives the key
  std::vector<ClosedLoopMethod> methods;                     ///< the methods whose run the key changes
};

using M = ClosedLoopMethod;
const std::vector<M> kFuzzy = {M::fuzzy_pd, M::fuzzy_pd_t2};

const std::vector<TunableKey>& tunableKeys() {
  static const std::vector<TunableKey> keys = {
      {{"fuzzy.membership.error_peak", "", "inner peak a of the scaled-error sets (−1, −a, 0, a, 1)"},
       [](const ClosedLoopOptions& o) { return o.fuzzyErrorPeak; }, kFuzzy},
      {{"fuzzy.membership.rate_peak", "", "inner peak a of the scaled error-rate sets"},
       [](const ClosedLoopOptions& o) { return o.fuzzyRatePeak; }, kFuzzy},
      {{"fuzzy.membership.output_peak", "", "inner peak of the output sets (the centre-average centres ±a)"},
       [](const ClosedLoopOptions& o) { return o.fuzzyOutputPeak; }, kFuzzy},
      {{"fuzzy.ke", "", "error input scaling"}, [](const ClosedLoopOptions& o) { return o.fuzzyKe; }, kFuzzy},
      {{"fuzzy.kd", "", "error-rate input scaling"}, [](const ClosedLoopOptions& o) { return o.fuzzyKd; }, kFuzzy},
      {{"fuzzy.kf", "", "output scaling"}, [](const ClosedLoopOptions& o) { return o.fuzzyKf; }, kFuzzy},
      {{"fuzzy.footprint", "", "type-2 footprint δ (input units)"},
       [](const ClosedLoopOptions& o) { return o.footprint; }, {M::fuzzy_pd_t2}},
      {{"gain", "1/s", "CLIK gain K of dls, pseudo_inverse, dls_nakamura, dls_fuzzy"},
       [](const ClosedLoopOptions& o) { return o.clikGain; }, {M::dls, M::pseudo_inverse, M::dls_nakamura, M::dls_fuzzy}},
      {{"damping.lambda", "", "fixed DLS damping λ"}, [](const ClosedLoopOptions& o) { return o.dlsDamping; }, {M::dls, M::fuzzy_pd, M::fuzzy_pd_t2}},
      {{"damping.lambda_min", "", "λmin of the fuzzy damping rule"},
       [](const ClosedLoopOptions& o) { return o.dampingMin; }, {M::dls_fuzzy}},
      {{"damping.lambda_max", "", "λmax (λ0 of Nakamura's rule)"},
       [](const ClosedLoopOptions& o) { return o.dampingMax; }, {M::dls_nakamura, M::dls_fuzzy}},
      {{"damping.error_scale", "", "e0 of the fuzzy damping rule"},
       [](const ClosedLoopOptions& o) { return o.dampingErrorScale; }, {M::dls_fuzzy}},
      {{"smc.kp", "", "SMC+PD kp"}, [](const ClosedLoopOptions& o) { return o.kp; }, {M::smc_pd}},
      {{"smc.kd", "", "SMC+PD kd"}, [](const ClosedLoopOptions& o) { return o.kd; }, {M::smc_pd}},
      {{"smc.switching_gain", "", "SMC+PD switching gain H"}, [](const ClosedLoopOptions& o) { return o.switchingGain; }, {M::smc_pd}},
      {{"smc.boundary_layer", "", "SMC+PD boundary layer φ"}, [](const ClosedLoopOptions& o) { return o.boundaryLayer; }, {M::smc_pd}},
      {{"smc.beta", "1/s", "sliding slope β (α of novakovic)"}, [](const ClosedLoopOptions& o) { return o.slope; }, {M::smc_pd, M::novakovic}},
      {{"novakovic.delta", "", "δ of (3.42)"}, [](const ClosedLoopOptions& o) { return o.novakovicDelta; }, {M::novakovic}},
      {{"novakovic.epsilon", "", "ε of (3.46) or μ of (3.48)"},
       [](const ClosedLoopOptions& o) { return o.denominatorEpsilon; }, {M::novakovic}},
  };
  return keys;
}

const TunableKey& tunableKey(const std::string& name, const std::string& where) {
  std::string known;
  for (const TunableKey& key : tunableKeys()) {
    if (key.description.name == name) return key;
    known += (known.empty() ? "" : ", ") + key.description.name;
  }
  throw InputError("tune: " + where + ": \"" + name + "\" is not a tunable IK scenario key (known: " + known + ")");
}

/// Parses the candidate and resolves it against its model: every check a run makes before it starts.
void checkIkScenario(const std::string& text) {
  const IkScenario scenario = parseIkScenario(text);
  const KinematicChain chain = makeKinematicModel(scenario.model);
  resolveIkScenario(scenario, chain);
}

}  // namespace

std::vector<IkTunableValue> ikTunableParametersOf(const IkScenario& scenario) {
  std::vector<IkTunableValue> list;
  for (const TunableKey& key : tunableKeys())
    if (std::find(key.methods.begin(), key.methods.end(), scenario.options.method) != key.methods.end())
      list.push_back({key.description, key.current(scenario.options)});
  return list;
}

const std::vector<IkTunable>& ikTunableParameters() {
  static const std::vector<IkTunable> list = [] {
    std::vector<IkTunable> out;
    for (const TunableKey& key : tunableKeys()) out.push_back(key.description);
    return out;
  }();
  return list;
}

bool isIkTuneSpec(const std::string& jsonText) {
  const Json json = Json::parse(jsonText, nullptr, false);
  return json.is_object() && json.contains("ik");
}

IkTuneSpec parseIkTuneSpec(const std::string& jsonText, const std::string& baseFolder) {
  const Json json = parseSpecificationObject(jsonText, "tune");
  rejectUnknownKeys(json, {"name", "ik", "parameters", "cost", "optimiser", "robust"}, "", "tune");
  IkTuneSpec spec;
  if (json.contains("name")) {
    require(json.at("name").is_string(), "tune: name must be a string");
    spec.name = json.at("name").get<std::string>();
  }
  const Json& ik = json.at("ik");
  require(ik.is_object() && ik.size() == 1 && (ik.contains("scenario") || ik.contains("file")),
          "tune: ik must be {\"scenario\": {...}} or {\"file\": PATH} (an IK scenario, 'armlab-cli ik --scenario')");
  if (ik.contains("scenario")) {
    require(ik.at("scenario").is_object(), "tune: ik.scenario must be an object");
    spec.baseScenarioJson = ik.at("scenario").dump();
    spec.baseDescription = "inline IK scenario";
  } else {
    require(ik.at("file").is_string(), "tune: ik.file must be a path");
    std::filesystem::path file = ik.at("file").get<std::string>();
    if (file.is_relative()) file = std::filesystem::path(baseFolder) / file;
    spec.baseScenarioJson = readScenarioText(file.string());
    spec.baseDescription = "IK scenario file " + file.string();
  }
  IkScenario base;
  try {
    base = parseIkScenario(spec.baseScenarioJson);
    checkIkScenario(spec.baseScenarioJson);
  } catch (const InputError& error) {
    throw InputError(std::string("tune: ik: ") + error.what());
  }

  spec.parameters = detail::readParameters(
      json, "an IK scenario key such as fuzzy.membership.error_peak",
      [&](const Json& entry, const std::string& named, const std::string& where, TunedParameter& parameter) {
        const TunableKey& key = tunableKey(parameter.name, where);
        require(entry.contains("min") && entry.contains("max"),
                "tune: " + named + ": min and max are required for an IK key");
        parameter.unit = key.description.unit;
        detail::readParameterRange(entry, named, -std::numeric_limits<double>::max(),
                                   std::numeric_limits<double>::max(), key.current(base.options), parameter);
      });
  require(spec.parameters.size() <= 12, "tune: at most 12 IK parameters (every corner of the box is checked)");

  const Json cost = json.contains("cost") ? json.at("cost") : Json::object();
  require(cost.is_object(), "tune: cost must be an object");
  rejectUnknownKeys(cost, {"joint_rate_weight", "chattering_weight"}, "cost", "tune");
  spec.weights.jointRate = detail::nonNegativeWeight(cost, "joint_rate_weight");
  spec.weights.chattering = detail::nonNegativeWeight(cost, "chattering_weight");
  detail::readOptimiser(json, spec.parameters, spec.optimiser);
  // A key the method never reads would spend the budget on runs that differ in nothing.
  const std::vector<IkTunableValue> read = ikTunableParametersOf(base);
  for (std::size_t p = 0; p < spec.parameters.size(); ++p) {
    const std::string& name = spec.parameters[p].name;
    if (std::any_of(read.begin(), read.end(), [&](const IkTunableValue& k) { return k.key.name == name; })) continue;
    std::string used;
    for (const IkTunableValue& k : read) used += (used.empty() ? "" : ", ") + k.key.name;
    throw InputError("tune: parameters[" + std::to_string(p) + "] (" + name + "): method " +
                     toString(base.options.method) + " does not use this key (its tunable keys: " + used + ")");
  }

  // Every corner of the box (see the header: the constraints are convex, so this covers the whole box).
  const std::size_t n = spec.parameters.size();
  for (std::uint64_t corner = 0; corner < (std::uint64_t{1} << n); ++corner) {
    std::vector<double> values(n);
    std::string at;
    for (std::size_t p = 0; p < n; ++p) {
      values[p] = (corner >> p) & 1 ? spec.parameters[p].maximum : spec.parameters[p].minimum;
      at += (at.empty() ? "" : ", ") + spec.parameters[p].name + " = " + formatNumber(values[p]);
    }
    try {
      checkIkScenario(ikCandidateScenario(spec, values));
    } catch (const InputError& error) {
      throw InputError("tune: the range admits an invalid scenario at the corner " + at + ": " + error.what());
    }
  }

  // Robust: the draws' factors are IK scenario key paths (docs/tuning.md), checked at their edges on the start
  // candidate. A factor on a tuned key would overwrite the candidate's value and so hide it from the optimiser.
  spec.robust = detail::readRobust(json, ikCandidateScenario(spec, spec.optimiser.start), checkIkScenario);
  bool noiseLevelDrawn = base.options.targetNoise > 0 || base.options.jointNoise > 0;
  for (std::size_t f = 0; f < spec.robust.draws.factors.size(); ++f) {
    const std::string& path = spec.robust.draws.factors[f].path;
    const std::string where = "tune: robust.factors[" + std::to_string(f) + "] (" + path + ")";
    for (const TunedParameter& parameter : spec.parameters)
      require(path != parameter.name, where + ": the key is tuned (a parameter); a factor may not draw it");
    noiseLevelDrawn = noiseLevelDrawn || path == "noise.target" || path == "noise.joints";
  }
  for (std::size_t f = 0; f < spec.robust.draws.factors.size(); ++f)
    require(spec.robust.draws.factors[f].path != "noise.seed" || noiseLevelDrawn,
            "tune: robust.factors[" + std::to_string(f) +
                "] (noise.seed): the scenario has no noise (noise.target and noise.joints are 0), so every seed "
                "gives the same run; set a noise level or draw one");
  return spec;
}

IkTuneSpec loadIkTuneSpec(const std::string& path) {
  const std::string folder = std::filesystem::path(path).parent_path().string();
  return parseIkTuneSpec(readScenarioText(path), folder.empty() ? "." : folder);
}

std::string ikCandidateScenario(const IkTuneSpec& spec, const std::vector<double>& values) {
  require(values.size() == spec.parameters.size(), "tune: expected one value per tuned parameter");
  // Ordered, so that the tuned scenario file keeps the base's key order; a key path's sections are created as needed.
  nlohmann::ordered_json scenario = nlohmann::ordered_json::parse(spec.baseScenarioJson);
  for (std::size_t p = 0; p < values.size(); ++p) {
    const std::string& path = spec.parameters[p].name;
    nlohmann::ordered_json* node = &scenario;
    std::size_t begin = 0;
    for (std::size_t dot = path.find('.'); dot != std::string::npos; begin = dot + 1, dot = path.find('.', begin)) {
      nlohmann::ordered_json& child = (*node)[path.substr(begin, dot - begin)];
      if (!child.is_object()) child = nlohmann::ordered_json::object();
      node = &child;
    }
    (*node)[path.substr(begin)] = values[p];
  }
  return scenario.dump(2);
}

IkScenarioCost ikScenarioCost(const std::string& scenarioJson, const IkCostWeights& weights) {
  IkScenarioCost result;
  ClosedLoopRun run;
  try {
    const IkScenario scenario = parseIkScenario(scenarioJson);
    const KinematicChain chain = makeKinematicModel(scenario.model);
    const IkRunSetup setup = resolveIkScenario(scenario, chain);
    run = runClosedLoopIk(chain, *setup.reference, setup.q0, setup.options);
  } catch (const InputError&) {
    return result;  // priced as a divergence, as the dynamics tuning prices a rejected draw
  }
  if (!run.completed) return result;
  result.iae = run.iae.sum();
  result.peakJointRate = run.maxAbsJointRate.sum();
  result.chattering = run.jointRateChattering.sum();
  const double cost = result.iae + weights.jointRate * result.peakJointRate + weights.chattering * result.chattering;
  if (!std::isfinite(cost) || cost >= kDivergedCost) return IkScenarioCost{};
  result.cost = cost;
  result.diverged = false;
  return result;
}

double evaluateIkCost(const IkTuneSpec& spec, const std::vector<double>& values) {
  const std::string candidate = ikCandidateScenario(spec, values);
  if (!spec.robust.enabled) return ikScenarioCost(candidate, spec.weights).cost;
  return robustCost(spec.robust, candidate,
                    [&](const std::string& drawJson) { return ikScenarioCost(drawJson, spec.weights).cost; });
}

}  // namespace armlab::tune
