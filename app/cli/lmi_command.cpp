// armlab-cli lmi: LMI analysis and synthesis of §4.5 / §4.13 (thesis E13, E14), the γ-vs-bound curve, JSON out.
#include <cmath>
#include <iomanip>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "armlab/lmi/apply_gains.hpp"
#include "armlab/lmi/gain_lmi.hpp"
#include "armlab/scenario/scenario.hpp"
#include "armlab/util/atomic_file.hpp"
#include "armlab/util/error.hpp"
#include "cli_command.hpp"
#include "cli_options.hpp"

namespace armlab::cli {
namespace {

using nlohmann::json;

const char* kUsage =
    "usage: armlab-cli lmi analyze --kp K[,K...] --kv K[,K...] [--json] [--out FILE]\n"
    "       armlab-cli lmi synthesize [--dof N] [--bound Y] [--q-min Q] [--json] [--out FILE]\n"
    "                                 [--apply SCENARIO.json --controller INDEX --save OUT.json]\n"
    "       armlab-cli lmi curve [--dof N] [--q-min Q] [--bounds Y,Y,... | --range LOW,HIGH,COUNT] [--json] [--out FILE]\n"
    "       armlab-cli lmi printed (4.55 | 4.101) [--dof N] [--json]\n"
    "analyze: least beta with A'P + PA + P^2/beta + I < 0 for A = [[0, I], [-kp, -kv]] (DSDP), and the\n"
    "  frequency-domain value sup_w |(jwI - A)^-1|^2 it must equal (thesis E14a).\n"
    "synthesize: max gamma^2 with Q = P^-1 >= q_min I and |Y| <= bound, Y = F Q (E14b); the gains sit on the bound.\n"
    "  --apply writes kp, kv into controller INDEX of a scenario and saves it (kv is dropped for P-SMC, E13).\n"
    "curve: the gamma-vs-bound trade-off. printed: the LMIs as printed, reported as what they are (E14).";

struct Options {
  std::string mode;
  std::vector<double> kp, kv, bounds;
  std::vector<double> range;
  int dof = 2;
  double bound = lmi::SynthesisOptions{}.gainBound;
  double qMin = lmi::SynthesisOptions{}.qMin;
  bool json = false;
  std::string out, apply, save, printed;
  int controller = -1;
};

Options parse(const std::vector<std::string>& args) {
  require(!args.empty(), "give a mode: analyze, synthesize, curve or printed (see 'armlab-cli lmi --help')");
  Options options;
  options.mode = args[0];
  require(options.mode == "analyze" || options.mode == "synthesize" || options.mode == "curve" ||
              options.mode == "printed",
          "unknown mode " + quoteInput(options.mode) +
              " (known: analyze, synthesize, curve, printed; see 'armlab-cli lmi --help')");
  for (std::size_t i = 1; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> std::string {
      require(i + 1 < args.size(), "option " + a + " needs a value");
      return args[++i];
    };
    // Gains and bounds are checked here, naming the option: 1e300 would reach the SDP solver as an unnamed
    // "initial point is not finite".
    auto gains = [&]() {
      const std::string text = value();
      std::vector<double> values = parseNumberList(text, a);
      for (double v : values)
        require(v > 0.0 && v <= 1e8, "option " + a + ": " + quoteInput(text) + ": every value must be in (0, 1e8]");
      return values;
    };
    if (a == "--kp") options.kp = gains();
    else if (a == "--kv") options.kv = gains();
    else if (a == "--bounds") options.bounds = gains();
    else if (a == "--range") options.range = parseNumberList(value(), a);
    else if (a == "--dof") options.dof = static_cast<int>(parseInteger(value(), a, 1, 64));
    else if (a == "--bound") options.bound = parseNumber(value(), a, 1e-6, 1e8);
    else if (a == "--q-min") options.qMin = parseNumber(value(), a, 1e-12, 1e6);
    else if (a == "--controller") options.controller = static_cast<int>(parseInteger(value(), a, 0, 1000));
    else if (a == "--json") options.json = true;
    else if (a == "--out") options.out = parsePath(value(), a);
    else if (a == "--apply") options.apply = parsePath(value(), a);
    else if (a == "--save") options.save = parsePath(value(), a);
    else if (options.mode == "printed" && options.printed.empty() && !a.empty() && a[0] != '-') options.printed = a;
    else throw InputError("unknown option " + quoteInput(a) + " (see 'armlab-cli lmi --help')");
  }
  return options;
}

json vectorJson(const Vector& v) { return std::vector<double>(v.data(), v.data() + v.size()); }
json matrixJson(const Matrix& m) {
  json rows = json::array();
  for (Eigen::Index r = 0; r < m.rows(); ++r) rows.push_back(vectorJson(m.row(r).transpose()));
  return rows;
}
// JSON has no infinity: a non-finite value is written as null.
json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

void emit(const json& document, const Options& options, const std::string& text) {
  if (!options.out.empty()) {
    writeFileAtomically(options.out, [&](std::ostream& stream) { stream << document.dump(2) << "\n"; });
  }
  if (options.json) {
    std::cout << document.dump(2) << "\n";
  } else {
    std::cout << text;
  }
}

int analyze(const Options& options) {
  require(!options.kp.empty() && !options.kv.empty(), "lmi analyze needs --kp and --kv");
  const Vector kp = Eigen::Map<const Vector>(options.kp.data(), static_cast<Eigen::Index>(options.kp.size()));
  const Vector kv = Eigen::Map<const Vector>(options.kv.data(), static_cast<Eigen::Index>(options.kv.size()));
  const lmi::GainAnalysis a = lmi::analyzeGain(kp, kv);
  json document = {{"problem", "analysis (E14a)"},
                   {"status", lmi::toString(a.status)},
                   {"message", a.message},
                   {"kp", vectorJson(a.kp)},
                   {"kv", vectorJson(a.kv)},
                   {"frequency_beta", number(a.frequencyBeta)}};
  std::ostringstream text;
  text << std::setprecision(10) << "status: " << lmi::toString(a.status) << "\n" << a.message << "\n";
  text << "frequency-domain beta = sup_w |(jwI - A)^-1|^2 = " << a.frequencyBeta << "\n";
  if (a.status == lmi::SdpStatus::Optimal) {
    document["beta"] = a.beta;
    document["gamma"] = a.gamma;
    document["relative_mismatch"] = a.relativeMismatch;
    document["P"] = matrixJson(a.P);
    text << "SDP beta = " << a.beta << "  gamma = 1/sqrt(beta) = " << a.gamma
         << "  relative mismatch = " << a.relativeMismatch << "\n";
  }
  emit(document, options, text.str());
  return a.status == lmi::SdpStatus::Optimal ? 0 : 3;
}

lmi::SynthesisOptions synthesisOptions(const Options& options) {
  lmi::SynthesisOptions s;
  s.dof = options.dof;
  s.gainBound = options.bound;
  s.qMin = options.qMin;
  return s;
}

int synthesize(const Options& options) {
  const lmi::GainSynthesis r = lmi::synthesizeGains(synthesisOptions(options));
  json document = {{"problem", "synthesis (E14b)"},
                   {"status", lmi::toString(r.status)},
                   {"message", r.message},
                   {"gain_bound", options.bound},
                   {"q_min", options.qMin}};
  std::ostringstream text;
  text << std::setprecision(8) << "status: " << lmi::toString(r.status) << "\n" << r.message << "\n";
  if (r.status == lmi::SdpStatus::Optimal) {
    document["kp"] = vectorJson(r.kp);
    document["kv"] = vectorJson(r.kv);
    document["gamma"] = r.gamma;
    document["beta"] = r.beta;
    document["exact_beta"] = r.exactBeta;
    document["P"] = matrixJson(r.P);
    document["certificate"] = {{"lmi_max_eigenvalue", r.certificate.lmiMaxEigenvalue},
                               {"p_min_eigenvalue", r.certificate.pMinEigenvalue},
                               {"frequency_beta", r.certificate.frequencyBeta},
                               {"holds", r.certificate.holds}};
    text << "kp = " << r.kp.transpose() << "\nkv = " << r.kv.transpose() << "\ngamma = " << r.gamma
         << "  beta = " << r.beta << "  exact beta of these gains = " << r.exactBeta << "\n"
         << "certificate: lambda_max(A'P + PA + P^2/beta + I) = " << r.certificate.lmiMaxEigenvalue
         << ", lambda_min(P) = " << r.certificate.pMinEigenvalue << (r.certificate.holds ? " (holds)" : " (FAILS)")
         << "\n";
  }
  if (!options.apply.empty()) {
    require(!options.save.empty() && options.controller >= 0, "lmi synthesize --apply needs --controller and --save");
    Scenario scenario = loadScenario(options.apply);
    require(options.controller < static_cast<int>(scenario.controllers.size()),
            "lmi: the scenario has " + std::to_string(scenario.controllers.size()) + " controllers");
    const lmi::AppliedGains applied = lmi::applyGains(r, scenario.controllers[options.controller]);
    saveScenario(scenario, options.save);
    document["applied_groups"] = applied.groups;
    document["applied_note"] = applied.note;
    text << "applied " << applied.groups.size() << " gain groups to controller " << options.controller << " -> "
         << options.save << (applied.note.empty() ? "" : "\n" + applied.note) << "\n";
  }
  emit(document, options, text.str());
  return r.status == lmi::SdpStatus::Optimal ? 0 : 3;
}

int curve(const Options& options) {
  std::vector<double> bounds = options.bounds;
  if (bounds.empty()) {
    const std::vector<double> range = options.range.empty() ? std::vector<double>{0.1, 1000.0, 13} : options.range;
    require(range.size() == 3, "lmi curve --range needs LOW,HIGH,COUNT");
    require(range[0] > 0.0 && range[1] > range[0] && range[1] <= 1e8,
            "option --range: needs 0 < LOW < HIGH <= 1e8");
    require(range[2] >= 2 && range[2] <= 1000 && range[2] == std::floor(range[2]),
            "option --range: COUNT must be a whole number in [2, 1000]");
    bounds = lmi::logSpacedBounds(range[0], range[1], static_cast<int>(range[2]));
  }
  const std::vector<lmi::TradeOffPoint> points = lmi::gammaVersusBound(synthesisOptions(options), bounds);
  json rows = json::array();
  std::ostringstream text;
  text << "gamma vs gain bound (q_min = " << options.qMin << ", dof = " << options.dof << ")\n"
       << std::setw(12) << "bound" << std::setw(16) << "status" << std::setw(12) << "gamma" << std::setw(12)
       << "exact_beta" << std::setw(12) << "kp1" << std::setw(12) << "kv1" << "\n";
  for (const lmi::TradeOffPoint& p : points) {
    const bool ok = p.status == lmi::SdpStatus::Optimal;
    rows.push_back({{"gain_bound", p.gainBound},
                    {"status", lmi::toString(p.status)},
                    {"gamma", ok ? json(p.gamma) : json(nullptr)},
                    {"beta", ok ? json(p.beta) : json(nullptr)},
                    {"exact_beta", ok ? json(p.exactBeta) : json(nullptr)},
                    {"kp", vectorJson(p.kp)},
                    {"kv", vectorJson(p.kv)}});
    text << std::setw(12) << std::setprecision(5) << p.gainBound << std::setw(16) << lmi::toString(p.status);
    if (ok) {
      text << std::setw(12) << std::setprecision(6) << p.gamma << std::setw(12) << p.exactBeta << std::setw(12)
           << p.kp[0] << std::setw(12) << p.kv[0];
    }
    text << "\n";
  }
  emit(json{{"problem", "gamma vs bound (E14b)"}, {"q_min", options.qMin}, {"points", rows}}, options, text.str());
  return 0;
}

int printed(const Options& options) {
  require(options.printed == "4.55" || options.printed == "4.101", "lmi printed needs 4.55 or 4.101");
  const lmi::PrintedProblem which = options.printed == "4.55" ? lmi::PrintedProblem::Eq455 : lmi::PrintedProblem::Eq4101;
  const lmi::PrintedProblemReport r = lmi::solvePrintedProblem(which, options.dof);
  json document = {{"problem", "(" + options.printed + ") as printed, X free"},
                   {"status", lmi::toString(r.status)},
                   {"message", r.message},
                   {"beta_last", r.beta},
                   {"p_min_eigenvalue_last", r.pMinEigenvalue},
                   {"gain_norm_last", number(r.gainNorm)}};
  emit(document, options, "status: " + std::string(lmi::toString(r.status)) + "\n" + r.message + "\n");
  return 0;
}

const CommandRegistrar registrar({"lmi", "LMI gain analysis / synthesis on DSDP, gamma-vs-bound curve (ch. 4, E13-E14)",
                                  kUsage, [](const std::vector<std::string>& args) {
                                    const Options options = parse(args);
                                    if (options.mode == "analyze") return analyze(options);
                                    if (options.mode == "synthesize") return synthesize(options);
                                    if (options.mode == "curve") return curve(options);
                                    return printed(options);
                                  }});

}  // namespace

void checkLmiArguments(const std::vector<std::string>& args) { (void)parse(args); }

}  // namespace armlab::cli
