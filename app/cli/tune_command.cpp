// armlab-cli tune: gain tuning against IAE (issue 15, item 4; docs/tuning.md). One controller of a base scenario,
// some of its parameters within their metadata ranges, an NLopt optimiser with a budget and a seed; the tuned
// scenario (which 'armlab-cli run' accepts and which reproduces the reported cost) and the CSV of every evaluation
// are written together or not at all.
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <functional>
#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>

#include <nlohmann/json.hpp>
#include <tbb/global_control.h>

#include "armlab/tune/ik_tune_spec.hpp"
#include "armlab/tune/tune_spec.hpp"
#include "armlab/util/atomic_file.hpp"
#include "armlab/util/error.hpp"
#include "cli_command.hpp"

namespace armlab::cli {
namespace {

using namespace armlab::tune;

struct TuneOptions {
  std::string specPath, scenarioPath, csvPath;
  int threads = 0;
  bool json = false;
};

TuneOptions parseTuneOptions(const std::vector<std::string>& args) {
  TuneOptions o;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> std::string {
      require(i + 1 < args.size(), "option " + a + " needs a value");
      return args[++i];
    };
    if (a == "--save-scenario") o.scenarioPath = value();
    else if (a == "--csv") o.csvPath = value();
    else if (a == "--json") o.json = true;
    else if (a == "--threads") {
      const std::string text = value();
      require(!text.empty() && text.size() <= 4 && text.find_first_not_of("0123456789") == std::string::npos,
              "option --threads needs a whole number in [1, 1024] (got \"" + text + "\")");
      o.threads = std::stoi(text);
      require(o.threads >= 1 && o.threads <= 1024, "option --threads must be in [1, 1024]");
    } else if (!a.empty() && a[0] == '-') throw InputError("unknown option " + a + " (see 'armlab-cli tune --help')");
    else {
      require(o.specPath.empty(), "only one tuning file may be given (got " + a + ")");
      o.specPath = a;
    }
  }
  require(!o.specPath.empty(), "tune needs SPEC.json (see 'armlab-cli tune --help')");
  require(!o.scenarioPath.empty(), "tune needs --save-scenario FILE (the tuned scenario)");
  require(!o.csvPath.empty(), "tune needs --csv FILE (every evaluation)");
  return o;
}

/// Shortest text that reads back as the same double (the CSV and the summary must reproduce costs exactly).
std::string exact(double x) {
  std::ostringstream out;
  out << std::setprecision(std::numeric_limits<double>::max_digits10) << x;
  return out.str();
}

/// What the command needs of a tuning problem, dynamics or IK: the parameters, the optimiser, the cost, and the
/// text of the tuned scenario at a point. One run-and-report path serves both (no second optimiser loop).
struct TuningProblem {
  std::string name;
  std::vector<TunedParameter> parameters;
  OptimiserSettings optimiser;
  std::function<double(const std::vector<double>&)> cost;
  std::function<std::string(const OptimiserResult&)> tunedScenarioText;
  bool robust = false;
  std::uint64_t robustDraws = 0;
  std::string kind;  ///< "scenario" or "ik" (the JSON summary's "kind")
};

void writeEvaluationsCsv(const TuningProblem& problem, const OptimiserResult& result, std::ostream& out) {
  out << "iteration";
  for (const auto& parameter : problem.parameters) out << ',' << parameter.name;
  out << ",cost,diverged\n";
  for (const Evaluation& e : result.evaluations) {
    out << e.iteration;
    for (double x : e.parameters) out << ',' << exact(x);
    out << ',' << exact(e.cost) << ',' << (e.cost >= kDivergedCost ? 1 : 0) << '\n';
  }
}

TuningProblem dynamicsProblem(const std::string& specPath) {
  auto spec = std::make_shared<const TuneSpec>(loadTuneSpec(specPath));
  TuningProblem problem;
  problem.name = spec->name;
  problem.parameters = spec->parameters;
  problem.optimiser = spec->optimiser;
  problem.cost = [spec](const std::vector<double>& x) { return evaluateCost(*spec, x); };
  problem.tunedScenarioText = [spec](const OptimiserResult& result) {
    Scenario tuned = candidateScenario(*spec, result.best);
    ControllerSpec& controller = tuned.controllers.front();
    controller.label = (controller.label.empty() ? controller.kind : controller.label) + " (tuned)";
    tuned.description = "Tuned by armlab-cli tune (" + spec->optimiser.algorithm + ", " +
                        std::to_string(result.evaluations.size()) + " evaluations, seed " +
                        std::to_string(spec->optimiser.seed) + ") from " + spec->baseDescription + ": " +
                        spec->base.description;
    return serializeScenario(tuned);
  };
  problem.robust = spec->robust.enabled;
  problem.robustDraws = spec->robust.enabled ? spec->robust.draws.drawCount() : 0;
  problem.kind = "scenario";
  return problem;
}

TuningProblem ikProblem(const std::string& specPath) {
  auto spec = std::make_shared<const IkTuneSpec>(loadIkTuneSpec(specPath));
  TuningProblem problem;
  problem.name = spec->name;
  problem.parameters = spec->parameters;
  problem.optimiser = spec->optimiser;
  problem.cost = [spec](const std::vector<double>& x) { return evaluateIkCost(*spec, x); };
  // An IK scenario has no description key (strict keys): the file is the base with the tuned keys set.
  problem.tunedScenarioText = [spec](const OptimiserResult& result) {
    return ikCandidateScenario(*spec, result.best) + "\n";
  };
  problem.robust = spec->robust.enabled;
  problem.robustDraws = spec->robust.enabled ? spec->robust.draws.drawCount() : 0;
  problem.kind = "ik";
  return problem;
}

int runTune(const TuneOptions& o) {
  // An "ik" key makes it a closed-loop IK tuning (ik_tune_spec.hpp); otherwise a dynamics scenario's controller.
  const TuningProblem problem =
      isIkTuneSpec(readScenarioText(o.specPath)) ? ikProblem(o.specPath) : dynamicsProblem(o.specPath);
  checkOutputTarget(o.scenarioPath);
  checkOutputTarget(o.csvPath);
  std::unique_ptr<tbb::global_control> threadLimit;
  if (o.threads > 0)
    threadLimit = std::make_unique<tbb::global_control>(tbb::global_control::max_allowed_parallelism,
                                                        static_cast<std::size_t>(o.threads));
  const auto started = std::chrono::steady_clock::now();
  const OptimiserResult result = minimise(problem.cost, problem.optimiser);
  const double wallSeconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  const double before = result.evaluations.front().cost;

  StagedFiles outputs;
  const std::string scenarioText = problem.tunedScenarioText(result);
  outputs.stage(o.scenarioPath, [&](std::ostream& out) { out << scenarioText; });
  outputs.stage(o.csvPath, [&](std::ostream& out) { writeEvaluationsCsv(problem, result, out); });

  nlohmann::ordered_json summary;
  summary["name"] = problem.name;
  if (problem.kind == "ik") summary["kind"] = problem.kind;  // the dynamics summary keeps its keys as they were
  summary["algorithm"] = problem.optimiser.algorithm;
  summary["robust"] = problem.robust;
  summary["evaluations"] = result.evaluations.size();
  summary["stop_reason"] = result.stopReason;
  summary["wall_seconds"] = wallSeconds;
  summary["cost_before"] = before;
  summary["cost_after"] = result.bestCost;
  summary["diverged_after"] = result.bestCost >= kDivergedCost;
  nlohmann::ordered_json gains = nlohmann::ordered_json::object();
  for (std::size_t p = 0; p < problem.parameters.size(); ++p)
    gains[problem.parameters[p].name] = {{"before", problem.parameters[p].start}, {"after", result.best[p]},
                                         {"unit", problem.parameters[p].unit}};
  summary["parameters"] = gains;
  std::ostringstream text;
  if (o.json) {
    text << summary.dump(2) << '\n';
  } else {
    text << "tune " << problem.name << ": " << problem.optimiser.algorithm << ", " << result.evaluations.size()
         << " evaluations (" << result.stopReason << ") in " << std::fixed << std::setprecision(2) << wallSeconds
         << " s" << (problem.robust ? ", robust over " + std::to_string(problem.robustDraws) + " draws" : "")
         << '\n';
    text.unsetf(std::ios::fixed);
    text << "  cost before " << std::setprecision(6) << before << "  after " << result.bestCost << '\n';
    // IK key paths are longer than gain names: the column is as wide as the longest name.
    std::size_t width = 10;
    for (const auto& parameter : problem.parameters) width = std::max(width, parameter.name.size() + 1);
    for (std::size_t p = 0; p < problem.parameters.size(); ++p)
      text << "  " << std::left << std::setw(static_cast<int>(width)) << problem.parameters[p].name << std::right
           << std::setw(12) << problem.parameters[p].start << " -> " << std::setw(12) << result.best[p] << ' '
           << problem.parameters[p].unit << '\n';
  }
  outputs.commit();
  writeStandardOutput(text.str());
  // The best point diverged too: nothing usable was found (the files still say what was tried).
  return result.bestCost >= kDivergedCost ? kExitRunFailed : kExitOk;
}

const CommandRegistrar tuneCommand({
    "tune",
    "tune a controller's gains against IAE (+ torque or chattering penalty) with NLopt; saves the tuned scenario",
    "usage: armlab-cli tune SPEC.json --save-scenario FILE --csv FILE [--json] [--threads N]\n"
    "  SPEC.json           base scenario, controller, parameters and ranges, cost, optimiser, optional robust\n"
    "                      sweep (docs/tuning.md); or, with an \"ik\" key, a closed-loop IK scenario whose keys\n"
    "                      (fuzzy membership peaks, scalings, gains) are tuned against IAE + joint-rate penalties,\n"
    "                      optionally robust over draws of IK scenario keys (noise seeds and levels, q0, target)\n"
    "  --save-scenario F   the tuned scenario (the tuned controller alone); 'armlab-cli run F' reproduces the cost\n"
    "                      (an IK spec: the tuned IK scenario, for 'armlab-cli ik --scenario F')\n"
    "  --csv F             every evaluation: iteration, the parameters, cost, diverged (0/1)\n"
    "  --json              the summary (costs before and after, gains, wall time) as JSON on stdout\n"
    "  --threads N         threads for a robust cost's draws and ARMLAB_PSO/ARMLAB_GA batches (default: every core)\n"
    "A diverged evaluation costs 1e6 (finite: the optimiser goes on). Both files are written together or not at all.\n"
    "exit codes: 0 done, 2 bad input (the message names the key), 3 every evaluation diverged, 4 an output could\n"
    "not be written",
    [](const std::vector<std::string>& args) {
      for (const auto& a : args)
        if (a == "--help" || a == "-h") {
          for (const auto& command : commands())
            if (command.name == "tune") std::cout << command.usage << '\n';
          return 0;
        }
      return runTune(parseTuneOptions(args));
    }});

}  // namespace
}  // namespace armlab::cli
