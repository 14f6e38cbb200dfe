#include "armlab/scenario/presets.hpp"

#include <algorithm>

#include "armlab/util/error.hpp"

namespace armlab {

std::vector<std::string> presetNames() {
  std::vector<std::string> names;
  for (const auto& preset : embeddedPresets()) names.emplace_back(preset.name);
  std::sort(names.begin(), names.end());
  return names;
}

Scenario loadPreset(const std::string& name) {
  for (const auto& preset : embeddedPresets()) {
    if (name != preset.name) continue;
    try {
      return parseScenario(preset.json);
    } catch (const InputError& error) {
      throw InputError("preset " + name + ": " + error.what());
    }
  }
  std::string known;
  for (const auto& n : presetNames()) known += (known.empty() ? "" : ", ") + n;
  throw InputError("unknown preset " + quoteInput(name) + " (known: " + known + ")");
}

}  // namespace armlab
