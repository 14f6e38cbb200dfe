#pragma once
// Recording export for MATLAB users: a MAT-file (v5, through libmatio) with one double column vector per recorded
// column and run, named <run>_<column> (e.g. CTC_q1, CTC_tau2), plus <run>_columns listing the units.
#include <string>
#include <vector>

#include "armlab/sim/recording.hpp"

namespace armlab::gui {

/// A MATLAB variable name from free text: letters, digits and '_', starting with a letter, at most 63 characters.
std::string matlabName(const std::string& text);

/// Writes the runs (labels[i] names recordings[i]) with t in [fromTime, toTime]; written to a temporary file and
/// renamed. Throws std::runtime_error naming the path on failure.
void writeMatFile(const std::vector<std::string>& labels, const std::vector<Recording>& recordings,
                  const std::string& path, double fromTime = -1e300, double toTime = 1e300);

}  // namespace armlab::gui
