// armlab-cli: run any ArmLab scenario headless. Subcommands register themselves (cli_command.hpp).
#include <algorithm>
#include <csignal>
#include <cstdio>
#include <exception>
#include <iostream>

#include "armlab/util/atomic_file.hpp"
#include "armlab/util/error.hpp"
#include "armlab/util/process_memory.hpp"
#include "cli_command.hpp"

// This dispatcher is also armlab-render's and armlab-sweep-mpi's (app/cli/extra.cmake), each built with its own
// name here, so that their help names the program that prints it.
#ifndef ARMLAB_PROGRAM_NAME
#define ARMLAB_PROGRAM_NAME "armlab-cli"
#endif

namespace armlab::cli {

namespace {
constexpr const char* kProgramName = ARMLAB_PROGRAM_NAME;

void printHelp() {
  auto sorted = commands();
  std::sort(sorted.begin(), sorted.end(), [](const auto& a, const auto& b) { return a.name < b.name; });
  std::cout << "usage: " << kProgramName << " COMMAND [ARGS...]\n\ncommands:\n";
  for (const auto& command : sorted) std::cout << "  " << command.name << "  " << command.summary << '\n';
  std::cout << "\n'" << kProgramName << " help COMMAND' (or COMMAND --help) shows a command's usage.\n"
            << kExitCodesHelp;
}

bool asksForHelp(const std::vector<std::string>& args) {
  return std::any_of(args.begin(), args.end(), [](const std::string& a) { return a == "--help" || a == "-h"; });
}

int reportError(const std::string& command, const char* what, int code) {
  std::cerr << "armlab-cli " << command << ": error: " << armlab::boundedMessage(what) << '\n';
  return code;
}
}  // namespace

}  // namespace armlab::cli

int main(int argc, char** argv) {
  armlab::keepFreedMemoryForReuse();  // compare and sweeps run many simulations in one process
  // A file size limit (ulimit -f) must fail the write that crosses it, not kill the process half-way through a
  // temporary: with SIGXFSZ ignored, write() returns EFBIG and the output discipline removes the temporary.
  std::signal(SIGXFSZ, SIG_IGN);
  using namespace armlab::cli;
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "help" || args[0] == "--help" || args[0] == "-h") {
    if (args.size() > 1) {
      for (const auto& command : commands())
        if (command.name == args[1]) {
          std::cout << command.usage << '\n' << kExitCodesHelp;
          return 0;
        }
      std::cerr << kProgramName << ": unknown command " << armlab::quoteInput(args[1]) << " (try '" << kProgramName
                << " help')\n";
      return armlab::kExitBadInput;
    }
    printHelp();
    return args.empty() ? armlab::kExitBadInput : armlab::kExitOk;
  }
  for (const auto& command : commands()) {
    if (command.name != args[0]) continue;
    const std::vector<std::string> rest(args.begin() + 1, args.end());
    int code = armlab::kExitOk;
    try {
      if (asksForHelp(rest)) {
        std::cout << command.usage << '\n' << kExitCodesHelp;
      } else {
        code = command.run(rest);
      }
      armlab::writeStandardOutput({});  // a cut standard output is an error, never exit 0
    } catch (const armlab::InputError& error) {
      return reportError(command.name, error.what(), armlab::kExitBadInput);
    } catch (const armlab::OutputError& error) {
      return reportError(command.name, error.what(), armlab::kExitOutput);
    } catch (const std::bad_alloc&) {
      return reportError(command.name, "out of memory", 1);
    } catch (const std::exception& error) {
      return reportError(command.name, error.what(), 1);
    }
    return code;
  }
  std::cerr << kProgramName << ": unknown command " << armlab::quoteInput(args[0]) << " (try '" << kProgramName
            << " help')\n";
  return armlab::kExitBadInput;
}
