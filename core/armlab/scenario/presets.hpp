#pragma once
// Named scenario presets: resources/presets/NAME.json embedded at build time (core/embed_presets.cmake).
#include <string>
#include <vector>

#include "armlab/scenario/scenario.hpp"

namespace armlab {

struct EmbeddedPreset {
  const char* name;
  const char* json;
};
const std::vector<EmbeddedPreset>& embeddedPresets();

/// Names of every preset, sorted.
std::vector<std::string> presetNames();
/// The parsed preset; throws InputError listing the names if `name` is unknown.
Scenario loadPreset(const std::string& name);

}  // namespace armlab
