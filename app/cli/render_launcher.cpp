// armlab-cli render: handed to armlab-render (app/render) with the same arguments, whose exit code it returns, so
// that armlab-cli links none of OSG, OSMesa (and through it LLVM) or X11 (issue 16): they cost every other command
// tens of milliseconds of dynamic loading.
#include "cli_command.hpp"
#include "program_launch.hpp"
#include "render_usage.hpp"

namespace armlab::cli {
namespace {

int launchRender(const std::vector<std::string>& args) {
  std::vector<std::string> renderArgs{"render"};
  renderArgs.insert(renderArgs.end(), args.begin(), args.end());
  return runProgram(siblingProgram("ARMLAB_RENDER", "armlab-render"), renderArgs,
                    "build the armlab-render target, or set ARMLAB_RENDER");
}

const CommandRegistrar registrar{CliCommand{"render", kRenderSummary, kRenderUsage, launchRender}};

}  // namespace
}  // namespace armlab::cli
