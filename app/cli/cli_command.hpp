#pragma once
// Subcommands of armlab-cli register themselves from their own source file, so each area owns its commands.
#include <functional>
#include <string>
#include <vector>

namespace armlab::cli {

struct CliCommand {
  std::string name;     ///< e.g. "run"
  std::string summary;  ///< one line for `armlab-cli help`
  std::string usage;    ///< full usage text
  /// Arguments after the command name. Returns the process exit code; throw armlab::InputError for bad input.
  std::function<int(const std::vector<std::string>& args)> run;
};

std::vector<CliCommand>& commands();

/// Printed under every command's usage: the same codes in every command (README, "Exit codes").
inline constexpr const char* kExitCodesHelp =
    "exit codes: 0 ok, 2 bad input (the message names the key or option), 3 a run diverged, failed or did not\n"
    "converge, 4 an output could not be written (nothing was published), 1 an unexpected internal error\n";

struct CommandRegistrar {
  explicit CommandRegistrar(CliCommand command) { commands().push_back(std::move(command)); }
};

}  // namespace armlab::cli
