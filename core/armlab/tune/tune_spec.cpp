#include "armlab/tune/tune_spec.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>
#include <tbb/parallel_for.h>

#include "armlab/sweep/statistics.hpp"
#include "armlab/tune/spec_reading.hpp"
#include "armlab/util/error.hpp"
#include "armlab/util/json_checks.hpp"

namespace armlab::tune {

using Json = nlohmann::json;

namespace detail {

/// A finite number at `key` (JSON has no NaN; an overflowing literal such as 1e999 fails at parsing, above).
double numberAt(const Json& object, const std::string& key, const std::string& path) {
  const Json& value = object.at(key);
  require(value.is_number() && std::isfinite(value.get<double>()),
          "tune: " + path + "." + key + " must be a finite number");
  return value.get<double>();
}

namespace {
std::uint64_t seedAt(const Json& object, const std::string& key, const std::string& path) {
  const Json& seed = object.at(key);
  require(seed.is_number_unsigned() || (seed.is_number_integer() && seed.get<std::int64_t>() >= 0),
          "tune: " + path + "." + key + " must be a non-negative integer");
  return seed.get<std::uint64_t>();
}
}  // namespace

void readParameterRange(const Json& entry, const std::string& named, double metaMinimum, double metaMaximum,
                        double current, TunedParameter& parameter) {
  const std::string metaRange = "[" + formatNumber(metaMinimum) + ", " + formatNumber(metaMaximum) + "]";
  parameter.minimum = entry.contains("min") ? numberAt(entry, "min", named) : metaMinimum;
  parameter.maximum = entry.contains("max") ? numberAt(entry, "max", named) : metaMaximum;
  require(parameter.minimum >= metaMinimum && parameter.maximum <= metaMaximum,
          "tune: " + named + ": the range [" + formatNumber(parameter.minimum) + ", " +
              formatNumber(parameter.maximum) + "] lies outside the parameter's metadata range " + metaRange);
  require(parameter.minimum < parameter.maximum, "tune: " + named + ": min must be below max");
  parameter.start = entry.contains("start") ? numberAt(entry, "start", named) : current;
  require(parameter.start >= parameter.minimum && parameter.start <= parameter.maximum,
          "tune: " + named + ": the start " + formatNumber(parameter.start) + " lies outside the range [" +
              formatNumber(parameter.minimum) + ", " + formatNumber(parameter.maximum) + "]" +
              (entry.contains("start") ? "" : " (it is the scenario's value; give \"start\")"));
}

std::vector<TunedParameter> readParameters(
    const Json& root, const std::string& nameHint,
    const std::function<void(const Json&, const std::string&, const std::string&, TunedParameter&)>& describe) {
  require(root.contains("parameters") && root.at("parameters").is_array() && !root.at("parameters").empty(),
          "tune: parameters must be a non-empty array of {\"name\": ..., \"min\": ..., \"max\": ...}");
  std::vector<TunedParameter> parameters;
  std::set<std::string> names;
  for (std::size_t p = 0; p < root.at("parameters").size(); ++p) {
    const Json& entry = root.at("parameters")[p];
    const std::string where = "parameters[" + std::to_string(p) + "]";
    require(entry.is_object() && entry.contains("name") && entry.at("name").is_string(),
            "tune: " + where + " must be an object with a name (" + nameHint + ")");
    rejectUnknownKeys(entry, {"name", "min", "max", "start"}, where, "tune");
    TunedParameter parameter;
    parameter.name = entry.at("name").get<std::string>();
    const std::string named = where + " (" + parameter.name + ")";
    require(names.insert(parameter.name).second, "tune: " + named + " appears twice");
    describe(entry, named, where, parameter);
    parameters.push_back(parameter);
  }
  return parameters;
}

void readOptimiser(const Json& root, const std::vector<TunedParameter>& parameters, OptimiserSettings& settings) {
  const Json optimiser = root.contains("optimiser") ? root.at("optimiser") : Json::object();
  require(optimiser.is_object(), "tune: optimiser must be an object");
  rejectUnknownKeys(optimiser, {"algorithm", "evaluations", "seed", "relative_tolerance"}, "optimiser", "tune");
  if (optimiser.contains("algorithm")) {
    require(optimiser.at("algorithm").is_string(), "tune: optimiser.algorithm must be a string");
    settings.algorithm = optimiser.at("algorithm").get<std::string>();
  }
  bool known = false;
  for (const auto& [name, description] : optimiserAlgorithms()) known = known || name == settings.algorithm;
  if (!known) {
    std::string list;
    for (const auto& [name, description] : optimiserAlgorithms()) list += (list.empty() ? "" : ", ") + name;
    throw InputError("tune: optimiser.algorithm \"" + settings.algorithm + "\" is not one of: " + list);
  }
  if (optimiser.contains("evaluations")) {
    const double budget = numberAt(optimiser, "evaluations", "optimiser");
    require(budget >= 1 && budget <= 1e6 && budget == std::floor(budget),
            "tune: optimiser.evaluations must be a whole number in [1, 1e6] (got " + formatNumber(budget) + ")");
    settings.maxEvaluations = static_cast<int>(budget);
  }
  if (optimiser.contains("seed")) settings.seed = seedAt(optimiser, "seed", "optimiser");
  if (optimiser.contains("relative_tolerance")) {
    settings.relativeTolerance = numberAt(optimiser, "relative_tolerance", "optimiser");
    require(settings.relativeTolerance >= 0, "tune: optimiser.relative_tolerance must be >= 0");
  }
  for (const auto& parameter : parameters) {
    settings.lower.push_back(parameter.minimum);
    settings.upper.push_back(parameter.maximum);
    settings.start.push_back(parameter.start);
  }
}

double nonNegativeWeight(const Json& cost, const std::string& key) {
  if (!cost.contains(key)) return 0.0;
  const double weight = numberAt(cost, key, "cost");
  require(weight >= 0, "tune: cost." + key + " must be >= 0 (got " + formatNumber(weight) + ")");
  return weight;
}

RobustSettings readRobust(const Json& root, const std::string& candidateJson,
                          const std::function<void(const std::string&)>& checkScenario) {
  RobustSettings settings;
  if (!root.contains("robust")) return settings;
  const Json& robust = root.at("robust");
  require(robust.is_object(), "tune: robust must be an object");
  rejectUnknownKeys(robust, {"factors", "design", "seed", "statistic", "quantile"}, "robust", "tune");
  const std::string statistic =
      robust.contains("statistic") && robust.at("statistic").is_string() ? robust.at("statistic").get<std::string>()
                                                                         : (robust.contains("statistic") ? "?" : "mean");
  if (statistic == "mean") {
    settings.statistic = RobustStatistic::Mean;
    require(!robust.contains("quantile"), "tune: robust.quantile applies to statistic \"quantile\" only");
  } else if (statistic == "quantile") {
    settings.statistic = RobustStatistic::Quantile;
    require(robust.contains("quantile"), "tune: robust.quantile is required with statistic \"quantile\"");
    settings.quantile = numberAt(robust, "quantile", "robust");
    require(settings.quantile >= 0 && settings.quantile <= 1,
            "tune: robust.quantile must be in [0, 1] (got " + formatNumber(settings.quantile) + ")");
  } else {
    throw InputError("tune: robust.statistic must be \"mean\" or \"quantile\"");
  }
  // The factors and design are a sweep's (docs/sweeps.md), read and checked by the sweep engine against the
  // candidate scenario.
  Json draws = Json::object();
  for (const char* key : {"factors", "design", "seed"})
    if (robust.contains(key)) draws[key] = robust.at(key);
  settings.draws.baseScenarioJson = candidateJson;
  try {
    sweep::parseDraws(draws.dump(), checkScenario, settings.draws);
  } catch (const InputError& error) {
    std::string why = error.what();
    if (why.rfind("sweep: ", 0) == 0) why = why.substr(7);
    throw InputError("tune: robust: " + why);
  }
  require(settings.draws.drawCount() <= 100000, "tune: robust: at most 100000 draws per evaluation");
  settings.enabled = true;
  return settings;
}

}  // namespace detail

namespace {

using detail::numberAt;
using detail::nonNegativeWeight;

/// The metadata of a parameter name or per-joint group of the controller: the intersection of the members'
/// ranges, the first member's current value, the unit.
struct ParameterMetadata {
  double minimum = -std::numeric_limits<double>::infinity(), maximum = std::numeric_limits<double>::infinity();
  double current = 0;
  std::string unit;
  std::vector<std::string> members;  ///< the names the value is written to
};

ParameterMetadata metadataOf(const ParameterSet& set, const std::string& name, const std::string& where) {
  ParameterMetadata meta;
  for (int i = 0; i < set.size(); ++i) {
    const ParameterSpec& spec = set.specs()[static_cast<std::size_t>(i)];
    if (spec.name != name && spec.group != name) continue;
    if (meta.members.empty()) meta.current = set.value(i), meta.unit = spec.unit;
    meta.minimum = std::max(meta.minimum, spec.minimum);
    meta.maximum = std::min(meta.maximum, spec.maximum);
    meta.members.push_back(spec.name);
  }
  if (meta.members.empty()) {
    std::string known;
    for (const auto& spec : set.specs()) known += (known.empty() ? "" : ", ") + spec.name;
    throw InputError("tune: " + where + ": the controller has no parameter \"" + name + "\" (it has: " + known +
                     "; a per-joint group such as kp sets every joint)");
  }
  return meta;
}

/// Writes `value` for parameter `name` into a controller spec: a group replaces its members' own entries, so the
/// tuned value is the one in force (a scenario's parameters apply in key order, a group before its members).
void setParameter(ControllerSpec& controller, const std::string& name, double value) {
  for (auto it = controller.parameters.begin(); it != controller.parameters.end();) {
    const std::string& key = it->first;
    const bool member = key.size() > name.size() && key.compare(0, name.size(), name) == 0 &&
                        key.find_first_not_of("0123456789", name.size()) == std::string::npos;
    it = member ? controller.parameters.erase(it) : std::next(it);
  }
  controller.parameters[name] = {value};
}

int controllerIndexOf(const Json& selector, const Scenario& base) {
  const int count = static_cast<int>(base.controllers.size());
  if (selector.is_number_integer()) {
    const auto index = selector.get<std::int64_t>();
    require(index >= 0 && index < count, "tune: controller index " + std::to_string(index) +
                                             " is out of range (the base has " + std::to_string(count) +
                                             " controllers)");
    return static_cast<int>(index);
  }
  require(selector.is_string(), "tune: controller must be an index or a controller's label or kind");
  const std::string wanted = selector.get<std::string>();
  int found = -1;
  for (int i = 0; i < count; ++i) {
    const ControllerSpec& c = base.controllers[static_cast<std::size_t>(i)];
    if (c.label == wanted || (c.label.empty() && c.kind == wanted) || (wanted == c.kind)) {
      require(found < 0, "tune: controller \"" + wanted + "\" matches more than one controller of the base; give its index");
      found = i;
    }
  }
  require(found >= 0, "tune: the base has no controller labelled or of kind \"" + wanted + "\"");
  return found;
}

}  // namespace

TuneSpec parseTuneSpec(const std::string& jsonText, const std::string& baseFolder) {
  const Json json = parseSpecificationObject(jsonText, "tune");
  rejectUnknownKeys(json, {"name", "base", "controller", "parameters", "cost", "optimiser", "robust"}, "", "tune");
  TuneSpec spec;
  if (json.contains("name")) {
    require(json.at("name").is_string(), "tune: name must be a string");
    spec.name = json.at("name").get<std::string>();
  }
  require(json.contains("base") && json.at("base").is_object(),
          "tune: base is required: {\"preset\": NAME}, {\"file\": PATH} or {\"scenario\": {...}}");
  sweep::BaseScenario base = sweep::parseBaseScenario(json.at("base").dump(), baseFolder, "tune");
  spec.base = std::move(base.scenario);
  spec.baseDescription = std::move(base.description);

  require(json.contains("controller"), "tune: controller is required (an index into the base's controllers, or a label or kind)");
  spec.controllerIndex = controllerIndexOf(json.at("controller"), spec.base);
  const SimulationSetup setup = buildSimulation(spec.base, spec.controllerIndex);
  const ParameterSet& parameterSet = setup.controller->parameters();

  spec.parameters = detail::readParameters(
      json, "see 'armlab-cli controllers'",
      [&](const Json& entry, const std::string& named, const std::string& where, TunedParameter& parameter) {
        const ParameterMetadata meta = metadataOf(parameterSet, parameter.name, where);
        parameter.unit = meta.unit;
        detail::readParameterRange(entry, named, meta.minimum, meta.maximum, meta.current, parameter);
      });
  // Per-joint names of one group and the group itself would overwrite each other.
  for (const auto& a : spec.parameters)
    for (const auto& b : spec.parameters)
      if (a.name != b.name) {
        const auto members = metadataOf(parameterSet, a.name, "parameters").members;
        require(std::find(members.begin(), members.end(), b.name) == members.end(),
                "tune: parameters " + a.name + " and " + b.name + " set the same gain; give one of them");
      }

  const Json cost = json.contains("cost") ? json.at("cost") : Json::object();
  require(cost.is_object(), "tune: cost must be an object");
  rejectUnknownKeys(cost, {"rms_torque_weight", "chattering_weight"}, "cost", "tune");
  spec.weights.rmsTorque = nonNegativeWeight(cost, "rms_torque_weight");
  spec.weights.chattering = nonNegativeWeight(cost, "chattering_weight");

  detail::readOptimiser(json, spec.parameters, spec.optimiser);

  spec.robust = detail::readRobust(json, serializeScenario(candidateScenario(spec, spec.optimiser.start)),
                                  [](const std::string& scenarioJson) { parseScenario(scenarioJson); });
  requireRecordingFits(candidateScenario(spec, spec.optimiser.start), 0, defaultRecordingLimitBytes());
  return spec;
}

TuneSpec loadTuneSpec(const std::string& path) {
  const std::string text = readScenarioText(path);
  const std::string folder = std::filesystem::path(path).parent_path().string();
  return parseTuneSpec(text, folder.empty() ? "." : folder);
}

Scenario candidateScenario(const TuneSpec& spec, const std::vector<double>& values) {
  require(values.size() == spec.parameters.size(), "tune: expected one value per tuned parameter");
  Scenario scenario = spec.base;
  ControllerSpec controller = spec.base.controllers[static_cast<std::size_t>(spec.controllerIndex)];
  for (std::size_t p = 0; p < values.size(); ++p) setParameter(controller, spec.parameters[p].name, values[p]);
  scenario.controllers = {controller};
  return scenario;
}

ScenarioCost scenarioCost(const Scenario& scenario, const CostWeights& weights) {
  ScenarioCost result;
  RunResult run;
  try {
    run = runScenario(scenario, 0);
  } catch (const InputError&) {
    return result;  // e.g. a robust draw's scenario rejected: priced as a divergence, as a sweep counts it failed
  }
  if (run.status != SimulationStatus::Finished) return result;
  for (const JointMetrics& joint : run.metrics.joints) {
    result.iae += joint.iae;
    result.rmsTorque += joint.rmsTorque;
    result.chattering += joint.chattering;
  }
  const double cost = result.iae + weights.rmsTorque * result.rmsTorque + weights.chattering * result.chattering;
  // A finished run whose metrics overflowed is as useless as a diverged one, and must not beat it.
  if (!std::isfinite(cost) || cost >= kDivergedCost) return ScenarioCost{};
  result.cost = cost;
  result.diverged = false;
  return result;
}

double evaluateCost(const TuneSpec& spec, const std::vector<double>& values) {
  const Scenario candidate = candidateScenario(spec, values);
  if (!spec.robust.enabled) return scenarioCost(candidate, spec.weights).cost;
  return robustCost(spec.robust, serializeScenario(candidate), [&](const std::string& drawJson) {
    return scenarioCost(parseScenario(drawJson), spec.weights).cost;
  });
}

double robustCost(const RobustSettings& robust, const std::string& candidateJson,
                  const std::function<double(const std::string& drawJson)>& costOfDraw) {
  sweep::SweepSpec draws = robust.draws;
  draws.baseScenarioJson = candidateJson;
  std::vector<double> costs(draws.drawCount());
  // Each draw writes its own slot: the sum below is taken in draw order, whatever the thread count.
  tbb::parallel_for(std::uint64_t{0}, draws.drawCount(), [&](std::uint64_t i) {
    try {
      costs[i] = costOfDraw(sweep::scenarioJsonWithValues(draws, sweep::drawValues(draws, i)));
    } catch (const InputError&) {
      costs[i] = kDivergedCost;
    }
  });
  if (robust.statistic == RobustStatistic::Mean) {
    double sum = 0;
    for (double c : costs) sum += c;
    return sum / static_cast<double>(costs.size());
  }
  std::sort(costs.begin(), costs.end());
  return sweep::quantileOfSorted(costs, robust.quantile);
}

}  // namespace armlab::tune
