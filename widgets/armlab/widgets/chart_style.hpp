#pragma once
// Colours of the compared controllers, fixed by the controller's identity (its kind), not by its place in the list:
// CTC is the same blue whether it is compared first or third, in the window, the IAE bars and every export
// (issue 11: colours changed with the position in the list).
#include <QColor>
#include <string>

namespace armlab::widgets {

/// The colour of controller `kind` (a registry key, controllerKinds()); `occurrence` tells the second, third …
/// run of the same kind in one comparison apart (darker shades of the kind's colour). Unknown kinds get grey.
QColor controllerColour(const std::string& kind, int occurrence = 0);

/// The desired trajectory's dashed line: near-black, drawn over the runs.
QColor desiredColour();

}  // namespace armlab::widgets
