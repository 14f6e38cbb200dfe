#pragma once
// The render command's texts, shared by armlab-cli (which hands `render` to armlab-render) and armlab-render.
namespace armlab::cli {

inline constexpr const char* kRenderSummary = "render the arm at a time of a scenario to a PNG (headless, OSMesa)";
inline constexpr const char* kRenderUsage =
    "armlab-cli render SCENARIO --at T --png FILE [--width W] [--height H] [--view home|front] [--controller I]\n"
    "  SCENARIO  a scenario JSON file or a preset name\n"
    "  --at T    simulated time (s) to draw; the run stops there\n"
    "Drawn by armlab-render (beside armlab-cli, or $ARMLAB_RENDER), so that armlab-cli loads no 3D libraries.\n";

}  // namespace armlab::cli
