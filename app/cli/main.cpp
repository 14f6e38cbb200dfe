// armlab-cli: run any ArmLab scenario headless. Subcommands register themselves (cli_command.hpp).
#include <algorithm>
#include <exception>
#include <iostream>

#include "armlab/util/error.hpp"
#include "armlab/util/process_memory.hpp"
#include "cli_command.hpp"

namespace armlab::cli {

std::vector<CliCommand>& commands() {
  static std::vector<CliCommand> list;
  return list;
}

namespace {
void printHelp() {
  auto sorted = commands();
  std::sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  std::cout << "usage: armlab-cli COMMAND [ARGS...]\n\ncommands:\n";
  for (const auto& command : sorted) std::cout << "  " << command.name << "  " << command.summary << '\n';
  std::cout << "\n'armlab-cli help COMMAND' shows a command's usage.\n";
}
}  // namespace

}  // namespace armlab::cli

int main(int argc, char** argv) {
  armlab::keepFreedMemoryForReuse();  // compare and sweeps run many simulations in one process
  using namespace armlab::cli;
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "help" || args[0] == "--help" || args[0] == "-h") {
    if (args.size() > 1) {
      for (const auto& command : commands())
        if (command.name == args[1]) {
          std::cout << command.usage << '\n';
          return 0;
        }
    }
    printHelp();
    return args.empty() ? 2 : 0;
  }
  for (const auto& command : commands()) {
    if (command.name != args[0]) continue;
    try {
      return command.run(std::vector<std::string>(args.begin() + 1, args.end()));
    } catch (const armlab::InputError& error) {
      std::cerr << "armlab-cli " << command.name << ": error: " << error.what() << '\n';
      return 2;
    } catch (const std::exception& error) {
      std::cerr << "armlab-cli " << command.name << ": error: " << error.what() << '\n';
      return 1;
    }
  }
  std::cerr << "armlab-cli: unknown command \"" << args[0] << "\" (try 'armlab-cli help')\n";
  return 2;
}
