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

struct CommandRegistrar {
  explicit CommandRegistrar(CliCommand command) { commands().push_back(std::move(command)); }
};

}  // namespace armlab::cli
