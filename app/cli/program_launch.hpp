#pragma once
// armlab-cli hands the commands that need heavy libraries to programs of their own, so that it loads none of them
// (issue 16): `run --figures` runs armlab-figures (Qt), `render` runs armlab-render (OSG, OSMesa), and `sweep` under
// mpirun becomes armlab-sweep-mpi (OpenMPI).
#include <string>
#include <vector>

namespace armlab::cli {

/// The program to run: $ENVIRONMENT_VARIABLE if set, else `name` beside this executable, else `name` from PATH.
std::string siblingProgram(const char* environmentVariable, const std::string& name);

/// Runs `program` with `args` (without argv[0]), standard streams shared, and returns its exit code. Throws
/// std::runtime_error naming `hint` when it cannot start, and when it ends by a signal.
int runProgram(const std::string& program, const std::vector<std::string>& args, const std::string& hint);

/// Replaces this process by `program` with `args` (without argv[0]): same process id, environment and streams
/// (what mpirun needs of its ranks). Returns only by throwing std::runtime_error naming `hint`.
[[noreturn]] void replaceProcess(const std::string& program, const std::vector<std::string>& args,
                                 const std::string& hint);

}  // namespace armlab::cli
