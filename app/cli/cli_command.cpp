#include "cli_command.hpp"

namespace armlab::cli {

std::vector<CliCommand>& commands() {
  static std::vector<CliCommand> list;
  return list;
}

}  // namespace armlab::cli
