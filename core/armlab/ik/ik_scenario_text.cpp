#include "armlab/ik/ik_scenario_text.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "armlab/kinematics/models.hpp"

namespace armlab {

namespace {
using OrderedJson = nlohmann::ordered_json;

std::vector<double> toStd(const Vector& v) { return std::vector<double>(v.data(), v.data() + v.size()); }
}  // namespace

std::string serializeIkScenario(const IkScenario& scenario) {
  const ClosedLoopOptions& o = scenario.options;
  OrderedJson json;
  json["model"] = scenario.model;
  json["method"] = toString(o.method);
  OrderedJson trajectory = {{"kind", scenario.trajectory}};
  if (!scenario.point.empty()) trajectory["point"] = scenario.point;
  if (scenario.trajectory == "line") {
    trajectory["from"] = scenario.from;
    trajectory["to"] = scenario.to;
    trajectory["period"] = scenario.period;
  }
  if (scenario.constants) {
    const ScaraTrajectoryConstants& k = *scenario.constants;
    trajectory["constants"] = {{"link1_offset", k.link1Offset}, {"absolute_offset", k.absoluteOffset},
                               {"amplitude", k.amplitude},      {"frequency", k.frequency},
                               {"cosine_amplitude", k.cosineAmplitude}, {"z_start", k.zStart},
                               {"z_rate", k.zRate}};
  }
  json["trajectory"] = trajectory;
  if (!scenario.q0.empty()) json["q0"] = scenario.q0;
  if (o.initialVelocity.size() > 0) json["initial_velocity"] = toStd(o.initialVelocity);
  json["start"] = o.startTime;
  json["duration"] = o.duration;
  json["step"] = o.step;
  json["record_interval"] = o.recordInterval;
  json["integrator"] = toString(o.integrator);
  json["convergence_tolerance"] = o.convergenceTolerance;
  json["gain"] = o.clikGain;
  OrderedJson damping = {{"lambda", o.dlsDamping}, {"lambda_min", o.dampingMin}, {"lambda_max", o.dampingMax}};
  // Left out, the robot's own w0 applies (defaultManipulabilityThreshold): written only when the scenario set it.
  if (scenario.manipulabilityThresholdGiven) damping["manipulability_threshold"] = o.manipulabilityThreshold;
  damping["error_scale"] = o.dampingErrorScale;
  json["damping"] = damping;
  json["fuzzy"] = {{"ke", o.fuzzyKe}, {"kd", o.fuzzyKd}, {"kf", o.fuzzyKf}, {"footprint", o.footprint},
                   {"mapping", o.fuzzyMapping == FuzzyMapping::dls ? "dls" : "transpose"},
                   {"membership", {{"error_peak", o.fuzzyErrorPeak}, {"rate_peak", o.fuzzyRatePeak}, {"output_peak", o.fuzzyOutputPeak}}}};
  // One slope field: β of the SMC+PD loop, α of Novakovic's (the parser refuses both at once).
  OrderedJson smc = {{"kp", o.kp}, {"kd", o.kd}, {"switching_gain", o.switchingGain}, {"boundary_layer", o.boundaryLayer}};
  OrderedJson novakovic = OrderedJson::object();
  if (o.method == ClosedLoopMethod::novakovic) novakovic["alpha"] = o.slope;
  else smc["beta"] = o.slope;
  novakovic["delta"] = o.novakovicDelta;
  novakovic["denominator"] = o.denominator == NovakovicDenominator::burton_zinober ? "burton_zinober" : "spong";
  novakovic["epsilon"] = o.denominatorEpsilon;
  json["smc"] = smc;
  json["novakovic"] = novakovic;
  json["noise"] = {{"target", o.targetNoise}, {"joints", o.jointNoise}, {"seed", o.noiseSeed}};
  return json.dump(2) + "\n";
}

IkScenario ikScenarioTemplate(const std::string& model, const std::string& method) {
  const KinematicChain chain = makeKinematicModel(model);  // throws InputError naming the known models
  // Only what makes the run; the parser supplies every other default (the SMC loops' 5 µs step, C6, among them).
  OrderedJson json = {{"model", model}};
  if (model == "scara") {
    json["method"] = "smc_pd";
    json["trajectory"] = {{"kind", "scara_3_56"}};
  } else if (chain.dof() == 2) {
    json["method"] = "fuzzy_pd";
    json["trajectory"] = {{"kind", "point"}, {"point", {-0.5, 0.8}}};
    json["q0"] = {0.5, 0.5};  // thesis C5: the start pose is not given (ik_presets.cpp)
  } else {
    json["method"] = "dls";
    const Eigen::Vector3d target = forwardKinematics(chain, Vector::Constant(chain.dof(), 0.3)).translation();
    json["trajectory"] = {{"kind", "point"}, {"point", {target.x(), target.y(), target.z()}}};
    json["q0"] = std::vector<double>(static_cast<std::size_t>(chain.dof()), 0.0);
  }
  if (!method.empty()) json["method"] = method;
  return parseIkScenario(json.dump());
}

IkPresetResult runResolvedIkScenario(const KinematicChain& chain, const IkRunSetup& setup) {
  IkPresetResult result;
  result.name = "scenario";
  result.model = chain.name();
  const std::string method = toString(setup.options.method);
  result.description = method + " on " + chain.name() + ", " + setup.reference->description();
  result.runs.push_back({method, runClosedLoopIk(chain, *setup.reference, setup.q0, setup.options)});
  const ClosedLoopRun& run = result.runs.back().run;
  appendRunFigures(method, run, chain, result.figures);
  if (std::isfinite(run.minDamping)) {
    result.figures.emplace_back(method + ".min_damping", run.minDamping);
    result.figures.emplace_back(method + ".max_damping", run.maxDamping);
  }
  return result;
}

IkPresetResult runIkScenario(const IkScenario& scenario) {
  const KinematicChain chain = makeKinematicModel(scenario.model);
  return runResolvedIkScenario(chain, resolveIkScenario(scenario, chain));
}

}  // namespace armlab
