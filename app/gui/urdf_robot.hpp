#pragma once
// File → Open robot (URDF): the current scenario moved onto a URDF robot (issue 13, item 6).
#include <string>

#include "armlab/scenario/scenario.hpp"

namespace armlab::gui {

/// `current` with robot {"kind": "urdf", "file": path} (the file's single chain), joint sines of 0.2 rad about
/// the middle of each joint's limits (+0.5 rad for revolute joints, inside the limits) from the trajectory, and
/// every controller given gains from a 10 rad/s bandwidth (ζ = 1) per joint inertia unless it already has a tuning:
/// the thesis gains are sized for the 2-link arm. Throws InputError naming the file, link or joint if the URDF cannot
/// be used.
Scenario scenarioWithUrdfRobot(const Scenario& current, const std::string& path);

}  // namespace armlab::gui
