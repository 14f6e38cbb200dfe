#include "armlab/sweep/sweep_presets.hpp"

#include <algorithm>

#include "armlab/util/error.hpp"

namespace armlab::sweep {

std::vector<std::string> sweepPresetNames() {
  std::vector<std::string> names;
  for (const auto& preset : embeddedSweepPresets()) names.emplace_back(preset.name);
  std::sort(names.begin(), names.end());
  return names;
}

std::string sweepPresetText(const std::string& name) {
  for (const auto& preset : embeddedSweepPresets())
    if (name == preset.name) return preset.json;
  std::string known;
  for (const auto& n : sweepPresetNames()) known += (known.empty() ? "" : ", ") + n;
  throw InputError("unknown sweep preset \"" + name + "\" (known: " + known + ")");
}

SweepSpec loadSweepPreset(const std::string& name) {
  const std::string text = sweepPresetText(name);
  try {
    return parseSweepSpec(text);
  } catch (const InputError& error) {
    throw InputError("sweep preset " + name + ": " + error.what());
  }
}

}  // namespace armlab::sweep
