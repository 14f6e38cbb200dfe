#include "program_launch.hpp"

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <stdexcept>

extern char** environ;

namespace armlab::cli {

std::string siblingProgram(const char* environmentVariable, const std::string& name) {
  if (const char* path = std::getenv(environmentVariable)) return path;
  std::error_code error;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", error);
  if (!error) {
    const std::filesystem::path beside = self.parent_path() / name;
    if (std::filesystem::exists(beside)) return beside.string();
  }
  return name;  // from PATH
}

namespace {
// argv for `program`: its own name, then `args`, then the terminating null (pointers into `storage`).
std::vector<char*> argumentVector(const std::string& program, const std::vector<std::string>& args,
                                  std::vector<std::string>& storage) {
  storage = {program};
  storage.insert(storage.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : storage) argv.push_back(a.data());
  argv.push_back(nullptr);
  return argv;
}
}  // namespace

void replaceProcess(const std::string& program, const std::vector<std::string>& args, const std::string& hint) {
  std::vector<std::string> storage;
  std::vector<char*> argv = argumentVector(program, args, storage);
  std::cout.flush();  // the new image writes to the same standard output after what this one printed
  std::cerr.flush();
  execvp(program.c_str(), argv.data());
  throw std::runtime_error("cannot start " + program + " (" + hint + ")");
}

int runProgram(const std::string& program, const std::vector<std::string>& args, const std::string& hint) {
  std::vector<std::string> storage;
  std::vector<char*> argv = argumentVector(program, args, storage);
  std::cout.flush();  // the child writes to the same standard output after what this process printed
  pid_t child = 0;
  if (posix_spawnp(&child, program.c_str(), nullptr, nullptr, argv.data(), environ) != 0)
    throw std::runtime_error("cannot start " + program + " (" + hint + ")");
  int status = 0;
  while (waitpid(child, &status, 0) < 0)
    if (errno != EINTR) throw std::runtime_error(program + " did not finish");
  if (!WIFEXITED(status)) throw std::runtime_error(program + " did not finish");
  return WEXITSTATUS(status);
}

}  // namespace armlab::cli
