#pragma once
// Runs armlab-cli (ARMLAB_CLI_PATH, a compile definition of the test) with its output captured: shared by the
// suites that test the command line end to end.
#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace armlab::testing {

struct CliResult {
  int exitCode;
  std::string output;  // stdout and stderr
};

inline CliResult runCli(const std::string& arguments) {
  const std::string command = std::string(ARMLAB_CLI_PATH) + " " + arguments + " 2>&1";
  FILE* pipe = popen(command.c_str(), "r");
  std::string output;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe)) output += buffer;
  const int status = pclose(pipe);
  return {WEXITSTATUS(status), output};
}

}  // namespace armlab::testing
