#pragma once
// armlab-figures (app/figures) draws the charts with Qt offscreen so that armlab-cli links no Qt: 'run --figures'
// and 'replicate' start it through here.
#include <string>
#include <vector>

namespace armlab::cli {

/// Runs armlab-figures ($ARMLAB_FIGURES, else beside armlab-cli, else from PATH) with `arguments` and returns its
/// exit code; throws std::runtime_error when it cannot be started or does not finish.
int runFiguresProgram(const std::vector<std::string>& arguments);

}  // namespace armlab::cli
