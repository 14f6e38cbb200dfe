#include "figures_program.hpp"

#include <spawn.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <stdexcept>

extern char** environ;

namespace armlab::cli {

namespace {
std::string figuresProgram() {
  if (const char* path = std::getenv("ARMLAB_FIGURES")) return path;
  std::error_code error;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", error);
  if (!error) {
    const std::filesystem::path beside = self.parent_path() / "armlab-figures";
    if (std::filesystem::exists(beside)) return beside.string();
  }
  return "armlab-figures";  // from PATH
}
}  // namespace

int runFiguresProgram(const std::vector<std::string>& arguments) {
  const std::string program = figuresProgram();
  std::vector<std::string> args{program};
  args.insert(args.end(), arguments.begin(), arguments.end());
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  std::cout.flush();
  pid_t child = 0;
  if (posix_spawnp(&child, program.c_str(), nullptr, nullptr, argv.data(), environ) != 0)
    throw std::runtime_error("cannot start " + program + " (build the armlab-figures target, or set ARMLAB_FIGURES)");
  int status = 0;
  if (waitpid(child, &status, 0) < 0 || !WIFEXITED(status)) throw std::runtime_error(program + " did not finish");
  return WEXITSTATUS(status);
}

}  // namespace armlab::cli
