// armlab-cli run / compare / presets: dynamic-control experiments (chapters 2, 4, 5).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "armlab/control/registry.hpp"
#include "armlab/scenario/presets.hpp"
#include "armlab/scenario/scenario.hpp"
#include "armlab/util/atomic_file.hpp"
#include "armlab/util/error.hpp"
#include "armlab/util/process_memory.hpp"
#include "cli_command.hpp"
#include "cli_options.hpp"
#include "figures_program.hpp"
#include "recording_export.hpp"

namespace armlab::cli {
namespace {

struct RunOptions {
  std::string scenarioPath;
  std::string preset;
  std::string csvPath;
  std::string matPath;
  std::string figuresDir;
  std::string figureFormats = "svg,pdf,png";
  bool json = false;
  bool timing = false;
  std::vector<std::string> controllers;  // compare: kinds to run instead of the scenario's list
  std::string saveScenarioPath;
};

RunOptions parseRunOptions(const std::vector<std::string>& args, bool allowControllers) {
  RunOptions options;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> std::string {
      require(i + 1 < args.size(), "option " + a + " needs a value");
      return args[++i];
    };
    if (a == "--csv") options.csvPath = parsePath(value(), a);
    else if (a == "--mat") options.matPath = parsePath(value(), a);
    else if (a == "--figures") options.figuresDir = parsePath(value(), a);
    else if (a == "--figure-format") options.figureFormats = value();
    else if (a == "--json") options.json = true;
    else if (a == "--timing") options.timing = true;
    else if (a == "--preset") options.preset = value();
    else if (a == "--save-scenario") options.saveScenarioPath = parsePath(value(), a);
    else if (allowControllers && a == "--controllers") options.controllers = parseNameList(value(), a);
    else if (!a.empty() && a[0] == '-') throw InputError("unknown option " + quoteInput(a));
    else {
      require(options.scenarioPath.empty(), "only one scenario file may be given (got " + quoteInput(a) + ")");
      options.scenarioPath = a;
    }
  }
  for (const std::string& format : parseNameList(options.figureFormats, "--figure-format"))
    require(format == "svg" || format == "pdf" || format == "png",
            "option --figure-format: unknown format " + quoteInput(format) + " (svg, pdf, png)");
  require(options.scenarioPath.empty() != options.preset.empty(),
          "give exactly one of SCENARIO.json or --preset NAME (see 'armlab-cli presets')");
  return options;
}

std::string slug(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (std::isalnum(static_cast<unsigned char>(c))) out += static_cast<char>(std::tolower(c));
    else if (!out.empty() && out.back() != '-') out += '-';
  }
  while (!out.empty() && out.back() == '-') out.pop_back();
  return out.empty() ? "run" : out;
}

/// One CSV path per run: the path itself for one run, else FILE-<label>.csv; labels that give the same name (two
/// CTC runs) are numbered, FILE-ctc.csv and FILE-ctc-2.csv, so that no run's file overwrites another's.
std::vector<std::string> csvPathsFor(const std::string& base, const std::vector<RunResult>& runs) {
  if (runs.size() == 1) return {base};
  const auto dot = base.rfind('.');
  const auto slash = base.rfind('/');
  const bool hasExtension = dot != std::string::npos && (slash == std::string::npos || dot > slash);
  const std::string stem = hasExtension ? base.substr(0, dot) : base;
  const std::string extension = hasExtension ? base.substr(dot) : ".csv";
  std::vector<std::string> paths;
  std::set<std::string> taken;
  for (const RunResult& run : runs) {
    const std::string name = slug(run.label);
    std::string path = stem + "-" + name + extension;
    for (int copy = 2; !taken.insert(path).second; ++copy) path = stem + "-" + name + "-" + std::to_string(copy) + extension;
    paths.push_back(path);
  }
  return paths;
}

nlohmann::ordered_json metricsJson(const RunResult& run) {
  nlohmann::ordered_json joints = nlohmann::ordered_json::array();
  for (const auto& joint : run.metrics.joints) {
    nlohmann::ordered_json entry;
    for (const auto& d : metricDescriptors()) {
      const double value = joint.*(d.member);
      entry[d.key] = std::isfinite(value) ? nlohmann::ordered_json(value) : nlohmann::ordered_json(nullptr);
    }
    joints.push_back(entry);
  }
  return joints;
}

std::string formatValue(double value) {
  if (!std::isfinite(value)) return "never";
  std::ostringstream out;
  out << std::setprecision(4) << std::defaultfloat << value;
  return out.str();
}

void printTable(const Scenario& scenario, const std::vector<RunResult>& runs) {
  std::cout << "scenario: " << scenario.name << '\n';
  if (!scenario.description.empty()) std::cout << scenario.description << '\n';
  constexpr int labelWidth = 32, cellWidth = 12;
  // Two header lines: the controller label over its joints' columns, then the joint numbers.
  std::cout << std::left << std::setw(labelWidth) << "controller";
  for (const auto& run : runs) {
    const int width = cellWidth * static_cast<int>(run.metrics.joints.size());
    std::cout << std::right << std::setw(width) << run.label.substr(0, static_cast<std::size_t>(width - 2));
  }
  std::cout << '\n' << std::left << std::setw(labelWidth) << "metric [unit]";
  for (const auto& run : runs)
    for (std::size_t j = 0; j < run.metrics.joints.size(); ++j)
      std::cout << std::right << std::setw(cellWidth) << ("joint " + std::to_string(j + 1));
  std::cout << '\n';
  for (const auto& d : metricDescriptors()) {
    std::cout << std::left << std::setw(labelWidth) << (std::string(d.key) + " [" + d.unit + "]");
    for (const auto& run : runs)
      for (const auto& joint : run.metrics.joints)
        std::cout << std::right << std::setw(cellWidth) << formatValue(joint.*(d.member));
    std::cout << '\n';
  }
}

// The charts are drawn by armlab-figures (app/figures), the workbench's chart code on Qt's offscreen platform, so
// that armlab-cli links no Qt. It runs the scenario again, saved beside the figures (the same seed gives the same
// numbers bit for bit), which also leaves every figure reproducible from that file.
int drawFigures(const Scenario& scenario, const RunOptions& options) {
  std::filesystem::create_directories(options.figuresDir);
  const std::string scenarioPath = (std::filesystem::path(options.figuresDir) / "scenario.json").string();
  saveScenario(scenario, scenarioPath);
  return runFiguresProgram({scenarioPath, "--out", options.figuresDir, "--format", options.figureFormats});
}

int executeRuns(Scenario scenario, const RunOptions& options) {
  if (!options.controllers.empty()) {
    scenario.controllers.clear();
    for (const auto& kind : options.controllers) {
      ControllerSpec spec;
      spec.kind = kind;
      scenario.controllers.push_back(spec);
    }
    scenario = parseScenario(serializeScenario(scenario));  // validates the new list
  }
  // Every check before any work: output folders, and whether each run's recording fits in memory.
  if (!options.csvPath.empty()) checkOutputTarget(options.csvPath);
  if (!options.saveScenarioPath.empty()) checkOutputTarget(options.saveScenarioPath);
  if (!options.matPath.empty()) checkOutputTarget(options.matPath);
  std::uint64_t recordingTotal = 0;
  for (std::size_t i = 0; i < scenario.controllers.size(); ++i) {
    const std::uint64_t bytes = estimatedRecordingBytes(scenario, static_cast<int>(i));
    if (bytes > defaultRecordingLimitBytes()) requireRecordingFits(scenario, static_cast<int>(i), defaultRecordingLimitBytes());
    recordingTotal += bytes;
  }
  // Every run's recording is kept until the files are written, so each run records into fresh memory: mapped here
  // in 2 MiB pages, the runs do not fault it in 4 KiB at a time (a 10 s 2-link run: 5.5 → 2.3 ms, process_memory.hpp).
  prefaultHeap(static_cast<std::size_t>(std::min<std::uint64_t>(recordingTotal, std::uint64_t{1} << 40)));
  std::vector<RunResult> runs;
  int exitCode = kExitOk;
  for (std::size_t i = 0; i < scenario.controllers.size(); ++i) {
    runs.push_back(runScenario(scenario, static_cast<int>(i)));
    const RunResult& run = runs.back();
    if (run.status != SimulationStatus::Finished) {
      std::cerr << "armlab-cli: " << run.label << ": " << run.message << '\n';
      exitCode = kExitRunFailed;
    }
  }
  // All files or none: each is staged complete beside its target, then all are renamed.
  StagedFiles outputs;
  if (!options.saveScenarioPath.empty()) {
    const std::string text = serializeScenario(scenario);
    outputs.stage(options.saveScenarioPath, [&](std::ostream& out) { out << text; });
  }
  if (exitCode == kExitOk && !options.csvPath.empty()) {
    const std::vector<std::string> paths = csvPathsFor(options.csvPath, runs);
    for (std::size_t i = 0; i < runs.size(); ++i)
      outputs.stage(paths[i], [&](std::ostream& out) { writeCsv(runs[i].recording, out); });
  }
  if (exitCode == kExitOk && !options.matPath.empty()) {
    std::vector<std::string> labels;
    std::vector<Recording> recordings;
    for (const auto& run : runs) labels.push_back(run.label), recordings.push_back(run.recording);
    outputs.stageByPath(options.matPath, [&](const std::string& temporary) {
      gui::writeMatFile(labels, recordings, temporary);
    });
  }
  if (options.json) {
    nlohmann::ordered_json out;
    out["scenario"] = scenario.name;
    out["runs"] = nlohmann::ordered_json::array();
    for (std::size_t i = 0; i < runs.size(); ++i) {
      const RunResult& run = runs[i];
      nlohmann::ordered_json entry = {{"label", run.label},
                                      {"kind", scenario.controllers[i].kind},
                                      {"status", toString(run.status)},
                                      {"message", run.message},
                                      {"simulated_seconds", run.metrics.duration},
                                      {"wall_seconds", run.wallSeconds}};
      entry["joints"] = metricsJson(run);
      out["runs"].push_back(entry);
    }
    writeStandardOutput(out.dump(2) + "\n");
  } else if (exitCode == kExitOk) {
    printTable(scenario, runs);
  }
  outputs.commit();
  // The figures are drawn by a separate program (armlab-cli links no Qt) into their own folder, after the files.
  if (exitCode == kExitOk && !options.figuresDir.empty()) exitCode = drawFigures(scenario, options);
  if (options.timing)
    for (const auto& run : runs)
      std::cerr << "timing: " << run.label << ": " << run.metrics.duration << " s simulated in "
                << run.wallSeconds * 1e3 << " ms wall = " << run.metrics.duration / run.wallSeconds
                << "x real time\n";
  return exitCode;
}

Scenario scenarioFrom(const RunOptions& options) {
  return options.preset.empty() ? loadScenario(options.scenarioPath) : loadPreset(options.preset);
}

const CommandRegistrar runCommand({
    "run",
    "run a scenario (every controller in it) and print the metrics table",
    "usage: armlab-cli run (SCENARIO.json | --preset NAME) [--csv FILE] [--mat FILE] [--figures DIR]\n"
    "                      [--figure-format svg,pdf,png] [--json] [--timing] [--save-scenario FILE]\n"
    "  --csv FILE     per-step recording as CSV (one file per controller: FILE-<label>.csv when several)\n"
    "  --mat FILE     every run's recording as one MAT-file (<run>_<column> vectors, <run>_columns names and units)\n"
    "  --figures DIR  the workbench's charts (position, error, torque per joint) as files in DIR, with charts.pdf\n"
    "                 (one chart per page) and the scenario.json they came from; drawn by armlab-figures\n"
    "  --figure-format LIST  any of svg, pdf, png (default all three)\n"
    "  --json         metrics as JSON on stdout instead of the table\n"
    "  --timing       report simulated seconds per wall second on stderr\n"
    "  --save-scenario FILE  the scenario as run, as JSON\n"
    "Outputs are all-or-nothing: every file is written complete beside its target and then renamed; when a run\n"
    "diverges no CSV, MAT or figures are written.",
    [](const std::vector<std::string>& args) {
      const RunOptions options = parseRunOptions(args, false);
      return executeRuns(scenarioFrom(options), options);
    }});

const CommandRegistrar compareCommand({
    "compare",
    "run several controllers on one scenario and print their metrics side by side",
    "usage: armlab-cli compare (SCENARIO.json | --preset NAME) [--controllers KIND,KIND,...] [--csv FILE] [--mat FILE]\n"
    "                          [--figures DIR] [--json]   (the files as for 'run')\n"
    "  --controllers  replaces the scenario's controllers by these kinds with their default gains\n"
    "                 (kinds: see 'armlab-cli controllers')",
    [](const std::vector<std::string>& args) {
      const RunOptions options = parseRunOptions(args, true);
      return executeRuns(scenarioFrom(options), options);
    }});

const CommandRegistrar presetsCommand({
    "presets",
    "list the named scenario presets (thesis experiments); --show NAME prints one as JSON",
    "usage: armlab-cli presets [--show NAME]",
    [](const std::vector<std::string>& args) {
      if (args.size() == 2 && args[0] == "--show") {
        writeStandardOutput(serializeScenario(loadPreset(args[1])));
        return 0;
      }
      require(args.empty(), "usage: armlab-cli presets [--show NAME]");
      for (const auto& name : presetNames()) {
        const Scenario scenario = loadPreset(name);
        std::cout << std::left << std::setw(32) << name << scenario.description << '\n';
      }
      return 0;
    }});

const CommandRegistrar controllersCommand({
    "controllers",
    "list the controller kinds with their parameters (name, default, range, unit)",
    "usage: armlab-cli controllers",
    [](const std::vector<std::string>& args) {
      require(args.empty(), "usage: armlab-cli controllers");
      for (const auto& info : controllerKinds()) {
        std::cout << info.kind << "  " << info.displayName << "  " << info.reference << '\n';
        const auto controller = info.create(2);
        for (const auto& spec : controller->parameters().specs())
          std::cout << "    " << std::left << std::setw(8) << spec.name << " default " << std::setw(8)
                    << spec.defaultValue << " range [" << spec.minimum << ", " << spec.maximum << "] " << spec.unit
                    << "  " << spec.description << '\n';
      }
      return 0;
    }});

}  // namespace
}  // namespace armlab::cli
