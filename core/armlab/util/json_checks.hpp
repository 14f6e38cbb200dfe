#pragma once
// Checks shared by the JSON specifications read with nlohmann::json (sweeps, tuning): one wording for every error.
#include <set>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "armlab/util/error.hpp"

namespace armlab {

/// Throws InputError "<owner>: unknown key \"<path>.<key>\"" for the first key of `object` not in `allowed`.
inline void rejectUnknownKeys(const nlohmann::json& object, const std::set<std::string>& allowed,
                              const std::string& path, const std::string& owner) {
  for (auto it = object.begin(); it != object.end(); ++it)
    if (!allowed.count(it.key()))
      throw InputError(owner + ": unknown key \"" + (path.empty() ? it.key() : path + "." + it.key()) + "\"");
}

/// `jsonText` parsed as the JSON object of an `owner` specification ("sweep", "tune"), every parse failure an
/// InputError naming it: "<owner>: malformed JSON: …", "<owner>: a number overflows: …" (1e999, which nlohmann
/// reports as out_of_range rather than a parse error), "<owner>: the specification must be a JSON object".
inline nlohmann::json parseSpecificationObject(const std::string& jsonText, const std::string& owner) {
  nlohmann::json json;
  try {
    json = nlohmann::json::parse(jsonText);
  } catch (const nlohmann::json::out_of_range& error) {
    throw InputError(owner + ": a number overflows: " + error.what());
  } catch (const nlohmann::json::exception& error) {
    throw InputError(owner + ": malformed JSON: " + error.what());
  }
  require(json.is_object(), owner + ": the specification must be a JSON object");
  return json;
}

/// A number as a message shows it (default stream precision: "1e+06", "0.05").
inline std::string formatNumber(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

}  // namespace armlab
