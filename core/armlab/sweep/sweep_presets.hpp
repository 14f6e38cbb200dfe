#pragma once
// Named sweep presets: resources/sweeps/NAME.json embedded at build time (core/embed_presets.cmake), the thesis's
// robustness claims as distributions (§4.6, §4.14, §5.5; docs/results.md).
#include <string>
#include <vector>

#include "armlab/scenario/presets.hpp"
#include "armlab/sweep/sweep_spec.hpp"

namespace armlab {
const std::vector<EmbeddedPreset>& embeddedSweepPresets();
}  // namespace armlab

namespace armlab::sweep {

/// Names of every sweep preset, sorted.
std::vector<std::string> sweepPresetNames();
/// The preset's JSON text; throws InputError listing the names if `name` is unknown.
std::string sweepPresetText(const std::string& name);
/// The parsed preset.
SweepSpec loadSweepPreset(const std::string& name);

}  // namespace armlab::sweep
