// armlab-cli replicate: the thesis's experiments of chapters 3–5 in one command (issue 14). It runs the dynamics
// presets, the IK presets, the LMI problems and the sweep presets, computes every claim's verdict from the measured
// numbers by the rule of resources/claims/claims.json (replicate/claims.hpp), and writes the data as CSV, claims.json,
// report.html and, through armlab-figures (Qt offscreen; armlab-cli links no Qt), the figures and report.pdf.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>
#include <tbb/parallel_for.h>

#include "armlab/ik/ik_presets.hpp"
#include "armlab/kinematics/models.hpp"
#include "armlab/lmi/gain_lmi.hpp"
#include "armlab/metrics/metrics.hpp"
#include "armlab/replicate/claims.hpp"
#include "armlab/scenario/presets.hpp"
#include "armlab/scenario/scenario.hpp"
#include "armlab/sweep/sweep_presets.hpp"
#include "armlab/util/atomic_file.hpp"
#include "armlab/util/error.hpp"
#include "cli_command.hpp"
#include "cli_options.hpp"
#include "figures_program.hpp"
#include "ik_output.hpp"

namespace armlab::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::ordered_json;
using replicate::Claim;
using replicate::ClaimRule;
using replicate::Evaluation;
using replicate::MeasureQuery;
using replicate::Verdict;
using sweep::Design;
using sweep::Factor;
using sweep::SweepSpec;
using sweep::drawValues;
using sweep::loadSweepPreset;
using sweep::scenarioForDraw;

const char* const kUsage =
    "usage: armlab-cli replicate --out DIR [--quick] [--draws N] [--no-figures]\n"
    "Runs the thesis's experiments (the dynamics presets of §4.6, §4.14 and §5.5, the IK presets of chapter 3, the\n"
    "LMI problems of §4.13 and the sweep presets) and writes into DIR:\n"
    "  data/*.csv     one CSV per experiment (the same bytes for the same commit)\n"
    "  figures/EXPERIMENT/*.svg|pdf|png   the workbench's charts, drawn headless by armlab-figures\n"
    "  claims.json    every claim of the thesis with its rule, the measured numbers, the computed verdict and its\n"
    "                 sensitivity to the choices the thesis leaves open (resources/claims/claims.json)\n"
    "  report.html, report.pdf   the claims table and the figures\n"
    "  --quick        a few sweep draws (8) and no slow comparator IK presets: for CI; the verdicts are the same\n"
    "  --draws N      draws per sweep preset (default: the preset's own count, 1,000; --quick 8)\n"
    "  --no-figures   data, claims.json and report.html only (no armlab-figures, no report.pdf)\n"
    "Exit 3 when a run failed (its claims are 'cannot be decided'; everything else is still written).\n"
    "docs/replication.md describes the claims file, the rules and the sensitivity.";

struct Options {
  std::string out;
  bool quick = false, figures = true;
  std::uint64_t draws = 0;
};

Options parse(const std::vector<std::string>& args) {
  Options options;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    const auto value = [&]() -> std::string {
      require(i + 1 < args.size(), "option " + a + " needs a value");
      return args[++i];
    };
    if (a == "--out") options.out = parsePath(value(), a);
    else if (a == "--quick") options.quick = true;
    else if (a == "--no-figures") options.figures = false;
    else if (a == "--draws") options.draws = static_cast<std::uint64_t>(parseInteger(value(), a, 1, 100000));
    else throw InputError("unknown option " + quoteInput(a) + " (see 'armlab-cli replicate --help')");
  }
  require(!options.out.empty(), "missing --out DIR (see 'armlab-cli replicate --help')");
  if (options.draws == 0 && options.quick) options.draws = 8;  // 0: each sweep preset's own count
  return options;
}

// --- the experiments ---------------------------------------------------------------------------------------------

struct DynamicsExperiment {
  const char* preset;
  const char* link1Figure;  ///< the thesis's figure of link 1 this experiment redraws (link 2 is the next one)
  const char* link2Figure;
  const char* note;         ///< how the experiment differs from the printed figure, if it does
};
const DynamicsExperiment kDynamics[] = {
    {"s4_6_1_model_uncertainty", "4.1", "4.2", ""},
    {"s4_6_2_noise", "4.4", "4.5", ""},
    {"s4_6_3_disturbance", "4.6", "4.7", ""},
    {"s4_14_from_rest", "4.8", "4.9", " (Figure 4.10 is their IAE)"},
    {"s4_14_on_trajectory", "4.8", "4.9", ", started on the trajectory (C13)"},
    {"s4_14_lmi_from_rest", "4.8", "4.9", ", with the LMI-synthesized gains of §4.13"},
    {"s5_5_from_rest", "5.1", "5.2", " (Figure 5.3 is their IAE)"},
    {"s5_5_on_trajectory", "5.1", "5.2", ", started on the trajectory (C13)"},
};

struct IkExperiment {
  std::string name;
  const char* thesisFigures;
  std::function<IkPresetResult()> run;
  bool inQuick;
};
std::vector<IkExperiment> ikExperiments() {
  const auto preset = [](const char* name) { return [name] { return runIkPreset(name); }; };
  return {
      {"two_link_fuzzy_vs_dls", "Figures 3.4 and 3.5", preset("two_link_fuzzy_vs_dls"), true},
      // The DLS gain is a choice the thesis leaves open (§3.2.1): the same comparison at two other gains.
      {"two_link_fuzzy_vs_dls_gain_9_7", "Figure 3.4, DLS gain K = 9/7 /s", [] { return runTwoLinkFuzzyVsDls(9.0 / 7.0); }, true},
      {"two_link_fuzzy_vs_dls_gain_2", "Figure 3.4, DLS gain K = 2 /s", [] { return runTwoLinkFuzzyVsDls(2.0); }, true},
      {"scara_nonsingular_smc", "Figures 3.10–3.16", preset("scara_nonsingular_smc"), true},
      {"scara_singular_pass_smc", "Figures 3.19–3.24", preset("scara_singular_pass_smc"), true},
      {"scara_table_3_3", "Table 3.3, Figures 3.15 and 3.17", preset("scara_table_3_3"), true},
      {"scara_singular_pass_pseudo_inverse", "comparator of Figures 3.19–3.24", preset("scara_singular_pass_pseudo_inverse"), false},
      {"scara_singular_pass_novakovic", "(3.41)–(3.48) through the singularity", preset("scara_singular_pass_novakovic"), false},
  };
}

const char* const kSweeps[] = {"s4_6_mass_noise", "s4_14_mass_friction_disturbance", "s5_5_mass_friction_initial"};

std::string number(double value) {
  std::ostringstream out;
  out << std::setprecision(10) << value;
  return out.str();
}

std::string csvField(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

MetricsOptions metricsFor(const MetricsOptions& base, const std::optional<double>& settling,
                          const std::optional<double>& tolerance) {
  MetricsOptions options = base;
  if (settling) options.settlingTime = *settling;
  if (tolerance) options.errorTolerance = *tolerance;
  return options;
}

std::string optionsKey(const MetricsOptions& options) {
  return number(options.settlingTime) + "|" + number(options.errorTolerance);
}

std::optional<double> metricOf(const RunMetrics& metrics, const std::string& joint, const std::string& metric) {
  int index = 0;
  try {
    index = std::stoi(joint) - 1;
  } catch (const std::exception&) {
    return std::nullopt;
  }
  if (index < 0 || index >= static_cast<int>(metrics.joints.size())) return std::nullopt;
  for (const MetricDescriptor& d : metricDescriptors())
    if (metric == d.key) return metrics.joints[static_cast<std::size_t>(index)].*(d.member);
  return std::nullopt;
}

struct DynamicsResult {
  Scenario scenario;
  std::vector<RunResult> runs;
  std::map<std::string, RunMetrics> metricsCache;  // controller index | options → metrics

  const RunMetrics* metrics(std::size_t controller, const MetricsOptions& options) {
    if (runs[controller].status != SimulationStatus::Finished) return nullptr;
    const std::string key = std::to_string(controller) + "|" + optionsKey(options);
    auto found = metricsCache.find(key);
    if (found == metricsCache.end())
      found = metricsCache.emplace(key, computeMetrics(runs[controller].recording, options)).first;
    return &found->second;
  }
};

struct IkResult {
  IkPresetResult result;
  std::map<std::string, double> figures;
};

/// One sweep's draws: per draw and metric options, each controller's metrics (empty when its run failed).
struct SweepResult {
  SweepSpec spec;
  std::vector<std::string> optionKeys;
  std::vector<std::map<std::string, std::vector<std::optional<RunMetrics>>>> draws;
};

SweepResult runSweep(const std::string& name, std::uint64_t draws, const std::vector<MetricsOptions>& options) {
  SweepResult sweep;
  sweep.spec = loadSweepPreset(name);
  // The Latin hypercube is laid over the drawn count, so a smaller count is a smaller design, not a prefix.
  if (sweep.spec.design == Design::MonteCarlo && draws > 0) sweep.spec.samples = draws;
  const std::uint64_t count = draws > 0 ? std::min<std::uint64_t>(sweep.spec.drawCount(), draws) : sweep.spec.drawCount();
  sweep.draws.resize(count);
  // Draw i depends only on the sweep's seed and i: the result is the same at any thread count.
  tbb::parallel_for(std::uint64_t{0}, count, [&](std::uint64_t i) {
    const Scenario scenario = scenarioForDraw(sweep.spec, i);
    for (int c = 0; c < sweep.spec.controllerCount(); ++c) {
      const RunResult run = runScenario(scenario, c);
      for (const MetricsOptions& o : options) {
        auto& slot = sweep.draws[i][optionsKey(o)];
        slot.resize(static_cast<std::size_t>(sweep.spec.controllerCount()));
        if (run.status == SimulationStatus::Finished) slot[static_cast<std::size_t>(c)] = computeMetrics(run.recording, o);
      }
    }
  });
  return sweep;
}

// --- claims ------------------------------------------------------------------------------------------------------

ordered_json checksJson(const Evaluation& evaluation) {
  ordered_json checks = ordered_json::array();
  for (const replicate::Check& check : evaluation.checks) checks.push_back({{"text", check.text}, {"passed", check.passed}});
  return checks;
}

struct Replication {
  std::map<std::string, DynamicsResult> dynamics;
  std::map<std::string, IkResult> ik;
  std::map<std::string, SweepResult> sweeps;

  std::optional<double> measure(const MeasureQuery& q) {
    if (auto found = dynamics.find(q.experiment); found != dynamics.end()) {
      DynamicsResult& result = found->second;
      for (std::size_t c = 0; c < result.scenario.controllers.size(); ++c) {
        if (result.runs[c].label != q.controller) continue;
        const RunMetrics* metrics = result.metrics(c, metricsFor(result.scenario.metrics, q.settlingTime, q.errorTolerance));
        return metrics ? metricOf(*metrics, q.joint, q.metric) : std::nullopt;
      }
      return std::nullopt;
    }
    if (auto found = ik.find(q.experiment); found != ik.end()) {
      const auto& figures = found->second.figures;
      const auto completed = figures.find(q.controller + ".completed");
      if (completed == figures.end() || completed->second != 1.0) return std::nullopt;
      const auto value = figures.find(q.controller + "." + q.metric + (q.joint.empty() ? "" : "_" + q.joint));
      if (value == figures.end()) return std::nullopt;
      return value->second;
    }
    return std::nullopt;
  }

  /// The rule on every draw of a sweep: how many draws give each verdict.
  ordered_json evaluateOverDraws(const ClaimRule& rule, const std::string& sweepName, Verdict& overall) {
    const SweepResult& sweep = sweeps.at(sweepName);
    std::map<Verdict, std::uint64_t> counts;
    for (const auto& draw : sweep.draws) {
      const auto measureDraw = [&](const MeasureQuery& q) -> std::optional<double> {
        const auto found = draw.find(optionsKey(metricsFor(sweep.spec.base.metrics, q.settlingTime, q.errorTolerance)));
        if (found == draw.end()) return std::nullopt;
        for (std::size_t c = 0; c < sweep.spec.base.controllers.size(); ++c) {
          const ControllerSpec& spec = sweep.spec.base.controllers[c];
          if (spec.label != q.controller) continue;
          return found->second[c] ? metricOf(*found->second[c], q.joint, q.metric) : std::nullopt;
        }
        return std::nullopt;
      };
      ++counts[replicate::evaluate(rule, measureDraw).verdict];
    }
    const std::uint64_t total = sweep.draws.size();
    // The verdict most draws give (the share is reported beside it); a tie, or an undecidable draw, cannot be
    // decided: the distribution does not settle the claim either way then.
    overall = Verdict::cannotBeDecided;
    std::uint64_t most = 0;
    bool tie = false;
    for (const auto& [verdict, count] : counts) {
      if (count > most) overall = verdict, most = count, tie = false;
      else if (count == most && count > 0) tie = true;
    }
    if (tie || counts[Verdict::cannotBeDecided] > 0) overall = Verdict::cannotBeDecided;
    ordered_json result = {{"sweep", sweepName}, {"draws", total}};
    for (Verdict v : {Verdict::holds, Verdict::holdsInPart, Verdict::doesNotHold, Verdict::cannotBeDecided})
      result["draws_" + replicate::toString(v)] = counts[v];
    // The share of draws giving the verdict, with its Wilson score 95 % interval (the draws are independent).
    const double n = static_cast<double>(total), share = n > 0 ? static_cast<double>(most) / n : 0.0, z = 1.959964;
    const double centre = (share + z * z / (2 * n)) / (1 + z * z / n);
    const double half = z * std::sqrt(share * (1 - share) / n + z * z / (4 * n * n)) / (1 + z * z / n);
    result["share"] = share;
    result["share_95ci"] = {n > 0 ? centre - half : 0.0, n > 0 ? centre + half : 1.0};
    return result;
  }
};

std::string sensitivitySummary(Verdict verdict, const ordered_json& variants) {
  std::vector<std::string> changed, same;
  for (const auto& variant : variants) {
    const std::string text = variant["choice"].get<std::string>() + " (" + variant["label"].get<std::string>() + ")";
    if (variant["verdict"].get<std::string>() == replicate::toString(verdict)) same.push_back(text);
    else changed.push_back(text + ": " + variant["verdict"].get<std::string>());
  }
  if (variants.empty()) return "no open choice is evaluated";
  if (changed.empty()) return "the verdict stays '" + replicate::toString(verdict) + "' across every choice evaluated";
  std::string summary = "the verdict changes with ";
  for (std::size_t i = 0; i < changed.size(); ++i) summary += (i ? "; " : "") + changed[i];
  return summary + (same.empty() ? "" : " (unchanged elsewhere)");
}

// --- outputs -----------------------------------------------------------------------------------------------------

void writeDynamicsCsv(std::ostream& out, DynamicsResult& result) {
  // Every metric with the preset's options, and the §4.6 window and §4.14 tolerance choices beside them.
  out << "controller,joint";
  for (const MetricDescriptor& d : metricDescriptors()) out << ',' << d.key << " [" << d.unit << ']';
  out << ",max_error_after_2s [rad],max_error_after_5s [rad],convergence_time_tol_0.05 [s]\n";
  for (std::size_t c = 0; c < result.runs.size(); ++c) {
    const RunMetrics* metrics = result.metrics(c, result.scenario.metrics);
    if (!metrics) {
      out << csvField(result.runs[c].label) << ",," << csvField(result.runs[c].message) << '\n';
      continue;
    }
    const RunMetrics* from2 = result.metrics(c, metricsFor(result.scenario.metrics, 2.0, std::nullopt));
    const RunMetrics* from5 = result.metrics(c, metricsFor(result.scenario.metrics, 5.0, std::nullopt));
    const RunMetrics* loose = result.metrics(c, metricsFor(result.scenario.metrics, std::nullopt, 0.05));
    for (std::size_t j = 0; j < metrics->joints.size(); ++j) {
      out << csvField(result.runs[c].label) << ',' << j + 1;
      for (const MetricDescriptor& d : metricDescriptors()) out << ',' << number(metrics->joints[j].*(d.member));
      out << ',' << number(from2->joints[j].maxErrorAfterSettling) << ',' << number(from5->joints[j].maxErrorAfterSettling)
          << ',' << number(loose->joints[j].convergenceTime) << '\n';
    }
  }
}

void writeSweepCsv(std::ostream& out, const SweepResult& sweep) {
  out << "draw";
  for (const Factor& factor : sweep.spec.factors) out << ',' << csvField(factor.path);
  out << ",controller,joint";
  for (const MetricDescriptor& d : metricDescriptors()) out << ',' << d.key << " [" << d.unit << ']';
  out << '\n';
  const std::string key = optionsKey(sweep.spec.base.metrics);
  for (std::uint64_t i = 0; i < sweep.draws.size(); ++i) {
    const std::vector<double> values = drawValues(sweep.spec, i);
    const auto found = sweep.draws[i].find(key);
    for (std::size_t c = 0; c < sweep.spec.base.controllers.size(); ++c) {
      const std::string label = sweep.spec.base.controllers[c].label;
      const std::optional<RunMetrics>* metrics = found == sweep.draws[i].end() ? nullptr : &found->second[c];
      const std::size_t joints = metrics && *metrics ? (*metrics)->joints.size() : 0;
      for (std::size_t j = 0; j < std::max<std::size_t>(joints, 1); ++j) {
        out << i;
        for (double v : values) out << ',' << number(v);
        out << ',' << csvField(label) << ',' << (joints ? std::to_string(j + 1) : "failed");
        for (const MetricDescriptor& d : metricDescriptors())
          out << ',' << (joints ? number((*metrics)->joints[j].*(d.member)) : "");
        out << '\n';
      }
    }
  }
}

std::string html(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else if (c == '"') out += "&quot;";
    else out += c;
  }
  return out;
}

std::string verdictColour(const std::string& verdict) {
  if (verdict == "holds") return "#d9f2d9";
  if (verdict == "holds in part") return "#fff2cc";
  if (verdict == "does not hold") return "#f8d7da";
  return "#e2e3e5";
}

struct FigureEntry {
  std::string file;     ///< relative to DIR, without the extension
  std::string caption;  ///< what it shows and which scenario made it
};

std::string reportHtml(const ordered_json& claims, const std::vector<FigureEntry>& figures,
                       const std::vector<std::string>& lmiLines, const Options& options) {
  std::ostringstream out;
  out << "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>ArmLab replication report</title>\n"
         "<style>body{font-family:sans-serif;font-size:9pt}table{border-collapse:collapse}"
         "td,th{border:1px solid #999;padding:2px 4px;vertical-align:top;font-size:7pt}</style></head><body>\n"
         "<h1>ArmLab: replication of the thesis, chapters 3–5</h1>\n"
         "<p>Made by <code>armlab-cli replicate"
      << (options.quick ? " --quick" : "") << "</code> ("
      << (options.draws ? std::to_string(options.draws) : std::string("each preset's own count of")) << " draws per sweep). Each verdict is computed from the measured numbers by the rule of "
         "resources/claims/claims.json (docs/replication.md); none is stored. The sensitivity column shows the "
         "verdict under the other values of the choices the thesis leaves open.</p>\n"
         "<h2>Claims</h2>\n<table width=\"100%\">\n<tr><th>claim</th><th>thesis</th><th>ArmLab measured</th><th>verdict</th>"
         "<th>sensitivity</th></tr>\n";
  for (const auto& claim : claims["claims"]) {
    const std::string verdict = claim["verdict"];
    const std::string figureFile = "figures/" + claim["figure"].get<std::string>();
    std::string figureName = claim["figure"];
    for (std::size_t i = 0; i < figures.size(); ++i)
      if (figures[i].file == figureFile) figureName = std::to_string(i + 1).insert(0, 1, 'R');
    out << "<tr><td><b>" << html(claim["section"]) << "</b><br>" << html(claim["id"]) << "<br>Figure "
        << html(figureName) << "</td><td>“" << html(claim["thesis"]) << "”<br><i>" << html(claim["thesis_number"])
        << "</i><br>reading: " << html(claim["reading"]) << "</td><td>";
    for (const auto& check : claim["checks"])
      out << (check["passed"].get<bool>() ? "✓ " : "✗ ") << html(check["text"]) << "<br>";
    out << "</td><td bgcolor=\"" << verdictColour(verdict) << "\"><b>" << html(verdict) << "</b><br>"
        << html(claim["reason"]) << "</td><td>";
    for (const auto& variant : claim["sensitivity"]) {
      out << html(variant["choice"]) << " — " << html(variant["label"]) << ": <b>" << html(variant["verdict"]) << "</b>";
      if (variant.contains("over_draws"))
      {
        const auto& draws = variant["over_draws"];
        std::ostringstream share;
        share << std::fixed << std::setprecision(0) << 100 * draws["share"].get<double>() << " % of "
              << draws["draws"].get<std::uint64_t>() << " draws, 95 % CI " << 100 * draws["share_95ci"][0].get<double>()
              << "–" << 100 * draws["share_95ci"][1].get<double>() << " %";
        out << " (" << share.str() << ")";
      }
      out << "<br>";
    }
    out << "<i>" << html(claim["sensitivity_summary"]) << "</i></td></tr>\n";
  }
  out << "</table>\n<h2>LMI problems (§4.13, errata E13–E14)</h2>\n<ul>\n";
  for (const std::string& line : lmiLines) out << "<li>" << html(line) << "</li>\n";
  out << "</ul>\n<h2>Figures</h2>\n";
  if (!options.figures) out << "<p>Not drawn (--no-figures).</p>\n";
  for (std::size_t i = 0; options.figures && i < figures.size(); ++i)
    out << "<p><img src=\"" << html(figures[i].file) << ".png\" width=\"600\"><br><b>Figure R" << i + 1 << ".</b> "
        << html(figures[i].caption) << " (" << html(figures[i].file) << ".svg, .pdf)</p>\n";
  out << "</body></html>\n";
  return out.str();
}

int runReplicate(const std::vector<std::string>& args) {
  const Options options = parse(args);
  const auto started = std::chrono::steady_clock::now();
  const std::vector<Claim> claims = replicate::parseClaims(replicate::embeddedClaimsText());
  const nlohmann::json claimsSource = nlohmann::json::parse(replicate::embeddedClaimsText());
  std::error_code error;
  fs::create_directories(fs::path(options.out) / "data", error);
  if (error) throw OutputError("cannot create " + (fs::path(options.out) / "data").string() + ": " + error.message());
  const fs::path out(options.out);
  Replication replication;
  int exitCode = kExitOk;

  // Dynamics (chapters 4 and 5).
  for (const DynamicsExperiment& experiment : kDynamics) {
    DynamicsResult result;
    result.scenario = loadPreset(experiment.preset);
    for (std::size_t c = 0; c < result.scenario.controllers.size(); ++c) {
      result.runs.push_back(runScenario(result.scenario, static_cast<int>(c)));
      if (result.runs.back().status != SimulationStatus::Finished) {
        std::cerr << "armlab-cli replicate: " << experiment.preset << ": " << result.runs.back().label << ": "
                  << result.runs.back().message << '\n';
        exitCode = kExitRunFailed;
      }
    }
    replication.dynamics.emplace(experiment.preset, std::move(result));
  }
  // Inverse kinematics (chapter 3).
  const std::vector<IkExperiment> ikList = ikExperiments();
  for (const IkExperiment& experiment : ikList) {
    if (options.quick && !experiment.inQuick) continue;
    IkResult result{experiment.run(), {}};
    for (const auto& [key, value] : result.result.figures) result.figures[key] = value;
    replication.ik.emplace(experiment.name, std::move(result));
  }
  // Sweeps: the metric options every claim evaluated on a sweep needs.
  std::map<std::string, std::vector<MetricsOptions>> sweepOptions;
  for (const char* name : kSweeps) sweepOptions[name].push_back(loadSweepPreset(name).base.metrics);
  for (const Claim& claim : claims)
    for (const auto& variant : claim.sensitivity)
      if (!variant.sweep.empty()) {
        require(sweepOptions.count(variant.sweep) > 0, "claims: " + claim.id + ": unknown sweep " + variant.sweep);
        auto& list = sweepOptions[variant.sweep];
        const MetricsOptions o = metricsFor(list.front(), variant.rule.settlingTime, variant.rule.errorTolerance);
        if (std::none_of(list.begin(), list.end(), [&](const MetricsOptions& x) { return optionsKey(x) == optionsKey(o); }))
          list.push_back(o);
      }
  ordered_json claimsJson = {{"generator", "armlab-cli replicate"},
                             {"mode", options.quick ? "quick" : "full"},
                             {"sweep_draws", ordered_json::object()},
                             {"claims", ordered_json::array()}};
  for (const char* name : kSweeps) {
    replication.sweeps.emplace(name, runSweep(name, options.draws, sweepOptions[name]));
    claimsJson["sweep_draws"][name] = replication.sweeps.at(name).draws.size();
  }

  // Claims: every verdict computed here, from the numbers just measured.
  const auto measure = [&](const MeasureQuery& q) { return replication.measure(q); };
  std::set<std::string> claimFigures;
  for (const Claim& claim : claims) {
    const Evaluation evaluation = replicate::evaluate(claim.rule, measure);
    ordered_json entry = {{"id", claim.id},
                          {"section", claim.section},
                          {"thesis", claim.thesisWords},
                          {"thesis_number", claim.thesisNumber},
                          {"reading", claim.reading},
                          {"experiment", claim.rule.experiment},
                          {"figure", claim.figure}};
    entry["figure_files"] = ordered_json::array();
    if (options.figures)
      for (const char* format : {"svg", "pdf", "png"}) entry["figure_files"].push_back("figures/" + claim.figure + "." + format);
    claimFigures.insert(claim.figure);
    for (const auto& source : claimsSource["claims"])
      if (source["id"] == claim.id) entry["rule"] = source["rule"];
    entry["verdict"] = replicate::toString(evaluation.verdict);
    entry["reason"] = evaluation.reason;
    entry["checks"] = checksJson(evaluation);
    entry["sensitivity"] = ordered_json::array();
    for (const auto& variant : claim.sensitivity) {
      ordered_json v = {{"choice", variant.choice}, {"label", variant.label}};
      if (variant.sweep.empty()) {
        const Evaluation e = replicate::evaluate(variant.rule, measure);
        v["verdict"] = replicate::toString(e.verdict);
        v["reason"] = e.reason;
        v["checks"] = checksJson(e);
      } else {
        Verdict overall = Verdict::cannotBeDecided;
        v["over_draws"] = replication.evaluateOverDraws(variant.rule, variant.sweep, overall);
        v["verdict"] = replicate::toString(overall);
      }
      entry["sensitivity"].push_back(v);
    }
    entry["sensitivity_summary"] = sensitivitySummary(evaluation.verdict, entry["sensitivity"]);
    claimsJson["claims"].push_back(entry);
  }

  // LMI (§4.13): synthesis at the default bound, the γ-vs-bound curve, and Table 4.1's gains analysed.
  StagedFiles outputs;
  std::vector<std::string> lmiLines;
  {
    const lmi::GainSynthesis synthesis = lmi::synthesizeGains(lmi::SynthesisOptions{});
    const std::vector<lmi::TradeOffPoint> curve =
        lmi::gammaVersusBound(lmi::SynthesisOptions{}, lmi::logSpacedBounds(0.5, 50.0, 9));
    Vector kp(2), kvHybrid(2), kvRbf(2);
    kp << 25, 25;
    kvHybrid << 250, 250;
    kvRbf << 10, 10;
    const lmi::GainAnalysis hybrid = lmi::analyzeGain(kp, kvHybrid), rbf = lmi::analyzeGain(kp, kvRbf);
    std::ostringstream line;
    line << "synthesis (E14b) at bound " << lmi::SynthesisOptions{}.gainBound << ": " << lmi::toString(synthesis.status)
         << ", gamma " << number(synthesis.gamma) << ", kp " << number(synthesis.kp[0]) << ", kv " << number(synthesis.kv[0]);
    lmiLines.push_back(line.str());
    lmiLines.push_back("Table 4.1 hybrid gains kp 25, kv 250 analysed (E14a): " + std::string(lmi::toString(hybrid.status)) +
                       ", beta " + number(hybrid.beta) + " (frequency domain " + number(hybrid.frequencyBeta) + ")");
    lmiLines.push_back("Table 4.1 RBF gains kp 25, kv 10 analysed (E14a): " + std::string(lmi::toString(rbf.status)) +
                       ", beta " + number(rbf.beta) + " (frequency domain " + number(rbf.frequencyBeta) + ")");
    for (lmi::PrintedProblem problem : {lmi::PrintedProblem::Eq455, lmi::PrintedProblem::Eq4101}) {
      const lmi::PrintedProblemReport printed = lmi::solvePrintedProblem(problem, 2);
      lmiLines.push_back(std::string("the LMI (") + lmi::toString(problem) + ") as printed: " +
                         lmi::toString(printed.status) + ", " + printed.message);
    }
    outputs.stage((out / "data" / "lmi_curve.csv").string(), [&](std::ostream& csv) {
      csv << "gain_bound,status,gamma,beta,exact_beta,kp1,kv1\n";
      for (const lmi::TradeOffPoint& p : curve)
        csv << number(p.gainBound) << ',' << lmi::toString(p.status) << ',' << number(p.gamma) << ',' << number(p.beta)
            << ',' << number(p.exactBeta) << ',' << (p.kp.size() ? number(p.kp[0]) : "") << ','
            << (p.kv.size() ? number(p.kv[0]) : "") << '\n';
    });
  }

  // Data: one CSV per experiment, and the figures' jobs.
  ordered_json manifest = {{"formats", {"svg", "pdf", "png"}}, {"width", 800}, {"height", 500}, {"jobs", ordered_json::array()}};
  std::vector<FigureEntry> figures;
  for (const DynamicsExperiment& experiment : kDynamics) {
    DynamicsResult& result = replication.dynamics.at(experiment.preset);
    outputs.stage((out / "data" / (std::string(experiment.preset) + ".csv")).string(),
                  [&](std::ostream& csv) { writeDynamicsCsv(csv, result); });
    const fs::path folder = out / "figures" / experiment.preset;
    if (!options.figures) continue;
    fs::create_directories(folder, error);
    if (error) throw OutputError("cannot create " + folder.string() + ": " + error.message());
    const std::string scenarioText = serializeScenario(result.scenario);
    outputs.stage((folder / "scenario.json").string(), [&](std::ostream& file) { file << scenarioText; });
    manifest["jobs"].push_back({{"kind", "scenario"},
                                {"scenario", (folder / "scenario.json").string()},
                                {"out", folder.string()},
                                {"thesis_figures", {experiment.link1Figure, experiment.link2Figure}}});
    for (const char* figure : {experiment.link1Figure, experiment.link2Figure}) {
      std::string stem = figure;
      std::replace(stem.begin(), stem.end(), '.', '_');
      figures.push_back({"figures/" + std::string(experiment.preset) + "/figure_" + stem,
                         "Position, tracking error and torque of link " + std::string(figure == experiment.link1Figure ? "1" : "2") +
                             ", every controller of preset " + experiment.preset + ": the thesis's Figure " + figure +
                             experiment.note});
    }
  }
  for (const IkExperiment& experiment : ikList) {
    const auto found = replication.ik.find(experiment.name);
    if (found == replication.ik.end()) continue;
    const IkPresetResult& result = found->second.result;
    const KinematicChain chain = makeKinematicModel(result.model);
    const fs::path csvPath = out / "data" / (experiment.name + ".csv");
    outputs.stage(csvPath.string(), [&](std::ostream& csv) { writeIkRunsCsv(csv, chain, result.runs); });
    outputs.stage((out / "data" / (experiment.name + "_figures.csv")).string(), [&](std::ostream& csv) {
      csv << "figure,value\n";
      for (const auto& [key, value] : result.figures) csv << key << ',' << number(value) << '\n';
    });
    if (!options.figures) continue;
    const fs::path folder = out / "figures" / experiment.name;
    // One panel per joint or task axis, stacked with one legend of the runs (the thesis draws each joint's rate and
    // each axis' error in a figure of its own, Figures 3.10–3.16 and 3.19–3.24), each with its own unit.
    const auto jointPanels = [&](const std::string& prefix, const std::string& quantity, const char* rateSuffix) {
      ordered_json panels = ordered_json::array();
      for (const DhJoint& joint : chain.joints()) {
        const std::string unit = std::string(joint.type == JointType::prismatic ? "m" : "rad") + rateSuffix;
        panels.push_back({{"column", prefix + joint.name}, {"title", joint.name}, {"y_label", joint.name + quantity + " [" + unit + "]"}});
      }
      return panels;
    };
    ordered_json errorPanels = ordered_json::array();
    for (TaskAxis axis : result.runs.front().run.axes)
      errorPanels.push_back({{"column", std::string("e_") + toString(axis)}, {"title", toString(axis)},
                             {"y_label", std::string("e ") + toString(axis) + (axis == TaskAxis::yaw ? " [rad]" : " [m]")}});
    manifest["jobs"].push_back(
        {{"kind", "series"},
         {"csv", csvPath.string()},
         {"out", folder.string()},
         {"charts",
          {{{"stem", "ik_error"}, {"prefix", "e_"}, {"title", "Task error e = x_d − x, " + experiment.name}, {"panels", errorPanels}},
           {{"stem", "ik_rates"}, {"prefix", "qdot_"}, {"title", "Joint rates, " + experiment.name}, {"panels", jointPanels("qdot_", " rate", "/s")}},
           {{"stem", "ik_joints"}, {"prefix", "q_"}, {"title", "Joint values, " + experiment.name}, {"panels", jointPanels("q_", "", "")}}}}});
    for (const char* stem : {"ik_error", "ik_rates"})
      figures.push_back({"figures/" + experiment.name + "/" + stem,
                         std::string(stem == std::string("ik_error") ? "Task error" : "Joint rates") + " of every run of " +
                             experiment.name + " (" + result.description + "); the thesis's " + experiment.thesisFigures});
  }
  for (const char* name : kSweeps)
    outputs.stage((out / "data" / ("sweep_" + std::string(name) + ".csv")).string(),
                  [&](std::ostream& csv) { writeSweepCsv(csv, replication.sweeps.at(name)); });
  // Every figure a claim names must be among those drawn.
  for (const std::string& figure : claimFigures) {
    const bool drawn = std::any_of(figures.begin(), figures.end(), [&](const FigureEntry& f) { return f.file == "figures/" + figure; });
    require(!options.figures || drawn, "claims: figure " + figure + " is not drawn by replicate");
  }
  const std::string reportText = reportHtml(claimsJson, figures, lmiLines, options);
  outputs.stage((out / "claims.json").string(), [&](std::ostream& file) { file << claimsJson.dump(2) << '\n'; });
  outputs.stage((out / "report.html").string(), [&](std::ostream& file) { file << reportText; });
  if (options.figures) {
    manifest["jobs"].push_back({{"kind", "pdf"},
                                {"html", (out / "report.html").string()},
                                {"out", (out / "report.pdf").string()},
                                {"title", "ArmLab replication report"}});
    outputs.stage((out / "figures" / "manifest.json").string(), [&](std::ostream& file) { file << manifest.dump(2) << '\n'; });
  }
  outputs.commit();
  // The figures and the PDF after the data (each written to a temporary and renamed by armlab-figures).
  if (options.figures) {
    const int figuresExit = runFiguresProgram({"--manifest", (out / "figures" / "manifest.json").string()});
    if (figuresExit != 0) exitCode = figuresExit == kExitRunFailed ? kExitRunFailed : kExitOutput;
  }
  std::map<std::string, int> tally;
  for (const auto& claim : claimsJson["claims"]) ++tally[claim["verdict"].get<std::string>()];
  std::cout << "replicate: " << claimsJson["claims"].size() << " claims";
  for (const auto& [verdict, count] : tally) std::cout << ", " << count << " " << verdict;
  std::cout << "; wrote " << (out / "claims.json").string() << ", " << (out / "report.html").string()
            << (options.figures ? ", report.pdf and the figures" : "") << " in "
            << std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count() << " s\n";
  return exitCode;
}

const CommandRegistrar kReplicateRegistrar({"replicate",
                                            "run every thesis experiment and write the claims table, figures and a "
                                            "PDF replication report",
                                            kUsage, runReplicate});

}  // namespace
}  // namespace armlab::cli
