// armlab-cli ik: point and trajectory inverse kinematics and the chapter-3 presets (issue 4).
#include <cmath>
#include <iomanip>
#include <iostream>
#include <limits>
#include <sstream>

#include <nlohmann/json.hpp>

#include "armlab/ik/closed_loop_ik.hpp"
#include "armlab/ik/ik_presets.hpp"
#include "armlab/ik/ik_scenario.hpp"
#include "armlab/ik/ik_scenario_text.hpp"
#include "armlab/ik/ik_solver.hpp"
#include "armlab/kinematics/models.hpp"
#include "armlab/scenario/scenario.hpp"
#include "armlab/util/atomic_file.hpp"
#include "armlab/util/error.hpp"
#include "cli_command.hpp"
#include "cli_options.hpp"
#include "ik_output.hpp"

namespace armlab::cli {

void writeIkRunsCsv(std::ostream& out, const KinematicChain& chain, const std::vector<IkPresetRun>& runs) {
  out << std::setprecision(10);
  out << "run,t";
  for (const DhJoint& joint : chain.joints()) out << ",q_" << joint.name;
  for (const DhJoint& joint : chain.joints()) out << ",qdot_" << joint.name;
  const std::vector<TaskAxis>& axes = runs.front().run.axes;
  for (const char* prefix : {"x_", "xd_", "e_"}) {
    for (TaskAxis axis : axes) out << ',' << prefix << toString(axis);
  }
  out << '\n';
  for (const IkPresetRun& entry : runs) {
    const ClosedLoopRun& run = entry.run;
    for (std::size_t k = 0; k < run.time.size(); ++k) {
      out << entry.label << ',' << run.time[k];
      for (const Vector* series : {&run.q[k], &run.qDot[k], &run.x[k], &run.xDesired[k], &run.error[k]}) {
        for (Eigen::Index i = 0; i < series->size(); ++i) out << ',' << (*series)[i];
      }
      out << '\n';
    }
  }
}

namespace {

const char* const kIkUsage = R"(usage:
  armlab-cli ik --list-models | --list-solvers | --list-methods | --list-presets
  armlab-cli ik --preset NAME [--csv FILE] [--json]
  armlab-cli ik --scenario FILE.json [--csv FILE] [--json]
  armlab-cli ik --model NAME --target X,Y,Z[,ROLL,PITCH,YAW] [--position-only] [--solver NAME]
                [--q0 Q1,...] [--tolerance T] [--max-iterations N] [--time-budget S] [--seed N] [--damping L]
                [--full-steps] [--json] [--csv FILE]
  armlab-cli ik --model NAME --trajectory scara_3_49|scara_3_56|point [--point V1,...] --method NAME
                [--duration S] [--start S] [--step S] [--integrator rk4|rosenbrock2] [--gain K] [--q0 Q1,...]
                [--json] [--csv FILE]

Point IK solves FK(q) = target (full pose, or position only) and reports status, joints, residual and iterations;
without ROLL,PITCH,YAW the target is position-only. --damping L: lambda of the dls solver (2.17), default 0.1.
--full-steps: the jacobian_transpose, pseudo_inverse and dls solvers take the full steps of (2.10), (2.13), (2.17)
instead of halving each until the residual decreases (the default line search); the best iterate is reported.
Trajectory IK integrates a closed-loop method of chapter 3
along a Cartesian reference (--gain: K of the dls / pseudo_inverse / dls_nakamura / dls_fuzzy loops); 'point' holds --point (task axes: planar x,y; scara x,y,z,yaw; others x,y,z).
Closed-loop methods: fuzzy_pd (Table 3.1 PD-fuzzy), fuzzy_pd_t2 (its interval type-2 version, Karnik-Mendel),
dls (fixed lambda), dls_nakamura (lambda from the manipulability, Nakamura's rule), dls_fuzzy (lambda from fuzzy
rules on the manipulability and the error norm), pseudo_inverse, smc_pd, novakovic.
--scenario FILE.json sets one closed-loop run with every parameter; unknown keys are rejected:
  {"model": "scara", "method": "dls_fuzzy", "q0": [0, 1.5708, 1, 0], "duration": 6, "step": 1e-4, "gain": 10,
   "trajectory": {"kind": "line", "from": [..], "to": [..], "period": 4},   (or scara_3_49, scara_3_56, point)
   "damping": {"lambda": 0.1, "lambda_min": 0, "lambda_max": 0.1, "manipulability_threshold": 0.1, "error_scale": 0.05},
   "fuzzy": {"ke": 0.3, "kd": 0.2, "kf": 30, "footprint": 0.1, "mapping": "dls",   (mapping dls or transpose)
             "membership": {"error_peak": 0.5, "rate_peak": 0.5, "output_peak": 0.5}},   (sets at -1,-a,0,a,1)
   "smc": {"kp": 500, "kd": 10, "switching_gain": 500, "boundary_layer": 0.01, "beta": 50},   (smc_pd, C6)
   "novakovic": {"alpha": 50, "delta": 10, "denominator": "burton_zinober", "epsilon": 0.01},   (or "spong")
   "initial_velocity": [0, 0, 0, 0],   (start joint rate of smc_pd / novakovic; default at rest)
   "noise": {"target": 0.01, "joints": 0.01, "seed": 1},
   "start": 0, "record_interval": 1e-3, "integrator": "rk4", "convergence_tolerance": 1e-3}
  The SCARA kinds take "trajectory": {"kind": "scara_3_56", "constants": {"link1_offset": 1.0472,
   "absolute_offset": 1.5708, "amplitude": 0.1, "frequency": 7, "cosine_amplitude": -0.5236, "z_start": 1,
   "z_rate": 1.1}}: theta1 = link1_offset + amplitude sin(frequency t), theta1 + theta2 = absolute_offset +
   amplitude sin(frequency t) + cosine_amplitude cos t, z = z_start + z_rate t; any key left out keeps the
   kind's value ((3.49): cosine_amplitude 0.1, z_rate 0.1; (3.56): -pi/6, 1.1).
  (manipulability_threshold defaults to 10 % of the model's largest manipulability; docs/kinematics.md.)
The CSV (written atomically) holds the sampled run(s) in long format; --json prints a JSON summary.
Exit status: 0 converged / run completed, 3 not converged / run stopped, 2 bad input.)";

struct IkArguments {
  bool listModels = false, listSolvers = false, listMethods = false, listPresets = false;
  std::string preset, model, solver = "lm_restarts", trajectory, method = "smc_pd", integrator = "rk4";
  std::vector<double> target, q0, point;
  bool positionOnly = false, json = false, fullSteps = false;
  double damping = 0.1;
  std::string csvPath, scenarioPath;
  double tolerance = 1e-6, timeBudget = 0.05, duration = 10.0, start = 0.0, step = -1.0, gain = 1.0;
  int maxIterations = 200;
  std::uint64_t seed = 1;
};

IkArguments parseIkArguments(const std::vector<std::string>& args) {
  IkArguments parsed;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    const auto value = [&]() -> std::string {
      require(i + 1 < args.size(), "option " + a + " needs a value");
      return args[++i];
    };
    if (a == "--list-models") parsed.listModels = true;
    else if (a == "--list-solvers") parsed.listSolvers = true;
    else if (a == "--list-methods") parsed.listMethods = true;
    else if (a == "--list-presets") parsed.listPresets = true;
    else if (a == "--preset") parsed.preset = value();
    else if (a == "--scenario") parsed.scenarioPath = parsePath(value(), a);
    else if (a == "--model") parsed.model = value();
    else if (a == "--solver") parsed.solver = value();
    else if (a == "--target") parsed.target = parseNumberList(value(), a);
    else if (a == "--q0") parsed.q0 = parseNumberList(value(), a);
    else if (a == "--point") parsed.point = parseNumberList(value(), a);
    else if (a == "--position-only") parsed.positionOnly = true;
    else if (a == "--full-steps") parsed.fullSteps = true;
    else if (a == "--damping") parsed.damping = parseNumber(value(), a, 1e-9, 10.0);
    else if (a == "--tolerance") parsed.tolerance = parseNumber(value(), a, 1e-15, 1.0);
    else if (a == "--max-iterations") parsed.maxIterations = static_cast<int>(parseInteger(value(), a, 1, 1'000'000));
    else if (a == "--time-budget") parsed.timeBudget = parseNumber(value(), a, 1e-6, 3600.0);
    else if (a == "--seed") parsed.seed = static_cast<std::uint64_t>(parseInteger(value(), a, 0, 1LL << 53));
    else if (a == "--trajectory") parsed.trajectory = value();
    else if (a == "--method") parsed.method = value();
    else if (a == "--integrator") parsed.integrator = value();
    else if (a == "--duration") parsed.duration = parseNumber(value(), a, 1e-6, 1e4);
    else if (a == "--start") parsed.start = parseNumber(value(), a, 0.0, 1e4);
    else if (a == "--step") parsed.step = parseNumber(value(), a, 1e-9, 1.0);
    // A negative or zero gain turns the closed loop's correction around: the error grows instead of converging.
    else if (a == "--gain") parsed.gain = parseNumber(value(), a, 1e-9, 1e6);
    else if (a == "--csv") parsed.csvPath = parsePath(value(), a);
    else if (a == "--json") parsed.json = true;
    else throw InputError("unknown option " + quoteInput(a) + " (see 'armlab-cli help ik')");
  }
  return parsed;
}

Vector toVector(const std::vector<double>& values) {
  return Eigen::Map<const Vector>(values.data(), static_cast<Eigen::Index>(values.size()));
}

std::vector<double> toStd(ConstVectorRef values) { return {values.data(), values.data() + values.size()}; }

nlohmann::json finiteOrNull(double value) { return std::isfinite(value) ? nlohmann::json(value) : nlohmann::json(); }

void writeRunsCsv(const std::string& path, const KinematicChain& chain, const std::vector<IkPresetRun>& runs) {
  writeFileAtomically(path, [&](std::ostream& out) { writeIkRunsCsv(out, chain, runs); });
}

void printFigures(const std::string& title, const std::vector<std::pair<std::string, double>>& figures,
                  const std::vector<std::string>& notes) {
  std::cout << title << '\n';
  for (const auto& [key, value] : figures) std::cout << "  " << std::left << std::setw(40) << key << ' ' << value << '\n';
  for (const std::string& note : notes) std::cout << "  note: " << note << '\n';
}

nlohmann::json figuresJson(const std::vector<std::pair<std::string, double>>& figures) {
  nlohmann::json object = nlohmann::json::object();
  for (const auto& [key, value] : figures) object[key] = finiteOrNull(value);
  return object;
}

int runPreset(const IkArguments& parsed) {
  const IkPresetResult result = runIkPreset(parsed.preset);
  const KinematicChain chain = makeKinematicModel(result.model);
  if (!parsed.csvPath.empty()) writeRunsCsv(parsed.csvPath, chain, result.runs);
  if (parsed.json) {
    nlohmann::json out = {{"preset", result.name},
                          {"description", result.description},
                          {"model", result.model},
                          {"figures", figuresJson(result.figures)},
                          {"notes", result.notes}};
    std::cout << out.dump(2) << '\n';
  } else {
    printFigures(result.name + ": " + result.description, result.figures, result.notes);
  }
  return 0;
}

int runPointIk(const IkArguments& parsed, const KinematicChain& chain) {
  require(parsed.target.size() == 3 || parsed.target.size() == 6, "--target needs X,Y,Z or X,Y,Z,ROLL,PITCH,YAW");
  IkOptions options;
  options.tolerance = parsed.tolerance;
  options.maxIterations = parsed.maxIterations;
  options.timeBudget = parsed.timeBudget;
  options.seed = parsed.seed;
  options.damping = parsed.damping;
  options.lineSearch = !parsed.fullSteps;
  // The lm solvers accept only steps that lower the residual: there is no full-step variant to switch to.
  require(!parsed.fullSteps || parsed.solver == "jacobian_transpose" || parsed.solver == "pseudo_inverse" ||
              parsed.solver == "dls",
          "--full-steps applies to the solvers jacobian_transpose, pseudo_inverse and dls, not " +
              quoteInput(parsed.solver));
  const bool positionOnly = parsed.positionOnly || parsed.target.size() == 3;
  // A position target on the planar arm constrains (x, y) only (its natural task); otherwise the position rows.
  options.weights = TaskWeights::Ones();
  if (positionOnly) options.weights = chain.naturalTask().cwiseProduct((TaskWeights() << 1, 1, 1, 0, 0, 0).finished());
  auto solver = makeIkSolver(parsed.solver, chain, options);
  Eigen::Matrix<double, 6, 1> xyzRpy = Eigen::Matrix<double, 6, 1>::Zero();
  for (std::size_t i = 0; i < parsed.target.size(); ++i) xyzRpy[static_cast<Eigen::Index>(i)] = parsed.target[i];
  const Eigen::Isometry3d target = poseFromPositionAndRollPitchYaw(xyzRpy);
  const Vector guess = parsed.q0.empty() ? Vector(0.5 * (chain.lowerLimits() + chain.upperLimits()))
                                         : toVector(parsed.q0);
  const IkResult result = solver->solve(target, guess);
  const Eigen::Matrix<double, 6, 1> achieved = positionAndRollPitchYaw(result.achieved);
  if (!parsed.csvPath.empty()) {
    writeFileAtomically(parsed.csvPath, [&](std::ostream& out) {
      out << std::setprecision(12) << "status,iterations,attempts,residual";
      for (const DhJoint& joint : chain.joints()) out << ",q_" << joint.name;
      out << ",x,y,z,roll,pitch,yaw\n";
      out << toString(result.status) << ',' << result.iterations << ',' << result.attempts << ',' << result.residual;
      for (Eigen::Index i = 0; i < result.q.size(); ++i) out << ',' << result.q[i];
      for (int i = 0; i < 6; ++i) out << ',' << achieved[i];
      out << '\n';
    });
  }
  if (parsed.json) {
    const nlohmann::json out = {{"model", chain.name()},
                                {"solver", solver->name()},
                                {"status", toString(result.status)},
                                {"q", toStd(result.q)},
                                {"iterations", result.iterations},
                                {"attempts", result.attempts},
                                {"residual", result.residual},
                                {"achieved_xyz_rpy", toStd(achieved)}};
    std::cout << out.dump(2) << '\n';
  } else {
    std::cout << std::setprecision(10) << "status: " << toString(result.status) << "\nq: " << result.q.transpose()
              << "\nresidual: " << result.residual << "\niterations: " << result.iterations
              << " (attempts " << result.attempts << ")\nachieved x y z roll pitch yaw: " << achieved.transpose()
              << '\n';
  }
  return result.status == IkStatus::converged ? 0 : 3;
}

/// Runs one closed-loop IK scenario (from --scenario FILE or from the trajectory options) and prints it.
int runIkScenario(const IkScenario& scenario, const KinematicChain& chain, const IkArguments& parsed) {
  const IkRunSetup setup = resolveIkScenario(scenario, chain);
  const ClosedLoopOptions& options = setup.options;
  const IkPresetResult result = runResolvedIkScenario(chain, setup);  // the same run the workbench's IK tab makes
  const ClosedLoopRun& run = result.runs.front().run;
  const std::string method = result.runs.front().label;
  const std::vector<std::pair<std::string, double>>& figures = result.figures;
  if (!parsed.csvPath.empty()) writeRunsCsv(parsed.csvPath, chain, result.runs);
  if (parsed.json) {
    const nlohmann::json out = {{"model", chain.name()},
                                {"trajectory", setup.reference->description()},
                                {"method", method},
                                {"integrator", toString(options.integrator)},
                                {"step", options.step},
                                {"completed", run.completed},
                                {"message", run.message},
                                {"final_q", toStd(run.q.back())},
                                {"figures", figuresJson(figures)}};
    std::cout << out.dump(2) << '\n';
  } else {
    printFigures(method + " on " + setup.reference->description(), figures, {});
    if (!run.completed) std::cout << "  " << run.message << '\n';
  }
  return run.completed ? 0 : 3;
}

int runTrajectoryIk(const IkArguments& parsed, const KinematicChain& chain) {
  IkScenario scenario;
  scenario.model = parsed.model;
  scenario.trajectory = parsed.trajectory;
  require(parsed.trajectory == "scara_3_49" || parsed.trajectory == "scara_3_56" || parsed.trajectory == "point",
          "unknown trajectory " + quoteInput(parsed.trajectory) +
              " (known: scara_3_49, scara_3_56, point; a line and every method parameter: --scenario FILE)");
  if (parsed.trajectory == "point") require(!parsed.point.empty(), "--trajectory point needs --point V1,...");
  scenario.point = parsed.point;
  scenario.q0 = parsed.q0;
  ClosedLoopOptions& options = scenario.options;
  options.method = closedLoopMethodFromString(parsed.method);
  require(parsed.integrator == "rk4" || parsed.integrator == "rosenbrock2",
          "unknown integrator '" + parsed.integrator + "' (known: rk4, rosenbrock2)");
  options.integrator =
      parsed.integrator == "rk4" ? ClosedLoopIntegrator::rk4 : ClosedLoopIntegrator::rosenbrock2;
  options.duration = parsed.duration;
  options.startTime = parsed.start;
  options.clikGain = parsed.gain;
  const bool stiff = options.method == ClosedLoopMethod::smc_pd || options.method == ClosedLoopMethod::novakovic;
  // C6: the SMC loop needs ≈ 5 µs with RK4; the first-order loops are fine at 1 ms.
  options.step = parsed.step > 0 ? parsed.step : (stiff && options.integrator == ClosedLoopIntegrator::rk4 ? 5e-6 : 1e-3);
  options.recordInterval = std::max(1e-3, options.step);
  return runIkScenario(scenario, chain, parsed);
}

int runScenarioFile(const IkArguments& parsed) {
  // The scenario reader's checks: a folder, a missing file or one over 16 MiB (/dev/zero) is refused by name.
  const IkScenario scenario = parseIkScenario(readScenarioText(parsed.scenarioPath));
  const KinematicChain chain = makeKinematicModel(scenario.model);
  return runIkScenario(scenario, chain, parsed);
}

int runIkCommand(const std::vector<std::string>& args) {
  const IkArguments parsed = parseIkArguments(args);
  if (parsed.listModels || parsed.listSolvers || parsed.listMethods || parsed.listPresets) {
    if (parsed.listModels) for (const std::string& name : kinematicModelNames()) std::cout << name << '\n';
    if (parsed.listSolvers) for (const std::string& name : ikSolverNames()) std::cout << name << '\n';
    if (parsed.listMethods) for (const std::string& name : closedLoopMethodNames()) std::cout << name << '\n';
    if (parsed.listPresets) {
      for (const IkPresetInfo& info : ikPresets()) std::cout << std::left << std::setw(38) << info.name << info.description << '\n';
    }
    return 0;
  }
  if (!parsed.csvPath.empty()) checkOutputTarget(parsed.csvPath);
  if (!parsed.preset.empty()) return runPreset(parsed);
  if (!parsed.scenarioPath.empty()) return runScenarioFile(parsed);
  require(!parsed.model.empty(),
          "give --preset NAME, --scenario FILE, --model NAME with --target or --trajectory, or a --list option");
  const KinematicChain chain = makeKinematicModel(parsed.model);
  require(parsed.target.empty() != parsed.trajectory.empty(), "give exactly one of --target and --trajectory");
  return parsed.target.empty() ? runTrajectoryIk(parsed, chain) : runPointIk(parsed, chain);
}

const CommandRegistrar kIkRegistrar({"ik", "point and trajectory inverse kinematics, chapter-3 presets", kIkUsage,
                                     runIkCommand});

}  // namespace

void checkIkArguments(const std::vector<std::string>& args) { (void)parseIkArguments(args); }

}  // namespace armlab::cli
