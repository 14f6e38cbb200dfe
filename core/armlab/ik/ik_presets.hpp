#pragma once
// The chapter-3 experiments as named presets (issue 4), shared by `armlab-cli ik --preset` and the GUI.
#include <string>
#include <utility>
#include <vector>

#include "armlab/ik/closed_loop_ik.hpp"

namespace armlab {

struct IkPresetInfo {
  std::string name;
  std::string description;
};

struct IkPresetRun {
  std::string label;  ///< e.g. "smc_pd", "ann"
  ClosedLoopRun run;
};

struct IkPresetResult {
  std::string name, description, model;
  std::vector<IkPresetRun> runs;
  /// Named scalar results in a stable order, e.g. ("smc_pd.iae_x", 1.2e-5), ("fuzzy_pd.time_to_converge_s", 2.1).
  std::vector<std::pair<std::string, double>> figures;
  std::vector<std::string> notes;  ///< the readings used and what the thesis reports, for the report
};

/// Every preset with a one-line description.
std::vector<IkPresetInfo> ikPresets();
/// Runs the preset; throws InputError listing the names if unknown.
IkPresetResult runIkPreset(const std::string& name);

/// §3.2.1 (preset two_link_fuzzy_vs_dls) with the DLS comparator's gain K (the thesis gives none; the preset uses
/// K = 1 /s): DLS's convergence time scales as 1/K, so the sensitivity of "fuzzy is faster" is measured over K.
IkPresetResult runTwoLinkFuzzyVsDls(double dlsGain);

/// The figures for one run (IAE, max |e| per axis, max |q̇| per joint, time to converge, min σ) with `label.` prefix.
void appendRunFigures(const std::string& label, const ClosedLoopRun& run, const KinematicChain& chain,
                      std::vector<std::pair<std::string, double>>& figures);

/// RMS of ‖e‖ and of ‖q̇‖ over the recorded samples with t ≥ `from` (`label.rms_error_after_<from>s`,
/// `label.rms_joint_rate_after_<from>s`): the steady-state error and joint-rate chatter under noise.
void appendSteadyStateFigures(const std::string& label, const ClosedLoopRun& run, double from,
                              std::vector<std::pair<std::string, double>>& figures);

}  // namespace armlab
