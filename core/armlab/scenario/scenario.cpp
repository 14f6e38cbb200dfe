#include "armlab/scenario/scenario.hpp"

#include <algorithm>
#include <chrono>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>
#include <sstream>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "armlab/control/bandwidth_gains.hpp"
#include "armlab/control/registry.hpp"
#include "armlab/model/robot_library.hpp"
#include "armlab/model/two_link_arm.hpp"
#include "armlab/model/urdf_import.hpp"
#include "armlab/util/atomic_file.hpp"
#include "armlab/util/error.hpp"

namespace armlab {

using Json = nlohmann::json;
using OrderedJson = nlohmann::ordered_json;

namespace {

/// Reads one JSON object, remembering which keys were used so that unknown ones can be rejected by name.
class ObjectReader {
 public:
  ObjectReader(const Json& object, std::string path) : object_(object), path_(std::move(path)) {
    require(object_.is_object(), "scenario: " + path_ + " must be an object");
  }
  bool has(const std::string& key) const { return object_.contains(key); }
  std::string keyPath(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }
  const Json& get(const std::string& key) {
    used_.insert(key);
    return object_.at(key);
  }
  double number(const std::string& key, double fallback, double minimum = -1e300, double maximum = 1e300,
                bool exclusiveMinimum = false) {
    if (!has(key)) return fallback;
    const Json& value = get(key);
    require(value.is_number(), "scenario: " + keyPath(key) + " must be a number");
    const double x = value.get<double>();
    std::ostringstream range;
    range << (exclusiveMinimum ? "(" : "[") << minimum << ", " << maximum << "]";
    require(std::isfinite(x) && (exclusiveMinimum ? x > minimum : x >= minimum) && x <= maximum,
            "scenario: " + keyPath(key) + " = " + value.dump() + " is outside the allowed range " + range.str());
    return x;
  }
  std::string text(const std::string& key, const std::string& fallback, const std::set<std::string>& allowed = {}) {
    if (!has(key)) return fallback;
    const Json& value = get(key);
    require(value.is_string(), "scenario: " + keyPath(key) + " must be a string");
    const std::string s = value.get<std::string>();
    if (!allowed.empty() && !allowed.count(s)) {
      std::string list;
      for (const auto& a : allowed) list += (list.empty() ? "" : ", ") + a;
      throw InputError("scenario: " + keyPath(key) + " = " + quoteInput(s) + " is not one of: " + list);
    }
    return s;
  }
  bool boolean(const std::string& key, bool fallback) {
    if (!has(key)) return fallback;
    const Json& value = get(key);
    require(value.is_boolean(), "scenario: " + keyPath(key) + " must be true or false");
    return value.get<bool>();
  }
  std::vector<double> numbers(const std::string& key) {
    if (!has(key)) return {};
    const Json& value = get(key);
    return numberList(value, keyPath(key));
  }
  std::vector<std::string> strings(const std::string& key) {
    if (!has(key)) return {};
    const Json& value = get(key);
    require(value.is_array(), "scenario: " + keyPath(key) + " must be an array of strings");
    std::vector<std::string> list;
    for (const auto& item : value) {
      require(item.is_string(), "scenario: " + keyPath(key) + " must be an array of strings");
      list.push_back(item.get<std::string>());
    }
    return list;
  }
  static std::vector<double> numberList(const Json& value, const std::string& path) {
    std::vector<double> list;
    if (value.is_number()) {
      list.push_back(value.get<double>());
    } else {
      require(value.is_array(), "scenario: " + path + " must be a number or an array of numbers");
      for (const auto& item : value) {
        require(item.is_number(), "scenario: " + path + " must contain numbers only");
        list.push_back(item.get<double>());
      }
    }
    for (double x : list) require(std::isfinite(x), "scenario: " + path + " must be finite");
    return list;
  }
  /// Throws naming the first key that was never read.
  void rejectUnknown() const {
    for (auto it = object_.begin(); it != object_.end(); ++it)
      if (!used_.count(it.key())) throw InputError("scenario: unknown key " + quoteInput(keyPath(it.key())));
  }

 private:
  const Json& object_;
  std::string path_;
  std::set<std::string> used_;
};

std::string formatted(double value) {
  std::ostringstream out;
  out << value;
  return out.str();
}

const std::set<std::string> kTrajectoryKinds = {"thesis_4_57", "thesis_4_103", "thesis_5_25", "setpoint", "sines",
                                                "expression"};
const std::set<std::string> kDisturbanceKinds = {"none", "thesis_4_59", "staged_c11", "sine", "expression"};
const std::vector<std::string> kLumpedKeys = {"alpha", "beta", "epsilon", "e1", "e2", "g",
                                              "v1",    "v2",   "p1",      "p2", "l1", "l2"};
const std::vector<std::string> kPhysicalKeys = {"m1", "m2", "l1", "l2", "lc1", "lc2", "I1",
                                                "I2", "v1", "v2", "p1", "p2",  "g"};

RobotSpec parseRobot(const Json& json, const std::string& baseDirectory) {
  ObjectReader reader(json, "robot");
  RobotSpec robot;
  std::set<std::string> kinds = {"urdf"};  // a URDF file of the user's (docs/serial_chains.md)
  for (const auto& info : robotKinds()) kinds.insert(info.kind);
  robot.kind = reader.text("kind", robot.kind, kinds);
  if (robot.kind == "urdf") {
    require(reader.has("file"), "scenario: robot.file is required for robot.kind = \"urdf\"");
    const std::filesystem::path file = reader.text("file", "");
    robot.file = (file.is_absolute() || baseDirectory.empty() ? file : std::filesystem::path(baseDirectory) / file)
                     .lexically_normal()
                     .string();
    robot.tip = reader.text("tip", "");
  }
  robot.gravity = reader.boolean("gravity", robot.gravity);
  robot.parameterForm = reader.text("parameter_form", robot.parameterForm, {"lumped", "physical"});
  if (reader.has("parameters")) {
    ObjectReader parameters(reader.get("parameters"), "robot.parameters");
    const auto& keys = robot.parameterForm == "lumped" ? kLumpedKeys : kPhysicalKeys;
    for (const auto& key : keys)
      if (parameters.has(key)) robot.parameters[key] = parameters.number(key, 0.0, 0.0, 1e6);
    parameters.rejectUnknown();
  }
  reader.rejectUnknown();
  return robot;
}

ControllerSpec parseController(const Json& json, const std::string& path) {
  ObjectReader reader(json, path);
  ControllerSpec spec;
  spec.kind = reader.text("kind", spec.kind);
  spec.label = reader.text("label", "");
  if (reader.has("parameters")) {
    const Json& parameters = reader.get("parameters");
    require(parameters.is_object(), "scenario: " + path + ".parameters must be an object");
    for (auto it = parameters.begin(); it != parameters.end(); ++it)
      spec.parameters[it.key()] = ObjectReader::numberList(it.value(), path + ".parameters." + it.key());
  }
  if (reader.has("tuning")) {
    ObjectReader tuning(reader.get("tuning"), path + ".tuning");
    spec.tuningBandwidth = tuning.number("bandwidth", 10.0, 0.0, 1e4, true);
    spec.tuningDampingRatio = tuning.number("damping_ratio", 1.0, 0.0, 100.0, true);
    tuning.rejectUnknown();
  }
  reader.rejectUnknown();
  return spec;
}

TrajectorySpec parseTrajectory(const Json& json) {
  ObjectReader reader(json, "trajectory");
  TrajectorySpec spec;
  spec.kind = reader.text("kind", spec.kind, kTrajectoryKinds);
  if (spec.kind == "setpoint") {
    spec.setpoint = reader.numbers("position");
    require(!spec.setpoint.empty(), "scenario: trajectory.position is required for a set-point");
  }
  if (spec.kind == "expression") {
    spec.expressions = reader.strings("expressions");
    require(!spec.expressions.empty(), "scenario: trajectory.expressions is required for kind \"expression\"");
  }
  if (spec.kind == "sines") {
    spec.offset = reader.numbers("offset");
    spec.amplitude = reader.numbers("amplitude");
    spec.frequency = reader.numbers("frequency");
    spec.phase = reader.numbers("phase");
  }
  reader.rejectUnknown();
  return spec;
}

DisturbanceSpec parseDisturbance(const Json& json) {
  ObjectReader reader(json, "perturbations.disturbance");
  DisturbanceSpec spec;
  spec.kind = reader.text("kind", spec.kind, kDisturbanceKinds);
  if (spec.kind == "sine") {
    require(reader.has("terms"), "scenario: perturbations.disturbance.terms is required for kind \"sine\"");
    const Json& terms = reader.get("terms");
    require(terms.is_array(), "scenario: perturbations.disturbance.terms must be an array");
    for (std::size_t i = 0; i < terms.size(); ++i) {
      ObjectReader term(terms[i], "perturbations.disturbance.terms[" + std::to_string(i) + "]");
      StagedSineTerm t;
      t.amplitude = term.number("amplitude", 0.0, -1e6, 1e6);
      t.frequency = term.number("frequency", 0.0, -1e6, 1e6);
      t.phase = term.number("phase", 0.0);
      t.startTime = term.number("start", 0.0, 0.0);
      term.rejectUnknown();
      spec.terms.push_back(t);
    }
  }
  if (spec.kind == "expression") {
    spec.expressions = reader.strings("expressions");
    require(!spec.expressions.empty(), "scenario: perturbations.disturbance.expressions is required");
  }
  reader.rejectUnknown();
  return spec;
}

PerturbationSpec parsePerturbations(const Json& json) {
  ObjectReader reader(json, "perturbations");
  PerturbationSpec spec;
  spec.uncertainty.massPercent = reader.number("mass_percent", 0.0, -100.0, 1e4, true);
  spec.uncertainty.linkMassPercent = reader.numbers("link_mass_percent");
  for (double x : spec.uncertainty.linkMassPercent)
    require(x > -100.0 && x <= 1e4, "scenario: perturbations.link_mass_percent values must be in (-100, 1e4]");
  spec.uncertainty.viscousPercent = reader.number("viscous_percent", 0.0, -100.0, 1e4);
  spec.uncertainty.coulombPercent = reader.number("coulomb_percent", 0.0, -100.0, 1e4);
  if (reader.has("payload")) {
    ObjectReader payload(reader.get("payload"), "perturbations.payload");
    spec.payloadMass = payload.number("mass", 0.0, 0.0, 1e4);
    spec.payloadTime = payload.number("from", 0.0, 0.0);
    payload.rejectUnknown();
  }
  if (reader.has("noise")) {
    ObjectReader noise(reader.get("noise"), "perturbations.noise");
    spec.positionNoise = noise.number("position", 0.0, 0.0, 10.0);
    spec.velocityNoise = noise.number("velocity", 0.0, 0.0, 100.0);
    noise.rejectUnknown();
  }
  if (reader.has("disturbance")) spec.disturbance = parseDisturbance(reader.get("disturbance"));
  reader.rejectUnknown();
  return spec;
}

EstimatorSpec parseEstimator(const Json& json) {
  ObjectReader reader(json, "estimator");
  EstimatorSpec spec;
  spec.kind = reader.text("kind", "none", {estimatorKinds().begin(), estimatorKinds().end()});
  // A key of another kind is refused by name: a Kalman setting on the observer would otherwise do nothing.
  auto onlyFor = [&](const std::string& key, const std::set<std::string>& kinds, const std::string& which) {
    if (reader.has(key) && !kinds.count(spec.kind))
      throw InputError("scenario: estimator." + key + " applies to " + which + " only (kind is " +
                       quoteInput(spec.kind) + ")");
  };
  onlyFor("model", {"kalman"}, "kind \"kalman\"");
  for (const char* key : {"measurement_std", "process_noise"}) onlyFor(key, {"kalman", "ekf"}, "kinds \"kalman\" and \"ekf\"");
  onlyFor("initial_std", {"kalman", "ekf"}, "kinds \"kalman\" and \"ekf\"");
  onlyFor("jacobian_every", {"ekf"}, "kind \"ekf\"");
  for (const char* key : {"epsilon", "alpha"}) onlyFor(key, {"high_gain"}, "kind \"high_gain\"");
  for (const char* key : {"acceleration_bound", "lambda"}) onlyFor(key, {"sliding_mode"}, "kind \"sliding_mode\"");
  spec.model = reader.text("model", spec.model, {"constant_velocity", "constant_acceleration"});
  spec.measurementStd = reader.number("measurement_std", spec.measurementStd, 0.0, 10.0, true);
  spec.processNoise = reader.number("process_noise", spec.processNoise, 0.0, 1e12);
  if (reader.has("initial_std")) {
    ObjectReader initial(reader.get("initial_std"), "estimator.initial_std");
    spec.initialPositionStd = initial.number("position", spec.initialPositionStd, 0.0, 1e3);
    spec.initialVelocityStd = initial.number("velocity", spec.initialVelocityStd, 0.0, 1e4);
    spec.initialAccelerationStd = initial.number("acceleration", spec.initialAccelerationStd, 0.0, 1e6);
    require(spec.model == "constant_acceleration" || !initial.has("acceleration"),
            "scenario: estimator.initial_std.acceleration applies to model \"constant_acceleration\" only");
    initial.rejectUnknown();
  }
  const double jacobianEvery = reader.number("jacobian_every", spec.jacobianEvery, 1, 1e6);
  require(jacobianEvery == std::floor(jacobianEvery), "scenario: estimator.jacobian_every must be a whole number");
  spec.jacobianEvery = static_cast<int>(jacobianEvery);
  spec.epsilon = reader.number("epsilon", spec.epsilon, 0.0, 100.0, true);
  // Two positive numbers at `key`, or the defaults: the high-gain observer's [α₁, α₂], the super-twisting [λ₁, λ₀].
  const auto positivePair = [&](const std::string& key, double& first, double& second, const std::string& what) {
    if (!reader.has(key)) return;
    const std::vector<double> pair = reader.numbers(key);
    require(pair.size() == 2 && pair[0] > 0.0 && pair[1] > 0.0,
            "scenario: estimator." + key + " must be two positive numbers " + what);
    first = pair[0];
    second = pair[1];
  };
  positivePair("alpha", spec.alpha1, spec.alpha2, "[α₁, α₂] (s² + α₁ s + α₂ Hurwitz)");
  // The super-twisting observer's L ≥ |q̈| (rad/s²) and Levant's [λ₁, λ₀].
  spec.accelerationBound = reader.number("acceleration_bound", spec.accelerationBound, 0.0, 1e9, true);
  positivePair("lambda", spec.lambda1, spec.lambda0, "[λ₁, λ₀] (Levant's 1.5, 1.1)");
  reader.rejectUnknown();
  return spec;
}

SimulatorConfig parseSimulation(const Json& json) {
  ObjectReader reader(json, "simulation");
  SimulatorConfig config;
  std::set<std::string> integratorKeys;
  for (const IntegratorScheme scheme : kIntegratorSchemes) integratorKeys.insert(integratorKey(scheme));
  config.scheme = *integratorFromKey(reader.text("integrator", integratorKey(config.scheme), integratorKeys));
  // 1 ns at the least: a denormal step would pass "> 0" and fail later, far from its key.
  config.step = reader.number("step", config.step, 1e-9, 1.0);
  config.duration = reader.number("duration", config.duration, 0.0, 1e6, true);
  require(config.step <= config.duration, "scenario: simulation.step = " + formatted(config.step) +
                                              " s is longer than simulation.duration = " +
                                              formatted(config.duration) + " s");
  const std::string mode = reader.text("controller_mode", "continuous", {"continuous", "sampled"});
  config.controllerMode = mode == "continuous" ? ControllerMode::Continuous : ControllerMode::Sampled;
  config.controlPeriod = reader.number("control_period", config.step, 0.0, 10.0, true);
  config.relativeTolerance = reader.number("relative_tolerance", config.relativeTolerance, 0.0, 1.0, true);
  config.absoluteTolerance = reader.number("absolute_tolerance", config.absoluteTolerance, 0.0, 1.0, true);
  config.minimumStep = reader.number("minimum_step", config.minimumStep, 0.0, 1.0, true);
  config.stateBound = reader.number("state_bound", config.stateBound, 0.0, 1e300, true);
  const double recordEvery = reader.number("record_every", 1, 1, 1e6);
  require(recordEvery == std::floor(recordEvery), "scenario: simulation.record_every must be a whole number");
  config.recordEvery = static_cast<int>(recordEvery);
  require(config.duration / config.step <= 1e9, "scenario: simulation.duration / simulation.step exceeds 1e9 steps");
  reader.rejectUnknown();
  return config;
}

std::unique_ptr<DynamicsModel> makeRobot(const RobotSpec& spec) {
  if (spec.kind == "urdf") {
    require(spec.parameters.empty() && spec.parameterForm == "lumped",
            "scenario: robot.parameters and robot.parameter_form apply to the two_link robot only");
    return std::make_unique<SerialChainDynamics>(urdfRobotOf(spec)->dynamics);
  }
  if (spec.kind != "two_link") {
    // General serial chains (core/armlab/model/robot_library.hpp) have their own published or stated parameters.
    require(spec.parameters.empty() && spec.parameterForm == "lumped",
            "scenario: robot.parameters and robot.parameter_form apply to the two_link robot only");
    return makeDynamicRobot(spec.kind, spec.gravity);
  }
  auto value = [&](const std::string& key, double fallback) {
    auto it = spec.parameters.find(key);
    return it == spec.parameters.end() ? fallback : it->second;
  };
  if (spec.parameterForm == "physical") {
    TwoLinkPhysicalParameters p = TwoLinkPhysicalParameters::thesisEquivalent();
    p.mass[0] = value("m1", p.mass[0]);
    p.mass[1] = value("m2", p.mass[1]);
    p.length[0] = value("l1", p.length[0]);
    p.length[1] = value("l2", p.length[1]);
    p.centreOfMass[0] = value("lc1", p.centreOfMass[0]);
    p.centreOfMass[1] = value("lc2", p.centreOfMass[1]);
    p.inertia[0] = value("I1", p.inertia[0]);
    p.inertia[1] = value("I2", p.inertia[1]);
    p.viscous[0] = value("v1", p.viscous[0]);
    p.viscous[1] = value("v2", p.viscous[1]);
    p.coulomb[0] = value("p1", p.coulomb[0]);
    p.coulomb[1] = value("p2", p.coulomb[1]);
    p.g = value("g", p.g);
    return std::make_unique<TwoLinkArm>(p, spec.gravity);
  }
  TwoLinkLumpedParameters p;
  p.alpha = value("alpha", p.alpha);
  p.beta = value("beta", p.beta);
  p.epsilon = value("epsilon", p.epsilon);
  p.e1 = value("e1", p.e1);
  p.e2 = value("e2", p.e2);
  p.g = value("g", p.g);
  p.viscous[0] = value("v1", p.viscous[0]);
  p.viscous[1] = value("v2", p.viscous[1]);
  p.coulomb[0] = value("p1", p.coulomb[0]);
  p.coulomb[1] = value("p2", p.coulomb[1]);
  p.length1 = value("l1", p.length1);
  p.length2 = value("l2", p.length2);
  return std::make_unique<TwoLinkArm>(p, spec.gravity);
}

std::unique_ptr<Trajectory> makeTrajectory(const TrajectorySpec& spec, int dof) {
  std::unique_ptr<Trajectory> trajectory;
  if (spec.kind == "thesis_4_57") trajectory = makeThesisTrajectory457();
  else if (spec.kind == "thesis_4_103") trajectory = makeThesisTrajectory4103();
  else if (spec.kind == "thesis_5_25") trajectory = makeThesisTrajectory525();
  else if (spec.kind == "setpoint")
    trajectory = makeSetpointTrajectory(Eigen::Map<const Vector>(spec.setpoint.data(),
                                                                 static_cast<Eigen::Index>(spec.setpoint.size())));
  else if (spec.kind == "expression") trajectory = makeExpressionTrajectory(spec.expressions);
  else if (spec.kind == "sines") {
    auto perJoint = [&](const std::vector<double>& values, double fallback, const char* key) {
      require(values.empty() || values.size() == 1 || static_cast<int>(values.size()) == dof,
              std::string("scenario: trajectory.") + key + " needs 1 or " + std::to_string(dof) + " values");
      std::vector<double> out(static_cast<std::size_t>(dof), values.empty() ? fallback : values[0]);
      if (static_cast<int>(values.size()) == dof) out = values;
      return out;
    };
    const auto offset = perJoint(spec.offset, 0.0, "offset"), amplitude = perJoint(spec.amplitude, 0.2, "amplitude");
    const auto frequency = perJoint(spec.frequency, 1.0, "frequency"), phase = perJoint(spec.phase, 0.0, "phase");
    std::vector<std::vector<SineTerm>> terms;
    for (int j = 0; j < dof; ++j) terms.push_back({{amplitude[j], frequency[j], phase[j]}});
    trajectory = makeSineSumTrajectory(offset, terms, "joint sines");
  }
  else throw InputError("scenario: unknown trajectory " + quoteInput(spec.kind));
  require(trajectory->dof() == dof, "scenario: trajectory has " + std::to_string(trajectory->dof()) +
                                        " joints but the robot has " + std::to_string(dof));
  return trajectory;
}

std::unique_ptr<Disturbance> makeDisturbance(const DisturbanceSpec& spec, int dof) {
  if (spec.kind == "none") return nullptr;
  if (spec.kind == "thesis_4_59") return makeThesisDisturbance459(dof);
  if (spec.kind == "staged_c11") return makeStagedDisturbanceC11(dof);
  if (spec.kind == "sine") return makeStagedSineDisturbance(dof, spec.terms, {}, "sine terms");
  if (spec.kind == "expression") {
    require(static_cast<int>(spec.expressions.size()) == dof,
            "scenario: perturbations.disturbance.expressions needs one expression per joint (" +
                std::to_string(dof) + ")");
    return makeExpressionDisturbance(spec.expressions);
  }
  throw InputError("scenario: unknown disturbance " + quoteInput(spec.kind));
}

std::unique_ptr<Controller> makeConfiguredController(const ControllerSpec& spec, int dof, const std::string& path) {
  auto controller = makeController(spec.kind, dof);
  // A list parameter fixes what a scalar may also say (the RBF `centres` fix `nodes`): both at once is ambiguous.
  require(!(spec.parameters.count("centres") && spec.parameters.count("nodes")),
          "scenario: " + path + ".parameters: give 'nodes' or 'centres', not both (the centres fix the node count)");
  for (const auto& [name, values] : spec.parameters) {
    try {
      if (!controller->setListParameter(name, values)) controller->parameters().setGroup(name, values);
    } catch (const InputError& error) {
      throw InputError("scenario: " + path + ".parameters." + name + ": " + error.what());
    }
  }
  return controller;
}

}  // namespace

std::optional<UrdfRobot> urdfRobotOf(const RobotSpec& spec) {
  if (spec.kind == "urdf") {
    UrdfImportOptions options;
    options.tip = spec.tip;
    options.gravityOn = spec.gravity;
    return importUrdfFile(spec.file, options);
  }
  for (const std::string& name : shippedUrdfRobotNames())
    if (name == spec.kind) return importShippedUrdfRobot(name, spec.gravity);
  return std::nullopt;
}

namespace {

/// Where the parser is in the document ("controllers[1].parameters.kp"), kept from the parser's callback events so
/// that an error raised while reading a value (a number overflow, a duplicate key) names the key it belongs to.
class JsonPathTracker {
 public:
  bool operator()(int /*depth*/, Json::parse_event_t event, Json& parsed) {
    using Event = Json::parse_event_t;
    switch (event) {
      case Event::object_start:
      case Event::array_start:
        startElement();
        frames_.push_back(Frame{event == Event::array_start, -1, {}, {}});
        break;
      case Event::object_end:
      case Event::array_end:
        frames_.pop_back();
        break;
      case Event::key: {
        Frame& frame = frames_.back();
        frame.key = parsed.get<std::string>();
        // JSON leaves duplicate names undefined and nlohmann keeps the last: refuse them, naming the key.
        require(frame.keys.insert(frame.key).second, "scenario: duplicate key " + quoteInput(path()));
        break;
      }
      case Event::value:
        startElement();
        break;
    }
    return true;
  }
  std::string path() const {
    std::string text;
    for (const Frame& frame : frames_) {
      if (frame.array && frame.index >= 0) text += "[" + std::to_string(frame.index) + "]";
      if (!frame.array && !frame.key.empty()) text += (text.empty() ? "" : ".") + frame.key;
    }
    return text;
  }

 private:
  struct Frame {
    bool array;
    int index;
    std::string key;
    std::set<std::string> keys;
  };
  void startElement() {
    if (!frames_.empty() && frames_.back().array) ++frames_.back().index;
  }
  std::vector<Frame> frames_;
};

/// nlohmann's message without its "[json.exception.parse_error.101] " prefix.
std::string jsonProblem(const Json::exception& error) {
  std::string text = error.what();
  if (!text.empty() && text.front() == '[') {
    const auto close = text.find("] ");
    if (close != std::string::npos) text = text.substr(close + 2);
  }
  return boundedMessage(text, 200);
}

Json parseJsonNamingTheKey(const std::string& jsonText) {
  JsonPathTracker tracker;
  try {
    return Json::parse(jsonText, std::ref(tracker));
  } catch (const Json::exception& error) {
    // parse_error (syntax), out_of_range (a number like 1e999 overflows a double), and any other JSON error.
    const std::string where = tracker.path();
    const bool overflow = dynamic_cast<const Json::out_of_range*>(&error) != nullptr;
    throw InputError("scenario: " + std::string(overflow ? "" : "malformed JSON: ") +
                     (where.empty() ? "" : where + ": ") + jsonProblem(error));
  }
}

}  // namespace

Scenario parseScenario(const std::string& jsonText, const std::string& baseDirectory) {
  const Json json = parseJsonNamingTheKey(jsonText);
  ObjectReader reader(json, "");
  Scenario scenario;
  scenario.name = reader.text("name", scenario.name);
  scenario.description = reader.text("description", "");
  if (reader.has("robot")) scenario.robot = parseRobot(reader.get("robot"), baseDirectory);
  require(!(reader.has("controller") && reader.has("controllers")),
          "scenario: give either \"controller\" or \"controllers\", not both");
  if (reader.has("controller")) {
    scenario.controllers = {parseController(reader.get("controller"), "controller")};
  } else if (reader.has("controllers")) {
    const Json& list = reader.get("controllers");
    require(list.is_array() && !list.empty(), "scenario: controllers must be a non-empty array");
    scenario.controllers.clear();
    for (std::size_t i = 0; i < list.size(); ++i)
      scenario.controllers.push_back(parseController(list[i], "controllers[" + std::to_string(i) + "]"));
  }
  if (reader.has("trajectory")) scenario.trajectory = parseTrajectory(reader.get("trajectory"));
  if (reader.has("perturbations")) scenario.perturbations = parsePerturbations(reader.get("perturbations"));
  if (reader.has("initial_condition")) {
    ObjectReader initial(reader.get("initial_condition"), "initial_condition");
    scenario.initialCondition.kind = initial.text("kind", "rest", {"rest", "trajectory"});
    scenario.initialCondition.position = initial.numbers("position");
    initial.rejectUnknown();
  }
  if (reader.has("simulation")) scenario.simulation = parseSimulation(reader.get("simulation"));
  if (reader.has("estimator")) scenario.estimator = parseEstimator(reader.get("estimator"));
  if (reader.has("metrics")) {
    ObjectReader metrics(reader.get("metrics"), "metrics");
    scenario.metrics.settlingTime = metrics.number("settling_time", scenario.metrics.settlingTime, 0.0);
    scenario.metrics.errorTolerance = metrics.number("error_tolerance", scenario.metrics.errorTolerance, 0.0, 1e3,
                                                     true);
    metrics.rejectUnknown();
  }
  if (reader.has("seed")) {
    const Json& seed = reader.get("seed");
    require(seed.is_number_unsigned() || (seed.is_number_integer() && seed.get<std::int64_t>() >= 0),
            "scenario: seed must be a non-negative integer");
    scenario.seed = seed.get<std::uint64_t>();
  }
  reader.rejectUnknown();
  // Build every part once so that bad values fail here, naming their key, rather than at run time.
  for (std::size_t i = 0; i < scenario.controllers.size(); ++i) buildSimulation(scenario, static_cast<int>(i));
  return scenario;
}

Scenario loadScenario(const std::string& path) {
  return parseScenario(readScenarioText(path), std::filesystem::path(path).parent_path().string());
}

std::string readScenarioText(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code error;
  const fs::file_status status = fs::status(path, error);
  require(fs::exists(status), "scenario: cannot open " + quoteInput(path) + ": no such file");
  require(!fs::is_directory(status), "scenario: " + quoteInput(path) + " is a folder, not a scenario file");
  std::ifstream in(path, std::ios::binary);
  require(static_cast<bool>(in), "scenario: cannot open " + quoteInput(path) + ": " + std::strerror(errno));
  // Read at most one byte past the cap, so that /dev/zero or a huge file is refused without reading it all; in
  // pieces, not into a buffer of the cap's size, whose zeroing faulted in 16 MiB (~40 ms of a CLI run here).
  std::string text;
  char piece[1 << 16];
  while (in && text.size() <= kScenarioFileSizeLimit) {
    in.read(piece, static_cast<std::streamsize>(std::min(sizeof piece, kScenarioFileSizeLimit + 1 - text.size())));
    text.append(piece, static_cast<std::size_t>(in.gcount()));
  }
  require(!in.bad(), "scenario: cannot read " + quoteInput(path) + ": " + std::strerror(errno));
  require(text.size() <= kScenarioFileSizeLimit, "scenario: " + quoteInput(path) + " is larger than " +
                                                      std::to_string(kScenarioFileSizeLimit >> 20) +
                                                      " MiB: not a scenario file");
  return text;
}

std::string serializeScenario(const Scenario& s) {
  OrderedJson json;
  json["name"] = s.name;
  if (!s.description.empty()) json["description"] = s.description;
  json["robot"] = {{"kind", s.robot.kind}, {"gravity", s.robot.gravity}, {"parameter_form", s.robot.parameterForm}};
  if (!s.robot.parameters.empty()) {
    OrderedJson parameters = OrderedJson::object();
    for (const auto& [key, value] : s.robot.parameters) parameters[key] = value;
    json["robot"]["parameters"] = parameters;
  }
  if (s.robot.kind == "urdf") {
    json["robot"]["file"] = s.robot.file;
    if (!s.robot.tip.empty()) json["robot"]["tip"] = s.robot.tip;
  }
  OrderedJson controllers = OrderedJson::array();
  for (const auto& c : s.controllers) {
    OrderedJson controller = {{"kind", c.kind}};
    if (!c.label.empty()) controller["label"] = c.label;
    if (!c.parameters.empty()) {
      OrderedJson parameters = OrderedJson::object();
      for (const auto& [key, values] : c.parameters)
        parameters[key] = values.size() == 1 ? OrderedJson(values[0]) : OrderedJson(values);
      controller["parameters"] = parameters;
    }
    if (c.tuningBandwidth > 0.0)
      controller["tuning"] = {{"bandwidth", c.tuningBandwidth}, {"damping_ratio", c.tuningDampingRatio}};
    controllers.push_back(controller);
  }
  json["controllers"] = controllers;
  OrderedJson trajectory = {{"kind", s.trajectory.kind}};
  if (s.trajectory.kind == "setpoint") trajectory["position"] = s.trajectory.setpoint;
  if (s.trajectory.kind == "expression") trajectory["expressions"] = s.trajectory.expressions;
  if (s.trajectory.kind == "sines") {
    if (!s.trajectory.offset.empty()) trajectory["offset"] = s.trajectory.offset;
    if (!s.trajectory.amplitude.empty()) trajectory["amplitude"] = s.trajectory.amplitude;
    if (!s.trajectory.frequency.empty()) trajectory["frequency"] = s.trajectory.frequency;
    if (!s.trajectory.phase.empty()) trajectory["phase"] = s.trajectory.phase;
  }
  json["trajectory"] = trajectory;
  const PerturbationSpec& p = s.perturbations;
  OrderedJson perturbations = {{"mass_percent", p.uncertainty.massPercent},
                               {"viscous_percent", p.uncertainty.viscousPercent},
                               {"coulomb_percent", p.uncertainty.coulombPercent}};
  if (!p.uncertainty.linkMassPercent.empty()) perturbations["link_mass_percent"] = p.uncertainty.linkMassPercent;
  if (p.payloadMass > 0.0) perturbations["payload"] = {{"mass", p.payloadMass}, {"from", p.payloadTime}};
  perturbations["noise"] = {{"position", p.positionNoise}, {"velocity", p.velocityNoise}};
  OrderedJson disturbance = {{"kind", p.disturbance.kind}};
  if (p.disturbance.kind == "sine") {
    OrderedJson terms = OrderedJson::array();
    for (const auto& t : p.disturbance.terms)
      terms.push_back({{"amplitude", t.amplitude}, {"frequency", t.frequency}, {"phase", t.phase},
                       {"start", t.startTime}});
    disturbance["terms"] = terms;
  }
  if (p.disturbance.kind == "expression") disturbance["expressions"] = p.disturbance.expressions;
  perturbations["disturbance"] = disturbance;
  json["perturbations"] = perturbations;
  OrderedJson initial = {{"kind", s.initialCondition.kind}};
  if (!s.initialCondition.position.empty()) initial["position"] = s.initialCondition.position;
  json["initial_condition"] = initial;
  const SimulatorConfig& c = s.simulation;
  json["simulation"] = {
      {"integrator", integratorKey(c.scheme)},
      {"step", c.step},
      {"duration", c.duration},
      {"controller_mode", c.controllerMode == ControllerMode::Continuous ? "continuous" : "sampled"},
      {"control_period", c.controlPeriod},
      {"relative_tolerance", c.relativeTolerance},
      {"absolute_tolerance", c.absoluteTolerance},
      {"minimum_step", c.minimumStep},
      {"state_bound", c.stateBound},
      {"record_every", c.recordEvery}};
  json["metrics"] = {{"settling_time", s.metrics.settlingTime}, {"error_tolerance", s.metrics.errorTolerance}};
  const EstimatorSpec& e = s.estimator;
  if (e.kind != "none") {
    OrderedJson estimator = {{"kind", e.kind}};
    if (e.kind == "kalman") estimator["model"] = e.model;
    if (e.kind == "kalman" || e.kind == "ekf") {
      estimator["measurement_std"] = e.measurementStd;
      estimator["process_noise"] = e.processNoise;
      estimator["initial_std"] = {{"position", e.initialPositionStd}, {"velocity", e.initialVelocityStd}};
      if (e.kind == "kalman" && e.model == "constant_acceleration")
        estimator["initial_std"]["acceleration"] = e.initialAccelerationStd;
      if (e.kind == "ekf" && e.jacobianEvery != 1) estimator["jacobian_every"] = e.jacobianEvery;
    }
    if (e.kind == "high_gain") {
      estimator["epsilon"] = e.epsilon;
      estimator["alpha"] = {e.alpha1, e.alpha2};
    }
    if (e.kind == "sliding_mode") {
      estimator["acceleration_bound"] = e.accelerationBound;
      estimator["lambda"] = {e.lambda1, e.lambda0};
    }
    json["estimator"] = estimator;
  }
  json["seed"] = s.seed;
  return json.dump(2) + "\n";
}

void saveScenario(const Scenario& scenario, const std::string& path) {
  const std::string text = serializeScenario(scenario);
  writeFileAtomically(path, [&](std::ostream& out) { out << text; });
}

SimulationSetup buildSimulation(const Scenario& scenario, int controllerIndex) {
  require(controllerIndex >= 0 && controllerIndex < static_cast<int>(scenario.controllers.size()),
          "scenario: controller index " + std::to_string(controllerIndex) + " out of range");
  SimulationSetup setup;
  setup.nominal = makeRobot(scenario.robot);
  const int n = setup.nominal->dof();
  const PerturbationSpec& p = scenario.perturbations;
  setup.plant = setup.nominal->perturbed(p.uncertainty);
  if (p.payloadMass > 0.0) {
    ModelUncertainty withPayload = p.uncertainty;
    withPayload.payloadMass = p.payloadMass;
    setup.plantWithPayload = setup.nominal->perturbed(withPayload);
    setup.payloadTime = p.payloadTime;
  }
  const std::string path = scenario.controllers.size() == 1 && controllerIndex == 0
                               ? "controller"
                               : "controllers[" + std::to_string(controllerIndex) + "]";
  setup.controller = makeConfiguredController(scenario.controllers[controllerIndex], n, path);
  setup.trajectory = makeTrajectory(scenario.trajectory, n);
  setup.disturbance = makeDisturbance(p.disturbance, n);
  setup.positionNoise = UniformNoise(scenario.seed, p.positionNoise);
  setup.velocityNoise = UniformNoise(scenario.seed, p.velocityNoise);
  if (scenario.initialCondition.kind == "trajectory") {
    // C13 "on the trajectory": q(0) = q_d(0), q̇(0) = q̇_d(0).
    TrajectorySample start(n);
    setup.trajectory->evaluate(0.0, start);
    setup.initialPosition = start.position;
    setup.initialVelocity = start.velocity;
  } else {
    const auto& q0 = scenario.initialCondition.position;
    require(q0.empty() || static_cast<int>(q0.size()) == n,
            "scenario: initial_condition.position needs " + std::to_string(n) + " values");
    setup.initialPosition = q0.empty() ? Vector::Zero(n)
                                       : Vector(Eigen::Map<const Vector>(q0.data(), static_cast<Eigen::Index>(n)));
    setup.initialVelocity = Vector::Zero(n);
  }
  const ControllerSpec& controllerSpec = scenario.controllers[controllerIndex];
  if (controllerSpec.tuningBandwidth > 0.0) {
    // Gains from a bandwidth at q(0), then the explicit parameters on top.
    try {
      applyBandwidthTuning(*setup.controller, *setup.nominal, setup.initialPosition,
                           BandwidthTuning{controllerSpec.tuningBandwidth, controllerSpec.tuningDampingRatio});
    } catch (const InputError& error) {
      throw InputError("scenario: " + path + ".tuning: " + error.what());
    }
    for (const auto& [name, values] : controllerSpec.parameters) setup.controller->parameters().setGroup(name, values);
  }
  setup.config = scenario.simulation;
  setup.estimator = makeStateEstimator(scenario.estimator, n);
  if (setup.estimator) {
    // Reset here as well as in the Simulator, so that settings that cannot work at the control period fail when the
    // scenario is read, naming their key.
    require(p.velocityNoise == 0.0,
            "scenario: perturbations.noise.velocity must be 0 with an estimator (it measures joint positions only)");
    const SimulatorConfig& c = setup.config;
    setup.estimator->reset(*setup.nominal, c.controllerMode == ControllerMode::Sampled ? c.controlPeriod : c.step);
  }
  return setup;
}

namespace {

std::uint64_t recordingBytes(const SimulationSetup& setup) {
  const SimulatorConfig& config = setup.config;
  const double rows = std::floor(config.duration / config.step / config.recordEvery) + 2.0;
  const double columns = 1.0 + Recording::kPerJoint * setup.nominal->dof() +
                         static_cast<double>(setup.controller->internalNames().size()) +
                         (setup.estimator ? static_cast<double>(setup.estimator->recordedNames().size()) : 0.0);
  return static_cast<std::uint64_t>(std::min(rows * columns * sizeof(double), 1.8e19));
}

void requireSetupRecordingFits(const SimulationSetup& setup, std::uint64_t limitBytes) {
  const std::uint64_t bytes = recordingBytes(setup);
  if (bytes <= limitBytes) return;
  const SimulatorConfig& config = setup.config;
  const auto gib = [](double b) { return formatted(std::round(b / double(1 << 30) * 10.0) / 10.0) + " GiB"; };
  const double every = std::ceil(static_cast<double>(bytes) / static_cast<double>(limitBytes) * config.recordEvery);
  throw InputError("scenario: simulation.duration = " + formatted(config.duration) + " s at simulation.step = " +
                   formatted(config.step) + " s would record " + gib(static_cast<double>(bytes)) +
                   ", more than the " + gib(static_cast<double>(limitBytes)) +
                   " allowed (half of this machine's memory); set simulation.record_every to at least " +
                   formatted(every) + " or shorten the run");
}

}  // namespace

std::uint64_t estimatedRecordingBytes(const Scenario& scenario, int controllerIndex) {
  return recordingBytes(buildSimulation(scenario, controllerIndex));
}

void requireRecordingFits(const Scenario& scenario, int controllerIndex, std::uint64_t limitBytes) {
  requireSetupRecordingFits(buildSimulation(scenario, controllerIndex), limitBytes);
}

std::uint64_t defaultRecordingLimitBytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), pageSize = ::sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || pageSize <= 0) return std::uint64_t{4} << 30;
  return static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(pageSize) / 2;
}

RunResult runScenario(const Scenario& scenario, int controllerIndex) {
  RunResult result;
  SimulationSetup setup = buildSimulation(scenario, controllerIndex);
  // Checked on the setup the run uses: building it a second time for the check doubled a sweep draw's set-up.
  requireSetupRecordingFits(setup, defaultRecordingLimitBytes());
  const ControllerSpec& spec = scenario.controllers[controllerIndex];
  result.label = spec.label.empty() ? setup.controller->displayName() : spec.label;
  const auto start = std::chrono::steady_clock::now();
  Simulator simulator(std::move(setup));
  result.status = simulator.run();
  result.wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  result.message = simulator.message();
  result.recording = std::move(simulator.recording());
  if (result.recording.rowCount() > 0) result.metrics = computeMetrics(result.recording, scenario.metrics);
  return result;
}

}  // namespace armlab
