#include "armlab/replicate/claims.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "armlab/util/error.hpp"

namespace armlab::replicate {

namespace {

using nlohmann::json;

const std::set<std::string> kRuleKeys = {"experiment", "metric", "subject", "others",        "joints",
                                         "relation",   "factor", "low",     "high",          "limit",
                                         "values",     "settling_time",     "error_tolerance"};

std::string text(const json& object, const std::string& key, const std::string& where, bool required = true) {
  if (!object.contains(key)) {
    require(!required, where + ": missing key '" + key + "'");
    return {};
  }
  require(object[key].is_string(), where + ": '" + key + "' must be a string");
  return object[key].get<std::string>();
}

double number(const json& object, const std::string& key, const std::string& where, double fallback) {
  if (!object.contains(key)) return fallback;
  require(object[key].is_number() && std::isfinite(object[key].get<double>()),
          where + ": '" + key + "' must be a finite number");
  return object[key].get<double>();
}

ClaimRule parseRule(const json& object, const std::string& where) {
  require(object.is_object(), where + " must be an object");
  for (const auto& item : object.items())
    require(kRuleKeys.count(item.key()) > 0, where + ": unknown key '" + item.key() + "'");
  ClaimRule rule;
  rule.experiment = text(object, "experiment", where);
  rule.metric = text(object, "metric", where);
  rule.subject = text(object, "subject", where);
  rule.relation = text(object, "relation", where);
  require(std::find(kRelations.begin(), kRelations.end(), rule.relation) != kRelations.end(),
          where + ": relation '" + rule.relation + "' is not one of all_within_factor, below_by_factor, "
                  "above_by_factor, ratio_in, ordered, at_most, near_values");
  if (object.contains("others")) {
    require(object["others"].is_array(), where + ": 'others' must be a list of controller labels");
    for (const json& other : object["others"]) {
      require(other.is_string(), where + ": 'others' must be a list of controller labels");
      rule.others.push_back(other.get<std::string>());
    }
  }
  if (object.contains("joints")) {
    require(object["joints"].is_array(), where + ": 'joints' must be a list");
    for (const json& joint : object["joints"]) {
      require(joint.is_string() || joint.is_number_integer(), where + ": 'joints' holds joint numbers or names");
      rule.joints.push_back(joint.is_string() ? joint.get<std::string>() : std::to_string(joint.get<int>()));
    }
  }
  if (object.contains("values")) {
    require(object["values"].is_array(), where + ": 'values' must be a list of numbers");
    for (const json& value : object["values"]) {
      require(value.is_number(), where + ": 'values' must be a list of numbers");
      rule.values.push_back(value.get<double>());
    }
  }
  rule.factor = number(object, "factor", where, 1.0);
  rule.low = number(object, "low", where, 0.0);
  rule.high = number(object, "high", where, 0.0);
  rule.limit = number(object, "limit", where, 0.0);
  if (object.contains("settling_time")) rule.settlingTime = number(object, "settling_time", where, 0.0);
  if (object.contains("error_tolerance")) rule.errorTolerance = number(object, "error_tolerance", where, 0.0);
  require(rule.factor >= 1.0, where + ": 'factor' must be at least 1");
  const bool comparesOthers = rule.relation != "at_most";
  require(!comparesOthers || !rule.others.empty(), where + ": relation '" + rule.relation + "' needs 'others'");
  if (rule.relation == "ratio_in")
    require(rule.low > 0.0 && rule.high > rule.low, where + ": ratio_in needs 0 < low < high");
  if (rule.relation == "near_values")
    require(rule.values.size() == rule.others.size() + 1, where + ": near_values needs one value per controller");
  return rule;
}

std::string format(double value) {
  if (std::isnan(value) || std::isinf(value)) return "never";  // convergence_time: a time that never came
  std::ostringstream out;
  out << std::setprecision(3) << value;
  return out.str();
}

/// A time that never came compares as +infinity (convergence_time is NaN then).
double comparable(double value) { return std::isnan(value) ? std::numeric_limits<double>::infinity() : value; }

std::string jointText(const std::string& joint) {
  if (joint.empty()) return "";
  const bool numbered = std::all_of(joint.begin(), joint.end(), [](char c) { return c >= '0' && c <= '9'; });
  return (numbered ? "joint " : "") + joint + ": ";
}

}  // namespace

std::string embeddedClaimsText() {
  for (const EmbeddedPreset& file : embeddedClaimFiles())
    if (std::string(file.name) == "claims") return file.json;
  throw std::runtime_error("claims.json is not embedded (resources/claims/claims.json)");
}

std::vector<Claim> parseClaims(const std::string& jsonText) {
  json document;
  try {
    document = json::parse(jsonText);
  } catch (const json::parse_error& error) {
    throw InputError(std::string("claims: not valid JSON: ") + error.what());
  }
  require(document.is_object() && document.contains("claims") && document["claims"].is_array(),
          "claims: the file needs a 'claims' list");
  std::vector<Claim> claims;
  std::set<std::string> ids;
  for (const json& entry : document["claims"]) {
    require(entry.is_object(), "claims: every entry must be an object");
    Claim claim;
    claim.id = text(entry, "id", "claims: an entry");
    const std::string where = "claims: " + claim.id;
    require(ids.insert(claim.id).second, where + ": the id is used twice");
    for (const auto& item : entry.items()) {
      static const std::set<std::string> keys = {"id",      "section", "thesis", "thesis_number",
                                                 "reading", "figure",  "rule",   "sensitivity"};
      require(keys.count(item.key()) > 0, where + ": unknown key '" + item.key() + "' (a verdict is never stored)");
    }
    claim.section = text(entry, "section", where);
    claim.thesisWords = text(entry, "thesis", where);
    claim.thesisNumber = text(entry, "thesis_number", where);
    claim.reading = text(entry, "reading", where, false);
    claim.figure = text(entry, "figure", where);
    require(entry.contains("rule"), where + ": missing key 'rule'");
    claim.rule = parseRule(entry["rule"], where + ": rule");
    if (entry.contains("sensitivity")) {
      require(entry["sensitivity"].is_array(), where + ": 'sensitivity' must be a list");
      for (const json& variant : entry["sensitivity"]) {
        const std::string at = where + ": sensitivity";
        require(variant.is_object(), at + ": every entry must be an object");
        ClaimVariant parsed;
        parsed.choice = text(variant, "choice", at);
        parsed.label = text(variant, "label", at);
        parsed.sweep = text(variant, "sweep", at, false);
        // The variant overrides keys of the claim's rule; everything else stays as the rule says.
        json overridden = entry["rule"];
        for (const auto& item : variant.items())
          if (item.key() != "choice" && item.key() != "label" && item.key() != "sweep") overridden[item.key()] = item.value();
        parsed.rule = parseRule(overridden, at + " '" + parsed.label + "'");
        claim.sensitivity.push_back(std::move(parsed));
      }
    }
    claims.push_back(std::move(claim));
  }
  return claims;
}

std::string toString(Verdict verdict) {
  switch (verdict) {
    case Verdict::holds: return "holds";
    case Verdict::holdsInPart: return "holds in part";
    case Verdict::doesNotHold: return "does not hold";
    case Verdict::cannotBeDecided: return "cannot be decided";
  }
  return "cannot be decided";
}

Evaluation evaluate(const ClaimRule& rule, const Measure& measure) {
  Evaluation evaluation;
  std::string missing;
  const auto value = [&](const std::string& controller, const std::string& joint) -> double {
    const std::optional<double> measured =
        measure({rule.experiment, controller, joint, rule.metric, rule.settlingTime, rule.errorTolerance});
    if (!measured && missing.empty())
      missing = rule.metric + " of '" + controller + "'" + (joint.empty() ? "" : " (" + jointText(joint) + ")") +
                " in " + rule.experiment + " was not measured";
    return measured.value_or(std::numeric_limits<double>::quiet_NaN());
  };
  const std::vector<std::string> joints = rule.joints.empty() ? std::vector<std::string>{""} : rule.joints;
  std::vector<std::string> all{rule.subject};
  all.insert(all.end(), rule.others.begin(), rule.others.end());
  for (const std::string& joint : joints) {
    const std::string at = jointText(joint);
    if (rule.relation == "all_within_factor") {
      double lowest = std::numeric_limits<double>::infinity(), highest = 0.0;
      std::string listed;
      for (const std::string& controller : all) {
        const double v = comparable(value(controller, joint));
        lowest = std::min(lowest, v), highest = std::max(highest, v);
        listed += (listed.empty() ? "" : ", ") + controller + " " + format(v);
      }
      const double spread = highest / lowest;  // inf when one never came or one is 0 and another not
      const bool passed = lowest > 0.0 ? spread <= rule.factor : highest == 0.0;
      evaluation.checks.push_back({at + listed + ": largest / smallest " + format(spread) +
                                       (passed ? " <= " : " > ") + format(rule.factor),
                                   passed});
    } else if (rule.relation == "ordered") {
      bool passed = true;
      std::string listed;
      double previous = -std::numeric_limits<double>::infinity();
      for (const std::string& controller : all) {
        const double v = comparable(value(controller, joint));
        passed = passed && previous < v;
        previous = v;
        listed += (listed.empty() ? "" : " < ") + controller + " " + format(v);
      }
      evaluation.checks.push_back({at + listed + (passed ? ": in this order" : ": not in this order"), passed});
    } else if (rule.relation == "at_most") {
      const double v = comparable(value(rule.subject, joint));
      const bool passed = v <= rule.limit;
      evaluation.checks.push_back(
          {at + rule.subject + " " + format(v) + (passed ? " <= " : " > ") + format(rule.limit), passed});
    } else if (rule.relation == "near_values") {
      for (std::size_t i = 0; i < all.size(); ++i) {
        const double v = comparable(value(all[i], joint));
        const double printed = rule.values[i];
        const bool passed = v >= printed / rule.factor && v <= printed * rule.factor;
        evaluation.checks.push_back({at + all[i] + " " + format(v) + " vs the thesis's " + format(printed) +
                                         (passed ? ": within a factor " : ": not within a factor ") + format(rule.factor),
                                     passed});
      }
    } else {
      const double subject = comparable(value(rule.subject, joint));
      for (const std::string& other : rule.others) {
        const double against = comparable(value(other, joint));
        const double ratio = subject / against;
        bool passed = false;
        std::string relation;
        if (rule.relation == "below_by_factor") {
          passed = subject * rule.factor < against;
          relation = passed ? " < 1/" : " >= 1/";
          relation += format(rule.factor);
        } else if (rule.relation == "above_by_factor") {
          passed = subject > against * rule.factor;
          relation = (passed ? " > " : " <= ") + format(rule.factor);
        } else {  // ratio_in
          passed = ratio >= rule.low && ratio <= rule.high;
          relation = (passed ? " in [" : " outside [") + format(rule.low) + ", " + format(rule.high) + "]";
        }
        evaluation.checks.push_back({at + rule.subject + " " + format(subject) + " vs " + other + " " +
                                         format(against) + ": ratio " + format(ratio) + relation,
                                     passed});
      }
    }
  }
  if (!missing.empty()) {
    evaluation.verdict = Verdict::cannotBeDecided;
    evaluation.reason = missing;
    return evaluation;
  }
  const auto passed = static_cast<std::size_t>(
      std::count_if(evaluation.checks.begin(), evaluation.checks.end(), [](const Check& c) { return c.passed; }));
  evaluation.verdict = passed == evaluation.checks.size() ? Verdict::holds
                       : passed == 0                      ? Verdict::doesNotHold
                                                          : Verdict::holdsInPart;
  evaluation.reason = std::to_string(passed) + " of " + std::to_string(evaluation.checks.size()) +
                      " comparisons pass (" + rule.metric + ", " + rule.relation + ")";
  return evaluation;
}

}  // namespace armlab::replicate
