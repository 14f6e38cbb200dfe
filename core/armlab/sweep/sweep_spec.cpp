#include "armlab/sweep/sweep_spec.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "armlab/perturbation/disturbance.hpp"
#include "armlab/scenario/presets.hpp"
#include "armlab/util/error.hpp"
#include "armlab/util/json_checks.hpp"

namespace armlab::sweep {

using Json = nlohmann::json;
using OrderedJson = nlohmann::ordered_json;

namespace {

double numberAt(const Json& object, const std::string& key, const std::string& path) {
  require(object.contains(key), "sweep: " + path + "." + key + " is required");
  const Json& value = object.at(key);
  require(value.is_number() && std::isfinite(value.get<double>()),
          "sweep: " + path + "." + key + " must be a finite number");
  return value.get<double>();
}

double optionalNumber(const Json& object, const std::string& key, double fallback, const std::string& path) {
  return object.contains(key) ? numberAt(object, key, path) : fallback;
}

Distribution parseDistribution(const Json& json, const std::string& path) {
  require(json.is_object(), "sweep: " + path + " must be an object");
  require(json.contains("kind") && json.at("kind").is_string(),
          "sweep: " + path + ".kind must be one of: uniform, normal, log_uniform, list, grid");
  const std::string kind = json.at("kind").get<std::string>();
  Distribution d;
  if (kind == "uniform" || kind == "log_uniform") {
    rejectUnknownKeys(json, {"kind", "min", "max"}, path, "sweep");
    d.kind = kind == "uniform" ? DistributionKind::Uniform : DistributionKind::LogUniform;
    d.minimum = numberAt(json, "min", path);
    d.maximum = numberAt(json, "max", path);
    require(d.minimum <= d.maximum, "sweep: " + path + ": min must not exceed max (" + d.describe() + ")");
    require(d.kind == DistributionKind::Uniform || d.minimum > 0,
            "sweep: " + path + ": log_uniform needs min > 0 (" + d.describe() + ")");
  } else if (kind == "normal") {
    rejectUnknownKeys(json, {"kind", "mean", "sd", "min", "max"}, path, "sweep");
    d.kind = DistributionKind::Normal;
    d.mean = numberAt(json, "mean", path);
    d.deviation = numberAt(json, "sd", path);
    d.minimum = optionalNumber(json, "min", -std::numeric_limits<double>::infinity(), path);
    d.maximum = optionalNumber(json, "max", std::numeric_limits<double>::infinity(), path);
    require(d.deviation > 0, "sweep: " + path + ".sd must be > 0 (" + d.describe() + ")");
    require(d.minimum < d.maximum, "sweep: " + path + ": min must be below max (" + d.describe() + ")");
    // Beyond 8 standard deviations the truncated mass underflows: the inverse CDF would be meaningless.
    require((d.maximum - d.mean) / d.deviation > -8 && (d.minimum - d.mean) / d.deviation < 8,
            "sweep: " + path + ": the truncation interval lies more than 8 sd from the mean (" + d.describe() + ")");
  } else if (kind == "list") {
    rejectUnknownKeys(json, {"kind", "values"}, path, "sweep");
    d.kind = DistributionKind::List;
    require(json.contains("values") && json.at("values").is_array() && !json.at("values").empty(),
            "sweep: " + path + ".values must be a non-empty array of numbers");
    for (const auto& v : json.at("values")) {
      require(v.is_number() && std::isfinite(v.get<double>()), "sweep: " + path + ".values must hold numbers only");
      d.values.push_back(v.get<double>());
    }
  } else if (kind == "grid") {
    rejectUnknownKeys(json, {"kind", "min", "max", "points"}, path, "sweep");
    d.kind = DistributionKind::Grid;
    d.minimum = numberAt(json, "min", path);
    d.maximum = numberAt(json, "max", path);
    const double points = numberAt(json, "points", path);
    require(points >= 2 && points <= 1e6 && points == std::floor(points),
            "sweep: " + path + ".points must be a whole number in [2, 1e6]");
    require(d.minimum < d.maximum, "sweep: " + path + ": min must be below max");
    const auto count = static_cast<std::size_t>(points);
    for (std::size_t k = 0; k < count; ++k)
      d.values.push_back(k + 1 == count ? d.maximum
                                        : d.minimum + (d.maximum - d.minimum) * static_cast<double>(k) /
                                                          static_cast<double>(count - 1));
  } else {
    throw InputError("sweep: " + path + ".kind = \"" + kind +
                     "\" is not one of: uniform, normal, log_uniform, list, grid");
  }
  return d;
}

/// One step of a key path: an object key, or an array index.
struct PathStep {
  std::string key;  // empty for an index
  std::size_t index = 0;
};

std::vector<PathStep> parsePath(const std::string& path) {
  std::vector<PathStep> steps;
  std::size_t i = 0;
  auto bad = [&](const std::string& why) { throw InputError("sweep: factor path \"" + path + "\": " + why); };
  if (path.empty()) bad("empty");
  while (i < path.size()) {
    std::size_t end = i;
    while (end < path.size() && path[end] != '.' && path[end] != '[') ++end;
    if (end == i) bad("empty key at character " + std::to_string(i + 1));
    steps.push_back({path.substr(i, end - i), 0});
    i = end;
    while (i < path.size() && path[i] == '[') {
      const std::size_t close = path.find(']', i);
      if (close == std::string::npos || close == i + 1) bad("malformed index");
      const std::string digits = path.substr(i + 1, close - i - 1);
      for (char c : digits)
        if (c < '0' || c > '9') bad("index \"" + digits + "\" is not a whole number");
      steps.push_back({"", static_cast<std::size_t>(std::stoull(digits))});
      i = close + 1;
    }
    if (i < path.size()) {
      if (path[i] != '.') bad("expected '.' or '[' at character " + std::to_string(i + 1));
      ++i;
      if (i == path.size()) bad("ends with '.'");
    }
  }
  return steps;
}

/// Sets the value at `path` in the scenario JSON; missing object keys are created (the scenario parser then
/// rejects an unknown one by name), array indices must exist.
void setAtPath(OrderedJson& root, const std::string& path, const OrderedJson& value) {
  OrderedJson* node = &root;
  std::string walked;
  for (const PathStep& step : parsePath(path)) {
    if (!step.key.empty()) {
      if (node->is_null()) *node = OrderedJson::object();
      require(node->is_object(), "sweep: factor path \"" + path + "\": " + walked + " is not an object");
      walked += (walked.empty() ? "" : ".") + step.key;
      node = &(*node)[step.key];
    } else {
      require(node->is_array(), "sweep: factor path \"" + path + "\": " + walked + " is not an array");
      require(step.index < node->size(), "sweep: factor path \"" + path + "\": index " + std::to_string(step.index) +
                                             " is out of range (" + walked + " has " +
                                             std::to_string(node->size()) + " entries)");
      walked += "[" + std::to_string(step.index) + "]";
      node = &(*node)[step.index];
    }
  }
  *node = value;
}

OrderedJson valueJson(const Factor& factor, double value) {
  if (factor.integer) return OrderedJson(static_cast<std::int64_t>(value));
  return OrderedJson(value);
}

double roundIfInteger(const Factor& factor, double value) { return factor.integer ? std::nearbyint(value) : value; }

std::string factorName(const SweepSpec& spec, std::size_t f) {
  return "factors[" + std::to_string(f) + "] (" + spec.factors[f].path + ", " +
         spec.factors[f].distribution.describe() + ")";
}

/// Values at the edges of a factor's support, checked against the scenario parser when the spec is read.
std::vector<double> edgeValues(const Distribution& d) {
  if (d.isDiscrete()) {
    if (d.values.size() <= 64) return d.values;
    return {d.values.front(), d.values.back()};
  }
  return {d.atQuantile(0.0), d.atQuantile(std::nextafter(1.0, 0.0))};
}

}  // namespace

std::string Distribution::describe() const {
  std::ostringstream out;
  switch (kind) {
    case DistributionKind::Uniform: out << "uniform [" << minimum << ", " << maximum << "]"; break;
    case DistributionKind::LogUniform: out << "log_uniform [" << minimum << ", " << maximum << "]"; break;
    case DistributionKind::Normal:
      out << "normal(mean " << mean << ", sd " << deviation << ") truncated to [" << minimum << ", " << maximum << "]";
      break;
    case DistributionKind::List: out << "list of " << values.size() << " values"; break;
    case DistributionKind::Grid:
      out << "grid [" << minimum << ", " << maximum << "] of " << values.size() << " points";
      break;
  }
  return out.str();
}

double Distribution::atQuantile(double u) const {
  switch (kind) {
    case DistributionKind::Uniform: return minimum + (maximum - minimum) * u;
    case DistributionKind::LogUniform:
      return std::exp(std::log(minimum) + (std::log(maximum) - std::log(minimum)) * u);
    case DistributionKind::List:
    case DistributionKind::Grid: {
      const auto k = static_cast<std::size_t>(u * static_cast<double>(values.size()));
      return values[std::min(k, values.size() - 1)];
    }
    case DistributionKind::Normal: {
      // Inverse CDF of the truncated normal by bisection on Φ(z) = erfc(−z/√2)/2: slow next to an inverse-CDF
      // approximation but exact to the last bit of z and free of tail-approximation error; a draw costs ~2 µs
      // against a ~3 ms run.
      auto cdf = [](double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); };
      double lo = std::max((minimum - mean) / deviation, -40.0);
      double hi = std::min((maximum - mean) / deviation, 40.0);
      const double target = cdf(lo) + u * (cdf(hi) - cdf(lo));
      for (int iteration = 0; iteration < 200; ++iteration) {
        const double mid = 0.5 * (lo + hi);
        if (mid <= lo || mid >= hi) break;
        (cdf(mid) < target ? lo : hi) = mid;
      }
      return std::clamp(mean + deviation * 0.5 * (lo + hi), minimum, maximum);
    }
  }
  return 0.0;
}

double unitUniform(std::uint64_t seed, std::uint64_t stream, std::uint64_t counter) {
  return UniformStream(seed, stream).at(counter);
}

std::uint64_t permuteIndex(std::uint64_t index, std::uint64_t n, std::uint64_t key) {
  if (n <= 1) return 0;
  int bits = 2;
  while (bits < 64 && (std::uint64_t{1} << bits) < n) ++bits;
  const int half = (bits + 1) / 2;  // a balanced Feistel network on 2·half bits ≥ log2 n
  const std::uint64_t mask = (std::uint64_t{1} << half) - 1;
  auto round = [&](std::uint64_t x) {
    std::uint64_t left = x >> half, right = x & mask;
    for (std::uint64_t r = 0; r < 4; ++r) {
      const std::uint64_t f = UniformNoise::splitmix64(key ^ (r * 0x9E3779B97F4A7C15ull) ^ right) & mask;
      const std::uint64_t newRight = left ^ f;
      left = right;
      right = newRight;
    }
    return (left << half) | right;
  };
  // Cycle walking: a bijection of [0, 4^half) restricted to [0, n) stays a bijection (fewer than 4 walks on
  // average, as 4^half < 4n).
  std::uint64_t x = round(index);
  while (x >= n) x = round(x);
  return x;
}

std::uint64_t SweepSpec::drawCount() const {
  if (design == Design::MonteCarlo) return samples;
  std::uint64_t count = 1;
  for (const auto& f : factors) count *= f.distribution.values.size();
  return count;
}

std::vector<double> drawValues(const SweepSpec& spec, std::uint64_t index) {
  std::vector<double> values(spec.factors.size());
  if (spec.design == Design::Factorial) {
    // Mixed radix, the last factor fastest (nested loops in factor order).
    std::uint64_t rest = index;
    for (std::size_t f = spec.factors.size(); f-- > 0;) {
      const auto& points = spec.factors[f].distribution.values;
      values[f] = roundIfInteger(spec.factors[f], points[rest % points.size()]);
      rest /= points.size();
    }
    return values;
  }
  for (std::size_t f = 0; f < spec.factors.size(); ++f) {
    double u = unitUniform(spec.seed, 2 * f + 1, index);
    if (spec.latinHypercube) {
      // Stratum permuted per factor from (seed, factor, i) alone; jittered within it.
      const std::uint64_t key = UniformNoise::splitmix64(spec.seed ^ UniformNoise::splitmix64(2 * f + 2));
      const std::uint64_t stratum = permuteIndex(index, spec.samples, key);
      u = std::min((static_cast<double>(stratum) + u) / static_cast<double>(spec.samples), std::nextafter(1.0, 0.0));
    }
    values[f] = roundIfInteger(spec.factors[f], spec.factors[f].distribution.atQuantile(u));
  }
  return values;
}

std::string scenarioJsonWithValues(const SweepSpec& spec, const std::vector<double>& values) {
  require(values.size() == spec.factors.size(), "sweep: expected one value per factor");
  OrderedJson json = OrderedJson::parse(spec.baseScenarioJson);
  for (std::size_t f = 0; f < spec.factors.size(); ++f) setAtPath(json, spec.factors[f].path, valueJson(spec.factors[f], values[f]));
  return json.dump();
}

Scenario scenarioWithValues(const SweepSpec& spec, const std::vector<double>& values) {
  return parseScenario(scenarioJsonWithValues(spec, values));
}

BaseScenario parseBaseScenario(const std::string& baseJsonText, const std::string& baseFolder,
                               const std::string& owner) {
  const Json base = Json::parse(baseJsonText);
  require(base.is_object(), owner + ": base must be an object: {\"preset\": NAME}, {\"file\": PATH} or {\"scenario\": {...}}");
  BaseScenario result;
  rejectUnknownKeys(base, {"preset", "file", "scenario", "set"}, "base", owner);
  require(base.contains("preset") + base.contains("file") + base.contains("scenario") == 1,
          owner + ": base needs exactly one of preset, file, scenario");
  try {
    if (base.contains("preset")) {
      require(base.at("preset").is_string(), owner + ": base.preset must be a string");
      result.scenario = loadPreset(base.at("preset").get<std::string>());
      result.description = "preset " + base.at("preset").get<std::string>();
    } else if (base.contains("file")) {
      require(base.at("file").is_string(), owner + ": base.file must be a string");
      std::filesystem::path file(base.at("file").get<std::string>());
      if (file.is_relative()) file = std::filesystem::path(baseFolder) / file;
      result.scenario = loadScenario(file.string());
      result.description = "file " + base.at("file").get<std::string>();
    } else {
      result.scenario = parseScenario(base.at("scenario").dump());
      result.description = "inline scenario";
    }
  } catch (const InputError& error) {
    throw InputError(std::string(owner + ": base: ") + error.what());
  }
  if (base.contains("set")) {
    // Fixed changes to the base by key path, before any factor (e.g. a sine disturbance in place of the preset's
    // staged one, so that its amplitudes can be factors).
    const Json& set = base.at("set");
    require(set.is_object(), owner + ": base.set must be an object of key path: value");
    OrderedJson scenarioJson = OrderedJson::parse(serializeScenario(result.scenario));
    for (auto it = set.begin(); it != set.end(); ++it) {
      try {
        setAtPath(scenarioJson, it.key(), OrderedJson::parse(it.value().dump()));
      } catch (const InputError& error) {
        throw InputError(owner + ": base.set." + it.key() + ": " + error.what());
      }
    }
    try {
      result.scenario = parseScenario(scenarioJson.dump());
    } catch (const InputError& error) {
      throw InputError(std::string(owner + ": base.set: ") + error.what());
    }
  }
  return result;
}

void parseDraws(const std::string& jsonText, const std::function<void(const std::string&)>& checkScenario,
                SweepSpec& spec) {
  const Json json = Json::parse(jsonText);
  if (json.contains("seed")) {
    const Json& seed = json.at("seed");
    require(seed.is_number_unsigned() || (seed.is_number_integer() && seed.get<std::int64_t>() >= 0),
            "sweep: seed must be a non-negative integer");
    spec.seed = seed.get<std::uint64_t>();
  }

  require(json.contains("factors") && json.at("factors").is_array(), "sweep: factors must be an array");
  const Json& factors = json.at("factors");
  std::set<std::string> paths;
  for (std::size_t f = 0; f < factors.size(); ++f) {
    const std::string where = "factors[" + std::to_string(f) + "]";
    require(factors[f].is_object(), "sweep: " + where + " must be an object");
    rejectUnknownKeys(factors[f], {"path", "distribution", "integer"}, where, "sweep");
    require(factors[f].contains("path") && factors[f].at("path").is_string(),
            "sweep: " + where + ".path must be a string (a scenario key path, e.g. perturbations.mass_percent)");
    Factor factor;
    factor.path = factors[f].at("path").get<std::string>();
    require(paths.insert(factor.path).second, "sweep: " + where + ": path \"" + factor.path + "\" appears twice");
    require(factors[f].contains("distribution"), "sweep: " + where + " (" + factor.path + "): distribution is required");
    factor.distribution = parseDistribution(factors[f].at("distribution"), where + " (" + factor.path + ").distribution");
    if (factors[f].contains("integer")) {
      require(factors[f].at("integer").is_boolean(), "sweep: " + where + ".integer must be true or false");
      factor.integer = factors[f].at("integer").get<bool>();
    }
    if (factor.integer)
      for (double v : edgeValues(factor.distribution))
        require(std::fabs(v) < 9e15, "sweep: " + where + " (" + factor.path + "): integer values must stay below 9e15");
    spec.factors.push_back(factor);
  }

  const Json design = json.contains("design") ? json.at("design") : Json::object();
  require(design.is_object(), "sweep: design must be an object");
  rejectUnknownKeys(design, {"kind", "samples", "latin_hypercube"}, "design", "sweep");
  const std::string kind = design.contains("kind") && design.at("kind").is_string()
                               ? design.at("kind").get<std::string>()
                               : (design.contains("kind") ? std::string("?") : std::string("monte_carlo"));
  if (kind == "monte_carlo") {
    const double samples = numberAt(design, "samples", "design");
    require(samples >= 1 && samples <= 1e12 && samples == std::floor(samples),
            "sweep: design.samples must be a whole number in [1, 1e12]");
    spec.samples = static_cast<std::uint64_t>(samples);
    if (design.contains("latin_hypercube")) {
      require(design.at("latin_hypercube").is_boolean(), "sweep: design.latin_hypercube must be true or false");
      spec.latinHypercube = design.at("latin_hypercube").get<bool>();
    }
  } else if (kind == "factorial") {
    spec.design = Design::Factorial;
    require(!design.contains("samples") && !design.contains("latin_hypercube"),
            "sweep: design.samples and design.latin_hypercube apply to kind monte_carlo only");
    require(!spec.factors.empty(), "sweep: a factorial design needs at least one factor");
    double count = 1;
    for (std::size_t f = 0; f < spec.factors.size(); ++f) {
      require(spec.factors[f].distribution.isDiscrete(),
              "sweep: " + factorName(spec, f) + ": a factorial design needs list or grid distributions");
      count *= static_cast<double>(spec.factors[f].distribution.values.size());
    }
    require(count <= 1e12, "sweep: the factorial design has more than 1e12 draws");
  } else {
    throw InputError("sweep: design.kind = \"" + kind + "\" is not one of: monte_carlo, factorial");
  }

  // Each factor alone at the edges of its support, through the scenario parser: a bad path or an out-of-range
  // value is reported now, naming the factor, rather than as failed rows.
  for (std::size_t f = 0; f < spec.factors.size(); ++f) {
    for (double edge : edgeValues(spec.factors[f].distribution)) {
      OrderedJson scenarioJson = OrderedJson::parse(spec.baseScenarioJson);
      try {
        setAtPath(scenarioJson, spec.factors[f].path, valueJson(spec.factors[f], roundIfInteger(spec.factors[f], edge)));
        checkScenario(scenarioJson.dump());
      } catch (const InputError& error) {
        std::string why = error.what();
        if (why.rfind("sweep: ", 0) == 0) why = why.substr(7);  // the prefix once
        throw InputError("sweep: " + factorName(spec, f) + " at " + formatNumber(edge) + ": " + why);
      }
    }
  }
}

SweepSpec parseSweepSpec(const std::string& jsonText, const std::string& baseFolder) {
  const Json json = parseSpecificationObject(jsonText, "sweep");
  rejectUnknownKeys(json, {"name", "description", "base", "factors", "design", "seed"}, "", "sweep");
  SweepSpec spec;
  if (json.contains("name")) {
    require(json.at("name").is_string(), "sweep: name must be a string");
    spec.name = json.at("name").get<std::string>();
  }
  if (json.contains("description")) {
    require(json.at("description").is_string(), "sweep: description must be a string");
    spec.description = json.at("description").get<std::string>();
  }
  require(json.contains("base") && json.at("base").is_object(),
          "sweep: base is required: {\"preset\": NAME}, {\"file\": PATH} or {\"scenario\": {...}}");
  BaseScenario base = parseBaseScenario(json.at("base").dump(), baseFolder, "sweep");
  spec.base = std::move(base.scenario);
  spec.baseDescription = std::move(base.description);
  spec.baseScenarioJson = serializeScenario(spec.base);
  spec.joints = buildSimulation(spec.base, 0).nominal->dof();

  parseDraws(jsonText, [](const std::string& scenarioJson) { parseScenario(scenarioJson); }, spec);
  // The canonical form identifies the sweep (resume, shards, merge): the base by content, not by where it was.
  Json canonical = json;
  canonical["base"] = Json{{"scenario", Json::parse(spec.baseScenarioJson)}};
  spec.canonicalJson = canonical.dump(2) + "\n";
  return spec;
}

SweepSpec loadSweepSpec(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  require(static_cast<bool>(in), "sweep: cannot open " + path);
  std::ostringstream text;
  text << in.rdbuf();
  return parseSweepSpec(text.str(), std::filesystem::path(path).parent_path().string().empty()
                                        ? "."
                                        : std::filesystem::path(path).parent_path().string());
}

}  // namespace armlab::sweep
