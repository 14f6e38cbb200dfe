#include "figures_program.hpp"

#include "program_launch.hpp"

namespace armlab::cli {

int runFiguresProgram(const std::vector<std::string>& arguments) {
  return runProgram(siblingProgram("ARMLAB_FIGURES", "armlab-figures"), arguments,
                    "build the armlab-figures target, or set ARMLAB_FIGURES");
}

}  // namespace armlab::cli
