#pragma once
// The IK runs' CSV (long format, one "run" column), shared by 'armlab-cli ik --csv' and 'armlab-cli replicate'.
#include <ostream>
#include <vector>

#include "armlab/ik/ik_presets.hpp"
#include "armlab/kinematics/kinematic_chain.hpp"

namespace armlab::cli {

/// run, t, q_<joint>..., qdot_<joint>..., x_<axis>..., xd_<axis>..., e_<axis>...: one row per recorded sample.
void writeIkRunsCsv(std::ostream& out, const KinematicChain& chain, const std::vector<IkPresetRun>& runs);

}  // namespace armlab::cli
