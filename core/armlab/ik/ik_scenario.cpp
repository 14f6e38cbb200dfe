#include "armlab/ik/ik_scenario.hpp"

#include <cmath>
#include <set>

#include <nlohmann/json.hpp>

#include "armlab/ik/adaptive_damping.hpp"
#include "armlab/util/error.hpp"
#include "armlab/util/json_checks.hpp"

namespace armlab {

using Json = nlohmann::json;

namespace {

const std::string kOwner = "IK scenario";

std::string keyPath(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }

/// A number in [minimum, maximum] (or (minimum, maximum] when `exclusiveMinimum`), the error naming the key.
double number(const Json& object, const std::string& path, const std::string& key, double fallback, double minimum,
              double maximum, bool exclusiveMinimum = false) {
  if (!object.contains(key)) return fallback;
  const Json& value = object.at(key);
  const std::string where = kOwner + ": " + keyPath(path, key);
  require(value.is_number(), where + " must be a number");
  const double x = value.get<double>();
  const bool above = exclusiveMinimum ? x > minimum : x >= minimum;
  require(std::isfinite(x) && above && x <= maximum,
          where + " = " + value.dump() + " is outside " + (exclusiveMinimum ? "(" : "[") + formatNumber(minimum) +
              ", " + formatNumber(maximum) + "]");
  return x;
}

std::vector<double> numbers(const Json& object, const std::string& path, const std::string& key) {
  if (!object.contains(key)) return {};
  const Json& value = object.at(key);
  const std::string where = kOwner + ": " + keyPath(path, key);
  require(value.is_array() && !value.empty(), where + " must be a non-empty array of numbers");
  std::vector<double> list;
  for (const Json& item : value) {
    require(item.is_number() && std::isfinite(item.get<double>()), where + " must contain finite numbers only");
    list.push_back(item.get<double>());
  }
  return list;
}

std::string text(const Json& object, const std::string& path, const std::string& key, const std::string& fallback,
                 const std::vector<std::string>& allowed) {
  if (!object.contains(key)) return fallback;
  const Json& value = object.at(key);
  const std::string where = kOwner + ": " + keyPath(path, key);
  require(value.is_string(), where + " must be a string");
  const std::string s = value.get<std::string>();
  std::string list;
  for (const std::string& name : allowed) {
    if (name == s) return s;
    list += (list.empty() ? "" : ", ") + name;
  }
  throw InputError(where + " = " + quoteInput(s) + " is not one of: " + list);
}

const Json& section(const Json& object, const std::string& key, const std::set<std::string>& allowed) {
  const Json& value = object.at(key);
  require(value.is_object(), kOwner + ": " + key + " must be an object");
  rejectUnknownKeys(value, allowed, key, kOwner);
  return value;
}

}  // namespace

std::vector<TaskAxis> defaultTaskAxes(const KinematicChain& chain) {
  if (chain.name() == "scara") return {TaskAxis::x, TaskAxis::y, TaskAxis::z, TaskAxis::yaw};
  if (chain.naturalTask()[2] == 0.0) return {TaskAxis::x, TaskAxis::y};
  return {TaskAxis::x, TaskAxis::y, TaskAxis::z};
}

IkScenario parseIkScenario(const std::string& content) {
  Json root;
  try {
    root = Json::parse(content);
  } catch (const Json::parse_error& error) {
    throw InputError(kOwner + ": not valid JSON (" + std::string(error.what()) + ")");
  }
  require(root.is_object(), kOwner + ": the top level must be an object");
  rejectUnknownKeys(root,
                    {"model", "method", "trajectory", "q0", "start", "duration", "step", "record_interval",
                     "integrator", "convergence_tolerance", "gain", "damping", "fuzzy", "smc", "novakovic",
                     "initial_velocity", "noise"},
                    "", kOwner);
  IkScenario scenario;
  require(root.contains("model") && root.at("model").is_string(), kOwner + ": model (a string) is required");
  scenario.model = root.at("model").get<std::string>();
  ClosedLoopOptions& options = scenario.options;
  options.method = closedLoopMethodFromString(text(root, "", "method", "smc_pd", closedLoopMethodNames()));
  options.integrator = text(root, "", "integrator", "rk4", {"rk4", "rosenbrock2"}) == "rk4"
                           ? ClosedLoopIntegrator::rk4
                           : ClosedLoopIntegrator::rosenbrock2;
  options.startTime = number(root, "", "start", 0.0, 0.0, 1e4);
  options.duration = number(root, "", "duration", 10.0, 0.0, 1e4, true);
  const bool stiff = options.method == ClosedLoopMethod::smc_pd || options.method == ClosedLoopMethod::novakovic;
  // C6: the SMC loop needs ≈ 5 µs with RK4; the first-order loops are fine at 1 ms (as the command-line route).
  const double defaultStep = stiff && options.integrator == ClosedLoopIntegrator::rk4 ? 5e-6 : 1e-3;
  options.step = number(root, "", "step", defaultStep, 0.0, 1.0, true);
  options.recordInterval = number(root, "", "record_interval", std::max(1e-3, options.step), options.step, 1e4);
  options.convergenceTolerance = number(root, "", "convergence_tolerance", options.convergenceTolerance, 0.0, 1e3, true);
  // A negative or zero gain turns the correction around: the error grows instead of converging.
  options.clikGain = number(root, "", "gain", options.clikGain, 0.0, 1e6, true);
  scenario.q0 = numbers(root, "", "q0");
  // The start joint rate θ̇(0) of the second-order loops (C6 starts at rest); its size is checked against the model.
  const std::vector<double> initialVelocity = numbers(root, "", "initial_velocity");
  if (!initialVelocity.empty()) {
    require(stiff, kOwner + ": initial_velocity applies to the second-order methods smc_pd and novakovic only");
    options.initialVelocity = Eigen::Map<const Vector>(initialVelocity.data(), static_cast<Eigen::Index>(initialVelocity.size()));
  }

  if (root.contains("trajectory")) {
    const Json& trajectory = section(root, "trajectory", {"kind", "point", "from", "to", "period", "constants"});
    scenario.trajectory = text(trajectory, "trajectory", "kind", "point", {"scara_3_49", "scara_3_56", "point", "line"});
    if (trajectory.contains("constants")) {
      require(scenario.trajectory == "scara_3_49" || scenario.trajectory == "scara_3_56",
              kOwner + ": trajectory.constants applies to the kinds scara_3_49 and scara_3_56 only");
      const Json& given = trajectory.at("constants");
      const std::string path = "trajectory.constants";
      require(given.is_object(), kOwner + ": " + path + " must be an object");
      rejectUnknownKeys(given, {"link1_offset", "absolute_offset", "amplitude", "frequency", "cosine_amplitude",
                                "z_start", "z_rate"}, path, kOwner);
      ScaraTrajectoryConstants& k = scenario.constants.emplace(
          scenario.trajectory == "scara_3_56" ? scaraConstants356() : scaraConstants349());
      // θ1_d = a0 + A sin ωt, θ1_d + θ2_d = b0 + A sin ωt + c cos t, z_d = z0 + v t ((3.49)–(3.51), (3.56)–(3.58)).
      k.link1Offset = number(given, path, "link1_offset", k.link1Offset, -10.0, 10.0);
      k.absoluteOffset = number(given, path, "absolute_offset", k.absoluteOffset, -10.0, 10.0);
      k.amplitude = number(given, path, "amplitude", k.amplitude, -10.0, 10.0);
      k.frequency = number(given, path, "frequency", k.frequency, 0.0, 1e3);
      k.cosineAmplitude = number(given, path, "cosine_amplitude", k.cosineAmplitude, -10.0, 10.0);
      k.zStart = number(given, path, "z_start", k.zStart, -100.0, 100.0);
      k.zRate = number(given, path, "z_rate", k.zRate, -100.0, 100.0);
    }
    scenario.point = numbers(trajectory, "trajectory", "point");
    scenario.from = numbers(trajectory, "trajectory", "from");
    scenario.to = numbers(trajectory, "trajectory", "to");
    scenario.period = number(trajectory, "trajectory", "period", scenario.period, 0.0, 1e4, true);
  }

  if (root.contains("damping")) {
    const Json& damping = section(root, "damping", {"lambda", "lambda_min", "lambda_max", "manipulability_threshold",
                                                    "error_scale"});
    options.dlsDamping = number(damping, "damping", "lambda", options.dlsDamping, 0.0, 10.0, true);
    options.dampingMax = number(damping, "damping", "lambda_max", options.dampingMax, 0.0, 10.0, true);
    options.dampingMin = number(damping, "damping", "lambda_min", options.dampingMin, 0.0, options.dampingMax);
    scenario.manipulabilityThresholdGiven = damping.contains("manipulability_threshold");
    options.manipulabilityThreshold =
        number(damping, "damping", "manipulability_threshold", options.manipulabilityThreshold, 0.0, 1e6, true);
    options.dampingErrorScale = number(damping, "damping", "error_scale", options.dampingErrorScale, 0.0, 1e6, true);
  }
  if (root.contains("fuzzy")) {
    const Json& fuzzy = section(root, "fuzzy", {"ke", "kd", "kf", "footprint", "mapping", "membership"});
    options.fuzzyMapping = text(fuzzy, "fuzzy", "mapping", "dls", {"dls", "transpose"}) == "dls" ? FuzzyMapping::dls
                                                                                              : FuzzyMapping::transpose;
    options.fuzzyKe = number(fuzzy, "fuzzy", "ke", options.fuzzyKe, 0.0, 1e6, true);
    options.fuzzyKd = number(fuzzy, "fuzzy", "kd", options.fuzzyKd, 0.0, 1e6);
    options.fuzzyKf = number(fuzzy, "fuzzy", "kf", options.fuzzyKf, 0.0, 1e6, true);
    if (fuzzy.contains("membership")) {
      // The five-set partitions' inner peaks (FuzzyPdInference::fivePartition): sets at −1, −a, 0, a, 1, 0 < a < 1.
      const std::string path = "fuzzy.membership";
      const Json& membership = fuzzy.at("membership");
      require(membership.is_object(), kOwner + ": " + path + " must be an object");
      rejectUnknownKeys(membership, {"error_peak", "rate_peak", "output_peak"}, path, kOwner);
      const auto innerPeak = [&](const std::string& key, double fallback) {
        const double a = number(membership, path, key, fallback, 0.0, 1.0, true);
        require(a < 1.0, kOwner + ": " + path + "." + key + " = " + formatNumber(a) + " is outside (0, 1)");
        return a;
      };
      options.fuzzyErrorPeak = innerPeak("error_peak", options.fuzzyErrorPeak);
      options.fuzzyRatePeak = innerPeak("rate_peak", options.fuzzyRatePeak);
      options.fuzzyOutputPeak = innerPeak("output_peak", options.fuzzyOutputPeak);
    }
    // Half the narrowest side of the input sets in force (IntervalType2FuzzyPd::footprintLimit), exclusive: 0.25 for
    // C4's, min(a, 1 − a)/2 over the two inputs' inner peaks a otherwise.
    const double limit = IntervalType2FuzzyPd::footprintLimit(
        FuzzyPdInference::fivePartition(options.fuzzyErrorPeak, options.fuzzyRatePeak, options.fuzzyOutputPeak));
    // Checked where it is used (fuzzy_pd_t2) or given: the type-1 loop's narrow sets need no footprint.
    if (options.method == ClosedLoopMethod::fuzzy_pd_t2 || fuzzy.contains("footprint")) {
      options.footprint = number(fuzzy, "fuzzy", "footprint", options.footprint, 0.0, limit);
      require(options.footprint < limit, kOwner + ": fuzzy.footprint = " + formatNumber(options.footprint) +
                                             " is outside [0, " + formatNumber(limit) + ")" +
                                             (fuzzy.contains("membership") ? " (half the narrowest input set's side)" : ""));
    }
  }
  if (root.contains("smc")) {
    // §3.3.5 gains and the C6 slope β of s = β e + ė, (3.29)–(3.34).
    const Json& smc = section(root, "smc", {"kp", "kd", "switching_gain", "boundary_layer", "beta"});
    options.kp = number(smc, "smc", "kp", options.kp, 0.0, 1e9);
    options.kd = number(smc, "smc", "kd", options.kd, 0.0, 1e9);
    options.switchingGain = number(smc, "smc", "switching_gain", options.switchingGain, 0.0, 1e9);
    options.boundaryLayer = number(smc, "smc", "boundary_layer", options.boundaryLayer, 0.0, 1e3, true);
    options.slope = number(smc, "smc", "beta", options.slope, 0.0, 1e6, true);
  }
  if (root.contains("novakovic")) {
    // (3.41)–(3.48): S = α e + ė (α shares the slope field with the SMC's β), δ of (3.42), ε of (3.46) or μ of (3.48).
    const Json& novakovic = section(root, "novakovic", {"alpha", "delta", "denominator", "epsilon"});
    require(!(novakovic.contains("alpha") && root.contains("smc") && root.at("smc").contains("beta")),
            kOwner + ": novakovic.alpha and smc.beta set the same slope; give one");
    options.slope = number(novakovic, "novakovic", "alpha", options.slope, 0.0, 1e6, true);
    options.novakovicDelta = number(novakovic, "novakovic", "delta", options.novakovicDelta, 0.0, 1e9);
    options.denominator = text(novakovic, "novakovic", "denominator", "burton_zinober", {"burton_zinober", "spong"}) ==
                                  "burton_zinober"
                              ? NovakovicDenominator::burton_zinober
                              : NovakovicDenominator::spong;
    options.denominatorEpsilon = number(novakovic, "novakovic", "epsilon", options.denominatorEpsilon, 0.0, 1e3, true);
  }
  if (root.contains("noise")) {
    const Json& noise = section(root, "noise", {"target", "joints", "seed"});
    options.targetNoise = number(noise, "noise", "target", 0.0, 0.0, 1e3);
    options.jointNoise = number(noise, "noise", "joints", 0.0, 0.0, 1e3);
    if (noise.contains("seed")) {
      const Json& seed = noise.at("seed");
      require(seed.is_number_unsigned() || (seed.is_number_integer() && seed.get<std::int64_t>() >= 0),
              kOwner + ": noise.seed must be a non-negative integer");
      options.noiseSeed = seed.get<std::uint64_t>();
    }
  }
  if (scenario.trajectory == "point") require(!scenario.point.empty(), kOwner + ": trajectory.point is required for kind \"point\"");
  if (scenario.trajectory == "line")
    require(!scenario.from.empty() && !scenario.to.empty(), kOwner + ": trajectory.from and trajectory.to are required for kind \"line\"");
  return scenario;
}

IkRunSetup resolveIkScenario(const IkScenario& scenario, const KinematicChain& chain) {
  IkRunSetup setup;
  const auto toVector = [](const std::vector<double>& values) {
    return Vector(Eigen::Map<const Vector>(values.data(), static_cast<Eigen::Index>(values.size())));
  };
  if (scenario.trajectory == "scara_3_49" || scenario.trajectory == "scara_3_56") {
    require(chain.name() == "scara", kOwner + ": trajectory " + scenario.trajectory + " needs model scara");
    setup.reference = scenario.trajectory == "scara_3_49" ? makeScaraTrajectory349() : makeScaraTrajectory356();
    if (scenario.constants) {
      setup.reference = makeScaraTrajectory(*scenario.constants,
                                            setup.reference->description() + " with the scenario's constants");
    }
  } else if (scenario.trajectory == "point") {
    setup.reference = makeCartesianSetpoint(defaultTaskAxes(chain), toVector(scenario.point));
  } else {
    setup.reference = makeCartesianLine(defaultTaskAxes(chain), toVector(scenario.from), toVector(scenario.to),
                                        scenario.period);
  }
  if (!scenario.q0.empty()) {
    setup.q0 = toVector(scenario.q0);
  } else {
    const std::optional<Vector> onTrajectory = setup.reference->referenceJoints(scenario.options.startTime);
    require(onTrajectory.has_value(), kOwner + ": q0 is required for this trajectory");
    setup.q0 = *onTrajectory;
  }
  setup.options = scenario.options;
  const Eigen::Index startRates = scenario.options.initialVelocity.size();
  require(startRates == 0 || startRates == chain.dof(),
          kOwner + ": initial_velocity has " + std::to_string(startRates) + " entries; model " + chain.name() +
              " has " + std::to_string(chain.dof()) + " joints");
  if (!scenario.manipulabilityThresholdGiven) {
    setup.options.manipulabilityThreshold = defaultManipulabilityThreshold(chain, setup.reference->axes());
  }
  return setup;
}

}  // namespace armlab
