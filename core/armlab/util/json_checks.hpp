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

/// A number as a message shows it (default stream precision: "1e+06", "0.05").
inline std::string formatNumber(double x) {
  std::ostringstream out;
  out << x;
  return out.str();
}

}  // namespace armlab
